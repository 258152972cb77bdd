"""Restoring an autosave (every panel shows the restored session, a big curve is fitted into the view),
refused parameters said in full, the custom-mask family, every scheme family selectable, and view options
set by a script; each test reads back what the window shows (widget text, the panels' matplotlib
artists, the camera)."""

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
        qtbot.waitUntil(
            lambda p=panel: p.figure is not None and p.results is win.results and not p.runner.jobs, timeout=30000
        )


# after an autosave restore every panel shows the restored session -----------------------------------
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
    ref = Pipeline().compute(restored)  # an independent computation of the restored session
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
    """A curve computed off the GUI thread: the update scheduled by the session's change does not cancel
    the restore's own job, so the view is fitted to the restored curve."""
    monkeypatch.setenv("SUBDIV_AUTOSAVE_DIR", str(tmp_path))
    settle(qtbot, win)
    t = np.linspace(0, 2 * np.pi, 40, endpoint=False)
    far = np.c_[3 * np.cos(t) + 40, 2 * np.sin(t) - 25]  # far from the default session's curve
    restored = Session(points=far, closed=True, scheme=("C", {"k": 1}), levels=13)
    autosave.write(restored.to_dict(), None)
    assert win.offer_restore(ask=False)
    settle(qtbot, win, 500)
    assert len(win.results.curve.Q) == len(far) * 2**13
    cx, cy, half = win.viewport.camera_state()
    lo, hi = win.results.curve.Q.min(axis=0), win.results.curve.Q.max(axis=0)
    assert lo[0] < cx < hi[0] and lo[1] < cy < hi[1] and half < 2 * (hi - lo).max()


# a refused β (Kobbelt's implicit schemes) is said in full, in a user's words ------------------------
def _shown_in_full(win, text):
    banner = win.viewport.banner
    assert banner.isVisible() and banner.text() == text
    assert banner.height() >= banner.heightForWidth(banner.width()) and banner.width() <= win.viewport.width()
    status = win.status.text()
    assert text not in status and status.startswith("⚠ ") and "(in full above the view) · " in status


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
    msg = (
        "β was not applied: β must be symmetric (β₋ᵢ = βᵢ), got [1.0, -2.0, 3.0]. "
        "The curve keeps β = 1, 0, -9, 16, -9, 0, 1."
    )
    _shown_in_full(win, msg)
    assert sp.beta.text() == "1, -2, 3" and "b00020" in sp.beta.styleSheet()  # left as typed, marked
    assert np.array_equal(win.results.curve.Q, Q) and win.session.scheme_params["beta"][3] == 16
    sp.beta.setText("1, 0, -9, 16, -9, 0, oops")
    sp.beta.editingFinished.emit()
    settle(qtbot, win)
    _shown_in_full(
        win,
        "β was not applied: entry 7 of β ('oops') is not a number (write e.g. 3, -0.5 or 9/16). "
        "The curve keeps β = 1, 0, -9, 16, -9, 0, 1.",
    )
    sp.beta.setText("1, 2, 3, 4")
    sp.beta.editingFinished.emit()
    settle(qtbot, win)
    _no_api_words(win.viewport.banner.text())
    assert "an odd number of values, at least 3, got 4 values" in win.viewport.banner.text()
    sp.beta.setText("1, 0, -9, 16, -9, 0, 1/1")  # a good β again: the banner goes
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


# the custom-mask family -----------------------------------------------------------------------------
def same_closed_curve(A, B) -> bool:
    """The same closed refined polygon up to where its numbering starts (a mask's offset shifts it)."""
    return len(A) == len(B) and any(np.allclose(np.roll(A, r, axis=0), B, atol=1e-12) for r in range(len(A)))


