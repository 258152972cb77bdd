"""The viewport is a native child window (app/qt/native_view.py): VTK draws into its own X window, which
must never outlive, or be outlived by, what VTK holds of it.  Each life-cycle here runs in its own process
(a crash there would take the test run with it) and must end with exit status 0 and no X error: windows
deleted without being closed, garbage-collected, left open at exit, two at once with one closed, hidden,
minimized and floated docks rendering, and a tiny window."""

import os
import subprocess
import sys

import numpy as np
import pytest
from qtpy.QtCore import Qt
from qtpy.QtWidgets import QWidget

from subdivstudio.app.qt.native_view import NativePlotter, native_possible
from .window_helpers import settle, win  # noqa: F401

ROOT = os.path.dirname(os.path.dirname(os.path.dirname(os.path.abspath(__file__))))

PRELUDE = """
import gc, sys, time
from qtpy.QtCore import QEventLoop, Qt
from qtpy.QtWidgets import QApplication, QDockWidget
app = QApplication(sys.argv[:1])
from subdivstudio.app.qt.main_window import MainWindow
from subdivstudio.app.session_io import DEFAULT_SESSION

def spin(seconds=0.3):
    t = time.perf_counter() + seconds
    while time.perf_counter() < t:
        app.processEvents(QEventLoop.AllEvents, 20)

def studio():
    w = MainWindow(ask_on_close=False)
    w.show()
    w.load(DEFAULT_SESSION)
    spin(0.8)
    return w

def edit(w, dx=0.05):
    P = w.session.points.copy()
    P[1, 0] += dx
    w.session.set_points(P)
    spin(0.3)
"""

LIFE_CYCLES = {
    "deleted without close": "w = studio(); edit(w); w.deleteLater(); spin(0.5)",
    "garbage collected": "w = studio(); edit(w); w.close(); del w; gc.collect(); spin(0.3)",
    "left open at exit": "w = studio(); edit(w); sys.exit(0)",
    "quit with the window open": "w = studio(); edit(w); app.quit(); spin(0.2)",
    "two windows, the first closed": (
        "a = studio(); b = studio(); a.close(); spin(0.3); edit(b); b.viewport.fit(); spin(0.2); b.close()"
    ),
    "hidden while it renders": "w = studio(); w.hide(); edit(w); edit(w, -0.05); w.show(); spin(0.3); w.close()",
    "minimized while it renders": "w = studio(); w.showMinimized(); edit(w); w.showNormal(); spin(0.3); w.close()",
    "docks floated and back": (
        "w = studio(); docks = w.findChildren(QDockWidget)\n"
        "for d in docks: d.setFloating(True)\n"
        "spin(0.3); edit(w)\n"
        "for d in docks: d.setFloating(False)\n"
        "spin(0.3); edit(w, -0.05); w.close()"
    ),
    "resized to nothing and back": (
        "w = studio(); w.resize(1, 1); spin(0.3); edit(w); w.resize(1200, 800); spin(0.3); w.close()"
    ),
    "closed now, deleted later": (
        "from qtpy.QtTest import QTest\n"
        "keep = []\n"
        "for i in range(6):\n"
        "    w = MainWindow(ask_on_close=False); w.load(DEFAULT_SESSION); w.show()\n"
        "    QTest.qWaitForWindowExposed(w, 30000); spin(0.2)\n"
        "    w.close(); keep.append(w)\n"
        "    if len(keep) > 2:\n"
        "        old = keep.pop(0); old.deleteLater(); del old; gc.collect()\n"
        "    spin(0.1)"
    ),
    "prepared (rendered hidden), then shown": (
        "w = MainWindow(ask_on_close=False); w.load(DEFAULT_SESSION); "
        "w.prepare_to_show(); w.show(); spin(0.8); edit(w); w.close()"
    ),
    "prepared (rendered hidden), closed unshown": (
        "w = MainWindow(ask_on_close=False); w.load(DEFAULT_SESSION); "
        "w.prepare_to_show(); spin(0.2); w.close(); w.deleteLater(); "
        "spin(0.2); gc.collect()"
    ),
    "a closed window's viewport asked to render": (
        "w = studio(); vp = w.viewport; w.close(); spin(0.2); "
        "vp.render(); vp.plotter.render(); vp.refresh(w.results); "
        "vp.fit(); spin(0.2)"
    ),
}


