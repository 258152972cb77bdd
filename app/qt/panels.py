"""Analysis panels: each a QWidget owning a matplotlib FigureCanvas with clear() and draw(results)
(the napari-matplotlib pattern).  The drawing itself is app.plots, shared with the figures.  Labels are
kept inside the canvas by matplotlib's constrained layout; a panel whose data belong to the last good
curve (not the polygon's) is greyed and says so."""
from __future__ import annotations

import re
import warnings

from matplotlib.backends.backend_qtagg import FigureCanvasQTAgg
from matplotlib.figure import Figure
from qtpy.QtCore import Signal
from qtpy.QtWidgets import QHBoxLayout, QLabel, QPushButton, QSizePolicy, QVBoxLayout, QWidget

from .. import plots

warnings.filterwarnings("ignore", message="constrained_layout not applied")   # a panel in a hidden tab


def breakable(text: str, run: int = 24) -> str:
    """``text`` with zero-width spaces in runs of more than ``run`` non-blank characters, so that a
    word-wrapped label can always wrap (and never widen its dock or cut the text off)."""
    return re.sub(r"(\S{%d})(?=\S)" % run, "\\1\u200b", text)


STALE_NOTE = "last good curve — not this polygon (see the message in the viewport)"


class PlotPanel(QWidget):
    title = "panel"
    nrows = 1
    ncols = 1

    def __init__(self, parent=None):
        super().__init__(parent)
        self.figure = Figure(figsize=(4, 2.6), layout="constrained")
        self.figure.get_layout_engine().set(h_pad=0.03, w_pad=0.03, hspace=0.02, wspace=0.02)
        self.canvas = FigureCanvasQTAgg(self.figure)
        layout = QVBoxLayout(self)
        layout.setContentsMargins(0, 0, 0, 0)
        layout.addWidget(self.canvas)
        self.setMinimumSize(260, 180)
        self.results = None

    def clear(self):
        self.figure.clear()

    def axes(self, n=None, **kw):
        return self.figure.subplots(n or self.nrows, 1, squeeze=False, **kw)[:, 0]

    def draw(self, results):
        self.results = results
        self.clear()
        self.plot(results)
        if results is not None and results.stale:
            self._grey()
        self.canvas.draw_idle()

    def _grey(self):
        for ax in self.figure.axes:
            for artist in list(ax.lines) + list(ax.patches) + list(ax.collections):
                artist.set_color("#b5b5b5")
        if self.figure.axes:
            self.figure.axes[0].set_title(STALE_NOTE, fontsize=7.5, color="#b00020")

    def plot(self, results):
        raise NotImplementedError

    def save(self, path, size=None, dpi=150):
        """Save as PNG, SVG or PDF (by extension); ``size`` (inches) renders at a fixed size."""
        if size is None:
            self.figure.savefig(str(path), dpi=dpi)
            return
        old = self.figure.get_size_inches().copy()
        self.figure.set_size_inches(*size, forward=False)
        try:
            self.figure.savefig(str(path), dpi=dpi)
        finally:
            self.figure.set_size_inches(*old, forward=False)
            self.canvas.draw_idle()


class CurvaturePanel(PlotPanel):
    title = "Curvature κ(s), κ′(s)"
    nrows = 2

    def plot(self, results):
        ak, akp = self.axes(sharex=True)
        plots.curvature(ak, akp, results.plotted)


class EdgePanel(PlotPanel):
    """Edge length against the edge's index (Figure 8) beside the distribution of the lengths."""
    title = "Edge lengths"

    def plot(self, results):
        a, b = self.figure.subplots(1, 2, width_ratios=[1.7, 1])
        curve = results.plotted
        plots.edge_lengths(a, curve)
        plots.edge_histogram(b, curve.edge_hist if curve is not None else None)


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
    that produced the interval is written under the plots (wrapped: it never widens the dock).
    ``extra_notes`` lists callables (holder, results) -> str | None for further lines, e.g. a numerical
    regularity estimate of the curve's κ."""
    title = "Regularity and shrinkage"
    nrows = 2
    restart = Signal()

    def __init__(self, parent=None):
        super().__init__(parent)
        self.holder = None
        self.message = "regularity: computing…"
        self.extra_notes = []
        self.method = QLabel(wordWrap=True)
        self.method.setStyleSheet("color: #444; font-size: 9pt")
        self.method.setSizePolicy(QSizePolicy.Ignored, QSizePolicy.Minimum)
        self.restart_button = QPushButton("Compute again")
        self.restart_button.setToolTip("run the regularity analysis of this scheme again")
        self.restart_button.clicked.connect(self.restart.emit)
        self.restart_button.hide()
        row = QHBoxLayout()
        row.addWidget(self.method, 1)
        row.addWidget(self.restart_button)
        self.layout().addLayout(row)

    def set_holder(self, holder, message="", can_restart=False):
        self.holder, self.message = holder, message
        self.restart_button.setVisible(bool(can_restart))
        self._notes()

    def _notes(self):
        holder = self.holder
        lines = []
        if holder is not None:
            notes = "; ".join(holder.notes)
            lines.append(f"{holder.method}{' — ' + notes if notes else ''}")
        for note in self.extra_notes:
            text = note(holder, self.results)
            if text:
                lines.append(text)
        self.method.setText(breakable("\n".join(lines)))

    def plot(self, results):
        a, b = self.axes()
        plots.regularity(a, self.holder, self.message)
        plots.shrinkage(b, results.scheme.shrinkage if not results.scheme.pending else None,
                        pending=results.scheme.pending)
        self._notes()


PANELS = [CurvaturePanel, EdgePanel, RatioPanel, BasisPanel, RegularityPanel]
