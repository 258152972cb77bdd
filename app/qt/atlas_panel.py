"""The atlas panel: the regularity atlas (app.atlas) of the current parameter family over one of its
parameters, the others at their current values: the Hölder exponent against the parameter with its
interval band, the certified cells and the C^n thresholds (app.atlas_plot), the current value marked.

The atlas runs off the GUI thread on its own one-thread pool (the scheme's analyses keep the shared
pool), cell by cell, each cell cached on disk by its exact mask (app.atlas.CellCache), so a rerun, a
finer grid or a run after a cancel reuses every cell it has.  A click on the plot sets the parameter to
the nearest grid value (the Parameters box's slider follows; the curve, basis and regularity with it).
Families with a parameter: a mask with names (schemes.family) and the ternary four-point scheme (mu)."""

from __future__ import annotations

from fractions import Fraction
from types import SimpleNamespace

from qtpy.QtCore import QEvent, QThreadPool, QTimer, Qt
from qtpy.QtWidgets import QComboBox, QHBoxLayout, QLabel, QLineEdit, QPushButton, QSizePolicy

from subdivstudio.analysis.progress import Cancelled
from .. import atlas as atlas_mod
from .. import family_values as fv
from .panels import NotesArea, PlotPanel
from .spin import TypedSpinBox
from .workers import Runner

#: ternary-4point as a family of mu (schemes.mary.ternary_four_point's mask a3, a0, 0, a2, a1, 1, ...)
TERNARY_4POINT = (
    "-1/18 + mu/6, -1/18 - mu/6, 0, 7/18 - mu/2, 13/18 + mu/2, 1, 13/18 + mu/2, 7/18 - mu/2, 0, "
    "-1/18 - mu/6, -1/18 + mu/6"
)
DEFAULT_CELLS = 41
AUTO_MS = 400  # an atlas of a changed family starts this long after the last change (when shown)
NO_FAMILY = (
    "the atlas needs a family with a parameter: choose “Mask with parameters” (e.g. -w, 0, 1/2+w, 1, "
    "1/2+w, 0, -w) or the ternary 4-point scheme (μ)"
)


def family_of(name: str, params: dict):
    """(mask text, offset, arity, {parameter: value}) of the session's scheme as a parameter family, or
    None when it has no parameter."""
    if name == "family" and params.get("values"):
        return params["coeffs"], int(params["offset"]), int(params.get("arity", 2)), dict(params["values"])
    if name == "ternary-4point":
        return TERNARY_4POINT, -5, 3, {"mu": params.get("mu", "1/11")}
    return None


