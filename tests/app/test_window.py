"""The studio window under Xvfb (pytest-qt + pytest-xvfb)."""

import numpy as np
import pytest

pytest.importorskip("pytestqt")
from qtpy.QtCore import QEvent, Qt  # noqa: E402

from subdivstudio.app.qt.main_window import MainWindow  # noqa: E402
from tests.app.images import assert_matches, colormap_pixels  # noqa: E402
from tests.app.window_helpers import dispose, mouse, settle, win  # noqa: E402,F401


def viewport_image(win):
    return np.asarray(win.viewport.plotter.screenshot(return_img=True))[..., :3].astype(int)


def test_window_shows_the_curve_in_curvature_colours(win, qtbot):
    assert len(win.results.curve.Q) == 8 * 2**6
    grab = win.grab_window().toImage()
    assert grab.width() > 1000
    assert colormap_pixels(viewport_image(win)) > 500


def test_scheme_and_k_widgets_change_the_point_count(win, qtbot):
    sp = win.scheme_panel
    sp.family.setCurrentIndex(list(sp.family.itemData(i) for i in range(sp.family.count())).index("C"))
    sp.k.setValue(3)
    sp.levels.setValue(4)
    qtbot.waitUntil(lambda: win.session.levels == 4 and win.session.scheme_params.get("k") == 3)
    settle(qtbot, win)
    assert win.session.scheme_name == "C" and len(win.results.curve.Q) == 8 * 2**4
    sp.levels.setValue(7)
    qtbot.waitUntil(lambda: len(win.results.curve.Q) == 8 * 2**7)
    sp.closed.setChecked(False)
    qtbot.waitUntil(lambda: not win.results.curve.closed)
    s = win.session.scheme()
    assert len(win.results.curve.Q) == s.output_count(8, 7, closed=False)


_mouse = mouse


def test_drag_moves_the_curve_and_undo_restores_it(win, qtbot):
    vp = win.viewport
    settle(qtbot, win)
    P0, Q0 = win.session.points, win.results.curve.Q.copy()
    start = np.round(vp.world_to_display(P0[3:4])[0])
    w = vp.plotter.interactor
    _mouse(w, QEvent.MouseButtonPress, start)
    for t in range(1, 6):
        _mouse(w, QEvent.MouseMove, start + [8 * t, -5 * t], Qt.NoButton)
        settle(qtbot, win)
    _mouse(w, QEvent.MouseButtonRelease, start + [40, -25], buttons=Qt.NoButton)
    settle(qtbot, win)
    P1 = win.session.points
    assert np.linalg.norm(P1[3] - P0[3]) > 0.05 and np.array_equal(np.delete(P1, 3, 0), np.delete(P0, 3, 0))
    assert not np.allclose(win.results.curve.Q, Q0)
    expect = vp.display_to_world(*(start + [40, -25]))
    assert np.allclose(P1[3], expect, atol=1e-9)
    win.undo_action.trigger()
    settle(qtbot, win)
    assert np.array_equal(win.session.points, P0) and np.array_equal(win.results.curve.Q, Q0)
    win.redo_action.trigger()
    settle(qtbot, win)
    assert np.array_equal(win.session.points, P1)


def test_a_drag_whose_release_was_lost_ends_at_the_next_move(win, qtbot):
    """Ctrl+N (or Ctrl+O) while a point is held: the save-first dialog takes the button's release, and the
    new session may have fewer points.  The next move without a button ends the drag: it neither moves a
    point of the new session nor raises IndexError (the banner said "internal error" on every move)."""
    vp = win.viewport
    settle(qtbot, win)
    w = vp.plotter.interactor
    win.session.set_points(np.r_[win.session.points, [[0.1, 0.1], [0.2, 0.3]]])
    settle(qtbot, win)
    start = np.round(vp.world_to_display(win.session.points[9:10])[0])
    _mouse(w, QEvent.MouseButtonPress, start)
    _mouse(w, QEvent.MouseMove, start + [5, 5], Qt.NoButton, Qt.LeftButton)
    win.session.set_points(win.session.points[:8], record=False)  # the session replaced mid-drag
    settle(qtbot, win)
    _mouse(w, QEvent.MouseMove, start + [9, 9], Qt.NoButton, Qt.LeftButton)  # button still held
    settle(qtbot, win)
    assert not vp.dragging and not getattr(win, "internal_error", "")
    start = np.round(vp.world_to_display(win.session.points[2:3])[0])
    _mouse(w, QEvent.MouseButtonPress, start)
    P = win.session.points.copy()
    _mouse(w, QEvent.MouseMove, start + [20, 20], Qt.NoButton, Qt.NoButton)  # its release went elsewhere
    settle(qtbot, win)
    assert not vp.dragging and np.array_equal(win.session.points, P)


