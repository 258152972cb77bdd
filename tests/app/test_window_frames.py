"""The drag path draws each move with one render of meshes updated in place: the drawn curve, its κ
colours and the scalar bar's labels stay those of the full curve.  Frame times and stalls are measured
by bench/studio.py (`make bench`), never asserted here; these tests count renders and compare numbers."""

import numpy as np
import pytest

pytest.importorskip("pytestqt")
import pyvista as pv  # noqa: E402
from qtpy.QtCore import QEvent, Qt  # noqa: E402
from qtpy.QtWidgets import QApplication  # noqa: E402

from subdivstudio.app.qt import workers  # noqa: E402
from tests.app.window_helpers import (
    drawn_labels,
    mouse,
    move_pressed,
    press_point,
    release_at,  # noqa: E402,F401
    scalar_bar,
    settle,
    win,
)


def count_renders(win):
    """A list that grows by one at every render of the viewport's VTK window."""
    seen = []
    win.viewport.plotter.ren_win.AddObserver("StartEvent", lambda *_: seen.append(1))
    return seen


from subdivstudio.app import colouring  # noqa: E402


def curve_mesh(win):
    return pv.wrap(win.viewport.scene.actors["curve"].mapper.GetInput())


def test_each_move_is_one_render_of_meshes_updated_in_place(win, qtbot):
    settle(qtbot, win, 300)
    w = win.viewport.plotter.interactor
    start = np.round(win.viewport.world_to_display(win.session.points[1:2])[0])
    mesh_before = win.viewport.scene.actors["curve"].mapper.GetInput()
    renders = count_renders(win)
    mouse(w, QEvent.MouseButtonPress, start)
    per_move = []
    for i in range(1, 9):
        n = len(renders)
        mouse(w, QEvent.MouseMove, start + [6 * i, 4 * i], Qt.NoButton, Qt.LeftButton)
        while win._timer.isActive() or win._pending:
            QApplication.processEvents()
        per_move.append(len(renders) - n)
        d, c = win.results.drawn, win.results.curve
        mesh = curve_mesh(win)
        assert win.viewport.scene.actors["curve"].mapper.GetInput() is mesh_before  # in place
        assert np.array_equal(mesh.points[:, :2], d.Q[:, :2])  # this move's curve
        assert np.array_equal(mesh.point_data["curvature"], d.kappa)
        lo, hi = colouring.limits(colouring.ranges(c.kappa), "kappa")[:2]  # of the full curve
        assert win.viewport.scene.actors["curve"].mapper.GetScalarRange() == (lo, hi)
        bar = scalar_bar(win)
        assert drawn_labels(bar) == colouring.tick_labels(lo, hi, bar.GetNumberOfLabels())[0]
    assert per_move == [1] * 8  # one render per move, none more
    assert np.array_equal(win.session.points[1], win.viewport.display_to_world(*(start + [48, 32])))
    mouse(w, QEvent.MouseButtonRelease, start + [48, 32], Qt.LeftButton, Qt.NoButton)
    settle(qtbot, win)
    assert not workers.POINTER_MOVING.is_set()


def test_a_change_of_topology_rebuilds_the_mesh(win, qtbot):
    settle(qtbot, win)
    old = win.viewport.scene.actors["curve"].mapper.GetInput()
    win.session.set_closed(False)
    settle(qtbot, win)
    mesh = curve_mesh(win)
    assert mesh is not old and mesh.n_points == len(win.results.drawn.Q)
    assert mesh.n_lines == 1 and np.asarray(mesh.lines)[0] == len(win.results.drawn.Q)  # open: no closing
    win.session.set_closed(True)
    settle(qtbot, win)
    assert np.asarray(curve_mesh(win).lines)[0] == len(win.results.drawn.Q) + 1  # closed again


def test_overlay_of_four_curves_is_one_render(win, qtbot):
    settle(qtbot, win, 300)
    renders = count_renders(win)
    win.session.set_view(overlay_k=True)
    while win._timer.isActive() or win._pending:
        QApplication.processEvents()
    assert len(renders) == 1  # not one per added actor and the legend
    assert {f"overlay{k}" for k in (0, 2, 4, 8)} <= set(win.viewport.scene.actors)


