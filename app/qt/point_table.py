"""A dockable table of the control points: type a coordinate, or paste rows (x, y[, z] separated by
tabs, commas or spaces, e.g. from a spreadsheet), add and delete rows.  A lazy Qt model over the
session's points (the view asks only for the cells it shows).  Every edit goes through the session (one
undo step)."""

from __future__ import annotations

import numpy as np
from qtpy.QtCore import QAbstractTableModel, QModelIndex, Qt, Signal
from qtpy.QtGui import QKeySequence
from qtpy.QtWidgets import QAbstractItemView, QAction, QApplication, QHeaderView, QTableView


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


class PointModel(QAbstractTableModel):
    """The control points as a lazy Qt model: the view asks for the cells it shows (a million points are
    not two million items made on the GUI thread); an edit goes to the session (one undo step)."""

    message = Signal(str)

    def __init__(self, session, parent=None):
        super().__init__(parent)
        self.session = session
        self.P = session.points

    def rowCount(self, parent=QModelIndex()):
        return 0 if parent.isValid() else len(self.P)

    def columnCount(self, parent=QModelIndex()):
        return 0 if parent.isValid() else (self.P.shape[1] if self.P.ndim == 2 else 2)

    def data(self, index, role=Qt.DisplayRole):
        if role in (Qt.DisplayRole, Qt.EditRole) and index.isValid():
            return f"{self.P[index.row(), index.column()]:.10g}"
        return None

    def headerData(self, section, orientation, role=Qt.DisplayRole):
        if role != Qt.DisplayRole:
            return None
        return "xyz"[section] if orientation == Qt.Horizontal else str(section)  # indices as elsewhere

    def flags(self, index):
        return Qt.ItemIsSelectable | Qt.ItemIsEnabled | Qt.ItemIsEditable

    def setData(self, index, value, role=Qt.EditRole):
        if role != Qt.EditRole or not index.isValid():
            return False
        i, j = index.row(), index.column()
        try:
            row = self.session.points[i].copy()
            row[j] = float(value)
            self.session.set_point(i, row)
        except ValueError as exc:
            text = str(exc)
            if "could not convert" in text:
                text = f"{value!r} is not a number"
            # the model names the point itself ("point 3: coordinates must be finite ..."): said once
            self.message.emit(text if text.startswith(f"point {i}:") else f"point {i}: {text}")
            return False
        return True

    def sync(self):
        """The session's points: a new row count or dimension resets the model, else the cells change."""
        P = self.session.points
        if P.shape != self.P.shape:
            self.beginResetModel()
            self.P = P
            self.endResetModel()
        elif not np.array_equal(P, self.P):
            self.P = P
            if len(P):
                self.dataChanged.emit(self.index(0, 0), self.index(len(P) - 1, P.shape[1] - 1))


class _Cell:
    """``table.item(i, j)`` as a QTableWidget had it (text, setText), for scripts and tests."""

    def __init__(self, table, i, j):
        self.table, self.i, self.j = table, i, j

    def text(self) -> str:
        return self.table.model().data(self.table.model().index(self.i, self.j)) or ""

    def setText(self, text: str):
        self.table.model().setData(self.table.model().index(self.i, self.j), text)


class _Header:
    """``table.horizontalHeaderItem(j)`` as a QTableWidget had it (its text)."""

    def __init__(self, text):
        self._text = text or ""

    def text(self) -> str:
        return self._text