def test_custom_mask_family_refines_saves_and_restores(win, qtbot, tmp_path):
    from subdivstudio import schemes
    from subdivstudio.app.qt.main_window import MainWindow
    from tests.app.window_helpers import dispose, select

    sp = win.scheme_panel
    select(sp.family, "mask")
    settle(qtbot, win)
    assert sp.mask.isVisible() and sp.offset.isVisible() and not sp.beta.isVisible()
    assert sp.mask.text() == "1/8, 1/2, 3/4, 1/2, 1/8" and sp.offset.value() == -2
    P = win.session.points
    cubic = schemes.make("L", k=2).subdivide(P, levels=win.session.levels, closed=True)  # the cubic B-spline
    assert same_closed_curve(win.results.curve.Q, cubic)
    sp.mask.setText("-1/16, 0, 9/16, 1, 9/16, 0, -1/16")  # the four-point scheme (C, k = 0)
    sp.offset.setValue(-3)
    sp.mask.editingFinished.emit()
    settle(qtbot, win)
    assert win.session.scheme_name == "mask" and win.session.scheme_params["offset"] == -3
    four = schemes.make("C", k=0).subdivide(P, levels=win.session.levels, closed=True)
    assert same_closed_curve(win.results.curve.Q, four)
    assert not win.viewport.banner.isVisible()
    path = tmp_path / "mask.json"
    assert win.save_to(path)
    other = MainWindow(ask_on_close=False)
    assert other.load(path)
    settle(qtbot, other)
    assert other.session.scheme_name == "mask" and other.scheme_panel.family.currentData() == "mask"
    assert other.scheme_panel.mask.text() == "-1/16, 0, 9/16, 1, 9/16, 0, -1/16"
    assert other.scheme_panel.offset.value() == -3
    assert np.array_equal(other.results.curve.Q, win.results.curve.Q)
    dispose(qtbot, other)


@pytest.mark.parametrize(
    "text,offset,said",
    [
        ("1, 2, 3", -1, "its even coefficients sum to 2 and its odd ones to 4; a convergent scheme needs equal sums"),
        ("1, x, 1", 0, "entry 2 of the mask ('x') is not a number"),
        ("1, 1/0", 0, "entry 2 of the mask (1/0) divides by zero"),
        ("__import__('os')", 0, "is not a number"),
        ("1, -1", 0, "even coefficients sum to 1 and its odd ones to -1"),
    ],
)
def test_a_bad_mask_is_said_in_the_window_and_the_curve_is_kept(win, qtbot, text, offset, said):
    from tests.app.window_helpers import select

    sp = win.scheme_panel
    select(sp.family, "mask")
    settle(qtbot, win)
    Q = win.results.curve.Q.copy()
    sp.offset.setValue(offset)
    settle(qtbot, win)
    sp.mask.setText(text)
    sp.mask.editingFinished.emit()
    settle(qtbot, win)
    banner = win.viewport.banner.text()
    assert banner.startswith("The mask was not applied: ") and said in banner
    assert banner.endswith(
        "The curve keeps the mask 1/8, 1/2, 3/4, 1/2, 1/8 at offset " + str(win.session.scheme_params["offset"]) + "."
    )
    assert sp.mask.text() == text and win.session.scheme_params["coeffs"] == [0.125, 0.5, 0.75, 0.5, 0.125]
    assert same_closed_curve(win.results.curve.Q, Q)  # the same curve (an offset only renumbers it)


def test_a_custom_mask_on_an_open_polygon_says_close_it(win, qtbot):
    from tests.app.window_helpers import select

    select(win.scheme_panel.family, "mask")
    settle(qtbot, win)
    win.scheme_panel.closed.setChecked(False)
    settle(qtbot, win)
    assert win.viewport.banner.text() == (
        "A custom mask has no rules for the ends of an open polygon: close the polygon."
    )


def test_every_family_can_be_chosen_without_an_error(win, qtbot):
    from subdivstudio.app.model import FAMILIES
    from tests.app.window_helpers import select

    win.internal_error = ""
    from subdivstudio.app.qt.main_window import install_excepthook

    install_excepthook(win)
    sp = win.scheme_panel
    assert [sp.family.itemData(i) for i in range(sp.family.count())] == list(FAMILIES)
    for name in FAMILIES:
        select(sp.family, name)
        settle(qtbot, win)
        assert win.session.scheme_name == name and not win.internal_error
        assert win.results.curve is not None and not win.results.stale


