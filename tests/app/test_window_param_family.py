"""The studio beyond binary masks (issue 29): a mask with named parameters gets a slider per parameter and
the curve, basis and regularity follow it (never a superseded value's result); the custom mask takes an
arity and the basis and regularity panels follow; sessions keep every engine family.  Each test reads
back what the window shows and compares it with an independent computation of the engine and analysis."""

from fractions import Fraction

import numpy as np
import pytest

from subdivstudio import schemes
from subdivstudio.analysis import basis, mary, regularity
from subdivstudio.app.family_values import STEPS
from subdivstudio.app.model import Session
from subdivstudio.app.session_io import read_session, write_session
from tests.app.window_helpers import select, settle, win  # noqa: F401

FOUR = "-w, 0, 1/2+w, 1, 1/2+w, 0, -w"


def _holder_shown(qtbot, win):
    panel = win.panels["RegularityPanel"]
    qtbot.waitUntil(lambda: panel.holder is not None and "holder" not in win.runner.jobs, timeout=30000)
    return panel.holder


def _basis_shown(qtbot, win):
    win.docks["BasisPanel"].raise_()
    panel = win.panels["BasisPanel"]
    qtbot.waitUntil(
        lambda: (
            not win.results.scheme.pending
            and panel.figure is not None
            and panel.results is win.results
            and not panel.runner.jobs
        ),
        timeout=30000,
    )
    return panel.figure.axes[0].lines[0]


def _slide_to(win, value):
    s = win.scheme_panel.params_box.sliders["w"]
    lo, hi = s.lo, s.hi
    i = (Fraction(value) - lo) * STEPS / (hi - lo)
    assert i.denominator == 1, "the value is one of the slider's exact steps"
    s.slider.setValue(int(i))


def test_a_family_gets_a_slider_and_the_panels_follow_it(win, qtbot):
    select(win.scheme_panel.family, "family")
    settle(qtbot, win)
    box = win.scheme_panel.params_box
    assert box.isVisible() and box.slider_names() == ["w"]
    assert box.sliders["w"].value.text() == "1/16"
    assert _holder_shown(qtbot, win).lower == pytest.approx(2.0, abs=1e-9)  # the DD four-point scheme
    _slide_to(win, Fraction(1, 32))
    assert box.sliders["w"].value.text() == "1/32"  # at once; the model follows after APPLY_MS
    qtbot.waitUntil(lambda: win.session.scheme_params["values"] == {"w": "1/32"}, timeout=5000)
    settle(qtbot, win)
    member = schemes.family(FOUR, offset=-3)(w="1/32")
    ref = regularity.holder(member)
    h = _holder_shown(qtbot, win)
    assert h.lower == pytest.approx(ref.lower, rel=1e-12) and h.upper == pytest.approx(ref.upper, rel=1e-12)
    assert 1.2 < h.lower < 1.25  # w = 1/32: C^1, not C^2
    Q = member.subdivide(win.session.points, levels=win.session.levels, closed=True)
    assert np.allclose(np.sort(win.results.curve.Q[:, 0]), np.sort(Q[:, 0]), atol=1e-12)
    u, phi = basis.basis_function(member, levels=8)
    line = _basis_shown(qtbot, win)
    assert np.allclose(line.get_ydata(), phi, atol=1e-12)


def test_fast_slider_moves_show_the_last_value_only(win, qtbot):
    select(win.scheme_panel.family, "family")
    settle(qtbot, win)
    _holder_shown(qtbot, win)
    undo_before = len(win.session._undo)
    for v in ("1/64", "3/64", "1/16", "5/64", "3/32"):  # faster than APPLY_MS: one edit at the end
        _slide_to(win, Fraction(v))
    qtbot.waitUntil(lambda: win.session.scheme_params["values"] == {"w": "3/32"}, timeout=5000)
    settle(qtbot, win)
    assert len(win.session._undo) == undo_before + 1
    ref = regularity.holder(schemes.family(FOUR, offset=-3)(w="3/32"))
    h = _holder_shown(qtbot, win)
    assert h.lower == pytest.approx(ref.lower, rel=1e-12)
    win.session.undo()
    settle(qtbot, win)
    assert win.session.scheme_params["values"] == {"w": "1/16"}
    assert win.scheme_panel.params_box.sliders["w"].value.text() == "1/16"


