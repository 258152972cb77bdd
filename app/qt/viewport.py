"""The PyVista viewport with editable control points: a native VTK window (app/qt/native_view.py), or
pyvistaqt's QtInteractor where native windows are not available.

Mouse: drag a control point to move it; Shift+click near an edge inserts a point there; right-click
(or Ctrl+click) on a point deletes it.  Everything else (pan with the left button on empty space,
the wheel zooms about the cursor) goes to VTK's 2-D interaction style.  Renders explicitly when the model
changes.  A banner above the view says plainly when the curve shown is not the polygon's (greyed)."""

from __future__ import annotations

import os

import numpy as np
from qtpy.QtCore import QEvent, Qt, QTimer, Signal
from qtpy.QtWidgets import QLabel, QVBoxLayout

from .. import grid
from ..fileio import save_png
from ..scene import Scene
from .native_view import NativePlotter, make_plotter
from .viewport_base import SHORTCUT_MODIFIERS, ViewportBase, ViewportFilter
from .workers import POINTER_MOVING, gui_frame

PICK_PIXELS = 12
#: OpenGL renderers that rasterize on the CPU: there one FXAA pass of the viewport costs more than a
#: frame (a stall of its own), so still frames are drawn without it and FXAA is used for the
#: pictures the user saves; on a GPU it costs nothing noticeable and every still frame has it
SOFTWARE_GL = ("llvmpipe", "softpipe", "swrast", "software rasterizer", "swiftshader", "gdi generic")
WHEEL_STEP = 1.15  # zoom factor per wheel notch
BANNER_STYLE = "background: #fff3cd; color: #5c3c00; border: 1px solid #e0b252; padding: 6px 10px;font-size: 11pt"
BANNER_MARGIN = 6  # logical pixels between the banner and the view's edges
NEAREST = 16  # candidates of a pick found by the fast projection, decided by the exact one
NUDGE_PIXELS = 1  # an arrow key moves the selected point this far on screen (Shift: ten times)
ARROWS = {Qt.Key_Left: (-1, 0), Qt.Key_Right: (1, 0), Qt.Key_Up: (0, -1), Qt.Key_Down: (0, 1)}


