"""Zoom and pan on the panels' plots, and their log scales.

The panels are pictures drawn by matplotlib's Agg off the GUI thread (app.qt.figure_view), not live
matplotlib canvases, so matplotlib's ``NavigationToolbar2QT`` (which drives a ``FigureCanvasQT`` and
redraws it on the GUI thread at every mouse move) does not apply.  The same tools are here: a compact
toolbar with Home, Pan, Zoom (to a rectangle) and, where the plotted quantity is positive and spans
decades, a log scale; the wheel zooms about the pointer.  The view turns mouse gestures into new axis
limits (in data coordinates, log axes in log space), the panel keeps them per axes and draws again with
them: the exports (``PlotPanel.save``) draw what is on screen."""

from __future__ import annotations

from dataclasses import dataclass, field

import numpy as np
from qtpy.QtCore import QPointF, QRectF, QSize, Qt, Signal
from qtpy.QtGui import QColor, QPen
from qtpy.QtWidgets import QAction, QActionGroup, QToolBar

from .figure_view import FigureView

WHEEL_ZOOM = 1.2  # factor per wheel notch
MIN_DRAG = 4  # logical pixels: a smaller zoom rectangle is a click, not a zoom


@dataclass(frozen=True)
class Navigation:
    """What the user did to a panel's axes: ``limits`` maps an axes' index in ``fig.axes`` to its
    (xlim or None, ylim or None); ``log``: the panel's log scale is on."""

    limits: dict = field(default_factory=dict)
    log: bool = False

    def with_limits(self, index: int, xlim=None, ylim=None, shared=()) -> Navigation:
        """A copy with axes ``index`` set to ``xlim`` / ``ylim`` (None: unchanged); the axes in
        ``shared`` (the same x quantity, e.g. s in both κ plots) take the same ``xlim``."""
        limits = dict(self.limits)
        old = limits.get(index, (None, None))
        limits[index] = (tuple(xlim) if xlim is not None else old[0], tuple(ylim) if ylim is not None else old[1])
        if xlim is not None:
            for j in set(shared) - {index}:
                limits[j] = (tuple(xlim), limits.get(j, (None, None))[1])
        return Navigation(limits, self.log)


def apply(fig, nav: Navigation | None) -> None:
    """Set the figure's axes to the limits in ``nav`` (axes it does not have are left alone)."""
    if nav is None:
        return
    for i, (xlim, ylim) in nav.limits.items():
        if 0 <= i < len(fig.axes):
            ax = fig.axes[i]
            if xlim is not None:
                ax.set_xlim(*xlim)
            if ylim is not None:
                ax.set_ylim(*ylim)


def _forward(lim, scale):
    lo, hi = lim
    if scale == "log" and lo > 0 and hi > 0:
        return np.log10(lo), np.log10(hi), True
    return lo, hi, False


def _back(a, b, log):
    return (10.0**a, 10.0**b) if log else (a, b)


def to_data(lim, scale, f: float) -> float:
    """The data value at fraction ``f`` (0 .. 1) of an axis with limits ``lim`` and ``scale``."""
    lo, hi, log = _forward(lim, scale)
    v = lo + f * (hi - lo)
    return 10.0**v if log else v


def span(lim, scale, f0: float, f1: float) -> tuple:
    """The limits covering fractions ``f0`` .. ``f1`` of the axis (a zoom to a rectangle)."""
    lo, hi, log = _forward(lim, scale)
    a, b = sorted((f0, f1))
    return _back(lo + a * (hi - lo), lo + b * (hi - lo), log)


def shift(lim, scale, df: float) -> tuple:
    """The limits moved by ``df`` of the axis' length (a pan: the data follow the pointer)."""
    lo, hi, log = _forward(lim, scale)
    d = df * (hi - lo)
    return _back(lo - d, hi - d, log)