def run_life_cycle(name, tmp_path, **env):
    env = {**os.environ, "PYTHONPATH": ROOT, "SUBDIV_AUTOSAVE_DIR": str(tmp_path), **env}
    p = subprocess.run(
        [sys.executable, "-c", PRELUDE + LIFE_CYCLES[name]], env=env, capture_output=True, text=True, timeout=120
    )
    assert p.returncode == 0, f"{name}: exit status {p.returncode}\n{p.stderr[-3000:]}"
    assert "X Error" not in p.stderr and "BadWindow" not in p.stderr, p.stderr[-3000:]


@pytest.mark.parametrize("name", sorted(LIFE_CYCLES))
def test_life_cycle_ends_cleanly(name, tmp_path):
    run_life_cycle(name, tmp_path)


def test_framebuffer_viewport_closed_now_and_deleted_later(tmp_path):
    """pyvistaqt's QOpenGLWidget viewport segfaulted when its window was deleted some time after it was
    closed (3 of 3 tries before the fix, app.qt.native_view.close_plotter)."""
    run_life_cycle("closed now, deleted later", tmp_path, SUBDIV_VIEWPORT="fbo")


def test_the_studio_viewport_is_native_under_x11(win, qtbot):  # noqa: F811
    """Under Xvfb (Qt's xcb platform) the viewport is the native window, with its own X window id, and
    nothing beside it became native with it but the banner over it (``AA_DontCreateNativeWidgetSiblings``:
    the docks and the panels stay in the window's one raster backing store)."""
    assert native_possible()
    settle(qtbot, win, 100)
    plotter = win.viewport.plotter
    assert isinstance(plotter, NativePlotter)
    assert plotter.testAttribute(Qt.WA_NativeWindow)
    assert plotter.ren_win.GetClassName() == "vtkXOpenGLRenderWindow"
    native = [w for w in win.findChildren(QWidget) if w.testAttribute(Qt.WA_NativeWindow)]
    # it, its box and the error banner that overlays it (a native child, else painted under the VTK window)
    assert set(native) == {plotter, win.viewport, win.viewport.banner}, [type(w).__name__ for w in native]


FBO = """
from pyvistaqt import QtInteractor
from subdivstudio.app.qt.native_view import native_possible
assert not native_possible()
w = studio()
assert isinstance(w.viewport.plotter, QtInteractor), type(w.viewport.plotter)
img = w.viewport.capture()
assert img.shape[0] > 100 and (img.reshape(-1, img.shape[-1])[:, :3] < 200).any()    # something drawn
edit(w)
w.close(); w.deleteLater(); spin(0.3); gc.collect()
print("fbo ok")
"""


def test_the_framebuffer_viewport_is_still_there_on_request(tmp_path):
    """``SUBDIV_VIEWPORT=fbo`` (and platforms without native windows, e.g. Wayland) use pyvistaqt's
    QOpenGLWidget viewport; it draws the scene.  In a process of its own: a window with that viewport
    deleted late, after the test that made it, crashed in pyvistaqt (a slot connected to its OpenGL
    context's ``destroyed`` signal was already freed)."""
    env = {**os.environ, "PYTHONPATH": ROOT, "SUBDIV_AUTOSAVE_DIR": str(tmp_path), "SUBDIV_VIEWPORT": "fbo"}
    p = subprocess.run([sys.executable, "-c", PRELUDE + FBO], env=env, capture_output=True, text=True, timeout=120)
    assert p.returncode == 0 and "fbo ok" in p.stdout, p.stderr[-3000:]


def _on_screen(plotter):
    """The native viewport's pixels as the X server holds them (RGB, top row first)."""
    from qtpy.QtGui import QImage
    from qtpy.QtWidgets import QApplication

    img = QApplication.primaryScreen().grabWindow(int(plotter.winId())).toImage()
    img = img.convertToFormat(QImage.Format_RGB888)
    w, h = img.width(), img.height()
    ptr = img.constBits()
    ptr.setsize(h * img.bytesPerLine())
    return np.frombuffer(ptr, np.uint8).reshape(h, img.bytesPerLine())[:, : 3 * w].reshape(h, w, 3).copy()


