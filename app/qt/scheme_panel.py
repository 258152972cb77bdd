"""The scheme panel: family, k, n, order, window, beta, a custom mask, levels, open/closed, example
polygons, and the view options.  Widgets reflect the model; edits go to the model (which validates them);
an edit the model refuses is said in full in the window's banner, in a user's words (app.messages)."""

from __future__ import annotations

import copy

import numpy as np

from qtpy.QtCore import Signal
from qtpy.QtWidgets import (
    QCheckBox,
    QComboBox,
    QDoubleSpinBox,
    QFormLayout,
    QGroupBox,
    QHBoxLayout,
    QLabel,
    QLineEdit,
    QPushButton,
    QVBoxLayout,
    QWidget,
)

from .. import colouring
from ..messages import not_applied
from ..model import COMB_SCALE_RANGE, FAMILIES
from ..numbers import brief_numbers, format_numbers, parse_numbers
from ..session_io import examples
from .param_dock import ParamBox
from .spin import TypedSpinBox
from subdivstudio.schemes.mary import MAX_ARITY
from ..family_values import family_choice

LABELS = {
    "L": "L — Lane–Riesenfeld (B-splines)",
    "C": "C — four-point smoothing S_C",
    "DD": "DD — Dubuc–Deslauriers 2n-point",
    "kappa": "κ — circle-preserving S_κ",
    "variational": "Variational (Kobbelt E_k)",
    "implicit": "Implicit (Kobbelt β)",
    "mask": "Custom mask (a_j, offset)",
    "family": "Mask with parameters (e.g. w)",
    "ternary-bspline": "Ternary B-spline (arity 3)",
    "ternary-4point": "Ternary 4-point (tension μ)",
    "exp-bspline": "Exp. B-spline, non-stationary",
    "exp-4point": "Exp. 4-point, non-stationary",
}
#: families whose mask is typed into the mask field (numbers, or expressions of named parameters)
MASK_FAMILIES = ("mask", "family")
INVALID_STYLE = "border: 1px solid #b00020"
MASK_EXAMPLE = "1/8, 1/2, 3/4, 1/2, 1/8"


def label(family: str) -> str:
    """The family's name in the window (its key when it has no label: never a KeyError)."""
    return LABELS.get(family, family)


def parse_beta(text: str) -> list[float]:
    """β's numbers (app.numbers: read, never evaluated)."""
    return parse_numbers(text, "β", "1, 0, -9, 16, -9, 0, 1")


def parse_mask(text: str) -> list[float]:
    """A mask's coefficients, e.g. '1/8, 1/2, 3/4, 1/2, 1/8' or '-1/16, 0, 9/16, 1, 9/16, 0, -1/16'."""
    return parse_numbers(text, "the mask", MASK_EXAMPLE)