class Viewport(ViewportBase):
    message = Signal(str)
    zoomed = Signal()
    hovered = Signal(float, float)  # mouse position (widget pixels) while not dragging
    hint = Signal(str)  # a word on an edit that did nothing (said in the status bar)
    coords = Signal(float, float, str)  # world (x, y) under the pointer, or of the point dragged ("point i")

    def __init__(self, session, parent=None):
        super().__init__(parent)
        self.session = session
        layout = QVBoxLayout(self)
        layout.setContentsMargins(0, 0, 0, 0)
        layout.setSpacing(0)
        self.plotter = make_plotter(self, multi_samples=1)  # no MSAA: costly per frame in software GL
        self.banner = _overlay_banner(self)
        self._software = None  # whether OpenGL is a software rasterizer (known once it has rendered)
        layout.addWidget(self.plotter.interactor)
        self.plotter.enable_2d_style()
        self.scene = Scene(self.plotter, scale=self.plotter.interactor.devicePixelRatioF())
        self._drag = None
        self._filter = _MouseFilter(self)
        self.plotter.interactor.installEventFilter(self._filter)
        self.plotter.interactor.setMouseTracking(True)
        self._shown = False
        self._closed = False
        self._user_moved = False
        self._last_curve = None
        self.drawing = False  # a click on empty space places a point (File → New empty canvas)
        self.selected = None  # the control point the arrow keys move (the last one pressed or placed)

    # drawing ------------------------------------------------------------------------------------------
    def software_gl(self):
        """True when OpenGL rasterizes on the CPU (llvmpipe under Xvfb ...), None until it has rendered
        (``SUBDIV_FXAA=1`` / ``0`` overrides: FXAA on every still frame or never)."""
        force = os.environ.get("SUBDIV_FXAA", "")
        if force in ("0", "1"):
            return force == "0"
        if self._software is None and not self._closed and _ready(self.plotter.ren_win):
            line = next(
                (ln for ln in self.plotter.ren_win.ReportCapabilities().splitlines() if "renderer string" in ln), ""
            )
            self._software = any(name in line.lower() for name in SOFTWARE_GL)
        return self._software

    def _antialias(self, on: bool):
        if bool(self.plotter.renderer.GetUseFXAA()) != on:
            if on:
                self.plotter.enable_anti_aliasing("fxaa")
            else:
                self.plotter.disable_anti_aliasing()

    def render(self):
        """One render of the scene: without FXAA while dragging and on a software rasterizer."""
        if self._closed:
            return
        self._antialias(self._drag is None and self.software_gl() is False)
        with gui_frame():
            self.plotter.render()

    def warm_up(self):
        """One render before the window first shows (the native viewport only: pyvistaqt's framebuffer
        widget has no OpenGL context until it is shown).  The first render of a context compiles the
        scene's shaders, which on llvmpipe is a stall of its own; done here it is not part of the first
        moments on screen."""
        if not self._closed and isinstance(self.plotter, NativePlotter):
            self.render()

    def refresh(self, results, reset_camera=False):
        if self._closed:
            return
        s = self.session
        self._last_curve = results.drawn if results is not None else None
        self.scene.keep_point = self.selected  # drawn however big the polygon (app.decimate)
        self.scene.update(s.view, s.points, s.closed, results)
        if reset_camera and self._shown:
            self.restore_view()
        else:
            self.render()

    def set_banner(self, text: str):
        """Show ``text`` in full over the top of the view (empty: hide the banner).  The banner overlays
        the view and never resizes it: in the layout it pushed the view down, the points jumped under the
        cursor (a right-click delete missed its point) and the view was not refitted when it went."""
        if text:
            if text != self.banner.text() or not self.banner.isVisible():
                self.banner.setText(text)
                self._place_banner()
                self.banner.show()
                self.banner.raise_()
        else:
            self.banner.hide()

    def _place_banner(self):
        width = max(self.width() - 2 * BANNER_MARGIN, 50)
        self.banner.setGeometry(BANNER_MARGIN, BANNER_MARGIN, width, self.banner.heightForWidth(width))

    def pixels_per_unit(self) -> float:
        """Screen pixels per world unit at the current zoom."""
        scale = float(self.plotter.camera.parallel_scale) or 1.0
        return self.plotter.interactor.height() / (2.0 * scale)

    def zoom_at(self, x, y, factor):
        """Zoom by ``factor`` (> 1 zooms in) keeping the world point under (x, y) fixed."""
        before = self.display_to_world(x, y)
        cam = self.plotter.camera
        cam.parallel_scale = float(cam.parallel_scale) / factor
        after = self.display_to_world(x, y)
        fx, fy, fz = cam.focal_point
        px, py, pz = cam.position
        dx, dy = before - after
        cam.focal_point = (fx + dx, fy + dy, fz)
        cam.position = (px + dx, py + dy, pz)
        self.plotter.renderer.ResetCameraClippingRange()
        self._user_moved = True
        self.render()
        self.zoomed.emit()

    def fit(self, results=None):
        if self._closed:
            return
        curve = results.drawn if results is not None else self._last_curve
        w, h = self.plotter.interactor.width(), self.plotter.interactor.height()
        self.scene.fit(self.session.points, curve, aspect=w / max(h, 1))
        self.render()

    def camera_state(self):
        return self.scene.camera_state()

    def restore_view(self):
        """The session's stored camera if it has one, else fit the curve."""
        cam = self.session.view.get("camera")
        if cam is None or self._closed:
            self.fit()
            return
        self.scene.apply_camera(cam)
        self._user_moved = True
        self.render()

    def showEvent(self, event):
        super().showEvent(event)
        # the device pixel ratio is known once the widget is on a screen (it read 1.0 when the scene was
        # made, so at QT_SCALE_FACTOR=2 lines, points and the scalar bar's text were drawn half size)
        self.scene.set_scale(self._ratio())
        if not self._shown:
            self._shown = True
            QTimer.singleShot(0, self.restore_view)

    def resizeEvent(self, event):
        super().resizeEvent(event)
        if self.banner.isVisible():
            self._place_banner()
        self.scene.set_scale(self._ratio())  # moved to a screen of another scale
        if self._shown and not self._user_moved:
            QTimer.singleShot(0, self.fit)

    def save_png(self, path):
        """The viewport as a PNG, always anti-aliased (FXAA), atomic and verified."""
        if not self._closed:
            save_png(self.capture(), path)

    def capture(self):
        """An FXAA-rendered picture of the viewport (RGB array); the live frames keep their setting."""
        self._antialias(True)
        try:
            return self.plotter.screenshot(None, return_img=True)
        finally:
            self._antialias(self._drag is None and self.software_gl() is False)

    # coordinates --------------------------------------------------------------------------------------
    def display_to_world(self, x, y):
        """Qt widget coordinates -> world (x, y) on the plane z = 0."""
        ren = self.plotter.renderer
        r = self._ratio()
        h = self.plotter.interactor.height()
        ren.SetDisplayPoint(x * r, (h - y) * r, 0)
        ren.DisplayToWorld()
        X, Y, Z, W = ren.GetWorldPoint()
        return np.array([X / W, Y / W]) if W else np.array([X, Y])

    def world_to_display(self, P):
        ren = self.plotter.renderer
        r = self._ratio()
        h = self.plotter.interactor.height()
        out = np.empty((len(P), 2))
        for i, p in enumerate(P):
            ren.SetWorldPoint(p[0], p[1], 0.0, 1.0)
            ren.WorldToDisplay()
            dx, dy, _ = ren.GetDisplayPoint()
            out[i] = dx / r, h - dy / r
        return out

    def world_to_display_fast(self, P):
        """world_to_display for many points at once (the 2-D parallel camera, up = +y, its view left of
        the colour bar's strip)."""
        cam = self.plotter.camera
        fx, fy, _ = cam.focal_point
        ppu = self.pixels_per_unit()
        w, h = self.plotter.interactor.width() * self.scene.view_fraction(), self.plotter.interactor.height()
        P = np.asarray(P, dtype=float)
        return np.c_[(P[:, 0] - fx) * ppu + w / 2.0, h / 2.0 - (P[:, 1] - fy) * ppu]

    def _nearest(self, P, x, y, edges: bool):
        """Indices of the few points (or edges from them) nearest to (x, y) by the vectorised 2-D
        projection, for the exact projection to decide among: a click on a million-point polygon costs
        milliseconds, not one VTK call per point."""
        D = self.world_to_display_fast(P)
        if edges:
            B = np.roll(D, -1, axis=0)
            AB = B - D
            t = np.clip(np.einsum("ij,ij->i", [x, y] - D, AB) / np.maximum(np.einsum("ij,ij->i", AB, AB), 1e-12), 0, 1)
            d = np.hypot(*(D + t[:, None] * AB - [x, y]).T)
            if not self.session.closed:
                d = d[:-1]
        else:
            d = np.hypot(D[:, 0] - x, D[:, 1] - y)
        k = min(NEAREST, len(d))
        return np.sort(np.argpartition(d, k - 1)[:k]) if len(d) > k else np.arange(len(d))

    def pick_point(self, x, y):
        P = self.session.points
        if not len(P):
            return None
        near = self._nearest(P, x, y, edges=False)
        d = np.linalg.norm(self.world_to_display(P[near]) - [x, y], axis=1)
        i = int(np.argmin(d))
        return int(near[i]) if d[i] <= PICK_PIXELS else None

    def pick_edge(self, x, y):
        """(edge index, world point) of the edge nearest to (x, y), or None beyond a few pixels."""
        P = self.session.points
        n = len(P)
        if n < 2:
            return None
        near = self._nearest(P, x, y, edges=True)
        ends = np.unique(np.r_[near, (near + 1) % n])
        D = dict(zip(ends.tolist(), self.world_to_display(P[ends])))
        best = None
        for e in near.tolist():
            a, b = D[e], D[(e + 1) % n]
            ab = b - a
            t = np.clip(np.dot([x, y] - a, ab) / max(np.dot(ab, ab), 1e-12), 0, 1)
            dist = np.linalg.norm(a + t * ab - [x, y])
            if best is None or dist < best[0]:
                best = (dist, e, t)
        if best is None or best[0] > 3 * PICK_PIXELS:
            return None
        _, e, t = best
        return e, (1 - t) * P[e, :2] + t * P[(e + 1) % n, :2]

    # editing ------------------------------------------------------------------------------------------
    def press(self, x, y, button, modifiers) -> bool:
        """Handle a press; True when it was an edit (so VTK does not also pan)."""
        try:
            if button == Qt.RightButton or (button == Qt.LeftButton and modifiers & Qt.ControlModifier):
                i = self.pick_point(x, y)
                if i is None:
                    return False
                self.session.delete_point(i)
                return True
            if button == Qt.LeftButton and modifiers & Qt.ShiftModifier:
                hit = self.pick_edge(x, y)
                if hit is None:  # said: a Shift+click away from the polygon did nothing, silently
                    self.hint.emit(f"Shift+click within {3 * PICK_PIXELS} px of an edge adds a point there")
                    return False
                self.session.insert_point(hit[0], hit[1])
                return True
            if button == Qt.LeftButton:
                i = self.pick_point(x, y)
                if i is None and self.drawing:
                    self.place(x, y)
                    return True
                if i is None:
                    self._user_moved = True
                    return False
                self._drag = self.selected = i  # no FXAA while dragging (render())
                self.session.begin_drag()
                return True
        except ValueError as exc:
            self.message.emit(str(exc))
            return True
        return False

    def move(self, x, y) -> bool:
        if self._drag is None:
            return False
        if self._drag >= len(self.session.points):  # the polygon was replaced mid-drag (Ctrl+N, an example)
            self.release()
            return False
        POINTER_MOVING.set()  # panel renders wait (cleared on rest and on release)
        xy = self.snapped(self.display_to_world(x, y))
        self.session.move_point(self._drag, xy)
        self.coords.emit(float(xy[0]), float(xy[1]), f"point {self._drag}")
        return True

    def place(self, x, y):
        """A new control point where the pointer is: at the end of the polygon, or before its first point
        when that is nearer (an open polygon extends at either end); it becomes the selected point."""
        xy = self.snapped(self.display_to_world(x, y))
        P = self.session.points
        first = not self.session.closed and len(P) >= 2 and np.hypot(*(P[0, :2] - xy)) < np.hypot(*(P[-1, :2] - xy))
        self.session.add_point(xy, at_start=first)
        self.selected = 0 if first else len(P)
        self.coords.emit(float(xy[0]), float(xy[1]), f"point {self.selected} placed")

    def snapped(self, xy):
        """``xy`` on the grid when the view snaps to it (app.grid), else as it is."""
        step = self.scene.grid_step() if self.session.view.get("snap_to_grid") else None
        return grid.snap(xy, step) if step else xy

    def nudge(self, dx_px: float, dy_px: float) -> bool:
        """Move the selected point by (dx, dy) pixels on screen (the arrow keys), or by (dx, dy) grid steps
        when the view snaps to the grid; True when one moved."""
        i = self.selected
        if i is None or not 0 <= i < len(self.session.points):
            return False
        step = self.scene.grid_step() if self.session.view.get("snap_to_grid") else None
        if step:
            xy = grid.snap(self.session.points[i, :2] + step * np.array([dx_px, -dy_px]) / NUDGE_PIXELS, step)
            self.session.move_point(i, xy)
            self.coords.emit(float(xy[0]), float(xy[1]), f"point {i}")
            return True
        D = self.world_to_display(self.session.points[i : i + 1])[0]
        xy = self.display_to_world(D[0] + dx_px, D[1] + dy_px)
        self.session.move_point(i, xy)
        self.coords.emit(float(xy[0]), float(xy[1]), f"point {i}")
        return True

    def release(self) -> bool:
        if self._drag is None:
            return False
        self._drag = None
        POINTER_MOVING.clear()
        self.session.end_drag()
        self.session.changed.emit("points")  # the full update (panels included) once the drag ends
        return True


