"""What the 2-D viewport (app/qt/viewport.py) and the 3-D one (app/qt/viewport3d.py) share: their life
(closing VTK's window once), reading back the frame VTK drew, and the event filter that turns the VTK
widget's Qt events into the viewport's edits before VTK's own interaction sees them.

A viewport subclass provides ``plotter``, ``_drag`` (None unless a point is being dragged), ``_filter`` (its
:class:`ViewportFilter`), ``press``, ``move`` and ``release``."""

from __future__ import annotations

import numpy as np
from qtpy.QtCore import QEvent, QObject, Qt
from qtpy.QtGui import QImage
from qtpy.QtWidgets import QWidget
from vtkmodules.util.numpy_support import vtk_to_numpy
from vtkmodules.vtkCommonCore import vtkUnsignedCharArray

from .native_view import NativePlotter, close_plotter
from .workers import POINTER_MOVING

#: modifiers that make a key a window shortcut, never a key typed into the viewport
SHORTCUT_MODIFIERS = Qt.ControlModifier | Qt.AltModifier | Qt.MetaModifier


class ViewportBase(QWidget):
    _closed = False
    _drag = None

    @property
    def dragging(self) -> bool:
        return self._drag is not None

    @property
    def alive(self) -> bool:
        return not self._closed

    def refresh_polygon(self):
        """Only the control polygon follows (the curve is being computed off the GUI thread)."""
        if not self._closed:
            s = self.session
            self.scene.keep_point = getattr(self, "selected", None)  # drawn however big the polygon
            self.scene.update_polygon(s.view, s.points, s.closed)
            self.render()

    def _ratio(self):
        return self.plotter.interactor.devicePixelRatioF()

    def frame_image(self):
        """The native viewport's current frame as a QImage (device pixels, its device pixel ratio set),
        read back from VTK; None for pyvistaqt's framebuffer widget, which ``QWidget.grab`` draws itself."""
        if self._closed or not isinstance(self.plotter, NativePlotter):
            return None
        self.render()
        W, H = self.plotter.ren_win.GetSize()
        pixels = vtkUnsignedCharArray()
        self.plotter.ren_win.GetPixelData(0, 0, W - 1, H - 1, 0, pixels, 0)
        rgb = np.ascontiguousarray(vtk_to_numpy(pixels).reshape(H, W, 3)[::-1])
        img = QImage(rgb.data, W, H, 3 * W, QImage.Format_RGB888).copy()  # copy: owns its pixels
        img.setDevicePixelRatio(self._ratio())
        return img

    def shutdown(self):
        """Stop the event filter and close VTK's window (once)."""
        if not self._closed:
            self._closed = True
            POINTER_MOVING.clear()
            self.plotter.interactor.removeEventFilter(self._filter)
            close_plotter(self.plotter)

    def closeEvent(self, event):
        self.shutdown()
        super().closeEvent(event)


class ViewportFilter(QObject):
    """The VTK widget's events: presses, moves and releases go to the viewport's editing first (True:
    it was an edit, VTK does not see it); keys typed into the viewport (no shortcut modifier) never reach
    VTK's interactor, whose default bindings ('3' stereo, 'w' wireframe, 'e'/'q' exit ...) are not the
    studio's (the window's shortcuts are resolved before, as ShortcutOverride events).  Subclasses say
    what a key, a hover and the wheel do."""

    def __init__(self, viewport):
        super().__init__(viewport)
        self.v = viewport

    def special(self, ev):
        """A subclass's own handling of ``ev`` before the shared one: True / False (handled, and whether
        VTK is kept from it), or None to go on."""
        return None

    def key(self, ev) -> bool:
        return True

    def hover(self, x, y):
        self.v.hovered.emit(float(x), float(y))

    def wheel(self, ev) -> bool:
        return False

    def eventFilter(self, obj, ev):
        done = self.special(ev)
        if done is not None:
            return done
        t = ev.type()
        if t in (QEvent.KeyPress, QEvent.KeyRelease) and not ev.modifiers() & SHORTCUT_MODIFIERS:
            return self.key(ev)
        if t == QEvent.MouseButtonPress:
            return self.v.press(ev.pos().x(), ev.pos().y(), ev.button(), ev.modifiers())
        if t == QEvent.MouseMove:
            if self.v.dragging and not ev.buttons() & Qt.LeftButton:
                self.v.release()  # its release went elsewhere: a dialog opened mid-drag (Ctrl+N ...)
            if self.v.move(ev.pos().x(), ev.pos().y()):
                return True
            if not ev.buttons():
                self.hover(ev.pos().x(), ev.pos().y())
            return False
        if t == QEvent.MouseButtonRelease:
            return self.v.release()
        if t == QEvent.Wheel:
            return self.wheel(ev)
        return False
