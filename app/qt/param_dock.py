"""The scheme's further parameters, under the scheme panel: a slider per named parameter of a parameter
family (``-w, 0, 1/2+w, 1, 1/2+w, 0, -w`` gets one for w), the ternary four-point scheme's tension mu,
the ternary B-spline's degree and the exponential schemes' number of uniform circle samples n.

A slider stands for exact rational values (app.family_values): its position, the value typed beside it
or a click in the atlas panel set the value, which goes to the model ``APPLY_MS`` after the last move
(debounced: the curve, basis and regularity then follow, their analyses off the GUI thread and a
superseded one dropped).  One drag of the slider is one undoable edit.  The range of each slider is
editable (from, to)."""

from __future__ import annotations

from fractions import Fraction

from qtpy.QtCore import Qt, QTimer, Signal
from qtpy.QtWidgets import QFormLayout, QGroupBox, QHBoxLayout, QLabel, QLineEdit, QSlider, QWidget

from .. import family_values as fv
from ..messages import not_applied
from .spin import TypedSpinBox

APPLY_MS = 60
INVALID_STYLE = "border: 1px solid #b00020"
#: the continuous parameters of built-in families with a slider: family -> (key, default range)
SLIDER_PARAMS = {"ternary-4point": ("mu", (Fraction(0), Fraction(1, 6)))}
#: the integer parameters with a spin box: family -> (key, label, minimum, maximum)
SPIN_PARAMS = {
    "ternary-bspline": ("degree", "degree d", 0, 12),
    "exp-bspline": ("n", "circle samples n (θ = 2π/n)", 3, 512),
    "exp-4point": ("n", "circle samples n (θ = 2π/n)", 3, 512),
}


class ParamSlider(QWidget):
    """One parameter: name, slider, the exact value (typed or shown) and the slider's range."""

    moved = Signal(str, object)  # name, Fraction (each move)
    pressed = Signal()

    def __init__(self, name: str, value, lo, hi, parent=None):
        super().__init__(parent)
        self.name = name
        self.lo, self.hi = Fraction(lo), Fraction(hi)
        row = QHBoxLayout(self)
        row.setContentsMargins(0, 0, 0, 0)
        self.slider = QSlider(Qt.Horizontal, minimum=0, maximum=fv.STEPS)
        self.slider.setObjectName(f"slider_{name}")
        self.value = QLineEdit(maximumWidth=90)
        self.value.setToolTip(f"{name}: an exact value (0.07, 1/16, -3/100); the slider's steps are exact too")
        self.from_ = QLineEdit(maximumWidth=56, toolTip="the slider's least value")
        self.to = QLineEdit(maximumWidth=56, toolTip="the slider's greatest value")
        row.addWidget(self.slider, 1)
        row.addWidget(self.value)
        row.addWidget(QLabel("in"))
        row.addWidget(self.from_)
        row.addWidget(QLabel("…"))
        row.addWidget(self.to)
        self._quiet = False
        self.show_value(value)
        self.slider.valueChanged.connect(self._slid)
        self.slider.sliderPressed.connect(self.pressed.emit)
        self.value.editingFinished.connect(self._typed)
        self.from_.editingFinished.connect(self._range)
        self.to.editingFinished.connect(self._range)

    def current(self) -> Fraction:
        return fv.slider_value(self.lo, self.hi, fv.STEPS, self.slider.value())

    def show_value(self, value):
        """Show ``value`` (widening the range to hold it) without emitting."""
        v = fv.exact(value)
        if not self.lo <= v <= self.hi:
            self.lo, self.hi = fv.default_range(v)
        self._quiet = True
        try:
            self.slider.setValue(fv.slider_index(self.lo, self.hi, fv.STEPS, v))
            self.value.setText(fv.text(v))
            self.value.setStyleSheet("")
            self.from_.setText(fv.text(self.lo))
            self.to.setText(fv.text(self.hi))
        finally:
            self._quiet = False

    def set_value(self, value):
        """Set ``value`` as if chosen (the atlas panel's click): shown, then emitted."""
        self.show_value(value)
        self.moved.emit(self.name, fv.exact(value))

    def _slid(self, _):
        if self._quiet:
            return
        v = self.current()
        self.value.setText(fv.text(v))
        self.value.setStyleSheet("")
        self.moved.emit(self.name, v)

    def _typed(self):
        try:
            v = fv.exact(self.value.text())
        except (ValueError, TypeError):
            self.value.setStyleSheet(INVALID_STYLE)
            return
        self.set_value(v)

    def _range(self):
        try:
            lo, hi = fv.parse_range(self.from_.text(), self.to.text())
        except ValueError:
            for w in (self.from_, self.to):
                w.setStyleSheet(INVALID_STYLE)
            return
        for w in (self.from_, self.to):
            w.setStyleSheet("")
        v = fv.exact(self.value.text()) if self.value.text() else self.current()
        self.lo, self.hi = lo, hi
        self._quiet = True
        try:
            self.slider.setValue(fv.slider_index(lo, hi, fv.STEPS, v))
        finally:
            self._quiet = False