def test_still_frames_skip_fxaa_on_a_software_rasterizer_and_saved_pictures_have_it(win, qtbot, tmp_path, monkeypatch):
    settle(qtbot, win, 300)
    vp = win.viewport
    caps = vp.plotter.ren_win.ReportCapabilities()
    software = any(name in caps.lower() for name in ("llvmpipe", "softpipe", "swrast"))
    assert vp.software_gl() is software
    vp.render()
    assert bool(vp.plotter.renderer.GetUseFXAA()) is (not software)
    used = []
    real = vp.plotter.screenshot

    def screenshot(*a, **k):
        used.append(bool(vp.plotter.renderer.GetUseFXAA()))
        return real(*a, **k)

    monkeypatch.setattr(vp.plotter, "screenshot", screenshot)
    vp.save_png(tmp_path / "v.png")
    assert used == [True] and (tmp_path / "v.png").stat().st_size > 1000
    assert bool(vp.plotter.renderer.GetUseFXAA()) is (not software)  # the live setting is back
    monkeypatch.setenv("SUBDIV_FXAA", "1")
    vp.render()
    assert vp.plotter.renderer.GetUseFXAA()


def test_panel_renders_wait_while_the_pointer_drags(win, qtbot):
    settle(qtbot, win, 300)
    from subdivstudio.app.qt.figure_view import render_pool

    qtbot.waitUntil(lambda: render_pool().activeThreadCount() == 0, timeout=120000)  # the estimate job may still run
    panel = win.panels["EdgePanel"]
    w = win.viewport.plotter.interactor
    start = np.round(win.viewport.world_to_display(win.session.points[1:2])[0])
    win._panel_timer.setInterval(100000)  # no rest redraw during this test
    mouse(w, QEvent.MouseButtonPress, start)
    mouse(w, QEvent.MouseMove, start + [5, 5], Qt.NoButton, Qt.LeftButton)
    assert workers.POINTER_MOVING.is_set()
    before = panel.renders
    panel.draw(win.results)
    qtbot.wait(600)
    assert panel.renders == before  # the render thread waits for the pointer
    mouse(w, QEvent.MouseButtonRelease, start + [5, 5], Qt.LeftButton, Qt.NoButton)
    assert not workers.POINTER_MOVING.is_set()
    qtbot.waitUntil(lambda: panel.renders > before, timeout=30000)
    assert panel.results is win.results


def test_a_panel_render_under_way_pauses_while_the_pointer_drags_and_stops_once_superseded(qtbot):
    """A render started on one release and still drawing when the user grabs again took a core from the
    drag's frames (llvmpipe rasterizes on both); it now pauses between drawing calls while the pointer
    drags (DRAG_PAUSE_S at most in all), and a cancelled one stops at its next call."""
    import time

    runner = workers.Runner()
    calls, outcome = [], []

    def fn(progress, cancel):
        for i in range(200):
            workers.yield_to_gui()  # what each Agg drawing call of a panel render does first
            calls.append(i)
            time.sleep(0.002)  # the drawing call
        return "drawn"

    def start(token):
        return runner.start("render", token, fn, lambda t, r: outcome.append(r), lambda t, m: outcome.append(m))

    try:
        start(1)
        qtbot.waitUntil(lambda: len(calls) > 0, timeout=5000)
        workers.POINTER_MOVING.set()
        qtbot.wait(50)
        paused_at = len(calls)
        qtbot.wait(400)
        assert len(calls) == paused_at < 200  # no drawing while the pointer drags
        workers.POINTER_MOVING.clear()
        qtbot.waitUntil(lambda: outcome == ["drawn"], timeout=10000)
        assert len(calls) == 200

        calls.clear()
        job = start(2)
        qtbot.waitUntil(lambda: len(calls) > 0, timeout=5000)
        workers.POINTER_MOVING.set()
        job.cancel()  # superseded while paused
        qtbot.waitUntil(lambda: len(outcome) == 2, timeout=10000)
        assert outcome[1] == "cancelled" and len(calls) < 200
    finally:
        workers.POINTER_MOVING.clear()
        runner.wait(10000)