class PointTable(QTableView):
    """The control-point table: type a coordinate, paste rows, Insert adds a point after the current row
    (midway to the next, or past an open polygon's end), Delete removes the selected rows; the row of
    the point selected in the viewport is selected here, and a row chosen here is the viewport's."""

    message = Signal(str)
    selected = Signal(int)  # a row chosen here (the viewport's arrow keys then move that point)
    title = "Control points"

    def __init__(self, session, parent=None):
        super().__init__(parent)
        self.session = session
        self._model = PointModel(session, self)
        self._model.message.connect(self.message.emit)
        self.setModel(self._model)
        self.horizontalHeader().setSectionResizeMode(QHeaderView.Stretch)
        self.verticalHeader().setDefaultSectionSize(self.fontMetrics().height() + 6)
        self.setSelectionBehavior(QAbstractItemView.SelectRows)
        self.setToolTip(
            "type a coordinate, or paste rows of x, y (Ctrl+V) at the selected row; Insert adds "
            "a point, Delete removes the selected ones"
        )
        self.setContextMenuPolicy(Qt.ActionsContextMenu)
        for text, slot in (
            ("Add a point after this one (Insert)", lambda: self.add_row()),
            ("Delete the selected points (Delete)", lambda: self.delete_rows()),
        ):
            act = QAction(text, self)
            act.triggered.connect(slot)
            self.addAction(act)
        self.selectionModel().currentRowChanged.connect(lambda cur, _: cur.isValid() and self.selected.emit(cur.row()))

    # QTableWidget's names, kept for scripts and tests ---------------------------------------------------
    def rowCount(self) -> int:
        return self._model.rowCount()

    def columnCount(self) -> int:
        return self._model.columnCount()

    def item(self, i, j) -> _Cell:
        return _Cell(self, i, j)

    def horizontalHeaderItem(self, j) -> _Header:
        return _Header(self._model.headerData(j, Qt.Horizontal))

    def setCurrentCell(self, i, j):
        self.setCurrentIndex(self._model.index(i, j))

    def currentRow(self) -> int:
        return self.currentIndex().row()

    def sync(self):
        self._model.sync()

    def show_selected(self, i):
        """Select the row of point ``i`` (chosen in the viewport) and bring it into view."""
        if i is None or not 0 <= i < self.rowCount() or self.currentRow() == i:
            return
        blocked = self.selectionModel().blockSignals(True)
        try:
            self.selectRow(i)
            self.setCurrentIndex(self._model.index(i, 0))
        finally:
            self.selectionModel().blockSignals(blocked)
        self.scrollTo(self._model.index(i, 0))

    def add_row(self, after=None):
        """A new point after row ``after`` (the current row; the last when none): midway to the next point,
        or, past the end of an open polygon, one edge further along its last edge."""
        P = self.session.points
        i = (self.currentRow() if self.currentRow() >= 0 else len(P) - 1) if after is None else after
        if len(P) == 0:
            xy = np.zeros(2)
        elif i >= len(P) - 1 and not self.session.closed:
            xy = 2 * P[-1, :2] - P[-2, :2] if len(P) > 1 else P[-1, :2] + 1.0
        else:
            xy = 0.5 * (P[i, :2] + P[(i + 1) % len(P), :2])
        try:
            if i >= len(P) - 1 and not self.session.closed:
                self.session.add_point(xy)
            else:
                self.session.insert_point(i, xy)
        except ValueError as exc:
            self.message.emit(str(exc))
            return
        self.sync()
        self.show_selected(i + 1)
        self.selected.emit(i + 1)

    def delete_rows(self, rows=None):
        """Delete the selected rows (or ``rows``) in one undo step; a polygon keeps at least two points."""
        rows = sorted({ix.row() for ix in self.selectionModel().selectedRows()} if rows is None else set(rows))
        P = self.session.points
        if not rows:
            return
        if len(P) - len(rows) < 2:
            self.message.emit("a polygon needs at least two points")
            return
        try:
            self.session.set_points(np.delete(P, rows, axis=0))
        except ValueError as exc:
            self.message.emit(str(exc))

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
        Q = np.vstack([P[:start], rows, P[start + len(rows) :]])
        try:
            self.session.set_points(Q)
        except ValueError as exc:
            self.message.emit(str(exc))

    def keyPressEvent(self, event):
        if event.matches(QKeySequence.Paste):
            self.paste()
            return
        if event.key() == Qt.Key_Insert:
            self.add_row()
            return
        if event.key() == Qt.Key_Delete and self.state() != QAbstractItemView.EditingState:
            self.delete_rows()
            return
        super().keyPressEvent(event)