class ParamBox(QGroupBox):
    """The Parameters box (see the module docstring); ``message`` as the scheme panel's (refusals)."""

    message = Signal(str)

    def __init__(self, session, parent=None):
        super().__init__("Parameters", parent)
        self.session = session
        self.form = QFormLayout(self)
        self.form.setRowWrapPolicy(QFormLayout.WrapLongRows)
        self.sliders: dict[str, ParamSlider] = {}
        self.spin = None
        self._layout_key = None
        self._want = {}  # name -> Fraction not yet applied
        self._record_next = True
        self._refused = False
        self._timer = QTimer(self, singleShot=True, interval=APPLY_MS)
        self._timer.timeout.connect(self.apply)
        self.session.changed.connect(self._changed)
        self.sync()

    # model -> widgets ---------------------------------------------------------------------------------
    def _changed(self, kind):
        if kind in ("scheme", "all"):
            self.sync()

    def slider_names(self) -> list:
        return list(self.sliders)

    def _values(self) -> dict:
        """name -> value of the session's scheme's slider parameters."""
        name, params = self.session.scheme_name, self.session.scheme_params
        if name == "family":
            return dict(params.get("values") or {})
        if name in SLIDER_PARAMS:
            key = SLIDER_PARAMS[name][0]
            return {key: params.get(key, 0)}
        return {}

    def sync(self):
        if self._timer.isActive():
            return  # a value is on its way to the model: the widgets show it already
        name, params = self.session.scheme_name, self.session.scheme_params
        values = self._values()
        key = (name, tuple(values), SPIN_PARAMS.get(name, (None,))[0])
        if key != self._layout_key:
            self._rebuild(name, values)
            self._layout_key = key
        for n, v in values.items():
            try:
                self.sliders[n].show_value(v)
            except (ValueError, TypeError):
                pass  # a float value the session holds is shown at its exact binary value; text it is not
        if self.spin is not None:
            k = SPIN_PARAMS[name][0]
            if isinstance(params.get(k), int):
                self.spin.show_value(params[k])

    def _rebuild(self, name, values):
        while self.form.rowCount():
            self.form.removeRow(0)
        self.sliders, self.spin = {}, None
        for n, v in values.items():
            try:
                lo, hi = SLIDER_PARAMS[name][1] if name in SLIDER_PARAMS else fv.default_range(v)
            except (ValueError, TypeError):
                lo, hi = fv.default_range(0)
            s = ParamSlider(n, v if lo <= fv.exact(v) <= hi else lo, lo, hi, self)
            s.moved.connect(self._moved)
            s.pressed.connect(self._pressed)
            self.sliders[n] = s
            self.form.addRow(n, s)
        if name in SPIN_PARAMS:
            k, text, lo, hi = SPIN_PARAMS[name]
            self.spin = TypedSpinBox(minimum=lo, maximum=hi, what=text)
            self.spin.valueChanged.connect(lambda v, k=k: self._spin(k, v))
            self.form.addRow(text, self.spin)
        if not self.sliders and self.spin is None:
            self.setVisible(False)  # the families of the papers: the scheme panel as it was
            return
        self.setVisible(True)

    # widgets -> model ---------------------------------------------------------------------------------
    def _pressed(self):
        self._record_next = True  # one drag, one undoable edit

    def _moved(self, name, value):
        self._want[name] = value
        self._timer.start()

    def set_value(self, name: str, value):
        """Set parameter ``name`` to ``value`` at once (the atlas panel's click)."""
        if name in self.sliders:
            self._record_next = True
            self.sliders[name].show_value(value)
            self._want[name] = fv.exact(value)
            self._timer.stop()
            self.apply()

    def apply(self):
        """Send the values waiting to the model (one edit)."""
        self._timer.stop()
        if not self._want:
            return
        want, self._want = self._want, {}
        name, params = self.session.scheme_name, self.session.scheme_params
        if name == "family":
            params["values"] = {**(params.get("values") or {}), **{n: fv.text(v) for n, v in want.items()}}
        elif name in SLIDER_PARAMS:
            k = SLIDER_PARAMS[name][0]
            if k not in want:
                return
            params[k] = fv.text(want[k])
        else:
            return
        dragging = any(s.slider.isSliderDown() for s in self.sliders.values())
        record, self._record_next = self._record_next or not dragging, not dragging
        try:
            self.session.set_scheme(name, params, record=record)
        except ValueError as exc:
            for n in want:
                if n in self.sliders:
                    self.sliders[n].value.setStyleSheet(INVALID_STYLE)
            at = ", ".join(f"{n} = {fv.text(v)}" for n, v in want.items())
            self._refused = True
            self.message.emit(not_applied(at, str(exc), "the last value that worked"))
            return
        if self._refused:  # a refusal said before is withdrawn
            self._refused = False
            self.message.emit("")

    def _spin(self, key, value):
        name = self.session.scheme_name
        if SPIN_PARAMS.get(name, (None,))[0] != key or self.session.scheme_params.get(key) == value:
            return
        params = {k: v for k, v in self.session.scheme_params.items() if k not in ("v0", "theta")}
        params[key] = value
        try:
            self.session.set_scheme(name, params)
        except ValueError as exc:
            self._refused = True
            self.message.emit(not_applied(key, str(exc), "the last value that worked"))
            self.sync()
