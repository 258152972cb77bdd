"""Never a stale picture (issue 27): typed fields commit once the typing pauses, a comparison of
superseded inputs is never shown, every panel says "computing…" while its inputs are newer than its
picture, and the comparison never takes the main curve's worker."""

import threading

import numpy as np
import pytest
from qtpy.QtCore import QEvent, Qt
from qtpy.QtWidgets import QApplication

from subdivstudio.app.qt import compare as compare_module
from subdivstudio.app.qt.figure_view import COMPUTING
from subdivstudio.app.qt.spin import DEBOUNCE_MS
from tests.app.window_helpers import WAIT, move_pressed, press_point, release_at, select, settle, win  # noqa: F401


def _type(qtbot, spin, text):
    """Select the field's text and type ``text`` key by key, as a user does."""
    spin.setFocus()
    spin.selectAll()
    qtbot.keyClicks(spin, text)


def _compare_on(win, qtbot, family="C", k=2):
    panel = win.panels["ComparePanel"]
    win.docks["ComparePanel"].raise_()
    select(panel.family, family)
    panel.k.setValue(k)
    panel.enabled.setChecked(True)
    qtbot.waitUntil(lambda: panel.comparison is not None, timeout=WAIT)
    return panel


def test_typing_20_into_k_gives_16_and_says_so(win, qtbot):
    """QSpinBox dropped the keystroke that made 20 of 2 (over the maximum): k became 2.  The field takes
    the whole number and clamps it when committed, saying the maximum in the status bar."""
    settle(qtbot, win)
    spin = win.scheme_panel.k
    assert "0–16" in spin.toolTip()
    _type(qtbot, spin, "20")
    assert spin.lineEdit().text() == "20"
    qtbot.waitUntil(lambda: win.session.scheme_params["k"] == 16, timeout=WAIT)
    assert spin.value() == 16 and spin.lineEdit().text() == "16"
    assert "k: at most 16; 20 was taken as 16" in win.status.text()


