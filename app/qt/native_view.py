"""The viewport's VTK widget: VTK's own native-window ``QVTKRenderWindowInteractor`` with PyVista's plotter
API (the construction of pyvistaqt's ``QtInteractor`` on a native window).

pyvistaqt 0.12 and later render through a ``QOpenGLWidget`` (a framebuffer object Qt composes into the
window).  Any ``QOpenGLWidget`` makes Qt compose the *whole* top-level window through OpenGL on every
frame; on a software rasterizer (llvmpipe under Xvfb, VMs without a GPU) that alone takes more than a
frame's budget at the studio's size (``make bench`` prints "Qt's composition of an empty OpenGL
window").  A native child window lets VTK draw straight into the window system, and the rest of the
window stays a plain raster backing store (docs/performance.md).

Native windows need X11 (Qt's ``xcb`` platform; Windows and macOS have them too).  ``make_plotter`` uses
pyvistaqt's ``QtInteractor`` where there is no native window system (Wayland, ``offscreen``) or when
``SUBDIV_VIEWPORT=fbo`` asks for it."""

from __future__ import annotations

import contextlib
import os

from pyvista.plotting.plotter import BasePlotter
from pyvista.plotting.render_window_interactor import RenderWindowInteractor
from qtpy.QtCore import Qt
from qtpy.QtGui import QGuiApplication
from vtkmodules.qt.QVTKRenderWindowInteractor import QVTKRenderWindowInteractor

NATIVE_PLATFORMS = ("xcb", "windows", "cocoa")


def native_possible() -> bool:
    """True when the viewport can be a native child window (and ``SUBDIV_VIEWPORT`` does not say ``fbo``)."""
    choice = os.environ.get("SUBDIV_VIEWPORT", "").lower()
    if choice in ("fbo", "native"):
        return choice == "native"
    return QGuiApplication.platformName() in NATIVE_PLATFORMS


def make_plotter(parent, multi_samples=1):
    """The viewport's plotter: ``NativePlotter`` where it can be, else pyvistaqt's ``QtInteractor``."""
    if native_possible():
        # a native child makes its siblings native too unless told not to: every dock and panel would be
        # an X window of its own
        QGuiApplication.setAttribute(Qt.AA_DontCreateNativeWidgetSiblings)
        return NativePlotter(parent, multi_samples=multi_samples)
    from pyvistaqt import QtInteractor

    return QtInteractor(parent, auto_update=False, multi_samples=multi_samples)


def close_plotter(plotter):
    """Close the viewport's plotter.  pyvistaqt's QOpenGLWidget connects a ``functools.partial`` to its
    OpenGL context's ``destroyed`` signal; when the widget was deleted after its window had been closed
    (``deleteLater`` run later, as for a test's window freed by the next test), that slot had been freed
    and Qt called into it: a segfault (core dumps, ``~QOpenGLWidget`` -> ``~QOpenGLContext`` ->
    ``destroyed``).  Once the plotter is closed nothing needs that signal, so it is disconnected."""
    plotter.close()
    if isinstance(plotter, NativePlotter):
        return
    context = getattr(plotter, "context", None)
    ctx = context() if callable(context) else None
    if ctx is not None:
        with contextlib.suppress(TypeError, RuntimeError):  # nothing connected / already deleted
            ctx.destroyed.disconnect()


@contextlib.contextmanager
def _no_base_plotter_init():
    """PyQt's cooperative ``QWidget.__init__`` goes on to ``BasePlotter.__init__`` (next in the MRO) with
    no arguments; it must run once, with ours, after the widget exists (pyvistaqt does the same)."""
    init = BasePlotter.__init__
    BasePlotter.__init__ = lambda *args, **kwargs: None
    try:
        yield
    finally:
        BasePlotter.__init__ = init


class _Closed:
    """Stands in for the VTK interactor after ``close``: Qt still delivers enter, leave and resize events
    to a closing widget, and the real interactor's render window is finalized by then."""

    def _noop(self, *args, **kwargs):
        return None

    SetDPI = EnterEvent = LeaveEvent = MouseMoveEvent = SetSize = ConfigureEvent = Render = _noop
    SetEventInformation = SetEventInformationFlipY = KeyPressEvent = KeyReleaseEvent = CharEvent = _noop
    LeftButtonPressEvent = LeftButtonReleaseEvent = MouseWheelForwardEvent = MouseWheelBackwardEvent = _noop
    RightButtonPressEvent = RightButtonReleaseEvent = MiddleButtonPressEvent = _noop
    MiddleButtonReleaseEvent = TimerEvent = _noop


class NativePlotter(QVTKRenderWindowInteractor, BasePlotter):
    """A PyVista plotter in a native child window (``interactor`` is the widget itself, as in pyvistaqt).

    Renders only when asked (``render``), on the GUI thread; never after ``close``."""

    def __init__(self, parent=None, multi_samples=1):
        with _no_base_plotter_init():
            QVTKRenderWindowInteractor.__init__(self, parent)
        BasePlotter.__init__(self)
        self.interactor = self
        self.ren_win = self.GetRenderWindow()
        self.ren_win.SetMultiSamples(multi_samples)
        # VTK draws into a framebuffer object of its own and copies it into the window at the end of a
        # frame; its default (BlitToHardware) also copies the depth buffer there, as a full-window shader
        # pass of a depth texture, which nothing reads here (picking is done on the control points, in
        # Python).  The colour copy alone (BlitToCurrent: into the window's framebuffer, bound when the
        # frame ends) shows the same pixels without that pass, a large part of a frame on llvmpipe
        self.ren_win.SetFrameBlitModeToBlitToCurrent()
        for renderer in self.renderers:
            renderer.view_isometric()
            self.ren_win.AddRenderer(renderer)
        self.background_color = self.theme.background
        self.iren = RenderWindowInteractor(self, interactor=self.ren_win.GetInteractor())
        self.iren.interactor.RemoveObservers("MouseMoveEvent")
        self.iren.initialize()
        self.enable_trackball_style()
        self._first_time = False  # BasePlotter: this plotter is shown by Qt, not by show()

    def render(self):
        if self._closed or self._RenderWindow is None:
            return
        self._rendered = True
        BasePlotter.render(self)

    def paintEvent(self, event):
        if not self._closed and self._RenderWindow is not None:
            super().paintEvent(event)

    def resizeEvent(self, event):
        if not self._closed and self._RenderWindow is not None:
            super().resizeEvent(event)

    def closeEvent(self, event):
        self.close()
        event.accept()

    def close(self):
        """Finalize VTK's window once (Qt may ask again, from ``closeEvent`` or a parent's ``destroyed``)."""
        if getattr(self, "_closed", True):
            return
        BasePlotter.close(self)  # finalizes the render window
        self._Iren = _Closed()
        self._RenderWindow = None
