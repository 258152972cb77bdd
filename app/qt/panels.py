"""Analysis panels: each a QWidget owning a matplotlib FigureCanvas with clear() and draw(results)
(the napari-matplotlib pattern).  The drawing itself is app.plots, shared with the figures.  Labels are
kept inside the canvas by matplotlib's constrained layout; a panel whose data belong to the last good
curve (not the polygon's) is greyed and says so."""

from __future__ import annotations

import re
import textwrap

import numpy as np

from qtpy.QtCore import QSize, Qt, QTimer, Signal
from qtpy.QtWidgets import QFrame, QHBoxLayout, QLabel, QPushButton, QScrollArea, QSizePolicy, QVBoxLayout, QWidget

from subdivstudio.analysis.progress import Cancelled
from .. import plots, regularity_notes
from ..fileio import save_figure
from ..render import check_size
from . import plot_navigation as navigation
from .figure_view import BASE_DPI, new_figure, render, render_pool
from .workers import RENDER_NICE, Runner


def breakable(text: str, run: int = 24) -> str:
    """``text`` with zero-width spaces in runs of more than ``run`` non-blank characters, so that a
    word-wrapped label can always wrap (and never widen its dock or cut the text off)."""
    return re.sub(r"(\S{%d})(?=\S)" % run, "\\1\u200b", text)


PLOT_MIN = (260, 150)  # a panel's least width and its plot's least height (logical pixels)
STALE_NOTE = "last good curve — not this polygon (see the message in the viewport)"


class NotesArea(QScrollArea):
    """A word-wrapped label under a plot, as tall as its text when there is room, else at least
    ``MIN_LINES`` lines and scrolled: the dock holding a panel does not ask for the height a wrapped label
    needs, and at 900 x 549 the regularity notes (197 px of text given 121 px) were drawn over the
    bottom of the plot and cut."""

    MIN_LINES = 3

    def __init__(self, label, parent=None):
        super().__init__(parent, widgetResizable=True, frameShape=QFrame.NoFrame)
        self.setHorizontalScrollBarPolicy(Qt.ScrollBarAlwaysOff)
        self.setSizePolicy(QSizePolicy.Ignored, QSizePolicy.Preferred)
        self.setWidget(label)
        self._width = None

    def _text_height(self, width):
        label = self.widget()
        return label.heightForWidth(max(width, 1)) if label.text() else 0

    def sizeHint(self):
        # the text's height at the area's own width, not its viewport's: the viewport narrows while the
        # scroll bar shows, and a hint that followed it grew, took the scroll bar away, shrank and brought
        # it back, a layout loop of hundreds of resizes a second in an idle window
        return QSize(super().sizeHint().width(), self._text_height(self.width()))

    def minimumSizeHint(self):
        label = self.widget()
        lines = self.MIN_LINES * label.fontMetrics().lineSpacing() + 2 * label.margin()
        return QSize(0, min(self.sizeHint().height(), lines))

    def resizeEvent(self, event):
        super().resizeEvent(event)
        if event.size().width() != self._width:  # the text's height depends on the width only
            self._width = event.size().width()
            self.updateGeometry()


def beside(panel, label, width: int = 330):
    """Put ``label`` (notes, a table) to the right of ``panel``'s plot, in a :class:`NotesArea` at most
    ``width`` px wide: under the plot it took the height a small screen's dock does not have."""
    layout = panel.layout()
    layout.removeWidget(panel.view)
    row = QHBoxLayout()
    row.addWidget(panel.view, 1)
    area = NotesArea(label, panel)
    area.setMaximumWidth(width)
    area.setSizePolicy(QSizePolicy.Preferred, QSizePolicy.Ignored)  # the plot sets the panel's height
    row.addWidget(area, 0)
    layout.insertLayout(layout.count(), row, 1)
    return area


