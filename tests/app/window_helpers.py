"""Shared helpers of the window tests (pytest-qt + pytest-xvfb)."""

import gc

import numpy as np
import pytest
from qtpy.QtCore import QEvent, QPoint, QPointF, Qt
from qtpy.QtGui import QMouseEvent
from qtpy.QtWidgets import QApplication

from subdivstudio.app.qt.main_window import MainWindow
from subdivstudio.app.session_io import DEFAULT_SESSION

WAIT = 30000  # ms before a wait for a window event is called a failure (tests/conftest.py: qtbot)


def dispose(qtbot, w):
    """Close a studio window and free it at a well-defined moment (VTK's render window dies with it)."""
    w.runner.cancel()
    w.runner.wait(5000)
    w.close()
    w.deleteLater()
    qtbot.wait(50)
    gc.collect()


@pytest.fixture
def win(qtbot):
    w = MainWindow(ask_on_close=False)
    w.load(DEFAULT_SESSION)
    with qtbot.waitExposed(w, timeout=WAIT):
        w.show()
    qtbot.wait(300)
    yield w
    dispose(qtbot, w)


def settle(qtbot, win, ms=50):
    """Let queued updates and any off-thread curve job finish."""
    qtbot.wait(ms)
    QApplication.processEvents()
    qtbot.waitUntil(lambda: getattr(win, "_job", None) is None and not win._pending, timeout=60000)
    QApplication.processEvents()


def mouse(widget, kind, pos, button=Qt.LeftButton, buttons=Qt.LeftButton, mods=Qt.NoModifier):
    ev = QMouseEvent(kind, QPointF(int(pos[0]), int(pos[1])), button, buttons, mods)  # QPointF: Qt 5 and 6
    QApplication.sendEvent(widget, ev)


def press_point(win, i=1):
    """Press the left button on control point ``i`` in the viewport; returns (the VTK widget, where)."""
    w = win.viewport.plotter.interactor
    start = np.round(win.viewport.world_to_display(win.session.points[i : i + 1])[0])
    mouse(w, QEvent.MouseButtonPress, start)
    return w, start


def move_pressed(w, start, offsets, qtbot=None, wait_ms=0):
    """Move the pressed pointer to ``start`` + each offset, Qt's events processed after each move (and
    ``wait_ms`` waited, with ``qtbot``)."""
    for offset in offsets:
        mouse(w, QEvent.MouseMove, start + np.asarray(offset), Qt.NoButton, Qt.LeftButton)
        QApplication.processEvents()
        if wait_ms:
            qtbot.wait(wait_ms)


def release_at(w, pos):
    mouse(w, QEvent.MouseButtonRelease, pos, Qt.LeftButton, Qt.NoButton)


def scalar_bar(win):
    """The curvature colour bar (app.curvature_bar), None when its strip's renderer does not hold it."""
    bar = win.viewport.scene.scalar_bar
    props = win.viewport.scene.bar_renderer.GetViewProps()
    if bar is None or not all(props.IsItemPresent(a) for a in bar.actors):
        return None
    return bar


def drawn_labels(bar):
    """The labels the bar draws, read back from its VTK text actors (bottom to top)."""
    return [actor.GetInput() for actor in bar.label_actors]


def polygon_edges(win) -> int:
    """Edges of the control polygon as drawn (read back from the actor's mapper input)."""
    import pyvista as pv

    lines = np.asarray(pv.wrap(win.viewport.scene.actors["polygon"].mapper.GetInput()).lines)
    count, i = 0, 0
    while i < len(lines):
        count += int(lines[i]) - 1
        i += int(lines[i]) + 1
    return count


def select(combo, data):
    combo.setCurrentIndex([combo.itemData(i) for i in range(combo.count())].index(data))