class _MouseFilter(ViewportFilter):
    def special(self, ev):
        """The arrow keys nudge the selected point."""
        if ev.type() == QEvent.KeyPress and ev.key() in ARROWS and not ev.modifiers() & SHORTCUT_MODIFIERS:
            step = NUDGE_PIXELS * (10 if ev.modifiers() & Qt.ShiftModifier else 1)
            dx, dy = ARROWS[ev.key()]
            self.v.nudge(dx * step, dy * step)
            return True
        return None

    def hover(self, x, y):
        super().hover(x, y)
        xy = self.v.display_to_world(x, y)
        self.v.coords.emit(float(xy[0]), float(xy[1]), "")

    def wheel(self, ev) -> bool:
        steps = ev.angleDelta().y() / 120.0
        if steps:
            pos = ev.pos() if hasattr(ev, "pos") else ev.position().toPoint()
            self.v.zoom_at(pos.x(), pos.y(), WHEEL_STEP**steps)
        return True


def _overlay_banner(parent) -> QLabel:
    """The banner: a child of the viewport outside its layout, placed over the top of the view.  Over the
    native VTK window it must be a native window itself (a plain child is painted under it), made so
    without making its ancestors native."""
    banner = QLabel(parent, wordWrap=True)
    banner.setStyleSheet(BANNER_STYLE)
    banner.setAttribute(Qt.WA_DontCreateNativeAncestors)
    if isinstance(parent.plotter, NativePlotter):
        banner.setAttribute(Qt.WA_NativeWindow)
    banner.hide()
    return banner


def _ready(ren_win) -> bool:
    """Whether the render window has an OpenGL context to ask about its renderer."""
    ready = getattr(ren_win, "GetReadyForRendering", None)  # pyvistaqt's framebuffer window
    return bool(ready()) if ready is not None else not ren_win.GetNeverRendered()
