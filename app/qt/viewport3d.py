"""The 3-D viewport of 3-D sessions: a trackball camera (VTK's, as PyVista users know it: left drag rotates,
Shift+left or middle drag pans, the wheel or right drag zooms) over the scene of app/scene3d.py.

Editing: drag a control point to move it in the plane through it parallel to the screen; hold X, Y or Z
while dragging to move it along that axis only (the point of the axis nearest to the mouse ray);
Shift+click near an edge inserts a point there; right-click (or Ctrl+click) on a point deletes it.
Keys in the viewport: R resets the camera, 1/2/3 look along the x, y, z axes, 0 the isometric view,
P switches between perspective and orthographic projection."""

from __future__ import annotations

import numpy as np
from qtpy.QtCore import QEvent, Qt, QTimer, Signal
from qtpy.QtWidgets import QLabel, QSizePolicy, QVBoxLayout

from ..fileio import save_png
from ..scene3d import Scene3D
from .frenet_control import FrenetControl
from .native_view import NativePlotter, make_plotter
from .viewport import BANNER_STYLE, PICK_PIXELS
from .viewport_base import ViewportBase, ViewportFilter
from .workers import POINTER_MOVING, gui_frame

AXIS_KEYS = {Qt.Key_X: 0, Qt.Key_Y: 1, Qt.Key_Z: 2}
VIEW_KEYS = {Qt.Key_1: "yz", Qt.Key_2: "xz", Qt.Key_3: "xy", Qt.Key_0: "isometric"}


