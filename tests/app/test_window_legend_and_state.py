"""The legend follows the curve, the polygon's topology follows open/closed, and a state the scheme
cannot refine is said plainly over a greyed curve."""

import numpy as np
import pytest

pytest.importorskip("pytestqt")
from qtpy.QtCore import QEvent, Qt  # noqa: E402

from subdivstudio.app.session_io import write_points_csv  # noqa: E402
from tests.app.window_helpers import (
    drawn_labels,
    mouse,
    polygon_edges,
    scalar_bar,
    select,  # noqa: E402,F401
    settle,
    win,
)


def expected_labels(win, bar):
    """The labels of the full curve's κ range (not the drawn copy's), symmetric about 0 when it holds it,
    with the digits the range needs (app.colouring)."""
    from subdivstudio.app import colouring

    k = win.results.curve.kappa
    k = k[np.isfinite(k)]
    lo, hi = max(-k.min(), k.max()) * np.array([-1, 1]) if k.min() < 0 < k.max() else (k.min(), k.max())
    if hi - lo < 1e-9 * max(1.0, abs(lo), abs(hi)):
        lo, hi = lo - 0.5, hi + 0.5  # a flat range: widened (app.colouring.limits)
    lut = win.viewport.scene.actors["curve"].mapper.lookup_table
    assert lut.GetRange() == pytest.approx((lo, hi), rel=1e-12)  # the curve's colours ...
    return colouring.tick_labels(float(lo), float(hi), bar.GetNumberOfLabels())[0]  # ... and the labels


def check_legend(win, qtbot, what):
    settle(qtbot, win)
    win.viewport.plotter.render()
    bar = scalar_bar(win)
    assert bar is not None, f"after {what}: no scalar bar"
    assert drawn_labels(bar) == expected_labels(win, bar), f"after {what}: the legend lies"


def test_scalar_bar_labels_follow_every_point_count_change(win, qtbot, tmp_path):
    check_legend(win, qtbot, "start")
    vp = win.viewport
    P0 = win.session.points
    mid = vp.world_to_display(((P0[0] + P0[1]) / 2)[None])[0]
    mouse(vp.plotter.interactor, QEvent.MouseButtonPress, mid, mods=Qt.ShiftModifier)
    mouse(vp.plotter.interactor, QEvent.MouseButtonRelease, mid, buttons=Qt.NoButton)
    check_legend(win, qtbot, "inserting a point")
    assert len(win.session.points) == 9
    P = win.session.points
    P[4] *= [1.6, 0.4]  # a sharper corner: a different κ range
    win.session.set_points(P)
    check_legend(win, qtbot, "moving a point")
    win.session.delete_point(4)
    check_legend(win, qtbot, "deleting a point")
    win.scheme_panel.levels.setValue(4)
    check_legend(win, qtbot, "changing the levels")
    win.scheme_panel.closed.setChecked(False)
    check_legend(win, qtbot, "opening the polygon")
    win.scheme_panel.scalar_bar.setChecked(False)
    settle(qtbot, win)
    assert scalar_bar(win) is None
    win.scheme_panel.scalar_bar.setChecked(True)
    check_legend(win, qtbot, "toggling the bar")
    sp = win.scheme_panel
    sp.example.setCurrentText("spiral")
    sp.load_example.click()
    check_legend(win, qtbot, "loading an example")
    select(sp.family, "L")
    check_legend(win, qtbot, "changing the scheme")
    t = np.linspace(0, 2 * np.pi, 11, endpoint=False)
    path = tmp_path / "pts.csv"
    write_points_csv(path, np.c_[3 * np.cos(t), np.sin(t) * (1 + 0.5 * np.cos(3 * t))])
    win.import_csv(path)
    check_legend(win, qtbot, "importing points")
    assert len(win.results.curve.Q) == win.session.scheme().output_count(11, win.session.levels, False)


def test_control_polygon_edges_follow_open_and_closed(win, qtbot):
    settle(qtbot, win)
    n = len(win.session.points)
    assert polygon_edges(win) == n
    for closed in (False, True, False, True):
        win.scheme_panel.closed.setChecked(closed)
        settle(qtbot, win)
        assert polygon_edges(win) == (n if closed else n - 1), f"closed={closed}"
    win.session.undo()  # undo restores the topology too
    settle(qtbot, win)
    assert not win.session.closed and polygon_edges(win) == n - 1


