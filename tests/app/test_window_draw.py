"""Draw from nothing (issue 27): File → New empty canvas, clicks place points, an open polygon extends
at either end, the pointer's and the dragged point's coordinates in the status bar, arrow keys nudge the
selected point; the drawing saved and reopened."""

import numpy as np
from qtpy.QtCore import QEvent, Qt
from qtpy.QtWidgets import QApplication

from subdivstudio.app.qt.main_window import MainWindow
from tests.app.window_helpers import dispose, mouse, settle, win  # noqa: F401


def _click(win, xy_display, mods=Qt.NoModifier):
    w = win.viewport.plotter.interactor
    mouse(w, QEvent.MouseButtonPress, xy_display, mods=mods)
    mouse(w, QEvent.MouseButtonRelease, xy_display, Qt.LeftButton, Qt.NoButton, mods=mods)
    QApplication.processEvents()


def test_an_empty_canvas_drawn_saved_and_reopened(win, qtbot, tmp_path):
    assert win.new_canvas()
    settle(qtbot, win)
    assert len(win.session.points) == 0 and not win.session.closed and win.viewport.drawing
    assert "a click places a point" in win.status.text()
    vp = win.viewport
    clicks = [(200, 300), (300, 200), (400, 250), (500, 320)]
    for c in clicks:
        _click(win, c)
    settle(qtbot, win)
    want = np.array([vp.display_to_world(*c) for c in clicks])
    np.testing.assert_allclose(win.session.points, want, rtol=0, atol=1e-12)
    assert win.results.curve is not None and not win.results.stale  # 4 points: a κ curve
    _click(win, (150, 330))  # nearer the first point: the polygon grows at that end
    settle(qtbot, win)
    P = win.session.points
    assert len(P) == 5 and np.allclose(P[0], vp.display_to_world(150, 330)) and np.allclose(P[1:], want)
    assert vp.selected == 0
    win.session.undo()  # one undo step per placed point
    settle(qtbot, win)
    np.testing.assert_allclose(win.session.points, want, atol=1e-12)
    _click(win, (560, 360))  # nearer the last: at the end
    settle(qtbot, win)
    assert len(win.session.points) == 5 and vp.selected == 4
    before = win.session.points[4].copy()
    w = vp.plotter.interactor
    for key, mods in ((Qt.Key_Right, Qt.NoModifier), (Qt.Key_Up, Qt.ShiftModifier)):
        qtbot.keyClick(w, key, mods)
    settle(qtbot, win)
    D0 = vp.world_to_display(before[None])[0]
    np.testing.assert_allclose(win.session.points[4], vp.display_to_world(D0[0] + 1, D0[1] - 10), atol=1e-9)
    qtbot.waitUntil(lambda: "point 4: x = " in win.cursor_label.text(), timeout=5000)
    x, y = win.session.points[4]
    assert f"x = {x:.4g}, y = {y:.4g}" in win.cursor_label.text()
    path = tmp_path / "drawn.json"
    assert win.save_to(path)
    other = MainWindow(ask_on_close=False)
    try:
        assert other.load(path)
        settle(qtbot, other)
        np.testing.assert_array_equal(other.session.points, win.session.points)
        assert not other.session.closed and not other.viewport.drawing
        np.testing.assert_allclose(other.results.curve.Q, win.results.curve.Q, atol=1e-12)
    finally:
        dispose(qtbot, other)


def test_without_drawing_a_click_on_empty_space_places_nothing_and_the_cursor_is_read(win, qtbot):
    settle(qtbot, win)
    n = len(win.session.points)
    assert not win.viewport.drawing
    _click(win, (30, 30))
    settle(qtbot, win)
    assert len(win.session.points) == n
    mouse(win.viewport.plotter.interactor, QEvent.MouseMove, (40, 50), Qt.NoButton, Qt.NoButton)
    x, y = win.viewport.display_to_world(40, 50)
    qtbot.waitUntil(lambda: win.cursor_label.text() == f"x = {x:.4g}, y = {y:.4g}", timeout=5000)
    win.draw_action.trigger()  # D: drawing on
    assert win.viewport.drawing
    _click(win, (30, 30))
    settle(qtbot, win)
    assert len(win.session.points) == n + 1


def test_the_point_table_is_a_lazy_model_that_adds_deletes_and_shows_the_selection(win, qtbot):
    """The table made two items per point on the GUI thread (2M for a million points): now a Qt model
    asked only for the cells in view.  Insert adds a point (midway to the next), Delete removes the
    selected rows (one undo step), and the point pressed in the viewport is the table's selected row."""
    from qtpy.QtCore import QAbstractTableModel
    from tests.app.window_helpers import press_point, release_at

    settle(qtbot, win)
    table = win.point_table
    win.docks["PointTable"].raise_()
    assert isinstance(table.model(), QAbstractTableModel)
    P0 = win.session.points
    table.setCurrentCell(2, 0)
    qtbot.keyClick(table, Qt.Key_Insert)
    settle(qtbot, win)
    P = win.session.points
    assert len(P) == 9 and np.allclose(P[3], (P0[2] + P0[3]) / 2) and table.rowCount() == 9
    assert table.currentRow() == 3
    table.selectRow(3)
    table.selectionModel().select(
        table.model().index(5, 0), table.selectionModel().Select | table.selectionModel().Rows
    )
    table.delete_rows()
    settle(qtbot, win)
    assert table.rowCount() == 7 and np.allclose(win.session.points, np.delete(P, [3, 5], axis=0))
    win.session.undo()
    settle(qtbot, win)
    assert table.rowCount() == 9
    w, start = press_point(win, 6)  # pressed in the viewport: selected in the table
    release_at(w, start)
    settle(qtbot, win)
    assert win.viewport.selected == 6 and table.currentRow() == 6
    table.setCurrentCell(1, 0)  # chosen in the table: the arrow keys move that point
    assert win.viewport.selected == 1
    big = np.c_[np.cos(np.linspace(0, 6.28, 1_000_000)), np.sin(np.linspace(0, 6.28, 1_000_000))]
    from subdivstudio.app.qt.point_table import PointModel
    from subdivstudio.app.model import Session

    model = PointModel(Session(points=big))  # a million rows: nothing made per row
    assert model.rowCount() == 1_000_000 and model.data(model.index(999_999, 1)) == f"{big[-1, 1]:.10g}"