class Viewport3D(ViewportBase):
    message = Signal(str)
    zoomed = Signal()
    hovered = Signal(float, float)
    hint = Signal(str)

    def __init__(self, session, parent=None):
        super().__init__(parent)
        self.session = session
        layout = QVBoxLayout(self)
        layout.setContentsMargins(0, 0, 0, 0)
        layout.setSpacing(0)
        self.banner = QLabel(wordWrap=True)
        self.banner.setStyleSheet(BANNER_STYLE)
        self.banner.setSizePolicy(QSizePolicy.Ignored, QSizePolicy.Minimum)
        self.banner.hide()
        layout.addWidget(self.banner)
        self.plotter = make_plotter(self, multi_samples=1)
        layout.addWidget(self.plotter.interactor)
        self.frenet = FrenetControl(session, self)
        layout.addWidget(self.frenet)
        self.plotter.enable_trackball_style()
        self.scene = Scene3D(self.plotter, scale=self.plotter.interactor.devicePixelRatioF())
        self.plotter.add_axes(line_width=2, labels_off=True)
        self._drag = None  # (index, start point) while dragging
        self.selected = None  # the control point last pressed (the point table selects its row)
        self._drawing = False
        self.axis = None  # 0, 1, 2 while X, Y or Z is held
        self._filter = _Filter3D(self)
        self.plotter.interactor.installEventFilter(self._filter)
        self.plotter.interactor.setMouseTracking(True)
        self._shown = False
        self._closed = False
        self._last_curve = None
        self.scene.set_perspective(session.view.get("perspective", True))

    @property
    def drawing(self) -> bool:
        return self._drawing

    @drawing.setter
    def drawing(self, on):
        """Drawing mode (View → Draw points) is the 2-D viewport's: here a click on empty space rotates."""
        self._drawing = bool(on)
        if on:
            self.hint.emit("in 3-D a click on empty space turns the view: Shift+click on an edge adds a point")

    def render(self):
        if not self._closed:
            with gui_frame():
                self.plotter.render()

    def warm_up(self):
        if not self._closed and isinstance(self.plotter, NativePlotter):
            self.render()

    def refresh(self, results, reset_camera=False):
        if self._closed:
            return
        s = self.session
        self._last_curve = results.drawn if results is not None else None
        self.scene.set_perspective(s.view.get("perspective", True))
        self.scene.update(s.view, s.points, s.closed, results)
        curve = results.curve if results is not None and not results.stale else None
        self.frenet.sync(s.view, curve, self.scene.frame_index)
        if reset_camera and self._shown:
            self.restore_view()
        else:
            self.render()

    def set_banner(self, text: str):
        if text:
            self.banner.setText(text)
            self.banner.show()
        else:
            self.banner.hide()

    def pixels_per_unit(self) -> float:
        cam = self.plotter.renderer.camera
        h = self.plotter.interactor.height()
        if cam.parallel_projection:
            return h / (2.0 * (float(cam.parallel_scale) or 1.0))
        d = float(np.linalg.norm(np.subtract(cam.position, cam.focal_point))) or 1.0
        return h / (2.0 * d * np.tan(np.radians(cam.view_angle) / 2))

    # camera -----------------------------------------------------------------------------------------
    def fit(self, results=None):
        if self._closed:
            return
        curve = results.drawn if results is not None else self._last_curve
        self.scene.fit(self.session.points, None if curve is None else curve.Q)
        self.render()

    def reset_view(self):
        """The isometric view, or the view along z of a polygon in a plane z = const (a session just made
        3-D looks as it did in 2-D, and a drag keeps it in its plane until the view is turned)."""
        P = self.session.points
        if len(P) and np.ptp(P[:, 2]) == 0:
            self.plotter.view_xy(render=False)
        else:
            self.plotter.view_isometric(render=False)
        self.fit()

    def view_along(self, plane: str):
        """Look along an axis: "yz" (along x), "xz" (along y), "xy" (along z), or "isometric"."""
        getattr(self.plotter, f"view_{plane}")(render=False)
        self.fit()

    def set_perspective(self, on: bool):
        self.session.set_view(perspective=bool(on))

    def camera_state(self):
        """None: a 3-D session keeps its camera as ``camera3d`` (``camera3d_state``)."""
        return None

    def camera3d_state(self):
        return self.scene.camera3d()

    def restore_view(self):
        cam = self.session.view.get("camera3d")
        if cam is None or self._closed:
            self.reset_view()
            return
        self.scene.apply_camera3d(cam)
        self.render()

    def showEvent(self, event):
        super().showEvent(event)
        self.scene.set_scale(self._ratio())
        if not self._shown:
            self._shown = True
            QTimer.singleShot(0, self.restore_view)

    def save_png(self, path):
        if not self._closed:
            save_png(self.capture(), path)

    def capture(self):
        return self.plotter.screenshot(None, return_img=True)

    # coordinates --------------------------------------------------------------------------------------
    def _display_to_world(self, x, y, depth):
        ren = self.plotter.renderer
        r, h = self._ratio(), self.plotter.interactor.height()
        ren.SetDisplayPoint(x * r, (h - y) * r, depth)
        ren.DisplayToWorld()
        X, Y, Z, W = ren.GetWorldPoint()
        return np.array([X, Y, Z]) / (W or 1.0)

    def world_to_display_fast(self, P):
        """Widget pixel coordinates (x right, y down) of the world points P (n, 3)."""
        return self._project(P)[0]

    def _project(self, P):
        """(widget pixels (n, 2), normalized depth (n,)) of the world points P: the camera's composite
        projection applied to all of them at once."""
        P = np.asarray(P, dtype=float)
        P = P if P.shape[1] == 3 else np.c_[P, np.zeros(len(P))]
        ren = self.plotter.renderer
        w, h = self.plotter.interactor.width(), self.plotter.interactor.height()
        M = ren.GetActiveCamera().GetCompositeProjectionTransformMatrix(ren.GetTiledAspectRatio(), -1, 1)
        A = np.array([[M.GetElement(i, j) for j in range(4)] for i in range(4)])
        H = np.c_[P, np.ones(len(P))] @ A.T
        ndc = H[:, :3] / H[:, 3:4]
        return np.c_[(ndc[:, 0] + 1) * w / 2, (1 - ndc[:, 1]) * h / 2], ndc[:, 2]

    def world_to_display(self, P):
        return self._project(P)[0]

    def pick_point(self, x, y):
        P = self.session.points
        if not len(P):
            return None
        D, z = self._project(P)
        d = np.linalg.norm(D - [x, y], axis=1)
        near = np.flatnonzero(d <= PICK_PIXELS)
        if not near.size:
            return None
        return int(near[np.argmin(z[near])])  # the nearest to the eye among those under the mouse

    def pick_edge(self, x, y):
        P = self.session.points
        D, _ = self._project(P)
        n = len(P)
        best = None
        for e in range(n if self.session.closed else n - 1):
            a, b = D[e], D[(e + 1) % n]
            ab = b - a
            t = float(np.clip(np.dot([x, y] - a, ab) / max(np.dot(ab, ab), 1e-12), 0, 1))
            dist = float(np.linalg.norm(a + t * ab - [x, y]))
            if best is None or dist < best[0]:
                best = (dist, e, t)
        if best is None or best[0] > 3 * PICK_PIXELS:
            return None
        _, e, t = best
        return e, (1 - t) * P[e] + t * P[(e + 1) % n]

    def drag_target(self, x, y, start):
        """Where a point dragged from ``start`` goes for the mouse at (x, y): in the plane through
        ``start`` parallel to the screen, or, with an axis held, the point of the axis line through
        ``start`` nearest to the mouse's ray."""
        ren = self.plotter.renderer
        ren.SetWorldPoint(*start, 1.0)
        ren.WorldToDisplay()
        depth = ren.GetDisplayPoint()[2]
        on_plane = self._display_to_world(x, y, depth)
        if self.axis is None:
            return on_plane
        near, far = self._display_to_world(x, y, 0.0), self._display_to_world(x, y, 1.0)
        d = far - near
        d /= np.linalg.norm(d) or 1.0
        a = np.zeros(3)
        a[self.axis] = 1.0
        w0 = start - near
        b = float(a @ d)
        den = 1.0 - b * b
        if den < 1e-9:  # looking along the axis: the mouse cannot say where on it
            return np.array(start, dtype=float)
        t = (b * (w0 @ d) - (w0 @ a)) / den
        out = np.array(start, dtype=float)
        out[self.axis] += t
        return out

    # editing ------------------------------------------------------------------------------------------
    def press(self, x, y, button, modifiers) -> bool:
        try:
            if button == Qt.RightButton or (button == Qt.LeftButton and modifiers & Qt.ControlModifier):
                i = self.pick_point(x, y)
                if i is None:
                    return False
                self.session.delete_point(i)
                return True
            if button == Qt.LeftButton and modifiers & Qt.ShiftModifier:
                hit = self.pick_edge(x, y)
                if hit is None:
                    return False  # Shift+drag away from the polygon pans (VTK)
                self.session.insert_point(hit[0], hit[1])
                return True
            if button == Qt.LeftButton:
                i = self.pick_point(x, y)
                if i is None:
                    return False  # the trackball rotates
                self._drag = (i, self.session.points[i].copy())
                self.selected = i
                self.session.begin_drag()
                return True
        except ValueError as exc:
            self.message.emit(str(exc))
            return True
        return False

    def move(self, x, y) -> bool:
        if self._drag is None:
            return False
        i, start = self._drag
        if i >= len(self.session.points):
            self.release()
            return False
        POINTER_MOVING.set()
        self.session.move_point(i, self.drag_target(x, y, start))
        return True

    def release(self) -> bool:
        if self._drag is None:
            return False
        self._drag = None
        POINTER_MOVING.clear()
        self.session.end_drag()
        self.session.changed.emit("points")
        return True

    def key(self, key, pressed) -> bool:
        if key in AXIS_KEYS:
            if pressed:
                self.axis = AXIS_KEYS[key]
                if self._drag is not None:  # the axis counts from where the point is now
                    self._drag = (self._drag[0], self.session.points[self._drag[0]].copy())
                self.hint.emit(f"moving along {'xyz'[self.axis]} only")
            elif self.axis == AXIS_KEYS[key]:
                self.axis = None
                if self._drag is not None:
                    self._drag = (self._drag[0], self.session.points[self._drag[0]].copy())
            return True
        if not pressed:
            return True
        if key in VIEW_KEYS:
            self.view_along(VIEW_KEYS[key])
        elif key == Qt.Key_R:
            self.reset_view()
        elif key == Qt.Key_P:
            self.set_perspective(not self.session.view.get("perspective", True))
        return True


class _Filter3D(ViewportFilter):
    def key(self, ev) -> bool:
        if not ev.isAutoRepeat():
            self.v.key(ev.key(), ev.type() == QEvent.KeyPress)
        return True

    def wheel(self, ev) -> bool:
        self.v.zoomed.emit()  # VTK zooms; the view's decimation follows
        return False