class AtlasPanel(PlotPanel):
    title = "Regularity atlas"

    def __init__(self, win):
        super().__init__(win)
        self.win, self.session = win, win.session
        self.atlas = None  # the app.atlas.Atlas shown
        self.atlas_spec = None  # what it is of: (text, offset, arity, name, others, lo, hi, count)
        self.cache_dir = None  # None: the per-user cache (app.atlas.default_cache_dir)
        row = QHBoxLayout()
        self.param = QComboBox(toolTip="the parameter the atlas runs over (the others stay at their values)")
        self.lo = QLineEdit(maximumWidth=70, toolTip="from (an exact value: 0.1, -3/16)")
        self.hi = QLineEdit(maximumWidth=70, toolTip="to")
        self.count = TypedSpinBox(minimum=2, maximum=1001, value=DEFAULT_CELLS, what="the cells")
        self.count.setToolTip("cells: values from … to, evenly spaced, ends included (exact rationals)")
        self.compute = QPushButton("Compute")
        self.compute.setToolTip("compute the atlas (cells already in the cache are read, not computed)")
        self.status = QLabel(wordWrap=True)
        self.status.setStyleSheet("color: #444; font-size: 9pt")
        for w in (QLabel("over"), self.param, QLabel("from"), self.lo, QLabel("to"), self.hi, self.count, self.compute):
            row.addWidget(w)
        self.status.setStyleSheet("color: #444; font-size: 8pt")
        self.status_area = NotesArea(self.status, self)  # two lines beside the controls, scrolled if longer
        self.status_area.setSizePolicy(QSizePolicy.Ignored, QSizePolicy.Fixed)
        self.status_area.setFixedHeight(2 * self.status.fontMetrics().lineSpacing() + 4)
        row.addWidget(self.status_area, 1)
        self.layout().insertLayout(0, row)
        self.atlas_runner = Runner(self, QThreadPool(self, maxThreadCount=1))  # self.runner renders
        self._auto = QTimer(self, singleShot=True, interval=AUTO_MS)
        self._auto.timeout.connect(self._auto_start)
        self.compute.clicked.connect(lambda: self.start(force=True))
        self.param.currentIndexChanged.connect(lambda _: self._param_chosen())
        self.view.installEventFilter(self)
        self.session.changed.connect(self._changed)
        self._sync_controls()
        self.redraw()

    # the family and its range -------------------------------------------------------------------------
    def family(self):
        return family_of(self.session.scheme_name, self.session.scheme_params)

    def _sync_controls(self):
        fam = self.family()
        names = list(fam[3]) if fam else []
        if [self.param.itemText(i) for i in range(self.param.count())] != names:
            self.param.blockSignals(True)
            self.param.clear()
            self.param.addItems(names)
            self.param.blockSignals(False)
            self._param_chosen()
        for w in (self.param, self.lo, self.hi, self.count, self.compute):
            w.setEnabled(fam is not None)

    def _param_chosen(self):
        """The range of the chosen parameter: its slider's (app.qt.param_dock), else about its value."""
        fam, name = self.family(), self.param.currentText()
        if not fam or not name:
            return
        slider = self.win.scheme_panel.params_box.sliders.get(name)
        lo, hi = (slider.lo, slider.hi) if slider is not None else fv.default_range(fam[3][name])
        self.lo.setText(fv.text(lo))
        self.hi.setText(fv.text(hi))

    def spec(self):
        """What the atlas would be of now, or None (no family); ValueError for a bad range."""
        fam = self.family()
        name = self.param.currentText()
        if fam is None or not name:
            return None
        text, offset, arity, values = fam
        lo, hi = fv.parse_range(self.lo.text(), self.hi.text())
        others = tuple(sorted((n, str(v)) for n, v in values.items() if n != name))
        return text, offset, arity, name, others, lo, hi, self.count.value()

    def current_value(self):
        fam = self.family()
        name = self.param.currentText()
        try:
            return fv.exact(fam[3][name]) if fam and name in fam[3] else None
        except (ValueError, TypeError):
            return None

    # model changes ------------------------------------------------------------------------------------
    def _changed(self, kind):
        if kind not in ("scheme", "all"):
            return
        self._sync_controls()
        try:
            spec = self.spec()
        except ValueError:
            spec = None
        if spec is not None and spec == self.atlas_spec:
            self.redraw()  # the same atlas; only the marked value moved
            return
        if self.atlas is not None:
            self.view.mark_outdated("the family changed: computing its atlas…" if spec else NO_FAMILY)
        if spec is None:
            self.atlas_runner.cancel()
            self.atlas = self.atlas_spec = None
            self._say(NO_FAMILY if self.family() is None else "")
            self.redraw()
        elif self.isVisible():
            self._auto.start()

    def showEvent(self, event):
        super().showEvent(event)
        try:
            spec = self.spec()
        except ValueError:
            spec = None
        if spec is not None and spec != self.atlas_spec:
            self._auto.start()

    def _auto_start(self):
        self.start(force=False)

    # the atlas off the GUI thread ---------------------------------------------------------------------
    def start(self, force: bool = False):
        try:
            spec = self.spec()
        except ValueError as exc:
            for w in (self.lo, self.hi):
                w.setStyleSheet("border: 1px solid #b00020")
            self._say(str(exc))
            return
        for w in (self.lo, self.hi):
            w.setStyleSheet("")
        if spec is None:
            self._say(NO_FAMILY)
            return
        if spec == self.atlas_spec and not force:
            return
        text, offset, arity, name, others, lo, hi, count = spec
        cache_dir = self.cache_dir

        def job(progress, cancel):
            from subdivstudio import schemes

            fam = schemes.family(text, offset, arity, defaults=dict(others))
            values = [lo + (hi - lo) * Fraction(i, count - 1) for i in range(count)]

            def tick(done, total):
                progress(done / total, f"atlas: {done} of {total} cells")
                if cancel():
                    raise Cancelled("atlas cancelled")

            return atlas_mod.run(fam, [(name, values)], workers=1, cache_dir=cache_dir, progress=tick)

        self._say(f"atlas of {name}: computing…")
        self.atlas_runner.start("atlas", spec, job, self._done, self._failed, self._progress, step_aside=True)

    def _progress(self, fraction, message):
        self._say(message)

    def _say(self, text: str):
        """The status beside the controls (two lines, scrolled) and whole in its tooltip."""
        self.status.setText(text)
        self.status_area.setToolTip(text)

    def _done(self, spec, atlas):
        try:
            now = self.spec()
        except ValueError:
            now = None
        if spec != now:
            return  # of a family or range changed since: its successor is on the way
        self.atlas, self.atlas_spec = atlas, spec
        st = atlas.stats
        thresholds = "; ".join(
            f"{k} for {', '.join(f'{a:.5g} … {b:.5g}' for a, b in runs)}" for k, runs in atlas.thresholds().items()
        )
        self._say(
            f"{st['cells']} cells ({st['cache_hits']} from the cache) · {thresholds or 'not continuous anywhere'}"
            " · a click sets the parameter"
        )
        self.redraw()

    def _failed(self, spec, msg):
        if msg != "cancelled":
            self._say(f"the atlas could not be computed: {msg}")

    def cancel(self):
        """Stop the atlas (its finished cells stay in the cache) and the render."""
        self._auto.stop()
        self.atlas_runner.cancel()
        self.runner.cancel()

    def wait_atlas(self, ms: int = 60000) -> bool:
        return self.atlas_runner.wait(ms)

    # drawing and clicks -------------------------------------------------------------------------------
    def redraw(self):
        self.draw(SimpleNamespace(stale=False))  # a new token: the render of the panel's own state

    def snapshot(self):
        return self.atlas, self.current_value(), self.status.text()

    def build(self, fig, results):
        self.build_from(fig, results, self.snapshot())

    def build_from(self, fig, results, state):
        atlas, current, _ = state
        ax = fig.subplots()
        if atlas is None:
            ax.set_axis_off()
            ax.text(
                0.5,
                0.5,
                NO_FAMILY if self.family() is None else "atlas: not computed yet",
                ha="center",
                va="center",
                wrap=True,
                fontsize=8,
                transform=ax.transAxes,
            )
            return
        from ..atlas_plot import draw_atlas

        draw_atlas(ax, atlas, current, legend=False)
        ax.link_key = "atlas"
        ax.set_title(
            f"Hölder exponent over {atlas.names[0]} (○ verified in exact arithmetic, · certified numerically)",
            fontsize=8,
        )

    def grid_value_at(self, x: float):
        """The atlas's grid value nearest the parameter value ``x`` (exact), or None."""
        if self.atlas is None or len(self.atlas.names) != 1:
            return None
        return min(self.atlas.axes[0], key=lambda v: abs(float(v) - x))

    def eventFilter(self, obj, event):
        if obj is self.view and event.type() == QEvent.MouseButtonPress and event.button() == Qt.LeftButton:
            hit = self.view.data_at(event.pos().x(), event.pos().y())
            if hit is not None and hit[0].key == "atlas":
                self.choose(hit[1])
                return True
        return super().eventFilter(obj, event)

    def choose(self, x: float):
        """Set the atlas's parameter to the grid value nearest ``x`` (a click on the plot)."""
        v = self.grid_value_at(x)
        if v is None or self.atlas_spec is None:
            return
        self.win.scheme_panel.params_box.set_value(self.atlas.names[0], v)