def test_a_refused_member_is_said_and_the_last_one_stays(win, qtbot):
    select(win.scheme_panel.family, "family")
    settle(qtbot, win)
    s = win.scheme_panel.params_box.sliders["w"]
    s.value.setText("1")  # w = 1 does not converge
    s.value.editingFinished.emit()
    qtbot.waitUntil(lambda: "not applied" in win.error, timeout=5000)
    assert "w = 1" in win.error and "converge" in win.error
    assert win.session.scheme_params["values"] == {"w": "1/16"}


def test_a_typed_mask_with_names_becomes_a_family_and_a_session_keeps_it(win, qtbot, tmp_path):
    sp = win.scheme_panel
    select(sp.family, "mask")
    settle(qtbot, win)
    sp.mask.setText("-u, 0, 1/2+u, 1, 1/2+u, 0, -u")
    sp.offset.setValue(-3)
    sp.mask.editingFinished.emit()
    settle(qtbot, win)
    assert win.session.scheme_name == "family" and sp.family.currentData() == "family"
    assert sp.params_box.slider_names() == ["u"] and win.session.scheme_params["values"] == {"u": "0"}
    sp.params_box.set_value("u", Fraction(1, 20))
    settle(qtbot, win)
    path = tmp_path / "family.json"
    write_session(path, win.session.to_dict())
    d = read_session(path)
    assert d["scheme"] == {
        "name": "family",
        "params": {"coeffs": "-u, 0, 1/2+u, 1, 1/2+u, 0, -u", "offset": -3, "arity": 2, "values": {"u": "1/20"}},
    }
    win.load(path)
    settle(qtbot, win)
    assert sp.params_box.sliders["u"].value.text() == "1/20"


def test_the_custom_mask_takes_an_arity_and_the_panels_follow(win, qtbot):
    sp = win.scheme_panel
    select(sp.family, "mask")
    settle(qtbot, win)
    sp.mask.setText("1, 3, 6, 7, 6, 3, 1")  # the ternary quadratic B-spline x 9
    sp.offset.setValue(-3)
    sp.arity.setValue(3)
    settle(qtbot, win)
    assert win.session.scheme_params["arity"] == 3
    assert len(win.results.curve.Q) == len(win.session.points) * 3**win.session.levels
    h = _holder_shown(qtbot, win)
    assert h.lower == h.upper == pytest.approx(2.0) and h.verified  # degree 2: exponent 2, exactly
    line = _basis_shown(qtbot, win)
    u, phi = mary.basis_function(schemes.make("ternary-bspline", degree=2), levels=5)
    assert np.allclose(line.get_xdata(), u) and np.allclose(line.get_ydata(), phi, atol=1e-12)
    assert "support width 3" in win.panels["BasisPanel"].figure.axes[0].get_title()


@pytest.mark.parametrize(
    "name, params",
    [
        ("ternary-bspline", {"degree": 4}),
        ("ternary-4point", {"mu": "1/12"}),
        ("exp-bspline", {"n": 6}),
        ("exp-4point", {"theta": 0.5}),
        ("family", {"coeffs": "1/4 - w, 3/4 + w, 3/4 + w, 1/4 - w", "offset": -2, "arity": 2, "values": {"w": 0.0}}),
    ],
)
def test_every_engine_family_saves_and_reopens(tmp_path, name, params):
    s = Session(points=[[1, 0], [0, 1], [-1, 0], [0, -1]], scheme=(name, params))
    path = tmp_path / "s.json"
    write_session(path, s.to_dict())
    d = read_session(path)
    assert d["scheme"] == {"name": name, "params": params}
    assert schemes.make(name, **d["scheme"]["params"]) == s.scheme()


@pytest.mark.parametrize("name", ["ternary-bspline", "ternary-4point", "exp-bspline", "exp-4point", "family"])
def test_an_open_polygon_is_refused_in_a_users_words(name):
    from subdivstudio.app.pipeline import Pipeline

    s = Session(points=[[0, 0], [1, 0], [1, 1], [0, 1]], closed=False, scheme=(name, {}))
    s.set_scheme(name)
    res = Pipeline().compute(s)
    assert res.curve is None and "close the polygon" in res.error and "schemes.make" not in res.error