def test_a_polygon_the_scheme_cannot_refine_is_said_plainly_over_a_greyed_curve(win, qtbot):
    select(win.scheme_panel.family, "C")
    settle(qtbot, win)
    win.session.set_points(win.session.points[:3])
    settle(qtbot, win)
    assert not win.viewport.banner.isVisible()
    assert win.viewport.scene.actors["curve"].mapper.scalar_visibility
    win.session.delete_point(0)  # a closed C polygon of 2 points
    settle(qtbot, win)
    banner = win.viewport.banner
    msg = "A closed C-scheme polygon needs at least 3 points; this one has 2. Add a point or open the polygon."
    assert banner.isVisible() and banner.text() == msg
    assert banner.height() >= banner.heightForWidth(banner.width())  # all of it shown, wrapped
    assert banner.width() <= win.viewport.width()
    actor = win.viewport.scene.actors["curve"]
    assert not actor.mapper.scalar_visibility and actor.prop.opacity < 1  # the old curve, greyed
    assert scalar_bar(win) is None  # no legend for it
    panel = win.panels["CurvaturePanel"]
    qtbot.waitUntil(
        lambda: panel.figure is not None and "last good curve" in panel.figure.axes[0].get_title(), timeout=20000
    )  # the plots say so too
    win.scheme_panel.closed.setChecked(False)  # an open C polygon needs 4
    settle(qtbot, win)
    assert banner.text() == ("An open C-scheme polygon needs at least 4 points; this one has 2. Add 2 points.")
    win.session.undo()
    win.session.undo()
    settle(qtbot, win)
    assert not banner.isVisible() and win.viewport.scene.actors["curve"].mapper.scalar_visibility
    assert len(win.results.curve.Q) == 3 * 2**win.session.levels


def test_long_regularity_note_wraps_and_does_not_widen_its_dock(win, qtbot):
    dock = win.panels["RegularityPanel"].parentWidget()
    dock.raise_()
    settle(qtbot, win)
    panel = win.panels["RegularityPanel"]
    width = dock.width()

    class Holder:
        method = "exact: invariant polytope proves the product " + "01" * 40 + " spectrum-maximizing " * 5
        notes = ["the quotient by the polytope's span has a long note, " * 6]

    panel.set_holder(Holder())
    qtbot.wait(100)
    assert dock.width() == width
    label = panel.method
    assert label.text().replace("\u200b", "") == f"{Holder.method} — {Holder.notes[0]}"  # all of it
    assert label.width() <= panel.width()
    assert label.height() >= label.heightForWidth(label.width())


def test_a_new_scheme_veils_the_curve_panels_until_their_pictures_arrive(win, qtbot, monkeypatch):
    """The curvature, edge-length and c/sqrt(a) panels kept the previous scheme's picture, unmarked, until
    the new one was drawn (about 1 s beside two busy processes).  Now veiled and said "updating…"
    meanwhile; the basis and regularity panels are blank; the veils go with the new pictures."""
    import threading
    from subdivstudio.app.qt.panels import CurvaturePanel

    settle(qtbot, win)
    qtbot.waitUntil(lambda: not win.runner.jobs, timeout=60000)
    curve_panels = [win.panels[n] for n in ("CurvaturePanel", "EdgePanel", "RatioPanel")]
    shown = [p for p in curve_panels if p.isVisible()]
    qtbot.waitUntil(lambda: all(p.view.image is not None for p in shown), timeout=30000)
    gate = threading.Event()
    real = CurvaturePanel.render_figure
    monkeypatch.setattr(CurvaturePanel, "render_figure", lambda self, *a: (gate.wait(20), real(self, *a))[1])
    old = win.panels["CurvaturePanel"].view.image
    win.session.set_scheme("C", {"k": 3})
    qtbot.waitUntil(lambda: win.session.scheme_name == "C" and not win._pending, timeout=10000)
    try:
        view = win.panels["CurvaturePanel"].view
        assert view.outdated and view.image is old  # kept, veiled, while it is drawn
        assert win.panels["BasisPanel"].view.image is None
        grab = view.grab().toImage()
        corner = grab.pixelColor(3, 3)
        assert min(corner.red(), corner.green(), corner.blue()) > 200
    finally:
        gate.set()
    qtbot.waitUntil(lambda: not any(p.view.outdated for p in shown), timeout=30000)
    assert win.panels["CurvaturePanel"].view.image is not old
    P = win.session.points.copy()
    P[0] += 0.05
    win.session.set_points(P)  # the same scheme: nothing veiled
    qtbot.waitUntil(lambda: not win._pending, timeout=10000)
    assert not any(p.view.outdated for p in curve_panels)
