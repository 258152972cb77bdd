"""Compare two schemes on the same polygon: the second scheme's limit curve over the first in the
viewport, the distance between the two curves, and their curvature plots side by side.  The second
curve is computed off the GUI thread (latest request wins), on a snapshot of the session, on a worker of
its own (one thread: it never holds the main curve's worker), after the main curve: a comparison is
started only once the main curve of the same inputs is on screen.

Never a stale picture: from the moment the polygon, the levels, the scheme or the second scheme change,
the second curve is taken out of the viewport, the panel's plot is veiled and its line says
"computing…"; a comparison of inputs changed since (``Compare.token``) is dropped, not shown."""

from __future__ import annotations

import copy
from dataclasses import dataclass

import numpy as np
from qtpy.QtCore import QThreadPool
from qtpy.QtWidgets import QCheckBox, QComboBox, QHBoxLayout, QLabel, QLineEdit

from subdivstudio import schemes
from .. import plots
from ..messages import scheme_words
from ..model import FAMILIES
from ..origin import origin_index
from ..pipeline import Request, decimated, measure
from .panels import PlotPanel
from ..numbers import format_numbers
from .scheme_panel import label, parse_beta, parse_mask
from .spin import TypedSpinBox
from .workers import Runner, wait_for_pointer_rest

COMPARE_COLOR = "#12a150"
COMPUTING = "computing…"


@dataclass
class Comparison:
    name: str
    params: dict
    drawn: object  # decimated CurveResult of the second curve (viewport)
    plotted: object  # ... and for the plots
    hausdorff: float  # symmetric Hausdorff distance between the two refined polygons
    mean: float  # mean distance from the first curve's points to the second curve
    error: str = ""
    request: object = None  # the session's inputs (app.pipeline.Request) it was computed of


def compare_curves(A, closed, req: Request, name, params, budget, progress=None, cancel=None) -> Comparison:
    """The second scheme's curve on the polygon of ``req`` and its distance to the refined polygon A.
    ``cancel()`` is asked between levels (schemes' ``subdivide``) and before the distances."""
    from scipy.spatial import cKDTree

    def stop():
        wait_for_pointer_rest()  # a drag's main curve first
        return cancel is not None and cancel()

    try:
        s = schemes.make(name, **params)
        B = s.subdivide(req.points, levels=req.levels, closed=req.closed, progress=progress, cancel=stop)
    except ValueError as exc:
        return Comparison(name, params, None, None, np.nan, np.nan, str(exc), req)
    if stop():
        raise schemes.Cancelled("superseded")
    cb = measure(B, closed, origin_index(name, params, req.levels, closed, len(B)))
    drawn, plotted = decimated(cb, budget)
    dab = cKDTree(B[:, :2]).query(A[:, :2])[0]
    dba = cKDTree(A[:, :2]).query(B[:, :2])[0]
    return Comparison(name, params, drawn, plotted, float(max(dab.max(), dba.max())), float(dab.mean()), request=req)


