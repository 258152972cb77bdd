"""While a point is dragged, the viewport follows every move and the panels redraw once the pointer
rests (debounced, PANEL_INTERVAL_MS) and on release, not during a continuous drag: a panel redraw on
the render thread holds the GIL and would slow the drag frames (bench/studio.py measures them)."""

import time

import numpy as np
import pytest

pytest.importorskip("pytestqt")
from qtpy.QtCore import QEvent, Qt  # noqa: E402
from qtpy.QtWidgets import QApplication  # noqa: E402

from subdivstudio.app.qt.updates import PANEL_INTERVAL_MS  # noqa: E402
from tests.app.window_helpers import WAIT, mouse, move_pressed, press_point, release_at, settle, win  # noqa: E402,F401


def test_panels_wait_for_the_pointer_to_rest_while_dragging(win, qtbot):
    settle(qtbot, win, 300)
    panel = win.panels["CurvaturePanel"]
    drawn = []
    real = panel.draw
    panel.draw = lambda res: (drawn.append(res), real(res))[1]
    w = win.viewport.plotter.interactor
    start = np.round(win.viewport.world_to_display(win.session.points[1:2])[0])
    before = win.results.curve.Q.copy()
    # the rest time stretched to 1 s so that machine load cannot fake a rest between two moves, and a
    # continuous drag of about 1.5 s: a throttle (redraw every interval) would redraw during it
    assert PANEL_INTERVAL_MS < 1000
    win._panel_timer.setInterval(1000)
    mouse(w, QEvent.MouseButtonPress, start)
    t_end = time.perf_counter() + 1.5
    i = 0
    while time.perf_counter() < t_end:  # a move every ~50 ms
        i += 1
        mouse(w, QEvent.MouseMove, start + [40 * np.sin(i / 6), 30 * (1 - np.cos(i / 6))], Qt.NoButton, Qt.LeftButton)
        for _ in range(3):
            QApplication.processEvents()
        qtbot.wait(50)
    assert win.viewport.dragging
    assert np.abs(win.results.curve.Q - before).max() > 1e-3  # the curve followed the moves
    assert drawn == []  # the panels waited
    qtbot.wait(1200)  # the pointer rests
    qtbot.waitUntil(lambda: len(drawn) > 0, timeout=3000)
    assert drawn[-1] is win.results  # the panel shows this curve
    mouse(w, QEvent.MouseButtonRelease, start, Qt.LeftButton, Qt.NoButton)
    qtbot.waitUntil(lambda: not win.viewport.dragging, timeout=3000)


def test_vtk_key_bindings_do_not_reach_the_viewport(win, qtbot):
    """VTK's default keys ('3' red/blue stereo, 'w' wireframe, 'e'/'q' exit, ...) are not the studio's:
    typed into the viewport they change nothing, and the window's shortcuts still work."""
    from qtpy.QtGui import QKeyEvent

    settle(qtbot, win, 300)
    w = win.viewport.plotter.interactor
    for key, text in ((Qt.Key_3, "3"), (Qt.Key_W, "w"), (Qt.Key_E, "e"), (Qt.Key_Q, "q"), (Qt.Key_P, "p")):
        for kind in (QEvent.KeyPress, QEvent.KeyRelease):
            QApplication.sendEvent(w, QKeyEvent(kind, key, Qt.NoModifier, text))
        QApplication.processEvents()
    assert not win.viewport.plotter.ren_win.GetStereoRender()
    assert win.viewport.alive and win.isVisible()
    rep = (
        win.viewport.scene.curve_actor.GetProperty().GetRepresentation()
        if hasattr(win.viewport.scene, "curve_actor")
        else 2
    )
    assert rep == 2  # VTK_SURFACE, not wireframe
    win.viewport.plotter.render()


def test_a_resting_drag_redraws_the_ratio_panel_for_the_dragged_polygon(win, qtbot):
    """Drag a point and hold it still (no release): the c/sqrt(a) panel redrawn on the rest shows the
    dragged polygon's ratios (Figure 10), not those from before the drag."""
    from subdivstudio.analysis import curves
    from subdivstudio.app.pipeline import SMOOTHING_STAGES

    settle(qtbot, win, 300)
    panel = win.panels["RatioPanel"]
    qtbot.waitUntil(lambda: panel.figure_results is win.results, timeout=WAIT)
    before = panel.figure_results.ratios.copy()
    w, start = press_point(win, 1)
    move_pressed(w, start, [[10 * i, 12 * i] for i in range(1, 11)], qtbot, wait_ms=20)
    qtbot.wait(3 * PANEL_INTERVAL_MS)  # the pointer rests, still pressed
    qtbot.waitUntil(lambda: panel.figure_results is win.results, timeout=WAIT)
    assert win.viewport.dragging
    truth = curves.smoothing_ratios(win.session.points, win.session.scheme(), SMOOTHING_STAGES)
    assert not np.allclose(before, truth)
    assert np.allclose(panel.figure_results.ratios, truth)
    release_at(w, start + [100, 120])
    qtbot.waitUntil(lambda: not win.viewport.dragging, timeout=3000)


def test_a_shift_click_away_from_the_polygon_says_how_to_add_a_point(win, qtbot):
    """Shift+click far from every edge: the status bar says how near an edge it must be; nothing is added; a
    Shift+click on an edge still adds a point."""
    from qtpy.QtCore import QEvent, Qt

    settle(qtbot, win, 100)
    w = win.viewport.plotter.interactor
    n = len(win.session.points)
    mouse(w, QEvent.MouseButtonPress, (3, 3), mods=Qt.ShiftModifier)
    mouse(w, QEvent.MouseButtonRelease, (3, 3), Qt.LeftButton, Qt.NoButton, Qt.ShiftModifier)
    settle(qtbot, win)
    assert len(win.session.points) == n
    assert "Shift+click within 36 px of an edge adds a point there" in win.status.text()
    mid = win.viewport.world_to_display(win.session.points[:2]).mean(axis=0)
    mouse(w, QEvent.MouseButtonPress, np.round(mid), mods=Qt.ShiftModifier)
    mouse(w, QEvent.MouseButtonRelease, np.round(mid), Qt.LeftButton, Qt.NoButton, Qt.ShiftModifier)
    settle(qtbot, win)
    assert len(win.session.points) == n + 1
    assert "adds a point there" not in win.status.text()
