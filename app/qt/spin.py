"""An integer field that takes what is typed and commits it when the typing pauses.

Qt's QSpinBox refuses a keystroke that leaves the text over its maximum: typing ``20`` into *levels*
(at most 14) left ``2``, and ``64`` into k (at most 16) left ``6``; with keyboard tracking each keystroke
was a new value (``1`` of ``14`` started a one-level computation).  :class:`TypedSpinBox` lets any
integer be typed, commits it ``DEBOUNCE_MS`` after the last keystroke or at once on Enter or when the
field loses focus, clamps a value out of range to the range and says so (``clamped``); its arrows, the
wheel and ``setValue`` act at once, as a QSpinBox's."""

from __future__ import annotations

import re

from qtpy.QtCore import Qt, QTimer, Signal
from qtpy.QtGui import QValidator
from qtpy.QtWidgets import QSpinBox

DEBOUNCE_MS = 400
_INTEGER = re.compile(r"^\s*[-+]?\d{1,9}\s*$")


class TypedSpinBox(QSpinBox):
    """A QSpinBox whose typed entry is committed after a pause (or on Enter), clamped with a message."""

    clamped = Signal(str)

    def __init__(self, *args, what: str = "the value", **kwargs):
        super().__init__(*args, **kwargs)
        self.what = what
        self.setKeyboardTracking(False)
        self._typed = QTimer(self, singleShot=True, interval=DEBOUNCE_MS)
        self._typed.timeout.connect(self.commit)
        self.lineEdit().textEdited.connect(lambda _: self._typed.start())

    def range_words(self) -> str:
        """The range, as the field's label says it (e.g. "0–14")."""
        return f"{self.minimum()}–{self.maximum()}"

    def validate(self, text, pos):
        """Any integer (with the prefix and suffix) is at least Intermediate: it can be typed whole and
        is clamped when committed, instead of the keystroke being dropped."""
        state, text, pos = super().validate(text, pos)
        if state == QValidator.Invalid and _INTEGER.match(self._bare(text)):
            state = QValidator.Intermediate
        return state, text, pos

    def _bare(self, text: str) -> str:
        p, s = self.prefix(), self.suffix()
        if p and text.startswith(p):
            text = text[len(p) :]
        if s and text.endswith(s):
            text = text[: len(text) - len(s)]
        return text

    def show_value(self, value: int):
        """The model's value, unless an entry is being typed (it is committed when the typing pauses): a
        window update between two keystrokes set the field back to the old value and lost the first."""
        if not self._typed.isActive():
            self.setValue(value)

    def commit(self):
        """Take the typed integer now: in range it becomes the value (``valueChanged`` if it differs);
        out of range it is clamped and ``clamped`` says so; anything else is left to Qt (which restores
        the last value)."""
        self._typed.stop()
        text = self._bare(self.lineEdit().text())
        if not _INTEGER.match(text):
            return
        typed = int(text)
        value = min(max(typed, self.minimum()), self.maximum())
        if value != typed:
            bound = "at most" if typed > value else "at least"
            self.clamped.emit(f"{self.what}: {bound} {value}; {typed} was taken as {value}")
        if value != self.value():
            self.setValue(value)
        else:
            self.lineEdit().setText(self.textFromValue(value).join((self.prefix(), self.suffix())))

    def keyPressEvent(self, event):
        if event.key() in (Qt.Key_Return, Qt.Key_Enter):
            self.commit()
        super().keyPressEvent(event)

    def focusOutEvent(self, event):
        if self._typed.isActive():
            self.commit()
        super().focusOutEvent(event)