class ComparePanel(PlotPanel):
    """κ(s) of the current scheme and of a second one, side by side, and the distance between them."""

    title = "Compare schemes"

    def __init__(self, parent=None):
        super().__init__(parent)
        self.comparison = None
        row = QHBoxLayout()
        self.enabled = QCheckBox("compare with")
        self.family = QComboBox()
        for key in FAMILIES:  # every family, the implicit and masks too
            self.family.addItem(label(key), key)
        self.family.setCurrentIndex(self.family.findData("C"))
        self.k = TypedSpinBox(minimum=0, maximum=16, value=2, prefix="k = ", what="k")
        self.n = TypedSpinBox(minimum=2, maximum=8, value=3, prefix="n = ", what="n")
        self.order = TypedSpinBox(minimum=1, maximum=8, value=3, prefix="order = ", what="order")
        self.coeffs = QLineEdit()  # β (implicit) or the mask's a_j
        self.offset = TypedSpinBox(minimum=-4096, maximum=4096, value=-2, prefix="offset ", what="the offset")
        for w in (self.enabled, self.family, self.k, self.n, self.order, self.coeffs, self.offset):
            row.addWidget(w, 1 if w is self.coeffs else 0)
        row.addStretch(1)
        self.distance = QLabel()
        self.layout().insertLayout(0, row)
        self.layout().addWidget(self.distance)
        self._controls()
        self.family.currentIndexChanged.connect(self._controls)

    def _controls(self, *_):
        name = self.family.currentData()
        keys = FAMILIES[name]
        for w, key in ((self.k, "k"), (self.n, "n"), (self.order, "order")):
            w.setVisible(key in keys)
        self.coeffs.setVisible(name in ("implicit", "mask"))
        self.offset.setVisible(name == "mask")
        if name in ("implicit", "mask"):
            default = FAMILIES[name]["beta" if name == "implicit" else "coeffs"]
            self.coeffs.setPlaceholderText(format_numbers(default))
            if not self.coeffs.text():
                self.coeffs.setText(format_numbers(default))
            self.coeffs.setToolTip(
                "β: symmetric, zero sum (Kobbelt §4)"
                if name == "implicit"
                else "the mask a_j (numbers or fractions, commas); its even and its odd "
                "coefficients are scaled to sum to 1"
            )

    def choice(self):
        """(name, params) of the second scheme; ValueError when a typed β or mask cannot be read."""
        name = self.family.currentData()
        params = copy.deepcopy(FAMILIES[name])
        for key, w in (("k", self.k), ("n", self.n), ("order", self.order)):
            if key in params:
                params[key] = w.value()
        if name == "implicit":
            params["beta"] = parse_beta(self.coeffs.text())
        elif name == "mask":
            params = {"coeffs": parse_mask(self.coeffs.text()), "offset": self.offset.value()}
        return name, params

    def settings(self) -> dict:
        """What a session keeps of the comparison: on or off, the family and its parameters."""
        try:
            name, params = self.choice()
        except ValueError:
            name, params = self.family.currentData(), copy.deepcopy(FAMILIES[self.family.currentData()])
        return {"enabled": self.enabled.isChecked(), "name": name, "params": params}

    def apply_settings(self, d: dict) -> None:
        """The comparison a session kept (as :meth:`settings` made it, validated by app.session_io)."""
        params = d.get("params", {})
        self.family.setCurrentIndex(max(0, self.family.findData(d.get("name", "C"))))
        for key, w in (("k", self.k), ("n", self.n), ("order", self.order)):
            if key in params:
                w.setValue(int(params[key]))
        if "beta" in params or "coeffs" in params:
            self.coeffs.setText(format_numbers(params.get("beta", params.get("coeffs"))))
        if "offset" in params:
            self.offset.setValue(int(params["offset"]))
        self.enabled.setChecked(bool(d.get("enabled", False)))

    def set_computing(self):
        """The inputs changed: no comparison is current until the new one arrives (said, plot veiled)."""
        self.comparison = None
        self.distance.setText(f"distance between the curves: {COMPUTING}")
        self.view.mark_outdated(COMPUTING)

    def set_comparison(self, comp):
        self.comparison = comp
        if comp is None:
            self.distance.setText("")
        elif comp.error:
            self.distance.setText(f"⚠ {scheme_words(comp.name, comp.params)}: {comp.error}")
        else:
            self.distance.setText(f"distance between the curves: Hausdorff {comp.hausdorff:.4g}, mean {comp.mean:.4g}")

    def snapshot(self):
        return self.comparison

    def build_from(self, fig, results, comp):
        a, b = fig.subplots(1, 2)
        a.link_key = b.link_key = "s"
        plots.curvature(a, None, results.plotted)
        a.set_title("this scheme", fontsize=8.5)
        if comp is None or comp.plotted is None:
            # not shared with ``a``: the message's empty ticks took away a's κ values
            plots._message(
                b, comp.error if comp is not None and comp.error else "tick “compare with” and choose a second scheme"
            )
            return
        b.sharey(a)  # one κ scale for both curves, numbered on the left only
        b.tick_params(axis="y", labelleft=False)
        plots.curvature(b, None, comp.plotted, color=COMPARE_COLOR)
        b.set_title(scheme_words(comp.name, comp.params), fontsize=8.5)
        b.set_ylabel("")