class PlotPanel(QWidget):
    """A panel: ``draw(results)`` renders its figure off the GUI thread (app.qt.figure_view), latest
    request wins; ``figure`` is the last rendered Figure; ``save`` renders one at a chosen size."""

    title = "panel"
    nrows = 1
    log_label = None  # the toolbar's log-scale toggle (app.qt.plot_navigation), where one makes sense
    rendered = Signal()

    def __init__(self, parent=None):
        super().__init__(parent)
        self.view = navigation.NavigableView(self)
        self.view.resized.connect(self._resized)
        self.nav = navigation.Navigation()
        self.navbar = navigation.NavigationBar(self.log_label, self.view)  # over the view's top left
        self.navbar.mode_changed.connect(lambda mode: setattr(self.view, "mode", mode))
        self.navbar.home.connect(lambda: self.navigate(navigation.Navigation({}, self.nav.log)))
        self.navbar.log_toggled.connect(lambda on: self.navigate(navigation.Navigation({}, on)))
        self.view.navigated.connect(self._navigated)
        layout = QVBoxLayout(self)
        layout.setContentsMargins(0, 0, 0, 0)
        layout.addWidget(self.view, 1)
        # the plot itself keeps 150 px (not the panel: a note or a row of controls under or over it took
        # that height from the plot, 70-115 px left of the regularity plot at 1366 x 768)
        self.setMinimumWidth(PLOT_MIN[0])
        self.view.setMinimumHeight(PLOT_MIN[1])
        self.results = None
        self.figure = None
        self.figure_results = None  # the results self.figure shows (self.results may be newer)
        self._dirty = False
        self._changed_since_draw = False  # inputs changed after the last draw: its picture is not current
        self.renders = 0
        self.runner = Runner(self, render_pool(), nice=RENDER_NICE)
        self._resize_timer = QTimer(self, singleShot=True, interval=120)
        self._resize_timer.timeout.connect(lambda: self.results is not None and self.draw(self.results))

    def clear(self):
        """Show nothing (and take no late picture of the results it had) until the next ``draw``."""
        self.figure = self.results = self.figure_results = None
        self._dirty = False
        self.runner.cancel()
        self.view.show_message()

    @staticmethod
    def axes(fig, n=1, **kw):
        return fig.subplots(n, 1, squeeze=False, **kw)[:, 0]

    def build(self, fig, results):
        """Draw ``results`` into ``fig`` (runs on the render thread: touch nothing but ``fig``)."""
        self.plot(fig, results)
        if results is not None and results.stale and results.curve is not None:
            grey(fig)  # a last good curve is shown; with none (it never had one) nothing is

    def mark_computing(self):
        """The inputs of this panel changed: say "computing…" until a picture of the new results is shown
        (a render of the results before, arriving meanwhile, keeps saying it)."""
        self._changed_since_draw = True
        if self.view.image is not None:
            self.view.mark_pending()

    def draw(self, results):
        self.results = results
        self._changed_since_draw = False
        if self.view.image is not None and results is not self.figure_results:
            self.view.mark_pending()
        if not self.isVisible():
            self._dirty = True  # drawn when shown
            return
        self._dirty = False
        size, ratio = (self.view.width(), self.view.height()), self.view.devicePixelRatioF()
        state, nav = self.snapshot(), self.nav

        def job(progress, cancel):
            if cancel():
                raise Cancelled("superseded")
            return self.render_figure(results, state, size, ratio, nav) + (ratio,)

        self.runner.start("render", results, job, self._rendered, self._render_failed)

    def snapshot(self):
        """Panel state the render thread needs besides the results (GUI-owned, copied here)."""
        return None

    def build_from(self, fig, results, state):
        self.build(fig, results)

    def render_figure(self, results, state, size, ratio, nav=None):
        """(figure, RGBA, [AxesInfo]) as the view shows it, ``size`` logical pixels: drawn, then drawn again
        only if a title was cut and has been wrapped (:func:`rewrap`).  Runs on the render thread."""
        return render(lambda fig: self.build_navigated(fig, results, state, nav), size, ratio, relayout=rewrap)

    def build_navigated(self, fig, results, state, nav):
        """``build_from``, then the user's log scale and zoom (``nav``, app.qt.plot_navigation); the
        figure carries ``nav`` as ``fig.navigation`` for panels whose log view plots another quantity."""
        fig.navigation = nav
        self.build_from(fig, results, state)
        if nav is not None and nav.log:
            self.log_scale(fig)
        navigation.apply(fig, nav)

    def log_scale(self, fig):
        """Put the panel's log scale on ``fig`` (panels with a ``log_label``)."""

    def navigate(self, nav):
        """Show the plots with the limits and log scale ``nav`` (a toolbar action or a gesture)."""
        self.nav = nav
        if self.results is not None:
            self.draw(self.results)

    def _navigated(self, index, xlim, ylim):
        infos = self.view.axes
        key = infos[index].key if 0 <= index < len(infos) else ""
        shared = [i for i, info in enumerate(infos) if key and info.key == key]
        self.navigate(self.nav.with_limits(index, xlim, ylim, shared))

    def _build_all(self, fig, results, state):
        """``build_from`` (zoomed and scaled as on screen), with every axes title wrapped to the figure: a
        narrow dock never cuts one off."""
        self.build_navigated(fig, results, state, self.nav)
        wrap_titles(fig)

    def _rendered(self, token, out):
        fig, img, infos, ratio = out
        if token is not self.results:
            return  # superseded meanwhile
        self.figure, self.figure_results = fig, token
        self.view.set_image(img, ratio, infos, pending=self.view.pending if self._changed_since_draw else "")
        self.renders += 1
        self.rendered.emit()

    def _render_failed(self, token, msg):
        """A render that raised: said in the panel (it showed its last picture as if current)."""
        if msg == "cancelled" or token is not self.results:
            return
        self.figure = self.figure_results = None
        self.view.show_message(f"this plot could not be drawn ({msg})")

    def wait(self, ms=20000):
        return self.runner.wait(ms)

    def showEvent(self, event):
        super().showEvent(event)
        if self._dirty and self.results is not None:
            self.draw(self.results)

    def enterEvent(self, event):
        super().enterEvent(event)
        self.navbar.hover(True)

    def leaveEvent(self, event):
        super().leaveEvent(event)
        self.navbar.hover(False)

    def _resized(self):
        if self.results is not None:
            self._resize_timer.start()

    def plot(self, fig, results):
        raise NotImplementedError

    def save(self, path, size=None, dpi=150):
        """Save as PNG, SVG or PDF (by extension) at ``size`` inches (default: as on screen) and ``dpi``.
        A PNG is held to the offscreen image limit (app.render.check_size, docs/limits.md): the export
        dialog allows 40 in at 1200 DPI, a 48000 x 48000 picture (9 GB), drawn on the GUI thread; ValueError
        names the size instead."""
        if size is None:
            size = (self.view.width() / BASE_DPI, self.view.height() / BASE_DPI)
        if self.results is None:
            raise ValueError(f"{self.title}: nothing drawn yet")
        if str(path).lower().endswith(".png"):
            check_size((round(size[0] * dpi), round(size[1] * dpi)))
        fig = new_figure(size, dpi)
        self._build_all(fig, self.results, self.snapshot())
        save_figure(fig, path, dpi=dpi)  # atomic, verified


