"""The row under the 3-D viewport that places the Frenet frame: a check box (frame on or off), a slider
over the curve's arc length (the session's ``frenet_at``, a fraction 0 .. 1 of the length, s measured from
the curve's origin as in the panels) and the s it stands for."""

from __future__ import annotations

from qtpy.QtCore import Qt
from qtpy.QtWidgets import QCheckBox, QHBoxLayout, QLabel, QSizePolicy, QSlider, QWidget

STEPS = 1000  # slider positions over the curve's length


class FrenetControl(QWidget):
    def __init__(self, session, parent=None):
        super().__init__(parent)
        self.session = session
        row = QHBoxLayout(self)
        row.setContentsMargins(6, 2, 6, 2)
        self.check = QCheckBox("Frenet frame at")
        self.check.setToolTip("draw the tangent T (red), principal normal N (green) and binormal B (blue) here")
        self.slider = QSlider(Qt.Horizontal)
        self.slider.setRange(0, STEPS)
        self.slider.setValue(STEPS // 2)
        self.slider.setToolTip("where on the curve: its arc length s from the curve's origin")
        self.slider.setSizePolicy(QSizePolicy.Expanding, QSizePolicy.Fixed)
        self.slider.setMinimumWidth(60)
        self.label = QLabel()
        self.label.setMinimumWidth(self.label.fontMetrics().horizontalAdvance("s = 0.0000 of 00.000"))
        row.addWidget(self.check)
        row.addWidget(self.slider, 1)
        row.addWidget(self.label)
        self.check.toggled.connect(self._toggled)
        self.slider.valueChanged.connect(self._moved)
        self.setSizePolicy(QSizePolicy.Ignored, QSizePolicy.Fixed)

    def fraction(self) -> float:
        return self.slider.value() / STEPS

    def _toggled(self, on):
        self._set(self.fraction() if on else None)

    def _moved(self, _value):
        if self.check.isChecked():
            self._set(self.fraction())

    def _set(self, value):
        try:
            self.session.set_view(frenet_at=value)
        except (TypeError, ValueError):  # the slider gives fractions in [0, 1]: not reached
            pass

    def sync(self, view, curve=None, index=None):
        """Follow the session's ``frenet_at`` and say the arc length of the frame's point (``index`` of
        the full ``curve``) and the curve's length."""
        f = view.get("frenet_at")
        for w in (self.check, self.slider):
            w.blockSignals(True)
        self.check.setChecked(f is not None)
        if f is not None:
            self.slider.setValue(round(f * STEPS))
        for w in (self.check, self.slider):
            w.blockSignals(False)
        if curve is None or not len(curve.edges):
            self.label.setText("")
            return
        from ..frenet_arrows import total_length

        length = total_length(curve)
        s = float(curve.arc[index]) if index is not None else self.fraction() * length
        self.label.setText(f"s = {s:.4g} of {length:.4g}")
