"""Truthful colour (issue 27): the colour bar's labels have the digits the range needs, signed κ gets a
diverging map centred on zero with the zero marked, a robust range marks its clipped ends, and the
curve can be coloured by κ, |κ|, κ′ or edge length."""

import json

import numpy as np

from subdivstudio.analysis import curves
from subdivstudio.app import colouring
from subdivstudio.app.session_io import examples, read_session
from tests.app.window_helpers import drawn_labels, scalar_bar, select, settle, win  # noqa: F401


def _value(label: str, offset: str) -> float:
    return float(label.lstrip("≤≥ ")) + (float(offset) if offset else 0.0)


def test_circle8_under_s_kappa_reads_its_one_part_in_a_million(win, qtbot):
    """circle8 under S_κ, k = 2 was painted yellow to purple with ticks 1.00 five times (the variation is
    about 5e-6): now five different labels, each within a tenth of a step of the value it stands for,
    read back from the drawn text actors (an offset in the title when the range is narrow)."""
    P, closed = examples()["circle8"]
    win.session.set_polygon(P, closed)
    win.session.set_scheme("kappa", {"k": 2})
    settle(qtbot, win)
    bar = scalar_bar(win)
    labels = drawn_labels(bar)
    assert len(set(labels)) == 5, labels
    k = win.results.curve.kappa
    lo, hi = float(k.min()), float(k.max())
    assert 1e-7 < hi - lo < 1e-4  # the case: a variation of parts per million
    want = np.linspace(lo, hi, 5)
    step = (hi - lo) / 4
    assert bar.offset and bar.GetTitle() == f"curvature κ − {bar.offset}"
    got = [_value(text, bar.offset) for text in labels]
    assert np.abs(np.array(got) - want).max() < 0.1 * step, (labels, bar.offset)


def test_signed_curvature_gets_a_diverging_map_centred_on_zero(win, qtbot):
    """The default polygon has inflections: the map is diverging, its range symmetric about 0, the
    middle label "0" with a mark across the strip, and κ = 0 painted the map's dark middle (it was a
    sequential map with no zero, and inflections were one colour among others)."""
    settle(qtbot, win)
    bar = scalar_bar(win)
    k = win.results.curve.kappa
    m = max(-k.min(), k.max())
    assert k.min() < 0 < k.max()
    lut = win.viewport.scene.actors["curve"].mapper.lookup_table
    assert lut.GetRange() == (-m, m) and bar.GetLookupTable().GetRange() == (-m, m)
    assert drawn_labels(bar)[2] == "0" and bar.zero.GetVisibility()
    assert np.allclose(lut.map_value(0.0)[:3], colouring.DIVERGING(0.5)[:3], atol=0.02)
    assert max(colouring.DIVERGING(0.5)[:3]) < 0.2  # dark on the white background
    win.session.set_view(colour_by="abs_kappa")  # unsigned: sequential, no zero
    settle(qtbot, win)
    assert not bar.zero.GetVisibility() and bar.GetTitle() == "|κ|"
    assert bar.GetLookupTable().GetRange() == (float(np.abs(k).min()), float(np.abs(k).max()))


def test_a_robust_range_clips_a_spike_and_marks_the_clipped_ends(win, qtbot):
    """One spike set the range and the rest of the curve was one colour: the robust range spans the 1st
    to 99th percentile of κ over the whole curve and the bar says ≤ and ≥ at its ends."""
    P = win.session.points.copy()
    P[2] = P[1] + 1e-3 * (P[3] - P[1])  # nearly a corner: a spike of curvature
    win.session.set_points(P)
    win.session.set_scheme("L", {"k": 1})
    select(win.scheme_panel.colour_range, "robust")
    settle(qtbot, win)
    assert win.session.view["colour_range"] == "robust"
    k = win.results.curve.kappa
    lo, hi = np.percentile(k, colouring.ROBUST_PERCENTILES)
    m = max(-lo, hi)
    assert m < 0.2 * np.abs(k).max()  # the spike is clipped
    assert win.viewport.scene.actors["curve"].mapper.lookup_table.GetRange() == (-m, m)
    labels = drawn_labels(scalar_bar(win))
    assert labels[-1].startswith("≥ ")  # the spike's end is clipped ...
    assert labels[0].startswith("≤ ") == (k.min() < -m)  # ... the other end only if values lie beyond
    assert abs(float(labels[-1][2:]) - m) <= 0.01 * m


def test_colour_by_edge_length_and_kappa_prime_and_the_choice_is_saved(win, qtbot, tmp_path):
    """The curve can be coloured by the length of the edge leaving each point (Figure 8) or by κ′; the
    drawn values are those of the full curve at the drawn points; the choice is saved in the session."""
    settle(qtbot, win)
    select(win.scheme_panel.colour_by, "edge")
    settle(qtbot, win)
    drawn = win.results.drawn
    mesh = win.viewport.scene.meshes["curve"]
    Q = win.results.curve.Q
    edges = curves.edge_lengths(Q, closed=True)
    np.testing.assert_allclose(mesh.point_data["curvature"], edges[drawn.index], rtol=1e-12)
    bar = scalar_bar(win)
    assert bar.GetTitle() == "edge length" and not bar.zero.GetVisibility()
    assert bar.GetLookupTable().GetRange() == (float(edges.min()), float(edges.max()))
    select(win.scheme_panel.colour_by, "kappa_prime")
    settle(qtbot, win)
    np.testing.assert_allclose(
        win.viewport.scene.meshes["curve"].point_data["curvature"],
        win.results.curve.kappa_prime[win.results.drawn.index],
        rtol=1e-12,
    )
    assert scalar_bar(win).GetTitle() == "κ′ = dκ/ds"
    path = tmp_path / "coloured.json"
    assert win.save_to(path)
    assert json.loads(path.read_text())["view"]["colour_by"] == "kappa_prime"
    assert read_session(path)["view"]["colour_by"] == "kappa_prime"
