"""A grid with optional snapping, and axes, in the 2-D viewport (issue 27, draw from nothing): the grid's
lines are drawn at the step's multiples over the whole view and follow the camera, snapped clicks, drags
and arrow keys put points exactly on the grid, and the options are saved in the session and reopened."""

import json

import numpy as np
import pytest
from qtpy.QtCore import QEvent, Qt
from qtpy.QtWidgets import QApplication

from subdivstudio.app import grid
from subdivstudio.app.qt.main_window import MainWindow
from subdivstudio.app.session_io import SessionError, read_session
from tests.app.window_helpers import dispose, mouse, move_pressed, release_at, settle, win  # noqa: F401


def _click(win, xy):
    w = win.viewport.plotter.interactor
    mouse(w, QEvent.MouseButtonPress, xy)
    mouse(w, QEvent.MouseButtonRelease, xy, Qt.LeftButton, Qt.NoButton)
    QApplication.processEvents()


def on_grid(P, step):
    k = np.asarray(P, float) / step
    return np.abs(k - np.round(k)).max() < 1e-9


def test_nice_steps_and_snapping():
    assert [grid.nice_step(h) for h in (10, 7, 3, 0.01, 2e5)] == pytest.approx([1, 1, 0.5, 0.001, 2e4])
    assert grid.grid_step({"grid_step": 0.25}, 10) == 0.25
    assert grid.grid_step({"grid_step": 1e-6}, 10) == pytest.approx(0.1)  # by tens to at most MAX_LINES (100)
    assert np.array_equal(grid.snap([0.26, -0.74], 0.5), [0.5, -0.5])
    assert not np.signbit(grid.snap([-0.2, 0.1], 1.0)).any()  # 0, not -0
    xs, ys = grid.lines(-1.2, 1.2, 0.1, 0.9, 0.5)
    assert np.array_equal(xs, [-1, -0.5, 0, 0.5, 1]) and np.array_equal(ys, [0.5])


def test_draw_on_the_grid_snap_drag_nudge_save_and_reopen(win, qtbot, tmp_path):
    assert win.new_canvas()
    settle(qtbot, win)
    vp, scene = win.viewport, win.viewport.scene
    assert win.session.view["show_grid"] and not win.session.view["snap_to_grid"]
    vp.render()
    layer = scene.grid
    assert layer.step == 1.0 and scene.grid_step() == 1.0  # the view -5 .. 5: steps of 1
    from vtkmodules.util.numpy_support import vtk_to_numpy

    pts = vtk_to_numpy(layer._grid_poly.GetPoints().GetData())[:, :2]
    seg = pts.reshape(-1, 2, 2)
    vertical = seg[:, 0, 0] == seg[:, 1, 0]
    assert on_grid(seg[vertical, 0, 0], 1.0) and on_grid(seg[~vertical, 0, 1], 1.0)  # lines at multiples
    x0, x1 = pts[:, 0].min(), pts[:, 0].max()
    y0, y1 = pts[:, 1].min(), pts[:, 1].max()
    left, bottom = vp.display_to_world(0, vp.plotter.interactor.height())
    right, top = vp.display_to_world(vp.plotter.interactor.width(), 0)
    assert x0 <= left and x1 >= right and y0 <= bottom and y1 >= top  # the grid covers the view
    assert "grid 1" in layer.text.GetInput()
    # unsnapped, a click lands where it is; snapped, on the nearest grid point
    _click(win, (203, 297))
    settle(qtbot, win)
    assert not on_grid(win.session.points, 1.0)
    win.scheme_panel.snap.setChecked(True)
    assert win.session.view["snap_to_grid"] and win.session.view["show_grid"]
    clicks = [(311, 205), (407, 262), (488, 331)]
    for c in clicks:
        _click(win, c)
    settle(qtbot, win)
    P = win.session.points
    assert len(P) == 4 and on_grid(P[1:], 1.0)
    np.testing.assert_array_equal(P[1:], [grid.snap(vp.display_to_world(*c), 1.0) for c in clicks])
    # a drag with snapping: the point jumps from grid point to grid point, and ends on one
    w = vp.plotter.interactor
    start = np.round(vp.world_to_display(P[2:3])[0])
    mouse(w, QEvent.MouseButtonPress, start)
    move_pressed(w, start, [(13, 7), (37, 22), (61, 45)], qtbot=qtbot, wait_ms=20)
    end = start + [61, 45]
    release_at(w, end)
    settle(qtbot, win)
    assert np.array_equal(win.session.points[2], grid.snap(vp.display_to_world(*end), 1.0))
    # arrow keys move the selected point by one grid step (Shift: ten)
    vp.selected = 2
    before = win.session.points[2].copy()
    qtbot.keyClick(w, Qt.Key_Right)
    qtbot.keyClick(w, Qt.Key_Up, Qt.ShiftModifier)
    settle(qtbot, win)
    assert np.array_equal(win.session.points[2], before + [1.0, 10.0])
    # a fixed step, kept in the session file and in the reopened window
    win.session.set_view(grid_step=0.25)
    settle(qtbot, win)
    vp.render()
    assert scene.grid_step() == 0.25 and "grid 0.25 · snap" in layer.text.GetInput()
    _click(win, (520, 300))
    settle(qtbot, win)
    assert on_grid(win.session.points[-1], 0.25)
    path = tmp_path / "grid.json"
    assert win.save_to(path)
    view = json.loads(path.read_text())["view"]
    assert (view["show_grid"], view["snap_to_grid"], view["grid_step"]) == (True, True, 0.25)
    other = MainWindow(ask_on_close=False)
    try:
        assert other.load(path)
        settle(qtbot, other)
        assert other.scheme_panel.show_grid.isChecked() and other.scheme_panel.snap.isChecked()
        other.viewport.render()
        assert other.viewport.scene.grid_step() == 0.25
        np.testing.assert_array_equal(other.session.points, win.session.points)
    finally:
        dispose(qtbot, other)
    # the grid off: no grid actors in the renderer
    win.scheme_panel.snap.setChecked(False)
    win.scheme_panel.show_grid.setChecked(False)
    settle(qtbot, win)
    vp.render()
    props = vp.plotter.renderer.GetViewProps()
    assert not any(props.IsItemPresent(a) for a in layer.actors) and scene.grid_step() is None


def test_a_negative_grid_step_is_refused_with_a_message(tmp_path):
    from subdivstudio.app.session_io import DEFAULT_SESSION

    d = json.loads(DEFAULT_SESSION.read_text())
    d.setdefault("view", {})["grid_step"] = -1
    p = tmp_path / "bad.json"
    p.write_text(json.dumps(d))
    with pytest.raises(SessionError, match=r"view.grid_step: expected a number >= 0"):
        read_session(p)


def test_an_empty_canvas_with_a_view_change_is_not_autosaved_and_does_not_crash(win, qtbot):
    """Autosave of an empty canvas whose view changed (the grid's snap ticked) raised SessionError in a
    timer's slot, which aborts the process: nothing to restore is written, and nothing said."""
    assert win.new_canvas()
    settle(qtbot, win)
    win.scheme_panel.snap.setChecked(True)
    assert win.session.dirty and len(win.session.points) == 0
    said = win.viewport.banner.text()
    assert win.autosave_now() is True and win.viewport.banner.text() == said
    for c in ((200, 300), (300, 200)):
        _click(win, c)
    settle(qtbot, win)
    assert win.autosave_now() is True