def _in_vtk(plotter):
    """The frame VTK drew (its display framebuffer, RGB, top row first)."""
    from vtkmodules.util.numpy_support import vtk_to_numpy
    from vtkmodules.vtkCommonCore import vtkUnsignedCharArray

    W, H = plotter.ren_win.GetSize()
    arr = vtkUnsignedCharArray()
    plotter.ren_win.GetPixelData(0, 0, W - 1, H - 1, 0, arr, 0)
    return vtk_to_numpy(arr).reshape(H, W, 3)[::-1]


def test_the_native_viewport_copies_only_colour_to_the_window_and_shows_every_frame(win, qtbot):  # noqa: F811
    """VTK's default end of frame (BlitToHardware) also copies its depth buffer into the window, a
    full-window shader pass on a software rasterizer that nothing reads; the viewport copies the colour
    only (BlitToCurrent).  What the X server shows is then exactly the frame VTK drew: at the start,
    after a drag step, after a resize and after the window was hidden and shown again."""
    from vtkmodules.vtkRenderingOpenGL2 import vtkOpenGLRenderWindow

    settle(qtbot, win, 100)
    plotter = win.viewport.plotter
    assert plotter.ren_win.GetFrameBlitMode() == vtkOpenGLRenderWindow.BlitToCurrent

    def shown_as_drawn():
        win.viewport.render()
        qtbot.wait(100)
        vtk, screen = _in_vtk(plotter), _on_screen(plotter)
        assert screen.shape == vtk.shape
        assert (vtk < 200).any(axis=-1).sum() > 2000  # the curve, the polygon, the bar
        assert np.array_equal(screen, vtk)
        return vtk

    first = shown_as_drawn()
    P = win.session.points.copy()
    P[1] += 0.2
    win.session.set_points(P)
    settle(qtbot, win)
    assert not np.array_equal(shown_as_drawn(), first)
    win.resize(win.width() - 120, win.height() - 60)
    settle(qtbot, win, 300)
    shown_as_drawn()
    win.hide()
    qtbot.wait(100)
    with qtbot.waitExposed(win, timeout=30000):
        win.show()
    settle(qtbot, win, 300)
    shown_as_drawn()


def test_the_window_picture_is_the_studio_s_even_under_another_window(win, qtbot):  # noqa: F811
    """``grab_window`` (``--screenshot``, the docs' screenshots) composes Qt's rendering of the widgets
    with VTK's frame: a window on top of the studio is not in it (a grab of the screen showed that
    window: two studios started with ``--screenshot`` on one display saved each other's pictures)."""
    from qtpy.QtCore import QPoint
    from qtpy.QtGui import QImage

    settle(qtbot, win, 100)
    plotter = win.viewport.plotter
    cover = QWidget(None, Qt.FramelessWindowHint | Qt.WindowStaysOnTopHint)
    cover.setStyleSheet("background: #ff0000")
    cover.setGeometry(win.geometry())
    with qtbot.waitExposed(cover, timeout=30000):
        cover.show()
    cover.raise_()
    qtbot.wait(200)
    try:
        assert (_on_screen(plotter)[..., 0] > 250).all()  # the screen shows the cover there
        img = win.grab_window().toImage().convertToFormat(QImage.Format_RGB888)
        ptr = img.constBits()
        ptr.setsize(img.height() * img.bytesPerLine())
        pic = np.frombuffer(ptr, np.uint8).reshape(img.height(), img.bytesPerLine())[:, : 3 * img.width()]
        pic = pic.reshape(img.height(), img.width(), 3)
        assert (img.width(), img.height()) == (win.width(), win.height())
        red = (pic[..., 0] > 250) & (pic[..., 1] < 10) & (pic[..., 2] < 10)
        assert not red.any()
        at = plotter.mapTo(win, QPoint(0, 0))
        frame = _in_vtk(plotter)
        h, w = frame.shape[:2]
        assert np.array_equal(pic[at.y() : at.y() + h, at.x() : at.x() + w], frame)  # the viewport, as drawn
        status = win.statusBar().geometry()
        assert (pic[status.top() : status.bottom(), :, :] < 128).any()  # its text is drawn
    finally:
        cover.close()
        cover.deleteLater()