def rewrap(fig, margin=3.0) -> bool:
    """After a draw: break each axes title that the figure cuts off (it is centred over its axes, which
    the constrained layout places, off-centre when a legend sits beside them) into shorter lines; True
    when one was, and the figure needs another draw (the layout moves the axes once a title has more
    lines).  matplotlib's own ``wrap=True`` made that layout cut the y labels."""
    renderer = fig.canvas.get_renderer()
    cut = False
    for title in (ax.title for ax in fig.axes if ax.title.get_text()):
        box = title.get_window_extent(renderer)
        centre = 0.5 * (box.x0 + box.x1)
        room = 2 * min(centre, fig.bbox.width - centre) - 2 * margin
        if box.width > room:
            cut = True
            longest = max(len(line) for line in title.get_text().split("\n"))
            title.set_text(textwrap.fill(" ".join(title.get_text().split()), max(12, int(longest * room / box.width))))
    return cut


def wrap_titles(fig, margin=3.0):
    """:func:`rewrap` until no title is cut (at most three layout passes): for a figure not drawn yet."""
    for _ in range(3):
        fig.draw_without_rendering()
        if not rewrap(fig, margin):
            return


def grey(fig):
    """Grey every curve of the figure and say why (the data are the last good curve's)."""
    for ax in fig.axes:
        for artist in list(ax.lines) + list(ax.patches) + list(ax.collections):
            artist.set_color("#b5b5b5")
    if fig.axes:
        fig.axes[0].set_title(STALE_NOTE, fontsize=7.5, color="#b00020")


class CurvaturePanel(PlotPanel):
    title = "Curvature κ(s), κ′(s)"
    nrows = 2

    def plot(self, fig, results):
        ak, akp = self.axes(fig, 2, sharex=True)
        ak.link_key = akp.link_key = "s"
        if results.plotted is not None and results.plotted.tau is not None:  # a space curve: |κ| and τ
            from ..plots3d import curvature_torsion

            curvature_torsion(ak, akp, results.plotted)
        else:
            plots.curvature(ak, akp, results.plotted)


class EdgePanel(PlotPanel):
    """Edge length against the edge's index (Figure 8) beside the distribution of the lengths."""

    title = "Edge lengths"
    log_label = "log length"

    def log_scale(self, fig):
        """Edge lengths on a log axis (the index plot; its limits are the lengths' own, with a margin)."""
        _log_y(fig.axes[0])

    def plot(self, fig, results):
        w, h = fig.get_size_inches()
        curve = results.plotted
        hist = curve.edge_hist if curve is not None else None
        if w >= 1.8 * h or h >= 2.4:  # side by side, or one above the other, when there is room
            a, b = (
                fig.subplots(1, 2, width_ratios=[1.7, 1])
                if w >= 1.8 * h
                else fig.subplots(2, 1, height_ratios=[1.4, 1])
            )
            plots.edge_histogram(b, hist)
        else:  # too small for two plots: the statistics only
            a = fig.subplots()
            if hist is not None:
                plots.edge_summary(a, hist[2])
        a.link_key = "edge"
        plots.edge_lengths(a, curve)