class Compare:
    """Keeps the comparison in step with the session (part of the window).  ``token`` names the inputs
    of the comparison wanted (bumped by every change of them); ``shown`` those of the one on screen."""

    def __init__(self, win, panel: ComparePanel):
        self.win, self.panel = win, panel
        self.token = 0
        self.shown = None
        self.pool = QThreadPool(win)
        self.pool.setMaxThreadCount(1)
        self.runner = Runner(win, pool=self.pool)
        panel.enabled.toggled.connect(lambda _: self._choice_changed())
        for w in (panel.family, panel.k, panel.n, panel.order, panel.offset):
            (w.currentIndexChanged if w is panel.family else w.valueChanged).connect(lambda *_: self._choice_changed())
        panel.coeffs.editingFinished.connect(self._choice_changed)
        win.session.changed.connect(self.inputs_changed)

    def inputs_changed(self, kind="all"):
        """The session changed (``kind`` as its ``changed`` signal): a change of the curve's inputs (not a
        view option) makes the comparison on screen stale at once: cancelled, taken away, said."""
        if kind == "view" or not self.panel.enabled.isChecked():
            return
        self.token += 1
        self.runner.cancel("compare")
        if self.shown is not None or self.panel.comparison is not None or "compare" in self.win.viewport.scene.meshes:
            self.shown = None
            if self.win.viewport.scene.set_extra("compare", None, True, COMPARE_COLOR):
                self.win.viewport.render()
        self.panel.set_computing()

    def _choice_changed(self):
        self.inputs_changed("all")
        self.update()

    def update(self):
        win, panel = self.win, self.panel
        res = win.results
        if not panel.enabled.isChecked() or res is None or res.curve is None or res.stale:
            self.runner.cancel("compare")
            self.shown = None
            panel.set_comparison(None)
            if win.viewport.scene.set_extra("compare", None, True, COMPARE_COLOR):
                win.viewport.render()
            if res is not None:
                panel.draw(res)
            return
        if win._job is not None or win._queued is not None:
            return  # the main curve of these inputs first: started when it is shown
        if self.shown == self.token and panel.comparison is not None:
            return  # a view-only update: the comparison on screen is of these inputs
        try:
            name, params = panel.choice()
        except ValueError as exc:
            self.runner.cancel("compare")
            family = panel.family.currentData()
            panel.set_comparison(
                Comparison(family, copy.deepcopy(FAMILIES[family]), None, None, np.nan, np.nan, str(exc))
            )
            panel.draw(res)
            return
        req, A, budget, token = Request.of(win.session), res.curve.Q, win.view_budget(), self.token
        if panel.comparison is None:
            panel.set_computing()
        self.runner.start(
            "compare",
            (token, res),
            lambda progress, cancel: compare_curves(
                A, res.curve.closed, req, name, params, budget, progress=progress, cancel=cancel
            ),
            self._done,
            self._failed,
            step_aside=True,
        )

    def _done(self, key, comp):
        """A comparison of the inputs ``key`` names: shown while they are still the session's and the
        window shows their curve.  A view-only update meanwhile (a zoom, a display option) makes new
        results of the same curve and starts no comparison; dropping the result then left the panel
        empty until the next edit."""
        token, res = key
        now = self.win.results
        if token != self.token or now is None or now.curve is not res.curve:
            return  # of inputs changed since: never shown
        self.shown = token
        self.panel.set_comparison(comp)
        self.win.viewport.scene.set_extra(
            "compare", comp.drawn.Q if comp.drawn is not None else None, now.curve.closed, COMPARE_COLOR
        )
        self.win.viewport.render()
        self.panel.draw(now)

    def _failed(self, key, msg):
        if key[0] != self.token:
            return
        if msg != "cancelled":
            self.panel.distance.setText(f"⚠ comparison failed: {msg}")
            self.win.show_error(f"comparison failed: {msg}")
