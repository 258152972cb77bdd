"""Panels' pictures rendered off the GUI thread.

A panel's matplotlib Figure is built and drawn by Agg on one render thread (serially: one figure at a
time, each created by that thread and handed over when done, so no figure is ever touched by two threads;
matplotlib keys its font cache by thread).  The GUI thread only paints the finished image, so a redraw
never stalls the window whatever the panel costs.  The view also draws a crosshair at a data x (linked
across panels) and reports the data coordinates under the mouse."""

from __future__ import annotations

import functools
from dataclasses import dataclass

import numpy as np
from qtpy.QtCore import QPointF, QRectF, Qt, QThreadPool, Signal
from qtpy.QtGui import QColor, QImage, QPainter, QPen
from qtpy.QtWidgets import QSizePolicy, QWidget

from .workers import wait_for_pointer_rest, yield_to_gui

BASE_DPI = 100


COMPUTING = "computing…"


def render_pool() -> QThreadPool:
    """The one thread that renders panels (serial by design)."""
    global _POOL
    if _POOL is None:
        _POOL = QThreadPool()
        _POOL.setMaxThreadCount(1)
    return _POOL


_POOL = None


@dataclass
class AxesInfo:
    """Where an Axes is in the image (pixels, origin top-left, logical units) and what it shows."""

    rect: tuple  # x, y, width, height
    xlim: tuple
    ylim: tuple
    key: str  # what its x axis measures ("s", "edge", ...; "" = not linked)
    xscale: str = "linear"  # matplotlib's scale names ("log": the limits' logarithms are linear on screen)
    yscale: str = "linear"


#: the Agg renderer's drawing and text-measuring calls: each steps aside first while the GUI thread draws a
#: frame (app.qt.workers.yield_to_gui), so a panel render never holds the GIL the frame needs
YIELDING_CALLS = (
    "draw_path",
    "draw_text",
    "get_text_width_height_descent",
    "draw_gouraud_triangles",
    "draw_image",
    "draw_markers",
    "draw_path_collection",
    "draw_quad_mesh",
)


def _yielding(method):
    def call(*args, **kwargs):
        yield_to_gui()
        return method(*args, **kwargs)

    return call


#: matplotlib's own layout and drawing steps that run long between two renderer calls (text layout from its
#: metrics cache, tick updates, a line's draw, an axis' tight box): these step aside too.  Between the
#: renderer's calls alone a regularity panel's render held the GIL up to 80-140 ms at a stretch, and the
#: frame of a 131k curve's release beside it stalled 57-70 ms (bench/studio, 2 runs of 6)
YIELDING_STEPS = (
    ("matplotlib.text", "Text", "_get_layout"),
    ("matplotlib.axis", "Axis", "_update_ticks"),
    ("matplotlib.axis", "Axis", "get_tightbbox"),
    ("matplotlib.lines", "Line2D", "draw"),
)


def yield_in_steps():
    """Make YIELDING_STEPS yielding, once: methods of matplotlib's classes, so for the whole process, which
    only the studio's entry point does (app.qt.process.install).  On the GUI thread, and outside a render
    job, a yield does nothing: the figures of ``subdiv figures`` and the exports are unaffected."""
    import importlib

    for module, cls_name, name in YIELDING_STEPS:
        cls = getattr(importlib.import_module(module), cls_name, None)
        method = getattr(cls, name, None) if cls is not None else None
        if method is not None and not getattr(method, "_yields", False):
            wrapped = functools.wraps(method)(_yielding(method))
            wrapped._yields = True
            setattr(cls, name, wrapped)