class RatioPanel(PlotPanel):
    title = "c/√a under smoothing"
    log_label = "log (c/√a − 1)"

    def plot(self, fig, results):
        nav = getattr(fig, "navigation", None)
        plots.ratios(self.axes(fig)[0], results.ratios, results.ratios_reason, excess=bool(nav and nav.log))


class BasisPanel(PlotPanel):
    title = "Basis function"

    def plot(self, fig, results):
        plots.scheme_basis(self.axes(fig)[0], results.scheme)

    def build(self, fig, results):
        """The scheme's own: greyed only when the scheme failed, not when the polygon did."""
        self.plot(fig, results)
        if results is not None and results.scheme_stale:
            grey(fig)


class RegularityPanel(PlotPanel):
    """The Hölder interval (computed off the GUI thread) and the shrinkage |λ1|^k against k; the method
    that produced the interval is written under the plots (wrapped: it never widens the dock).
    ``extra_notes`` lists callables (holder, results) -> str | None for further lines, e.g. a numerical
    regularity estimate of the curve's κ."""

    title = "Regularity and shrinkage"
    nrows = 2
    log_label = "log |λ₁|^k"
    restart = Signal()

    def log_scale(self, fig):
        """The shrinkage |λ1|^k on a log axis (a geometric decay is a straight line)."""
        if len(fig.axes) == 2:
            _log_y(fig.axes[1])

    def __init__(self, parent=None):
        super().__init__(parent)
        self.holder = None
        self.estimate = None  # app.regularity_notes.EstimateComparison (non-linear schemes)
        self.kobbelt = None  # Kobbelt's conjecture verdict line (variational E_k)
        self.message = "regularity: computing…"
        self.extra_notes = []
        self.method = QLabel(wordWrap=True)
        self.method.setStyleSheet("color: #444; font-size: 9pt")
        self.method.setSizePolicy(QSizePolicy.Ignored, QSizePolicy.Minimum)
        self.restart_button = QPushButton("Compute again")
        self.restart_button.setToolTip("run the regularity analysis of this scheme again")
        self.restart_button.clicked.connect(self.restart.emit)
        self.restart_button.hide()
        self.notes_area = NotesArea(self.method, self)
        row = QHBoxLayout()
        row.addWidget(self.notes_area, 1)
        row.addWidget(self.restart_button)
        self.layout().addLayout(row)
        self.layout().setStretchFactor(self.view, 1)

    def clear(self):
        super().clear()
        self.method.setText("")
        self.notes_area.updateGeometry()

    def set_holder(self, holder, message="", can_restart=False, estimate=None):
        self.holder, self.message, self.estimate = holder, message, estimate
        self.restart_button.setVisible(bool(can_restart))
        self._notes()

    def _notes(self):
        holder = self.holder
        lines = []
        if holder is not None:
            notes = "; ".join(holder.notes)
            lines.append(f"{holder.method}{' — ' + notes if notes else ''}")
        if self.estimate is not None:
            lines.append(regularity_notes.estimate_line(self.estimate))
        if self.kobbelt:
            lines.append(self.kobbelt)
        for note in self.extra_notes:
            text = note(holder, self.results)
            if text:
                lines.append(text)
        self.method.setText(breakable("\n".join(lines)))
        self.notes_area.updateGeometry()

    def snapshot(self):
        self._notes()
        return self.holder, self.message, self.estimate

    def build_from(self, fig, results, state):
        holder, message, est = state
        if est is not None:  # a non-linear scheme: the estimate only (no shrinkage without a symbol)
            ref = est.reference and (est.reference_label, est.reference)
            geo = getattr(est, "geometric", None)
            plots.regularity_estimate(
                self.axes(fig)[0],
                est.estimate,
                title=f"{est.label}: estimate",
                reference=ref,
                geometric=geo and (geo.low, geo.high),
            )
            if results.scheme_stale:  # a test polygon's estimate: not the polygon's
                grey(fig)
            return
        a, b = self.axes(fig, 2)
        plots.regularity(a, holder, message)
        plots.shrinkage(
            b, results.scheme.shrinkage if not results.scheme.pending else None, pending=results.scheme.pending
        )
        if results.scheme_stale:  # the scheme's own analyses: not the polygon's
            grey(fig)


def _log_y(ax):
    """A log y axis over the positive values of ``ax``'s lines (a factor 1.2 of margin either end)."""
    y = np.concatenate([np.asarray(line.get_ydata(), float) for line in ax.lines] or [np.empty(0)])
    y = y[np.isfinite(y) & (y > 0)]
    if not y.size:
        return
    ax.set_yscale("log")
    ax.set_ylim(y.min() / 1.2, y.max() * 1.2)


PANELS = [CurvaturePanel, EdgePanel, RatioPanel, BasisPanel, RegularityPanel]
