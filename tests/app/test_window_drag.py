"""While a point is dragged, the viewport follows every move and the panels redraw once the pointer
rests (debounced, PANEL_INTERVAL_MS) and on release: a panel redraw on the render thread holds the GIL,
and redrawing them every 120 ms of a continuous drag tripled the drag frames (bench/studio.py)."""
import numpy as np
import pytest

pytest.importorskip("pytestqt")
from qtpy.QtCore import QEvent, Qt  # noqa: E402
from qtpy.QtWidgets import QApplication  # noqa: E402

from subdivstudio.app.qt.updates import PANEL_INTERVAL_MS  # noqa: E402
from tests.app.window_helpers import mouse, settle, win  # noqa: E402,F401


def test_panels_wait_for_the_pointer_to_rest_while_dragging(win, qtbot):
    settle(qtbot, win, 300)
    panel = win.panels["CurvaturePanel"]
    drawn = []
    real = panel.draw
    panel.draw = lambda res: (drawn.append(res), real(res))[1]
    w = win.viewport.plotter.interactor
    start = np.round(win.viewport.world_to_display(win.session.points[1:2])[0])
    before = win.results.curve.Q.copy()
    mouse(w, QEvent.MouseButtonPress, start)
    for i in range(1, 16):                   # a continuous drag: a move every 20 ms, 300 ms in all
        mouse(w, QEvent.MouseMove, start + [3 * i, 2 * i], Qt.NoButton, Qt.LeftButton)
        for _ in range(3):
            QApplication.processEvents()
        qtbot.wait(20)
    assert win.viewport.dragging
    assert np.abs(win.results.curve.Q - before).max() > 1e-3          # the curve followed the moves
    assert drawn == []                                                  # the panels waited
    qtbot.wait(PANEL_INTERVAL_MS + 150)                                 # the pointer rests
    qtbot.waitUntil(lambda: len(drawn) > 0, timeout=3000)
    assert drawn[-1] is win.results                                     # the panel shows this curve
    mouse(w, QEvent.MouseButtonRelease, start + [45, 30], Qt.LeftButton, Qt.NoButton)
    qtbot.waitUntil(lambda: not win.viewport.dragging, timeout=3000)
