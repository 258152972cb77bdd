"""Studio defects found by users after the last QA round; each test reads back what the window shows
(widget text, the panels' matplotlib artists, the camera)."""
import numpy as np
import pytest

from subdivstudio.app import autosave
from subdivstudio.app.model import Session
from subdivstudio.app.pipeline import Pipeline
from tests.app.window_helpers import settle, win  # noqa: F401

PANELS = ["CurvaturePanel", "EdgePanel", "RatioPanel", "BasisPanel", "RegularityPanel"]
RESTORED = np.array([[0, 0], [3, 0], [4, 1], [3, 3], [0, 2.5], [-1, 1.0]])


def _rendered(qtbot, win, names=PANELS):
    for name in names:
        win.docks[name].raise_()
    for name in names:
        panel = win.panels[name]
        qtbot.waitUntil(lambda p=panel: p.figure is not None and p.results is win.results and not p.runner.jobs,
                        timeout=30000)


# 2. after an autosave restore every panel shows the restored session -----------------------------------
def test_after_a_restore_no_panel_shows_the_previous_session(win, qtbot, tmp_path, monkeypatch):
    monkeypatch.setenv("SUBDIV_AUTOSAVE_DIR", str(tmp_path))
    settle(qtbot, win)
    _rendered(qtbot, win)
    before = {name: (win.panels[name].figure, win.panels[name].view.image) for name in PANELS}
    restored = Session(points=RESTORED, closed=True, scheme=("C", {"k": 3}), levels=5)
    autosave.write(restored.to_dict(), None)
    assert win.offer_restore(ask=False)
    # at once (before any event is processed): no panel still shows the default session's picture
    for name in PANELS:
        panel = win.panels[name]
        assert panel.figure is not before[name][0] and panel.view.image is not before[name][1]
    settle(qtbot, win)
    _rendered(qtbot, win)
    ref = Pipeline().compute(restored)               # an independent computation of the restored session
    k_line = win.panels["CurvaturePanel"].figure.axes[0].lines[0]
    assert np.allclose(k_line.get_xdata(), ref.plotted.arc) and np.allclose(k_line.get_ydata(), ref.plotted.kappa)
    e_line = win.panels["EdgePanel"].figure.axes[0].lines[0]
    assert np.allclose(e_line.get_ydata(), ref.plotted.edges)
    r_line = win.panels["RatioPanel"].figure.axes[0].lines[0]
    assert np.allclose(r_line.get_ydata(), ref.ratios)
    qtbot.waitUntil(lambda: not win.results.scheme.pending, timeout=30000)
    _rendered(qtbot, win, ["BasisPanel", "RegularityPanel"])
    u, phi = ref.scheme.basis
    b_line = win.panels["BasisPanel"].figure.axes[0].lines[0]
    assert np.allclose(b_line.get_xdata(), u) and np.allclose(b_line.get_ydata(), phi)
    shrink = win.panels["RegularityPanel"].figure.axes[1].lines
    assert [np.allclose(l.get_ydata(), ref.scheme.shrinkage[n]) for l, n in zip(shrink, (4, 8, 16))] == [True] * 3


def test_a_restored_big_curve_is_fitted_into_the_view(win, qtbot, tmp_path, monkeypatch):
    """A curve computed off the GUI thread: the update scheduled by the session's change used to cancel
    the restore's own job and, with it, the fit to the restored curve."""
    monkeypatch.setenv("SUBDIV_AUTOSAVE_DIR", str(tmp_path))
    settle(qtbot, win)
    t = np.linspace(0, 2 * np.pi, 40, endpoint=False)
    far = np.c_[3 * np.cos(t) + 40, 2 * np.sin(t) - 25]     # far from the default session's curve
    restored = Session(points=far, closed=True, scheme=("C", {"k": 1}), levels=13)
    autosave.write(restored.to_dict(), None)
    assert win.offer_restore(ask=False)
    settle(qtbot, win, 500)
    assert len(win.results.curve.Q) == len(far) * 2 ** 13
    cx, cy, half = win.viewport.camera_state()
    lo, hi = win.results.curve.Q.min(axis=0), win.results.curve.Q.max(axis=0)
    assert lo[0] < cx < hi[0] and lo[1] < cy < hi[1] and half < 2 * (hi - lo).max()


# 1. a refused β (Kobbelt's implicit schemes) is said in full, in a user's words ------------------------
def _shown_in_full(win, text):
    banner = win.viewport.banner
    assert banner.isVisible() and banner.text() == text
    assert banner.height() >= banner.heightForWidth(banner.width()) and banner.width() <= win.viewport.width()
    status = win.status.text()
    assert text not in status and status.endswith("(in full above the view)")


def _no_api_words(text):
    for word in ("beta", "alpha", "make(", "schemes.", "np.float64"):
        assert word not in text


def test_a_refused_beta_is_said_in_full_in_a_users_words(win, qtbot):
    from tests.app.window_helpers import select
    sp = win.scheme_panel
    select(sp.family, "implicit")
    settle(qtbot, win)
    Q = win.results.curve.Q.copy()
    sp.beta.setText("1, -2, 3")
    sp.beta.editingFinished.emit()
    settle(qtbot, win)
    msg = ("β not applied: β must be symmetric (β₋ᵢ = βᵢ), got [1.0, -2.0, 3.0]. "
           "The curve keeps β = 1, 0, -9, 16, -9, 0, 1.")
    _shown_in_full(win, msg)
    assert sp.beta.text() == "1, -2, 3" and "b00020" in sp.beta.styleSheet()     # left as typed, marked
    assert np.array_equal(win.results.curve.Q, Q) and win.session.scheme_params["beta"][3] == 16
    sp.beta.setText("1, 0, -9, 16, -9, 0, oops")
    sp.beta.editingFinished.emit()
    settle(qtbot, win)
    _shown_in_full(win, "β not applied: entry 7 of β ('oops') is not a number (write e.g. 3, -0.5 or 9/16). "
                        "The curve keeps β = 1, 0, -9, 16, -9, 0, 1.")
    sp.beta.setText("1, 2, 3, 4")
    sp.beta.editingFinished.emit()
    settle(qtbot, win)
    _no_api_words(win.viewport.banner.text())
    assert "an odd number of values, at least 3, got 4 values" in win.viewport.banner.text()
    sp.beta.setText("1, 0, -9, 16, -9, 0, 1/1")                   # a good β again: the banner goes
    sp.beta.editingFinished.emit()
    settle(qtbot, win)
    assert not win.viewport.banner.isVisible() and sp.beta.styleSheet() == ""


def test_an_open_polygon_for_the_four_point_beta_is_explained_in_full(win, qtbot):
    from tests.app.window_helpers import select
    select(win.scheme_panel.family, "implicit")
    settle(qtbot, win)
    win.scheme_panel.closed.setChecked(False)
    settle(qtbot, win)
    text = win.viewport.banner.text()
    assert text.startswith("The implicit (β) scheme: open polygons are refined only when β’s roughness measure α")
    assert text.endswith("Refine the polygon closed, or use the family “Variational (Kobbelt E_k)” with order K.")
    _shown_in_full(win, text)
    _no_api_words(text)