def test_a_regularity_run_steps_aside_at_its_cancel_checks_while_a_frame_is_drawn(qtbot):
    """An analysis started with ``step_aside`` (the regularity run) waits at each cancel check while the
    GUI thread is in a frame (the LP solver, HiGHS, holds the GIL for the length of each call).  The curve
    job (no step_aside) goes on meanwhile."""
    import time

    runner = workers.Runner()
    steps = {"holder": [], "curve": []}

    def analysis(name):
        def fn(progress, cancel):
            for i in range(100):
                if cancel():
                    return "cancelled"
                steps[name].append(i)
                time.sleep(0.002)
            return "done"

        return fn

    outcome = {}
    try:
        frame = workers.gui_frame()
        frame.__enter__()
        try:
            runner.start(
                "holder",
                1,
                analysis("holder"),
                lambda t, r: outcome.__setitem__("holder", r),
                lambda t, m: None,
                step_aside=True,
            )
            runner.start("curve", 2, analysis("curve"), lambda t, r: outcome.__setitem__("curve", r), lambda t, m: None)
            workers.start_deferred()  # begun inside the frame (as a nested wait would), still in it
            t_end = time.monotonic() + 0.15
            while time.monotonic() < t_end:
                time.sleep(0.005)  # the GUI thread's frame goes on (it never waits itself)
            assert steps["holder"] == [] and len(steps["curve"]) > 5
        finally:
            frame.__exit__(None, None, None)
        qtbot.waitUntil(lambda: outcome.get("holder") == "done" and outcome.get("curve") == "done", timeout=10000)
        assert len(steps["holder"]) == 100
    finally:
        runner.wait(10000)


def test_a_paused_render_goes_on_after_the_drag_pause_limit(qtbot, monkeypatch):
    """The pause is bounded: a render waits at most DRAG_PAUSE_S in all for a drag (panels never starve)."""
    import time

    monkeypatch.setattr(workers, "DRAG_PAUSE_S", 0.3)
    runner = workers.Runner()
    took = []

    def fn(progress, cancel):
        t0 = time.monotonic()
        for _ in range(200):
            workers.yield_to_gui()
        took.append(time.monotonic() - t0)

    workers.POINTER_MOVING.set()
    try:
        runner.start("render", 1, fn, lambda *a: None, lambda *a: None)
        qtbot.waitUntil(lambda: len(took) == 1, timeout=10000)
        assert 0.25 < took[0] < 2.0  # paused about 0.3 s in all, not 0.3 s per call
    finally:
        workers.POINTER_MOVING.clear()
        runner.wait(10000)


def test_a_burst_of_progress_reports_is_shown_once(win, qtbot, monkeypatch):
    """Queued progress reports (the fast first levels of a big curve) do not repaint the window once each
    (QProgressBar.setValue repaints at once): the latest is shown, at most every PROGRESS_MS."""
    settle(qtbot, win)
    qtbot.waitUntil(lambda: not win.runner.jobs, timeout=60000)
    qtbot.wait(250)
    win.progress.setValue(0)
    shown = []
    real = win.progress.setValue
    monkeypatch.setattr(win.progress, "setValue", lambda v: (shown.append(v), real(v)))
    for level in range(1, 15):
        win._holder_progress(level / 14, f"level {level}/14")
    qtbot.waitUntil(lambda: win.progress.format() == "level 14/14", timeout=5000)
    qtbot.wait(300)
    assert shown == [1000] and win.progress.value() == 1000