def test_insert_and_delete_with_the_mouse(win, qtbot):
    vp = win.viewport
    settle(qtbot, win)
    P0 = win.session.points
    mid = vp.world_to_display(((P0[0] + P0[1]) / 2)[None])[0]
    _mouse(vp.plotter.interactor, QEvent.MouseButtonPress, mid, mods=Qt.ShiftModifier)
    _mouse(vp.plotter.interactor, QEvent.MouseButtonRelease, mid, buttons=Qt.NoButton)
    settle(qtbot, win)
    assert len(win.session.points) == 9
    p = vp.world_to_display(win.session.points[1:2])[0]
    _mouse(vp.plotter.interactor, QEvent.MouseButtonPress, p, button=Qt.RightButton, buttons=Qt.RightButton)
    settle(qtbot, win)
    assert np.array_equal(win.session.points, P0)


def test_save_reopen_and_corrupted_file(win, qtbot, tmp_path):
    win.session.set_scheme("DD", {"n": 3, "k": 2})
    win.session.set_view(show_comb=True, overlay_k=True)
    settle(qtbot, win)
    path = tmp_path / "s.json"
    assert win.save_to(path)
    cam = win.viewport.camera_state()
    other = MainWindow(ask_on_close=False)
    with qtbot.waitExposed(other, timeout=30000):
        other.show()
    assert other.load(path)
    settle(qtbot, other)
    assert other.session.to_dict() == win.session.to_dict()
    assert np.allclose(other.viewport.camera_state(), cam)  # the same view
    assert sorted(other.results.overlays) == [0, 2, 4, 8]
    bad = tmp_path / "bad.json"
    bad.write_text('{"format": "subdivision-studio-session", "version": 1, "points": [[0, 0], [1, "a"]]}')
    before = other.session.to_dict()
    assert other.load(bad) is False
    assert "points[1][1]" in other.viewport.banner.text() and other.session.to_dict() == before
    dispose(qtbot, other)


def test_bad_beta_shows_a_message_and_keeps_the_curve(win, qtbot):
    sp = win.scheme_panel
    sp.family.setCurrentIndex(list(sp.family.itemData(i) for i in range(sp.family.count())).index("implicit"))
    qtbot.waitUntil(lambda: win.session.scheme_name == "implicit")
    settle(qtbot, win)
    Q = win.results.curve.Q.copy()
    sp.beta.setText("1, 2, oops")
    sp.beta.editingFinished.emit()
    settle(qtbot, win)
    assert "not a number" in win.viewport.banner.text()
    sp.beta.setText("1, -2, 3")
    sp.beta.editingFinished.emit()
    settle(qtbot, win)
    assert "symmetric" in win.viewport.banner.text() and np.array_equal(win.results.curve.Q, Q)


def test_regularity_runs_off_thread_and_can_be_cancelled(win, qtbot):
    win.session.set_scheme("C", {"k": 3})
    panel = win.panels["RegularityPanel"]
    qtbot.waitUntil(lambda: panel.holder is not None, timeout=20000)
    assert panel.holder.exact and round(panel.holder.upper, 3) == 3.844
    win.session.set_scheme("DD", {"n": 5, "k": 3})  # a long one
    settle(qtbot, win)
    win.cancel_analysis()
    assert panel.holder is None and "cancelled" in panel.message


def test_reference_images(win, qtbot, tmp_path):
    settle(qtbot, win)
    win.viewport.fit(win.results)
    settle(qtbot, win)
    vp = tmp_path / "viewport.png"
    win.viewport.save_png(vp)
    assert_matches(vp, "window/viewport", tol=6)
    for name in ("CurvaturePanel", "RatioPanel"):
        out = tmp_path / f"{name}.png"
        win.panels[name].save(out, size=(5, 3.5), dpi=100)
        assert_matches(out, f"window/{name}")