def test_a_family_without_a_label_is_offered_by_its_name(qtbot, monkeypatch):
    from subdivstudio.app.qt import scheme_panel
    from subdivstudio.app.qt.compare import ComparePanel

    monkeypatch.delitem(scheme_panel.LABELS, "mask")
    monkeypatch.delitem(scheme_panel.LABELS, "DD")
    s = Session(points=RESTORED, closed=True, scheme=("mask", {"coeffs": [1, 2, 1], "offset": -1}))
    panel = scheme_panel.SchemePanel(s)
    qtbot.addWidget(panel)
    texts = {panel.family.itemData(i): panel.family.itemText(i) for i in range(panel.family.count())}
    assert texts["mask"] == "mask" and texts["DD"] == "DD" and panel.family.currentData() == "mask"
    assert panel.mask.text() == "1, 2, 1" and panel.offset.value() == -1
    compare = ComparePanel()
    qtbot.addWidget(compare)
    offered = {compare.family.itemData(i): compare.family.itemText(i) for i in range(compare.family.count())}
    # every family is offered for comparison, the custom mask and the implicit ones too (issue 27)
    assert offered["DD"] == "DD" and offered["mask"] == "mask" and compare.family.currentData() == "C"


# the |λ1|^k legend hides no data ---------------------------------------------------------------------
def _points_under_legend(ax):
    """Data points of the axes' marker lines inside the legend's box, both in display coordinates."""
    legend = ax.get_legend()
    assert legend is not None
    box = legend.get_window_extent()
    inside = 0
    for line in ax.lines:
        if line.get_marker() in (None, "None", ""):
            continue
        d = ax.transData.transform(np.c_[line.get_xdata(), line.get_ydata()])
        inside += int(np.sum((d[:, 0] >= box.x0) & (d[:, 0] <= box.x1) & (d[:, 1] >= box.y0) & (d[:, 1] <= box.y1)))
    return inside


@pytest.mark.parametrize("name,params", [("L", {"k": 4}), ("C", {"k": 4}), ("DD", {"n": 3, "k": 4})])
def test_the_shrinkage_legend_hides_no_data(win, qtbot, name, params):
    from subdivstudio.app.qt.figure_view import new_figure

    win.session.set_scheme(name, params)
    settle(qtbot, win)
    panel = win.panels["RegularityPanel"]
    win.docks["RegularityPanel"].raise_()
    qtbot.waitUntil(
        lambda: (
            not win.results.scheme.pending
            and panel.results is win.results
            and panel.figure is not None
            and not panel.runner.jobs
            and len(panel.figure.axes[1].lines) == 3
        ),
        timeout=30000,
    )
    ax = panel.figure.axes[1]
    assert ax.get_ylabel() == "|λ₁|^k" and [len(l.get_xdata()) for l in ax.lines] == [21, 21, 21]
    assert _points_under_legend(ax) == 0
    for size in ((2.6, 2.0), (3.0, 2.7), (4.5, 3.2)):  # other dock sizes, through the panel's own drawing
        fig = new_figure(size, 100)
        panel.build_from(fig, win.results, panel.snapshot())
        fig.canvas.draw()
        assert _points_under_legend(fig.axes[1]) == 0, size


def test_view_options_changed_by_a_script_show_in_the_panel_and_keep_a_refused_beta(win, qtbot):
    """The scheme panel follows the model: a view change made through ``session.set_view`` (a user's
    script, the console) ticks its check boxes, and leaves a β the engine refused as typed."""
    from tests.app.window_helpers import select

    sp = win.scheme_panel
    select(sp.family, "implicit")
    settle(qtbot, win)
    sp.beta.setText("1, -2, 3")
    sp.beta.editingFinished.emit()
    settle(qtbot, win)
    assert not sp.overlay.isChecked() and sp.show_polygon.isChecked()
    win.session.set_view(overlay_k=True, show_polygon=False, comb_scale=0.55)
    settle(qtbot, win)
    assert sp.overlay.isChecked() and not sp.show_polygon.isChecked() and sp.comb_scale.value() == 0.55
    assert win.session.view["overlay_k"] and not win.session.view["show_polygon"]  # no echo back
    assert sp.beta.text() == "1, -2, 3" and "b00020" in sp.beta.styleSheet()
    assert win.session.scheme_params["beta"][3] == 16