@functools.cache
def _canvas_class():
    """FigureCanvasAgg with yielding renderer calls.  matplotlib's figure and Agg modules are imported here,
    at the first figure (on the render thread), not with this module: the window's first frame does not
    wait for them (docs/performance.md)."""
    from matplotlib.backends.backend_agg import FigureCanvasAgg

    class _Canvas(FigureCanvasAgg):
        def get_renderer(self):
            """FigureCanvasAgg's renderer (made and reused by its rule), its calls made yielding once."""
            renderer = super().get_renderer()
            if not getattr(renderer, "_yields", False):
                for name in YIELDING_CALLS:
                    setattr(renderer, name, _yielding(getattr(renderer, name)))
                renderer._yields = True
            return renderer

    return _Canvas


def new_figure(size_in, dpi):
    """A constrained-layout matplotlib Figure on a yielding Agg canvas (and, in the studio's process,
    matplotlib's long steps made yielding: app.qt.process)."""
    from matplotlib.figure import Figure

    from . import process

    if process.installed():
        yield_in_steps()
    fig = Figure(figsize=size_in, dpi=dpi, layout="constrained")
    fig.get_layout_engine().set(h_pad=0.03, w_pad=0.03, hspace=0.02, wspace=0.02)
    _canvas_class()(fig)
    return fig


def render(build, size_px, ratio, relayout=None):
    """Build a figure of ``size_px`` logical pixels at device ratio ``ratio`` and draw it; returns
    (figure, RGBA array, [AxesInfo]).  ``relayout(fig)``, if given, looks at the drawn figure and returns
    True when it changed something that needs another draw (at most two more)."""
    wait_for_pointer_rest()  # not while a drag needs the GIL (app.qt.workers)
    w, h = max(int(size_px[0]), 60), max(int(size_px[1]), 40)
    fig = new_figure((w / BASE_DPI, h / BASE_DPI), BASE_DPI * ratio)
    build(fig)
    fig.canvas.draw()
    for _ in range(2):
        if relayout is None or not relayout(fig):
            break
        fig.canvas.draw()
    img = np.asarray(fig.canvas.buffer_rgba()).copy()
    H = img.shape[0]
    infos = []
    for ax in fig.axes:
        x0, y0, bw, bh = ax.get_window_extent().bounds
        infos.append(
            AxesInfo(
                (x0 / ratio, (H - y0 - bh) / ratio, bw / ratio, bh / ratio),
                tuple(ax.get_xlim()),
                tuple(ax.get_ylim()),
                getattr(ax, "link_key", ""),
                ax.get_xscale(),
                ax.get_yscale(),
            )
        )
    return fig, img, infos


def _at(lim, scale, f):
    """The data value at fraction ``f`` of an axis (a log axis is linear in the logarithm)."""
    lo, hi = lim
    if scale == "log" and lo > 0 and hi > 0:
        return float(10 ** (np.log10(lo) + f * (np.log10(hi) - np.log10(lo))))
    return lo + f * (hi - lo)


