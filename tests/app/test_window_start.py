"""The window's start (main_window.show_at_start, as ``subdiv studio`` runs it): the jobs it starts are held
until shortly after the viewport's first frame on screen (START_HOLD_MS after ``show`` at the latest), the
viewport is rendered once while hidden, and a window closed early
leaves nothing held for the next one."""

import time

from qtpy.QtCore import QThreadPool

from subdivstudio.app.qt import main_window, workers
from subdivstudio.app.qt.figure_view import render_pool
from subdivstudio.app.qt.main_window import MainWindow, show_at_start
from .window_helpers import WAIT, dispose


def test_the_jobs_of_the_start_begin_once_the_window_is_on_screen(qtbot, monkeypatch):
    """Loading the session starts the scheme's analyses and, once shown, the panels' renders; all of them
    wait until FIRST_FRAME_GRACE_MS after the viewport's first frame on screen (so that they do not compete
    with Qt's first paint of the window; START_HOLD_MS after ``show`` at the latest), then run, and every
    panel gets its picture."""
    w = MainWindow(ask_on_close=False)
    frames, released = [], []
    w.viewport.plotter.ren_win.AddObserver("EndEvent", lambda *_: w.isVisible() and frames.append(time.perf_counter()))
    monkeypatch.setattr(
        main_window, "release_jobs", lambda: (released.append(time.perf_counter()), workers.release_jobs())
    )
    try:
        assert show_at_start(w) == ""
        assert w.isVisible() and set(w.start_ms) == {"prepare", "show"}
        assert {"scheme", "holder"} <= set(w.runner.jobs)  # started by the load ...
        assert workers.GUI_FRAME.is_set() and workers._DEFERRED  # ... and held
        assert QThreadPool.globalInstance().activeThreadCount() == 0
        assert render_pool().activeThreadCount() == 0
        assert all(p.renders == 0 for p in w.panels.values())
        qtbot.waitUntil(lambda: not workers.GUI_FRAME.is_set(), timeout=WAIT)
        assert len(released) == 1 and frames  # released once (by the frame or by the timer) ...
        assert released[0] >= frames[0] + main_window.FIRST_FRAME_GRACE_MS / 1000 * 0.99  # after the first frame
        qtbot.wait(main_window.START_HOLD_MS)
        assert len(released) == 1 and not workers.GUI_FRAME.is_set()  # the timer's call did nothing more
        assert workers._DEFERRED == []
        shown = [name for name, p in w.panels.items() if p.isVisible()]
        assert shown
        qtbot.waitUntil(lambda: all(w.panels[name].renders > 0 for name in shown), timeout=WAIT)
        qtbot.waitUntil(lambda: not w.runner.jobs, timeout=WAIT)
    finally:
        dispose(qtbot, w)


def test_a_window_closed_during_the_hold_leaves_the_next_one_free(qtbot):
    """The hold ends on a timer of its own, not the window's: a window closed and freed before it ends
    leaves no held flag behind, and the next window's jobs run at once."""
    w = MainWindow(ask_on_close=False)
    show_at_start(w)
    dispose(qtbot, w)
    qtbot.waitUntil(lambda: not workers.GUI_FRAME.is_set(), timeout=WAIT)
    w2 = MainWindow(ask_on_close=False)
    try:
        w2.load(main_window.DEFAULT_SESSION)
        with qtbot.waitExposed(w2, timeout=WAIT):
            w2.show()
        assert not workers.GUI_FRAME.is_set() and workers._DEFERRED == []
        qtbot.waitUntil(lambda: not w2.runner.jobs, timeout=WAIT)
    finally:
        dispose(qtbot, w2)


def test_holds_nest_and_an_extra_release_does_nothing(qtbot):
    workers.hold_jobs()
    workers.hold_jobs()
    workers.release_jobs()
    assert workers.GUI_FRAME.is_set()
    workers.release_jobs()
    assert not workers.GUI_FRAME.is_set()
    workers.release_jobs()
    assert not workers.GUI_FRAME.is_set() and workers._HOLDS == [0]


def test_a_new_window_starts_no_job_before_the_event_loop_runs(qtbot):
    """The first update of a new window (its scheme's analyses, its regularity) waits for the event loop,
    so that nothing runs on the global pool through show_at_start's load and show, outside its hold."""
    w = MainWindow(ask_on_close=False)
    try:
        assert {"scheme", "holder"} <= set(w.runner.jobs)
        assert QThreadPool.globalInstance().activeThreadCount() == 0 and workers._DEFERRED
        qtbot.waitUntil(lambda: not workers.GUI_FRAME.is_set(), timeout=WAIT)
        qtbot.waitUntil(lambda: not w.runner.jobs, timeout=WAIT)
    finally:
        dispose(qtbot, w)


def test_jobs_report_through_one_channel_and_a_deleted_owner_hears_nothing(qtbot):
    """A job's progress, result and end reach its runner's callbacks, in order, on the GUI thread, with no
    signal connected per job (``Runner.start`` connected four, each waiting for the GIL beside a busy
    worker); once the runner's owner is deleted its callbacks are not called, and the job is let go."""
    import threading

    from qtpy.QtCore import QObject

    heard = []
    owner = QObject()
    runner = workers.Runner(owner, pool=QThreadPool())
    before = workers._reports().receivers(workers._reports().report)
    gui = threading.current_thread()

    def fn(progress, cancel):
        progress(0.5, "half")
        return 42

    job = runner.start(
        "x",
        "token",
        fn,
        lambda t, r: heard.append(("done", t, r, threading.current_thread())),
        lambda t, m: heard.append(("failed", t, m)),
        lambda f, m: heard.append(("progress", f, m)),
    )
    assert workers._reports().receivers(workers._reports().report) == before == 1
    qtbot.waitUntil(lambda: "x" not in runner.jobs, timeout=WAIT)
    assert heard == [("progress", 0.5, "half"), ("done", "token", 42, gui)]
    assert job not in workers._ALIVE
    gate = threading.Event()
    late = runner.start(
        "y",
        "t2",
        lambda progress, cancel: gate.wait(10) and 1,
        lambda t, r: heard.append(("late", r)),
        lambda t, m: heard.append(("late failed", m)),
    )
    owner.deleteLater()
    qtbot.waitUntil(lambda: workers._deleted(runner), timeout=WAIT)
    gate.set()
    qtbot.waitUntil(lambda: late not in workers._ALIVE, timeout=WAIT)
    assert heard[-1][0] == "done"  # nothing after the owner went
