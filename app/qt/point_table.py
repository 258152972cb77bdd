"""A dockable table of the control points: type a coordinate, or paste rows (x, y[, z] separated by
tabs, commas or spaces, e.g. from a spreadsheet).  Every edit goes through the model (one undo step)."""
from __future__ import annotations

import numpy as np
from qtpy.QtCore import Signal
from qtpy.QtGui import QKeySequence
from qtpy.QtWidgets import QApplication, QHeaderView, QTableWidget, QTableWidgetItem


def parse_rows(text: str, dims: int) -> np.ndarray:
    """Rows of numbers from pasted text (numbers only, never evaluated); ValueError names the line."""
    rows = []
    for n, line in enumerate(text.strip().splitlines(), 1):
        parts = [p for p in line.replace("\t", " ").replace(",", " ").replace(";", " ").split() if p]
        if not parts:
            continue
        try:
            vals = [float(p) for p in parts]
        except ValueError:
            raise ValueError(f"pasted line {n} ({line.strip()!r}) is not a row of numbers") from None
        if len(vals) < 2 or not np.all(np.isfinite(vals)):
            raise ValueError(f"pasted line {n}: expected x, y{', z' if dims == 3 else ''} as finite numbers")
        rows.append((vals + [0.0] * dims)[:dims])
    if not rows:
        raise ValueError("nothing to paste: expected rows of x, y")
    return np.array(rows, dtype=float)


class PointTable(QTableWidget):
    message = Signal(str)
    title = "Control points"

    def __init__(self, session, parent=None):
        super().__init__(parent)
        self.session = session
        self._sync = False
        self.itemChanged.connect(self._edited)
        self.horizontalHeader().setSectionResizeMode(QHeaderView.Stretch)
        self.setToolTip("type a coordinate, or paste rows of x, y (Ctrl+V) at the selected row")
        self.sync()

    def sync(self):
        P = self.session.points
        self._sync = True
        try:
            self.setColumnCount(P.shape[1])
            self.setHorizontalHeaderLabels(["x", "y", "z"][:P.shape[1]])
            if self.rowCount() != len(P):
                self.setRowCount(len(P))
                self.setVerticalHeaderLabels([str(i) for i in range(len(P))])   # indices as elsewhere
            for i, row in enumerate(P):
                for j, v in enumerate(row):
                    item = self.item(i, j)
                    text = f"{v:.10g}"
                    if item is None:
                        self.setItem(i, j, QTableWidgetItem(text))
                    elif item.text() != text:
                        item.setText(text)
        finally:
            self._sync = False

    def _edited(self, item):
        if self._sync:
            return
        i, j = item.row(), item.column()
        try:
            v = float(item.text())
            P = self.session.points
            row = P[i].copy()
            row[j] = v
            self.session.set_point(i, row)
        except ValueError as exc:
            text = str(exc)
            if "could not convert" in text:
                text = f"{item.text()!r} is not a number"
            # the model names the point itself ("point 3: coordinates must be finite ..."): said once
            self.message.emit(text if text.startswith(f"point {i}:") else f"point {i}: {text}")
            self.sync()

    def paste(self, text: str | None = None):
        """Replace the points from the selected row on by the pasted rows (adding rows past the end)."""
        text = QApplication.clipboard().text() if text is None else text
        P = self.session.points
        try:
            rows = parse_rows(text, P.shape[1])
        except ValueError as exc:
            self.message.emit(str(exc))
            return
        start = max(self.currentRow(), 0) if len(P) else 0
        Q = np.vstack([P[:start], rows, P[start + len(rows):]])
        try:
            self.session.set_points(Q)
        except ValueError as exc:
            self.message.emit(str(exc))

    def keyPressEvent(self, event):
        if event.matches(QKeySequence.Paste):
            self.paste()
            return
        super().keyPressEvent(event)