def test_a_long_progress_message_is_cut_to_the_bar_and_whole_in_its_tooltip(win, qtbot):
    """The bar is 180 px wide; a message of 40 characters ran past it, cut in the middle of a word."""
    settle(qtbot, win)
    qtbot.waitUntil(lambda: not win.runner.jobs, timeout=60000)
    win.progress.show()
    message = "joint spectral radius: polytope of 1234 vertices after 12 products"
    win._holder_progress(0.5, message)
    qtbot.waitUntil(lambda: win.progress.toolTip() == message, timeout=5000)
    shown = win.progress.format()
    assert shown.endswith("…") and message.startswith(shown[:-1])
    assert win.progress.fontMetrics().horizontalAdvance(shown) <= win.progress.width() - 8
    win._holder_progress(0.75, "level 3/9")
    qtbot.waitUntil(lambda: win.progress.format() == "level 3/9", timeout=5000)
    assert win.progress.toolTip() == "level 3/9"


def test_the_first_fit_of_a_window_renders_nothing_by_itself(qtbot):
    """PyVista's ``Plotter.camera`` resets and renders a camera not yet marked as set: the first fit of
    every window (a session's load) rendered once more than it needed (5 renders for a load, now 3)."""
    from subdivstudio.app.qt.main_window import MainWindow
    from tests.app.window_helpers import WAIT, dispose

    w = MainWindow(ask_on_close=False)
    with qtbot.waitExposed(w, timeout=WAIT):
        w.show()
    qtbot.wait(100)
    try:
        renders = count_renders(w)
        w.viewport.scene.fit(np.array([[0.0, 0.0], [2.0, 0.0], [1.0, 1.5]]))
        assert renders == []
        W, H = w.viewport.plotter.window_size
        assert w.viewport.scene.camera_state() == pytest.approx([1.0, 0.75, 0.62 * max(1.5, 2.0 / (W / H) / 0.85)])
    finally:
        dispose(qtbot, w)


def test_the_window_is_painted_once_off_screen_before_it_shows(qtbot, monkeypatch):
    """``prepare_to_show`` (run before the first show) paints the docks, menus and status bar into a
    pixmap (never the viewport, which Qt does not paint), renders the viewport once (its shaders are
    compiled then, not after the window appears), and leaves the window hidden with its docks as they
    were."""
    from qtpy.QtWidgets import QDockWidget, QWidget
    from subdivstudio.app.qt.main_window import MainWindow
    from tests.app.window_helpers import WAIT, dispose

    w = MainWindow(ask_on_close=False)
    try:
        from subdivstudio.app.session_io import DEFAULT_SESSION

        w.load(DEFAULT_SESSION)  # as app.qt.main_window.run does before it
        painted = []
        real_grab = QWidget.grab
        monkeypatch.setattr(QWidget, "grab", lambda self, *a: (painted.append(self), real_grab(self, *a))[1])
        docks = {d.windowTitle(): d.isHidden() for d in w.findChildren(QDockWidget)}
        renders = count_renders(w)
        assert w.prepare_to_show() > 0
        assert len(renders) == 1 and not w.isVisible()
        assert set(w.findChildren(QDockWidget)) <= set(painted) and w.statusBar() in painted
        assert w.viewport.plotter not in painted and w.viewport not in painted
        assert {d.windowTitle(): d.isHidden() for d in w.findChildren(QDockWidget)} == docks
        monkeypatch.undo()
        with qtbot.waitExposed(w, timeout=WAIT):
            w.show()
        qtbot.waitUntil(lambda: len(renders) > 1, timeout=WAIT)
    finally:
        dispose(qtbot, w)


def test_jobs_started_inside_a_gui_frame_begin_when_it_ends(qtbot):
    """A worker started in the middle of a frame (the end of a drag starts the panels' renders, the scheme
    analysis and the regularity run) begins when the frame ends, in the order started, instead of
    competing with the rest of the frame for the GIL."""
    import threading
    from qtpy.QtCore import QThreadPool

    pool = QThreadPool()
    pool.setMaxThreadCount(1)  # one thread: the order they begin in is the order they run in
    runner = workers.Runner(pool=pool)
    began = []
    done = threading.Event()

    def job(name):
        def fn(progress, cancel):
            began.append(name)
            if name == "b":
                done.set()

        return fn

    with workers.gui_frame():
        runner.start("a", 1, job("a"), lambda *a: None, lambda *a: None)
        runner.start("b", 2, job("b"), lambda *a: None, lambda *a: None)
        with workers.gui_frame():  # a nested frame ends: still inside the outer one
            pass
        assert not done.wait(0.3) and began == []
    assert done.wait(10) and began == ["a", "b"]
    with workers.gui_frame():
        runner.start("c", 3, job("c"), lambda *a: None, lambda *a: None)
        assert runner.wait(10000)  # waiting inside a frame starts what it holds back
    assert began == ["a", "b", "c"]