class FigureView(QWidget):
    """Paints a rendered panel image, a crosshair, and reports hover positions in data coordinates."""

    hovered = Signal(str, float)  # (axes key, data x); key "" and nan when the mouse leaves
    resized = Signal()

    def __init__(self, parent=None):
        super().__init__(parent)
        self.setSizePolicy(QSizePolicy.Expanding, QSizePolicy.Expanding)
        self.setMouseTracking(True)
        self.image = None
        self.axes = []
        self.cross = {}  # key -> data x of the crosshair
        self.message = ""  # said instead of "updating…" when there is no image (a failed render)
        self.outdated = ""  # said over the image, veiled, when it is of other data ("" = current)
        self.pending = ""  # said in a corner (no veil) while the picture's inputs have changed

    def set_image(self, img: np.ndarray, ratio: float, axes, pending: str = ""):
        """Show a rendered picture; ``pending``: its inputs have changed since it was asked for, and the
        corner keeps saying so."""
        h, w = img.shape[:2]
        q = QImage(img.data, w, h, 4 * w, QImage.Format_RGBA8888).copy()
        q.setDevicePixelRatio(ratio)
        self.image, self.axes, self.message, self.outdated, self.pending = q, axes, "", "", pending
        self.update()

    def mark_pending(self, text: str = COMPUTING):
        """The picture's inputs have changed and its new picture is on the way: ``text`` in the upper right
        corner (no veil: a drag or an edit does not flash the panel) until ``set_image`` replaces it."""
        if self.pending != text:
            self.pending = text
            self.update()

    def show_message(self, text: str = ""):
        """No picture: ``text`` (a failed render), or "updating…" when empty."""
        self.image, self.axes, self.message, self.outdated, self.pending = None, [], text, "", ""
        self.update()

    def mark_outdated(self, text: str = "updating…"):
        """The picture shown is of the previous data (a new scheme's is being drawn): veiled, and ``text``
        said over it, until ``set_image`` or ``show_message`` replaces it."""
        if self.image is not None and self.outdated != text:
            self.outdated, self.pending = text, ""
            self.update()

    def set_cross(self, key, x):
        if x is None:
            self.cross.pop(key, None)
        else:
            self.cross[key] = float(x)
        self.update()

    def paintEvent(self, event):
        p = QPainter(self)
        p.fillRect(self.rect(), Qt.white)
        if self.image is None:
            p.setPen(QColor("#a33" if self.message else "#888888"))
            p.drawText(
                self.rect().adjusted(8, 8, -8, -8), Qt.AlignCenter | Qt.TextWordWrap, self.message or "updating…"
            )
        else:
            p.drawImage(
                QRectF(
                    0,
                    0,
                    self.image.width() / self.image.devicePixelRatio(),
                    self.image.height() / self.image.devicePixelRatio(),
                ),
                self.image,
            )
            if self.outdated:
                p.fillRect(self.rect(), QColor(255, 255, 255, 170))
                p.setPen(QColor("#555555"))
                p.drawText(self.rect().adjusted(8, 8, -8, -8), Qt.AlignCenter | Qt.TextWordWrap, self.outdated)
                p.end()
                return  # no crosshair on a picture of other data
            if self.pending:
                self._paint_pending(p)
        pen = QPen(QColor(220, 40, 40, 200))
        pen.setWidthF(1.0)
        p.setPen(pen)
        for info in self.axes:
            x = self.cross.get(info.key) if info.key else None
            if x is None or not np.isfinite(x):
                continue
            x0, y0, w, h = info.rect
            lo, hi = info.xlim
            if hi == lo or not min(lo, hi) <= x <= max(lo, hi):
                continue
            px = x0 + (x - lo) / (hi - lo) * w
            p.drawLine(QPointF(px, y0), QPointF(px, y0 + h))
        p.end()

    def _paint_pending(self, p):
        """``pending`` in a small box at the upper right corner."""
        fm = p.fontMetrics()
        w, h = fm.horizontalAdvance(self.pending) + 10, fm.height() + 4
        box = QRectF(self.width() - w - 4, 4, w, h)
        p.fillRect(box, QColor(255, 248, 200, 235))
        p.setPen(QColor("#6b5600"))
        p.drawText(box, Qt.AlignCenter, self.pending)

    def data_at(self, x, y):
        """(AxesInfo, data x, data y) under the widget position, or None."""
        for info in self.axes:
            x0, y0, w, h = info.rect
            if x0 <= x <= x0 + w and y0 <= y <= y0 + h and w > 0 and h > 0:
                return info, _at(info.xlim, info.xscale, (x - x0) / w), _at(info.ylim, info.yscale, 1 - (y - y0) / h)
        return None

    def mouseMoveEvent(self, event):
        hit = self.data_at(event.pos().x(), event.pos().y())
        if hit is not None and hit[0].key:
            self.hovered.emit(hit[0].key, hit[1])
        super().mouseMoveEvent(event)

    def leaveEvent(self, event):
        self.hovered.emit("", float("nan"))
        super().leaveEvent(event)

    def resizeEvent(self, event):
        super().resizeEvent(event)
        self.resized.emit()