def zoom(lim, scale, f: float, factor: float) -> tuple:
    """The limits zoomed by ``factor`` (> 1 zooms in) about fraction ``f`` of the axis."""
    lo, hi, log = _forward(lim, scale)
    c = lo + f * (hi - lo)
    return _back(c - (c - lo) / factor, c + (hi - c) / factor, log)


class NavigationBar(QToolBar):
    """The panel's compact toolbar: Home, Pan, Zoom and (``log_label``) a log scale toggle.  It lies over
    the top left corner of the panel's picture while the pointer is over the panel or a mode is on, and
    takes no room from the plot (a plot 24 px shorter put the shrinkage legend over its data)."""

    home = Signal()
    log_toggled = Signal(bool)
    mode_changed = Signal(str)  # "pan", "zoom" or ""

    def __init__(self, log_label: str | None = None, parent=None):
        super().__init__(parent)
        self.setIconSize(QSize(14, 14))
        self.setStyleSheet(
            "QToolBar { spacing: 1px; padding: 0px; border: 1px solid #c8c8c8; background: #fafafa; }"
            " QToolButton { padding: 0px 3px; font-size: 8pt; }"
        )
        self.setAutoFillBackground(True)
        self.home_action = self.addAction("⌂ Home")
        self.home_action.setToolTip("back to the whole plot (the limits the data need)")
        self.home_action.triggered.connect(self.home.emit)
        group = QActionGroup(self)
        group.setExclusive(False)
        self.pan_action = QAction("Pan", self, checkable=True)
        self.pan_action.setToolTip("drag a plot to move it (the wheel zooms about the pointer)")
        self.zoom_action = QAction("Zoom", self, checkable=True)
        self.zoom_action.setToolTip("drag a rectangle to zoom into it (the wheel zooms about the pointer)")
        for action in (self.pan_action, self.zoom_action):
            group.addAction(action)
            self.addAction(action)
            action.toggled.connect(lambda on, a=action: self._mode(a, on))
        self.log_action = None
        if log_label:
            self.log_action = QAction(log_label, self, checkable=True)
            self.log_action.setToolTip(f"{log_label}: a log scale")
            self.log_action.toggled.connect(self.log_toggled.emit)
            self.addAction(self.log_action)
        self.hide()  # until the pointer comes over the panel

    def hover(self, on: bool) -> None:
        """Shown while the pointer is over the panel, and while a mode is on."""
        if on or self.mode:
            self.adjustSize()
            self.move(2, 2)
            self.show()
            self.raise_()
        else:
            self.hide()

    @property
    def mode(self) -> str:
        return "pan" if self.pan_action.isChecked() else "zoom" if self.zoom_action.isChecked() else ""

    def _mode(self, action, on):
        if on:  # one mode at a time, and none (hover and crosshair only) when both are off
            other = self.zoom_action if action is self.pan_action else self.pan_action
            other.setChecked(False)
        self.mode_changed.emit(self.mode)
        self.hover(self.underMouse() or bool(self.mode))