class SchemePanel(QWidget):
    message = Signal(str)
    note = Signal(str)  # a passing word for the status bar (a typed value clamped to its range)
    example_loaded = Signal()

    def __init__(self, session, parent=None):
        super().__init__(parent)
        self.session = session
        self._sync = False
        outer = QVBoxLayout(self)

        box = QGroupBox("Scheme")
        form = QFormLayout(box)
        form.setRowWrapPolicy(QFormLayout.WrapLongRows)  # a narrow dock puts a field under its label
        self.family = QComboBox()
        for key in FAMILIES:
            self.family.addItem(label(key), key)
        self.k = TypedSpinBox(minimum=0, maximum=16, what="k")
        self.n = TypedSpinBox(minimum=1, maximum=8, what="n")
        self.order = TypedSpinBox(minimum=1, maximum=8, what="order")
        self.local = QCheckBox("local (window r)")
        self.window = TypedSpinBox(minimum=0, maximum=4, what="the window")
        wrow = QHBoxLayout()
        wrow.addWidget(self.local)
        wrow.addWidget(self.window)
        self.beta = QLineEdit()
        self.beta.setPlaceholderText("1, 0, -9, 16, -9, 0, 1")
        self.mask = QLineEdit()
        self.mask.setPlaceholderText(MASK_EXAMPLE)
        self.offset = TypedSpinBox(minimum=-4096, maximum=4096, prefix="offset ", what="the offset")
        self.arity = TypedSpinBox(minimum=2, maximum=MAX_ARITY, prefix="arity ", what="the arity")
        crow = QHBoxLayout()  # one row: β, or (custom mask) its coefficients, offset and arity
        crow.setContentsMargins(0, 0, 0, 0)
        for w in (self.beta, self.mask, self.offset, self.arity):
            crow.addWidget(w, 1 if isinstance(w, QLineEdit) else 0)
        self.coeffs_label = QLabel("β")
        self.levels = TypedSpinBox(minimum=0, maximum=14, what="levels")  # > 1M points: off the GUI thread
        self.closed = QCheckBox("closed polygon")
        form.addRow("family", self.family)
        form.addRow(f"k (stages, {self.k.range_words()})", self.k)
        form.addRow(f"n (2n points, {self.n.range_words()})", self.n)
        form.addRow(f"order (E_k, {self.order.range_words()})", self.order)
        form.addRow("window", wrow)
        form.addRow(self.coeffs_label, crow)
        form.addRow(f"levels ({self.levels.range_words()})", self.levels)
        form.addRow("", self.closed)
        outer.addWidget(box)
        self.params_box = ParamBox(session, self)  # a slider per named parameter (app.qt.param_dock)
        self.params_box.message.connect(self.message.emit)
        outer.addWidget(self.params_box)

        ex = QGroupBox("Example polygons")
        er = QHBoxLayout(ex)
        self.example = QComboBox()
        self._examples = examples()
        for name in self._examples:
            self.example.addItem(name)
        self.load_example = QPushButton("Load")
        er.addWidget(self.example, 1)
        er.addWidget(self.load_example)
        outer.addWidget(ex)

        vb = QGroupBox("View")
        vf = QFormLayout(vb)
        self.show_polygon = QCheckBox("control polygon")
        self.show_comb = QCheckBox("curvature comb")
        self.comb_scale = QDoubleSpinBox(
            minimum=COMB_SCALE_RANGE[0], maximum=COMB_SCALE_RANGE[1], singleStep=0.05, decimals=2
        )
        self.overlay = QCheckBox("overlay k = 0, 2, 4, 8")
        self.scalar_bar = QCheckBox("scalar bar")
        self.show_grid = QCheckBox("grid and axes")
        self.snap = QCheckBox("snap to grid")
        self.snap.setToolTip("placed and dragged points land on the grid; the arrow keys move by one grid step")
        self.colour_by = QComboBox()
        for key, name in colouring.QUANTITIES.items():
            self.colour_by.addItem(name, key)
        self.colour_range = QComboBox()
        for key, name in colouring.RANGES.items():
            self.colour_range.addItem(name, key)
        for w in (self.show_polygon, self.show_comb):
            vf.addRow(w)
        vf.addRow("comb scale", self.comb_scale)
        vf.addRow(self.overlay)
        vf.addRow(self.scalar_bar)
        grid_row = QHBoxLayout()
        grid_row.addWidget(self.show_grid)
        grid_row.addWidget(self.snap)
        vf.addRow(grid_row)
        vf.addRow("colour by", self.colour_by)
        vf.addRow("colour range", self.colour_range)
        outer.addWidget(vb)
        outer.addStretch(1)

        tips = {
            self.family: "T F = S^k Z(F, S F) with S_L, S_C, Dubuc–Deslauriers or S_κ; or Kobbelt's schemes",
            self.k: "smoothing stages per step (generalized LR paper, eq. 4)",
            self.n: "Dubuc–Deslauriers 2n-point smoothing rule (n = 2 is S_C)",
            self.order: "Kobbelt: minimize the sum of squared order-th differences (eq. 7)",
            self.window: "Kobbelt §7: minimize over a window of 2r+2 old points (a stationary scheme)",
            self.beta: "Kobbelt §4: symmetric β with zero sum, e.g. 1, 0, -9, 16, -9, 0, 1 (four-point)",
            self.mask: "a linear binary scheme by its mask a_j (numbers or fractions such as 1/8, separated by "
            "commas); closed polygons only. Its even and its odd coefficients are scaled to sum to 1",
            self.offset: "the power of z of the first coefficient: the cubic B-spline is 1/8, 1/2, 3/4, 1/2, 1/8 "
            "at offset -2",
            self.arity: "m: one step splits every edge into m (the m phases of the mask each sum to 1); the "
            "ternary cubic B-spline is 1, 3, 6, 7, 6, 3, 1 at offset -3, arity 3",
            self.levels: "subdivision steps; the curve has n·2^levels points when closed",
            self.closed: "open polygons interpolate their end points (docs/boundary-rules.md)",
            self.comb_scale: "length of the comb teeth relative to an automatic scale",
            self.overlay: "limit curves for k = 0, 2, 4, 8 in the paper's colours (black, red, blue, brown)",
            self.colour_by: "what the curve's colour shows: κ and κ′ (signed: a map centred on zero), |κ|, or "
            "the length of the edge leaving each point",
            self.colour_range: "the whole range, or the 1st to 99th percentile (one spike no longer sets the "
            "colours; the bar marks the clipped ends ≤ and ≥)",
        }
        for w, tip in tips.items():
            w.setToolTip(tip)
        for w in (self.k, self.n, self.order, self.window, self.offset, self.arity, self.levels):
            w.setToolTip(
                f"{w.toolTip()} ({w.range_words()}; typed values are taken when the typing pauses or on Enter)"
            )
            w.clamped.connect(self.note.emit)
        self.family.currentIndexChanged.connect(self._family)
        self.k.valueChanged.connect(lambda v: self._param("k", v))
        self.n.valueChanged.connect(lambda v: self._param("n", v))
        self.order.valueChanged.connect(lambda v: self._param("order", v))
        self.local.toggled.connect(self._window)
        self.window.valueChanged.connect(self._window)
        self.beta.editingFinished.connect(self._beta)
        self.mask.editingFinished.connect(self._mask)
        self.offset.valueChanged.connect(lambda _: self._mask())
        self.arity.valueChanged.connect(lambda _: self._mask())
        self.levels.valueChanged.connect(lambda v: self._call(self.session.set_levels, v, what="levels"))
        self.closed.toggled.connect(lambda v: self._call(self.session.set_closed, v, what="open/closed"))
        self.load_example.clicked.connect(self._load_example)
        self.show_polygon.toggled.connect(lambda v: self._view(show_polygon=v))
        self.show_comb.toggled.connect(lambda v: self._view(show_comb=v))
        self.comb_scale.valueChanged.connect(lambda v: self._view(comb_scale=float(v)))
        self.overlay.toggled.connect(lambda v: self._view(overlay_k=v))
        self.scalar_bar.toggled.connect(lambda v: self._view(show_scalar_bar=v))
        self.show_grid.toggled.connect(lambda v: self._view(show_grid=v))
        self.snap.toggled.connect(lambda v: self._view(snap_to_grid=v, **({"show_grid": True} if v else {})))
        self.colour_by.currentIndexChanged.connect(lambda _: self._view(colour_by=self.colour_by.currentData()))
        self.colour_range.currentIndexChanged.connect(
            lambda _: self._view(colour_range=self.colour_range.currentData())
        )
        self.sync()

    # model -> widgets ---------------------------------------------------------------------------------
    def sync(self):
        self._sync = True
        try:
            s = self.session
            name, params = s.scheme_name, s.scheme_params
            self.family.setCurrentIndex(self.family.findData(name))
            self.k.show_value(params.get("k", 0))
            self.n.show_value(params.get("n", 3))
            self.order.show_value(params.get("order", 3))
            self.local.setChecked(params.get("window") is not None)
            self.window.show_value(params.get("window") or 1)
            self.beta.setText(format_numbers(params.get("beta", [])))
            coeffs = params.get("coeffs", [])
            self.mask.setText(coeffs if isinstance(coeffs, str) else format_numbers(coeffs))
            self.offset.show_value(int(params.get("offset", 0)))
            self.arity.show_value(int(params.get("arity", 2)))
            for w in (self.beta, self.mask):
                w.setStyleSheet("")
            is_mask = name in MASK_FAMILIES
            self.beta.setVisible(not is_mask)
            for w in (self.mask, self.offset, self.arity):
                w.setVisible(is_mask)
            for w in (self.beta, self.mask):
                w.setCursorPosition(0)  # the start of a long list in view
            self.coeffs_label.setText("mask a_j" if is_mask else "β")
            family = FAMILIES.get(name, {})
            for w, key in (
                (self.k, "k"),
                (self.n, "n"),
                (self.order, "order"),
                (self.beta, "beta"),
                (self.mask, "coeffs"),
                (self.offset, "offset"),
            ):
                w.setEnabled(key in family and (key != "n" or name == "DD"))  # exp-*'s n: the Parameters dock
            self.arity.setEnabled(is_mask)
            self.local.setEnabled(name == "variational")
            self.window.setEnabled(name == "variational" and params.get("window") is not None)
            self.levels.show_value(s.levels)
            self.closed.setChecked(s.closed)
            self._sync_view(family)
        finally:
            self._sync = False

    def sync_view(self):
        """The view options from the model only (a view change made elsewhere, e.g. by a script): a β or
        mask typed but refused stays as typed."""
        was, self._sync = self._sync, True
        try:
            self._sync_view(FAMILIES.get(self.session.scheme_name, {}))
        finally:
            self._sync = was

    def _sync_view(self, family):
        v = self.session.view
        self.show_polygon.setChecked(v["show_polygon"])
        self.show_comb.setChecked(v["show_comb"])
        self.comb_scale.setValue(v["comb_scale"])
        self.overlay.setChecked(v["overlay_k"])
        self.overlay.setEnabled("k" in family)
        self.scalar_bar.setChecked(v["show_scalar_bar"])
        self.show_grid.setChecked(v.get("show_grid", False))
        self.snap.setChecked(v.get("snap_to_grid", False))
        self.colour_by.setCurrentIndex(max(0, self.colour_by.findData(v.get("colour_by", "kappa"))))
        self.colour_range.setCurrentIndex(max(0, self.colour_range.findData(v.get("colour_range", "full"))))

    # widgets -> model ---------------------------------------------------------------------------------
    def _call(self, fn, *args, what="the change", kept="", **kw) -> bool:
        if self._sync:
            return False
        try:
            fn(*args, **kw)
        except ValueError as exc:
            self.message.emit(not_applied(what, str(exc), kept))
            self.sync()
            return False
        return True

    def _refuse(self, field, what, exc, kept):
        """An entry that cannot be used: said in full (banner), the field marked and left as typed."""
        field.setStyleSheet(INVALID_STYLE)
        self.message.emit(not_applied(what, str(exc), kept))

    def _family(self, _):
        key = self.family.currentData()
        if key != self.session.scheme_name:
            params = copy.deepcopy(FAMILIES[key])
            if "k" in params and "k" in self.session.scheme_params:
                params["k"] = self.session.scheme_params["k"]
            self._call(self.session.set_scheme, key, params, what=f"the family {label(key)}")

    def _param(self, key, value):
        if key == "n" and self.session.scheme_name != "DD":
            return
        if key in FAMILIES.get(self.session.scheme_name, {}):
            self._call(self.session.set_param, key, value, what=key)

    def _window(self, *_):
        if self.session.scheme_name == "variational":
            self._call(
                self.session.set_param,
                "window",
                self.window.value() if self.local.isChecked() else None,
                what="the window",
            )

    def _beta(self):
        if self._sync or self.session.scheme_name != "implicit":
            return
        kept = "β = " + brief_numbers(self.session.scheme_params["beta"])
        try:
            beta = parse_beta(self.beta.text())
            self.session.set_param("beta", beta)
        except ValueError as exc:
            self._refuse(self.beta, "β", exc, kept)
            return
        self._accepted(self.beta)

    def _accepted(self, field):
        """A field's entry was taken (perhaps unchanged): unmark it and withdraw its refusal."""
        if field.styleSheet():
            field.setStyleSheet("")
            self.message.emit("")

    def _mask(self):
        """The mask field, offset and arity: numbers make a custom mask; expressions of named parameters
        (``-w, 0, 1/2+w, 1, 1/2+w, 0, -w``) a parameter family, whose values the Parameters dock sets."""
        if self._sync or self.session.scheme_name not in MASK_FAMILIES:
            return
        old = self.session.scheme_params
        shown = old["coeffs"] if isinstance(old["coeffs"], str) else brief_numbers(old["coeffs"])
        kept = f"the mask {shown} at offset {old['offset']}"
        text, offset, arity = self.mask.text(), self.offset.value(), self.arity.value()
        try:
            try:
                coeffs = parse_mask(text)
            except ValueError as exc:
                coeffs = None
                fam = family_choice(text, offset, arity, old.get("values") or {}, exc)
            if coeffs is not None:
                params = {"coeffs": coeffs, "offset": offset} | ({"arity": arity} if arity != 2 else {})
                self.session.set_scheme("mask", params)
            else:
                self.session.set_scheme("family", fam)
        except ValueError as exc:
            self._refuse(self.mask, "The mask", exc, kept)
            return
        self._accepted(self.mask)
        if coeffs is not None:
            self._say_normalised(coeffs)

    def _say_normalised(self, coeffs):
        """A mask whose even or odd coefficients do not sum to 1 is scaled by the engine
        (schemes.from_mask): said, with the mask it became (1, 4, 6, 4, 1 is the cubic B-spline's ×8)."""
        try:
            used = self.session.scheme().params["coeffs"]
        except (ValueError, KeyError):
            return
        if not np.allclose(used, coeffs, rtol=1e-12, atol=0):
            self.note.emit(
                f"the mask {brief_numbers(coeffs)} was normalised: its even and its odd coefficients "
                f"are each scaled to sum to 1, giving {brief_numbers(used)}"
            )

    def _view(self, **kw):
        self._call(self.session.set_view, what="the view option", **kw)

    def _load_example(self):
        P, closed = self._examples[self.example.currentText()]
        if self._sync:
            return
        self.example_loaded.emit()  # the window fits the new curve into the view
        self._call(self.session.set_polygon, P, closed, what="the example polygon")
