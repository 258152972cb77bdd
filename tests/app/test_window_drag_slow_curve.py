"""A drag over a curve whose computation is slow (app.qt.updates.DRAG_FOLLOW_S): the control points
follow the pointer, no curve job runs for positions the pointer has left, and the release computes the
curve of where the point ends."""

import numpy as np

from subdivstudio.app.qt import updates
from tests.app.window_helpers import move_pressed, press_point, release_at, settle, win  # noqa: F401


def test_a_slow_curve_is_computed_at_the_release_not_during_the_drag(win, qtbot):
    t = np.linspace(0, 2 * np.pi, 16, endpoint=False)
    win.session.set_scheme("C", {"k": 2})
    win.session.set_points(np.c_[np.cos(t), np.sin(t), 0.2 * np.sin(3 * t)])
    win.session.set_levels(11)  # 32,768 points: off the GUI thread (SYNC_POINTS)
    settle(qtbot, win)
    assert len(win.results.curve.Q) == 16 * 2**11 > updates.SYNC_POINTS
    win.last_job_s = 2 * updates.DRAG_FOLLOW_S  # as if the last job had taken that long
    before = win.results.curve
    started = []
    real = win._start_curve_job
    win._start_curve_job = lambda *a: (started.append(win.viewport.dragging), real(*a))
    P0 = win.session.points
    w, start = press_point(win, 3)
    move_pressed(w, start, [(5, 3), (15, 8), (30, 12)], qtbot, 20)
    P = win.session.points
    assert np.linalg.norm(P[3] - P0[3]) > 1e-3 and win._job is None and started == []
    drawn = win.viewport.scene.meshes["points"].points
    np.testing.assert_allclose(drawn, P, rtol=0, atol=1e-12)  # the control points followed
    assert win.results.curve is before  # the old curve stays meanwhile
    release_at(w, start + (30, 12))
    settle(qtbot, win)
    assert started == [False]  # one job, at the release
    want = win.session.scheme().subdivide(P, levels=11, closed=True)
    from scipy.spatial import cKDTree

    got = win.results.curve.Q  # the same points (rolled to begin at the curve's origin)
    assert len(got) == len(want) and cKDTree(want).query(got)[0].max() < 1e-12