class NavigableView(FigureView):
    """A panel's picture with the navigation gestures: in ``mode`` "pan" a drag moves the axes under
    the pointer (the picture follows at once, the new one is drawn on release), in "zoom" a drag draws
    the rectangle to zoom into; the wheel zooms about the pointer in any mode.  Each gesture ends in
    ``navigated(axes index, xlim, ylim)``."""

    navigated = Signal(int, object, object)

    def __init__(self, parent=None):
        super().__init__(parent)
        self.mode = ""
        self._press = None  # (axes index, AxesInfo, start x, start y)
        self._at = None  # the pointer during a gesture

    def _axes_at(self, x, y):
        for i, info in enumerate(self.axes):
            x0, y0, w, h = info.rect
            if x0 <= x <= x0 + w and y0 <= y <= y0 + h and w > 0 and h > 0:
                return i, info
        return None

    @staticmethod
    def _fractions(info, x, y):
        x0, y0, w, h = info.rect
        return (x - x0) / w, 1.0 - (y - y0) / h

    def gesture_limits(self, info, start, end):
        """(xlim, ylim) that a pan or zoom gesture from ``start`` to ``end`` (widget pixels) sets."""
        fx0, fy0 = self._fractions(info, *start)
        fx1, fy1 = self._fractions(info, *end)
        xs, ys = getattr(info, "xscale", "linear"), getattr(info, "yscale", "linear")
        if self.mode == "pan":
            return shift(info.xlim, xs, fx1 - fx0), shift(info.ylim, ys, fy1 - fy0)
        fx0, fx1 = np.clip([fx0, fx1], 0, 1)
        fy0, fy1 = np.clip([fy0, fy1], 0, 1)
        return span(info.xlim, xs, fx0, fx1), span(info.ylim, ys, fy0, fy1)

    def mousePressEvent(self, event):
        hit = self._axes_at(event.pos().x(), event.pos().y()) if self.mode and self.image is not None else None
        if hit is not None and event.button() == Qt.LeftButton:
            self._press = (hit[0], hit[1], event.pos().x(), event.pos().y())
            self._at = (event.pos().x(), event.pos().y())
            event.accept()
            return
        super().mousePressEvent(event)

    def mouseMoveEvent(self, event):
        if self._press is not None:
            self._at = (event.pos().x(), event.pos().y())
            self.update()
        super().mouseMoveEvent(event)

    def mouseReleaseEvent(self, event):
        press, self._press = self._press, None
        if press is None:
            super().mouseReleaseEvent(event)
            return
        i, info, x0, y0 = press
        x1, y1 = event.pos().x(), event.pos().y()
        self.update()
        if self.mode == "zoom" and (abs(x1 - x0) < MIN_DRAG or abs(y1 - y0) < MIN_DRAG):
            return  # a click: no rectangle
        if self.mode == "pan" and (x1, y1) == (x0, y0):
            return
        xlim, ylim = self.gesture_limits(info, (x0, y0), (x1, y1))
        self.navigated.emit(i, xlim, ylim)

    def wheelEvent(self, event):
        pos = event.position() if hasattr(event, "position") else event.posF()
        hit = self._axes_at(pos.x(), pos.y()) if self.image is not None else None
        steps = event.angleDelta().y() / 120.0
        if hit is None or not steps:
            super().wheelEvent(event)
            return
        i, info = hit
        fx, fy = self._fractions(info, pos.x(), pos.y())
        factor = WHEEL_ZOOM**steps
        xlim = zoom(info.xlim, getattr(info, "xscale", "linear"), fx, factor)
        ylim = zoom(info.ylim, getattr(info, "yscale", "linear"), fy, factor)
        event.accept()
        self.navigated.emit(i, xlim, ylim)

    def paintEvent(self, event):
        if self._press is None or self._at is None or self.image is None:
            super().paintEvent(event)
            return
        from qtpy.QtGui import QPainter

        i, info, x0, y0 = self._press
        x1, y1 = self._at
        if self.mode == "pan":  # the picture of the axes follows the pointer until the new one is drawn
            super().paintEvent(event)
            p = QPainter(self)
            ax, ay, w, h = info.rect
            r = self.image.devicePixelRatio()
            p.setClipRect(QRectF(ax, ay, w, h))
            p.fillRect(QRectF(ax, ay, w, h), Qt.white)
            p.drawImage(QRectF(ax + x1 - x0, ay + y1 - y0, w, h), self.image, QRectF(ax * r, ay * r, w * r, h * r))
            p.end()
            return
        super().paintEvent(event)
        p = QPainter(self)
        pen = QPen(QColor(0, 0, 0, 200))
        pen.setStyle(Qt.DashLine)
        p.setPen(pen)
        p.drawRect(QRectF(QPointF(x0, y0), QPointF(x1, y1)).normalized())
        p.end()