def test_the_end_of_a_drag_leaves_the_smoothing_sweep_to_the_ratio_panel_thread(win, qtbot, monkeypatch):
    """At the release the c/sqrt(a) sweep of the ratio panel is computed by the panel's render thread, not
    the GUI thread, and the panel shows its values."""
    import threading

    from subdivstudio.analysis import curves

    settle(qtbot, win, 300)
    threads = []
    real = curves.smoothing_ratios
    monkeypatch.setattr(
        curves, "smoothing_ratios", lambda *a, **k: (threads.append(threading.current_thread()), real(*a, **k))[1]
    )
    panel = win.panels["RatioPanel"]
    w, start = press_point(win, 1)
    move_pressed(w, start, [[4 * i, 3 * i] for i in range(1, 4)])
    release_at(w, start + [12, 9])
    settle(qtbot, win)
    qtbot.waitUntil(lambda: panel.figure_results is win.results, timeout=30000)
    assert threads and threading.main_thread() not in threads
    assert np.allclose(panel.figure.axes[0].lines[0].get_ydata(), win.results.ratios)


def test_a_panel_whose_render_fails_says_so_and_recovers(win, qtbot, monkeypatch):
    """A render that raised on the render thread was dropped: the panel kept its last picture as if it
    were current.  Now it says the plot could not be drawn, and the next good render replaces that."""
    settle(qtbot, win)
    panel = win.panels["EdgePanel"]
    qtbot.waitUntil(lambda: panel.figure_results is win.results, timeout=30000)

    def broken(fig, results):
        raise RuntimeError("no room for the axes")

    monkeypatch.setattr(panel, "plot", broken)
    panel.draw(win.results)
    qtbot.waitUntil(lambda: "could not be drawn" in panel.view.message, timeout=30000)
    assert panel.view.image is None and panel.figure is None
    assert "RuntimeError: no room for the axes" in panel.view.message
    monkeypatch.undo()
    panel.draw(win.results)
    qtbot.waitUntil(lambda: panel.view.image is not None, timeout=30000)
    assert panel.view.message == "" and panel.figure_results is win.results


def test_panel_renders_and_analyses_keep_the_gui_priority(win, qtbot):
    """A panel render and an analysis worker (the curve, the comparison) run at the GUI thread's nice
    value.  At nice 10 beside two busy processes on two cores a worker got a tenth of a core: the panels
    showed the old curve for 7-9 s after a release, and a comparison took 70-100 s (issue 27)."""
    import os
    import threading

    def nice_of_this_thread(progress, cancel):
        return os.getpriority(os.PRIO_PROCESS, threading.get_native_id())

    gui = os.getpriority(os.PRIO_PROCESS, threading.get_native_id())
    seen = {}
    panel = win.panels["CurvaturePanel"]
    panel.runner.start(
        "probe",
        1,
        nice_of_this_thread,
        lambda t, n: seen.__setitem__("render", n),
        lambda t, m: seen.__setitem__("render", m),
    )
    win.runner.start(
        "probe",
        2,
        nice_of_this_thread,
        lambda t, n: seen.__setitem__("worker", n),
        lambda t, m: seen.__setitem__("worker", m),
    )
    win.compare.runner.start(
        "probe",
        3,
        nice_of_this_thread,
        lambda t, n: seen.__setitem__("compare", n),
        lambda t, m: seen.__setitem__("compare", m),
    )
    qtbot.waitUntil(lambda: len(seen) == 3, timeout=30000)
    assert seen == {"render": gui, "worker": gui, "compare": gui}