def test_autosave_and_restore_after_a_crash(win, qtbot, tmp_path, monkeypatch):
    monkeypatch.setenv("SUBDIV_AUTOSAVE_DIR", str(tmp_path))
    from subdivstudio.app import autosave

    P = win.session.points
    P[0] += [0.25, 0.5]
    win.session.set_points(P)
    win.session.set_scheme("L", {"k": 3})
    assert win._autosave_timer.isActive() and win._autosave_timer.interval() == 20000
    win.autosave_now()
    assert autosave.path().exists()
    other = MainWindow(ask_on_close=False)  # "the next start", after the first one died
    assert other.offer_restore(ask=False)
    assert other.session.to_dict() == win.session.to_dict() and other.session.dirty
    assert other.save_to(tmp_path / "saved.json") and not autosave.path().exists()
    dispose(qtbot, other)


def test_huge_request_runs_off_the_gui_thread_and_can_be_cancelled(win, qtbot, monkeypatch):
    import time as _time
    from subdivstudio import schemes

    P = np.random.default_rng(3).random((64, 2))
    win.session.set_scheme("L", {"k": 1})
    win.session.set_points(P)
    settle(qtbot, win)
    before = win.results.curve.Q.copy()
    real = win.pipeline.compute

    def endless(session, panels=True, progress=None, cancel=None, **kw):
        assert cancel is not None, "a big curve must be computed with a cancel callback (off the GUI thread)"
        while not cancel():  # a computation that ends only when cancelled
            _time.sleep(0.01)
        raise schemes.Cancelled("cancelled")

    monkeypatch.setattr(win.pipeline, "compute", endless)
    win.session.set_levels(14)  # 64 * 2^14 = 1,048,576 points: off the GUI thread
    qtbot.waitUntil(lambda: "curve" in win.runner.jobs and win.cancel_button.isVisible())
    assert win.viewport.alive  # the GUI thread is free meanwhile
    win.cancel_analysis()
    qtbot.waitUntil(lambda: not win.runner._running, timeout=10000)
    settle(qtbot, win)
    assert np.array_equal(win.results.curve.Q, before)  # the last good curve stays
    monkeypatch.setattr(win.pipeline, "compute", real)
    win.session.set_levels(13)
    qtbot.waitUntil(lambda: len(win.results.curve.Q) == 64 * 2**13, timeout=30000)


def test_an_exception_in_a_slot_is_reported_not_fatal(win, qtbot, capsys):
    import sys
    from subdivstudio.app.qt.main_window import install_excepthook

    old = sys.excepthook
    install_excepthook(win)
    try:
        sys.excepthook(RuntimeError, RuntimeError("boom"), None)
        assert "internal error: RuntimeError: boom" in win.viewport.banner.text()
    finally:
        sys.excepthook = old


def test_cancelling_a_big_curve_keeps_a_finished_regularity_estimate(win, qtbot, monkeypatch):
    """The κ-scheme's estimate was done, yet Cancel on a big curve said "regularity: cancelled" (the
    check looked at ``holder``, which non-linear schemes never have); a finished analysis stays."""
    import time as _time
    from subdivstudio import schemes

    panel = win.panels["RegularityPanel"]
    qtbot.waitUntil(lambda: panel.estimate is not None, timeout=60000)
    done = panel.estimate
    win.session.set_points(np.random.default_rng(4).random((64, 2)))
    settle(qtbot, win)

    def endless(session, panels=True, progress=None, cancel=None, **kw):
        while not cancel():
            _time.sleep(0.01)
        raise schemes.Cancelled("cancelled")

    monkeypatch.setattr(win.pipeline, "compute", endless)
    win.session.set_levels(14)
    qtbot.waitUntil(lambda: "curve" in win.runner.jobs and win.cancel_button.isVisible())
    win.cancel_analysis()
    qtbot.waitUntil(lambda: not win.runner._running, timeout=10000)
    assert panel.estimate is done and "cancelled" not in panel.message
    assert not panel.restart_button.isVisible()