def test_typing_14_into_levels_commits_once_after_the_pause(win, qtbot):
    """Each keystroke was a new value ("1" of "14" started a one-level computation): now the typed
    number is taken once, DEBOUNCE_MS after the last key (or on Enter), and never the "1"."""
    settle(qtbot, win)
    seen = []
    win.session.changed.connect(lambda kind: seen.append(win.session.levels))
    spin = win.scheme_panel.levels
    _type(qtbot, spin, "5")
    qtbot.wait(DEBOUNCE_MS // 3)
    assert seen == [] and win.session.levels == 6  # still typing: nothing committed
    qtbot.keyClick(spin, Qt.Key_Return)  # Enter: at once
    assert seen == [5] and win.session.levels == 5
    _type(qtbot, spin, "1")
    qtbot.wait(DEBOUNCE_MS // 3)
    qtbot.keyClicks(spin, "2")
    qtbot.wait(DEBOUNCE_MS // 3)
    assert seen == [5]
    qtbot.waitUntil(lambda: win.session.levels == 12, timeout=WAIT)
    assert seen == [5, 12]  # 1 was never a value
    spin.stepUp()  # the arrows act at once
    assert seen[-1] == 13


def test_typing_14_into_levels_with_compare_on_never_shows_a_stale_comparison(win, qtbot):
    """With compare on (C, k = 2), typing 14 into levels showed the level-1 comparison (Hausdorff 0.5587)
    for 70-100 s beside busy processes, unmarked.  Now, at every moment, what the panel and the viewport
    show is of the session's present inputs or is said to be computing."""
    settle(qtbot, win)
    panel = _compare_on(win, qtbot)
    _type(qtbot, win.scheme_panel.levels, "14")
    seen = {"computing": 0, "current": 0}

    def check():
        comp = panel.comparison
        if comp is None:
            assert COMPUTING in panel.distance.text()
            assert "compare" not in win.viewport.scene.meshes
            seen["computing"] += 1
            return False
        assert comp.request.levels == win.session.levels
        assert np.array_equal(comp.request.points, win.session.points)
        seen["current"] += 1
        return comp.request.levels == 14

    qtbot.waitUntil(check, timeout=60000)
    assert seen["computing"] > 0
    assert win.results.curve is not None and len(win.results.curve.Q) == 8 * 2**14


def test_a_comparison_of_superseded_inputs_is_never_shown(win, qtbot, monkeypatch):
    """A comparison still running when the polygon changes: its result arrives after the change and is
    dropped (it was shown as current when the window's curve had not changed yet); the panel says
    "computing…" from the change on, and the comparison of the new polygon follows."""
    settle(qtbot, win)
    panel = _compare_on(win, qtbot)
    gate, started = threading.Event(), threading.Event()
    real = compare_module.compare_curves

    def slow(*args, **kwargs):
        started.set()
        gate.wait(20)
        return real(*args, **kwargs)

    monkeypatch.setattr(compare_module, "compare_curves", slow)
    P = win.session.points.copy()
    P[0] += 0.1
    win.session.set_points(P)
    qtbot.waitUntil(started.is_set, timeout=WAIT)
    assert panel.comparison is None and COMPUTING in panel.distance.text()
    assert panel.view.outdated == COMPUTING or panel.view.image is None
    old = win.session.points.copy()
    P[1] += 0.1
    win.session.set_points(P)  # while the first comparison runs
    gate.set()
    qtbot.waitUntil(lambda: panel.comparison is not None, timeout=WAIT)
    assert np.array_equal(panel.comparison.request.points, win.session.points)
    assert not np.array_equal(panel.comparison.request.points, old)


def test_the_curve_panels_say_computing_until_their_pictures_arrive(win, qtbot, monkeypatch):
    """An edit of the polygon: the curvature panel says "computing…" (in its corner, no veil) at once,
    keeps saying it when a render of the results before the edit lands meanwhile, and stops with the
    picture of the new curve."""
    from subdivstudio.app.qt.panels import CurvaturePanel

    settle(qtbot, win)
    panel = win.panels["CurvaturePanel"]
    qtbot.waitUntil(lambda: panel.view.image is not None and not panel.runner.jobs, timeout=WAIT)
    gate = threading.Event()
    real = CurvaturePanel.render_figure
    monkeypatch.setattr(CurvaturePanel, "render_figure", lambda self, *a: (gate.wait(20), real(self, *a))[1])
    P = win.session.points.copy()
    P[2] += 0.05
    win.session.set_points(P)
    assert panel.view.pending == COMPUTING and not panel.view.outdated  # said at the change itself
    qtbot.waitUntil(lambda: not win._pending, timeout=WAIT)
    drawn_for = panel.results
    P[2] += 0.05
    win.session.set_points(P)  # newer inputs before the render of the first edit lands
    gate.set()
    qtbot.waitUntil(lambda: panel.figure_results is drawn_for or panel.figure_results is win.results, timeout=WAIT)
    if panel.figure_results is drawn_for and drawn_for is not win.results:
        assert panel.view.pending == COMPUTING
    qtbot.waitUntil(lambda: panel.figure_results is win.results, timeout=WAIT)
    assert panel.view.pending == ""
    grab = panel.view.grab().toImage()
    corner = grab.pixelColor(panel.view.width() - 8, 8)
    assert (corner.red(), corner.green(), corner.blue()) != (255, 248, 200)


def test_a_drag_cancels_the_comparison_and_it_runs_on_a_worker_of_its_own(win, qtbot):
    """Compare on at 14 levels: the main curve stopped following a drag (2-5 s behind) while the
    comparison's 131k-point curve held a worker.  The comparison has its own single-thread pool, is
    cancelled by the first move, and starts again only with the released curve."""
    settle(qtbot, win)
    win.session.set_levels(10)
    settle(qtbot, win)
    panel = _compare_on(win, qtbot)
    assert win.compare.pool is not win.runner.pool and win.compare.pool.maxThreadCount() == 1
    w, start = press_point(win, 1)
    move_pressed(w, start, [(6, 0)])
    job = win.compare.runner.jobs.get("compare")
    assert job is None or job.cancelled
    assert "compare" not in win.viewport.scene.meshes and panel.comparison is None
    move_pressed(w, start, [(12, 4), (18, 8)], qtbot, 20)
    release_at(w, start + np.array([18, 8]))
    settle(qtbot, win)
    qtbot.waitUntil(lambda: panel.comparison is not None, timeout=WAIT)
    assert np.array_equal(panel.comparison.request.points, win.session.points)
    assert "compare" in win.viewport.scene.meshes


def test_compare_with_a_custom_mask_and_implicit_and_the_settings_are_saved(win, qtbot, tmp_path):
    """The comparison offered only the families of k, n and order: now the implicit (β) and the custom
    mask too, typed as in the scheme panel; the session keeps the comparison and reopens it."""
    from subdivstudio import schemes
    from subdivstudio.app.qt.main_window import MainWindow
    from tests.app.window_helpers import dispose

    settle(qtbot, win)
    panel = win.panels["ComparePanel"]
    win.docks["ComparePanel"].raise_()
    select(panel.family, "mask")
    panel.coeffs.setText("-1/16, 0, 9/16, 1, 9/16, 0, -1/16")  # the four-point scheme
    panel.offset.setValue(-3)
    panel.coeffs.editingFinished.emit()
    panel.enabled.setChecked(True)
    qtbot.waitUntil(lambda: panel.comparison is not None and panel.comparison.drawn is not None, timeout=WAIT)
    four = schemes.make("C", k=0).subdivide(win.session.points, levels=win.session.levels, closed=True)
    comp = panel.comparison
    assert comp.name == "mask" and comp.params == {"coeffs": [-1 / 16, 0, 9 / 16, 1, 9 / 16, 0, -1 / 16], "offset": -3}
    from scipy.spatial.distance import directed_hausdorff

    A = win.results.curve.Q
    assert comp.hausdorff == pytest.approx(
        max(directed_hausdorff(A, four)[0], directed_hausdorff(four, A)[0]), rel=1e-9
    )
    panel.coeffs.setText("1, 2, nonsense")  # refused, said, nothing computed
    panel.coeffs.editingFinished.emit()
    qtbot.waitUntil(lambda: panel.comparison is not None and bool(panel.comparison.error), timeout=WAIT)
    assert "⚠" in panel.distance.text() and "compare" not in win.viewport.scene.meshes
    select(panel.family, "implicit")
    panel.coeffs.setText("1, 0, -9, 16, -9, 0, 1")
    panel.coeffs.editingFinished.emit()
    qtbot.waitUntil(
        lambda: (
            panel.comparison is not None and panel.comparison.name == "implicit" and panel.comparison.drawn is not None
        ),
        timeout=WAIT,
    )
    path = tmp_path / "compared.json"
    assert win.save_to(path)
    other = MainWindow(ask_on_close=False)
    try:
        assert other.load(path)
        settle(qtbot, other)
        p2 = other.panels["ComparePanel"]
        assert p2.enabled.isChecked() and p2.family.currentData() == "implicit"
        assert p2.choice() == ("implicit", {"beta": [1.0, 0.0, -9.0, 16.0, -9.0, 0.0, 1.0]})
        qtbot.waitUntil(lambda: p2.comparison is not None and p2.comparison.drawn is not None, timeout=WAIT)
    finally:
        dispose(qtbot, other)
