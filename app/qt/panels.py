"""Analysis panels: each a QWidget owning a matplotlib FigureCanvas with clear() and draw(results)
(the napari-matplotlib pattern).  The drawing itself is app.plots, shared with the figures."""
from __future__ import annotations

from matplotlib.backends.backend_qtagg import FigureCanvasQTAgg
from matplotlib.figure import Figure
from qtpy.QtWidgets import QLabel, QVBoxLayout, QWidget

from .. import plots
from ..fileio import save_figure


class PlotPanel(QWidget):
    title = "panel"
    nrows = 1

    def __init__(self, parent=None):
        super().__init__(parent)
        self.figure = Figure(figsize=(4, 2.6))
        self.canvas = FigureCanvasQTAgg(self.figure)
        layout = QVBoxLayout(self)
        layout.setContentsMargins(0, 0, 0, 0)
        layout.addWidget(self.canvas)
        self.setMinimumSize(260, 180)

    def clear(self):
        self.figure.clear()

    def axes(self, n=None, **kw):
        return self.figure.subplots(n or self.nrows, 1, squeeze=False, **kw)[:, 0]

    def draw(self, results):
        self.clear()
        self.plot(results)
        self._margins()
        self.canvas.draw_idle()

    def _margins(self):
        """Margins in pixels (cheap, unlike constrained layout on every redraw during a drag)."""
        w, h = self.figure.get_size_inches() * self.figure.dpi
        self.figure.subplots_adjust(left=min(0.4, 62 / w), right=1 - min(0.2, 12 / w),
                                    bottom=min(0.4, 44 / h), top=1 - min(0.3, 26 / h),
                                    hspace=min(0.9, 60 * self.nrows / h))

    def plot(self, results):
        raise NotImplementedError

    def save(self, path, size=None, dpi=150):
        """Save as PNG, SVG or PDF (by extension); ``size`` (inches) renders at a fixed size."""
        if size is None:
            save_figure(self.figure, path, dpi=dpi, bbox_inches="tight")     # atomic, verified
            return
        old = self.figure.get_size_inches().copy()
        self.figure.set_size_inches(*size, forward=False)
        try:
            self._margins()
            save_figure(self.figure, path, dpi=dpi)
        finally:
            self.figure.set_size_inches(*old, forward=False)
            self._margins()


class CurvaturePanel(PlotPanel):
    title = "Curvature κ(s), κ′(s)"
    nrows = 2

    def plot(self, results):
        ak, akp = self.axes(sharex=True)
        plots.curvature(ak, akp, results.curve)


class EdgePanel(PlotPanel):
    title = "Edge lengths"

    def plot(self, results):
        plots.edge_lengths(self.axes()[0], results.curve)


class RatioPanel(PlotPanel):
    title = "c/√a under smoothing"

    def plot(self, results):
        plots.ratios(self.axes()[0], results.ratios, results.ratios_reason)


class BasisPanel(PlotPanel):
    title = "Basis function"

    def plot(self, results):
        plots.scheme_basis(self.axes()[0], results.scheme)


class RegularityPanel(PlotPanel):
    """The Hölder interval (computed off the GUI thread) and the shrinkage |λ1|^k against k; the method
    that produced the interval is written under the plots."""
    title = "Regularity and shrinkage"
    nrows = 2

    def __init__(self, parent=None):
        super().__init__(parent)
        self.holder = None
        self.message = "regularity: computing…"
        self.method = QLabel(wordWrap=True)
        self.method.setStyleSheet("color: #444; font-size: 9pt")
        self.layout().addWidget(self.method)

    def set_holder(self, holder, message=""):
        self.holder, self.message = holder, message
        notes = "; ".join(holder.notes) if holder is not None else ""
        self.method.setText(f"{holder.method}{' — ' + notes if notes else ''}" if holder is not None else "")

    def plot(self, results):
        a, b = self.axes()
        plots.regularity(a, self.holder, self.message)
        plots.shrinkage(b, results.scheme.shrinkage)


PANELS = [CurvaturePanel, EdgePanel, RatioPanel, BasisPanel, RegularityPanel]
