"""Heavy analyses off the GUI thread, with progress and cancellation."""

from __future__ import annotations

import os
import threading
import time
from contextlib import contextmanager

from qtpy.QtCore import QObject, QRunnable, QThreadPool, Signal

from subdivstudio.analysis.progress import Cancelled
from subdivstudio.schemes import Cancelled as SubdivisionCancelled


class _Reports(QObject):
    """The one channel from every job's thread to the GUI thread: ``report(job, what, args)``, queued.
    One QObject for all jobs, connected once: a QObject per job with its signals connected as it started
    would make each ``connect`` wait for the GIL beside a worker running numpy, at the moment a release
    starts the panels' renders."""

    report = Signal(object, str, object)


_REPORTS = []  # the _Reports, made on the GUI thread by the first Runner


def _reports() -> _Reports:
    if not _REPORTS:
        _REPORTS.append(_Reports())
        _REPORTS[0].report.connect(_deliver)
    return _REPORTS[0]


def _deliver(job, what, args):
    """On the GUI thread: a job's report to its runner's callback; none once the runner's owner (a
    window, a panel) has been deleted.  "finished" also lets the job go (``_ALIVE``)."""
    runner = job.runner
    alive = runner is not None and not _deleted(runner)
    if what == "finished":
        _ALIVE.discard(job)
        if alive:
            runner._finished(job)
        return
    callback = job.callbacks.get(what)
    if alive and callback is not None:
        callback(*args)


def _deleted(obj) -> bool:
    try:
        obj.objectName()
    except RuntimeError:  # its C++ object is gone
        return True
    return False


_NICE = threading.local()
_CURRENT = threading.local()  # the job this worker thread runs (its cancel flag, its pause budget)
#: the analysis workers (the curve, the comparison, the regularity) and the panels' render thread keep the
#: GUI's priority: they step aside while the GUI thread draws a frame and while the pointer drags
#: (yield_to_gui, step_aside, wait_for_pointer_rest), and a nice value is system-wide, not only against the
#: GUI thread: at nice 10 beside two CPU-bound processes on two cores a thread got about a tenth of a core
#: (the panels showed the old curve for 7-9 s after a release, a comparison took 70-100 s)
WORKER_NICE = 0
RENDER_NICE = 0


def _lower_priority(nice: int = WORKER_NICE):
    """Linux: a nice value per thread (setpriority on the thread id), only ever raised (lowering it again
    needs privileges); elsewhere nothing."""
    if nice <= getattr(_NICE, "value", 0):
        return
    _NICE.value = nice
    try:
        os.setpriority(os.PRIO_PROCESS, threading.get_native_id(), nice)
    except (AttributeError, OSError):
        pass


class Job(QRunnable):
    def __init__(self, token, fn, nice: int = WORKER_NICE, step_aside: bool = False, runner=None, callbacks=None):
        super().__init__()
        self.token, self.fn, self.nice, self.step_aside = token, fn, nice, step_aside
        self.runner, self.callbacks = runner, callbacks or {}  # {"done", "failed", "progress"}
        self._reports = _reports()
        self._cancel = threading.Event()

    def cancel(self):
        self._cancel.set()

    @property
    def cancelled(self) -> bool:
        return self._cancel.is_set()

    def _emit(self, what, *args):
        try:
            self._reports.report.emit(self, what, args)
        except RuntimeError:  # the application went away meanwhile: nobody to tell
            self._cancel.set()

    def _cancel_stepping_aside(self) -> bool:
        """The analysis' cancel check, which first waits while the GUI thread draws a frame: scipy's LP
        solver (HiGHS, for ``regularity.holder``) holds the GIL for the length of each call, and a frame
        needs the GIL dozens of times; so at most one such call lands in a frame, not one after another."""
        _wait_while(GUI_FRAME, YIELD_LIMIT_S)
        return self._cancel.is_set()

    def run(self):
        _lower_priority(self.nice)
        _CURRENT.job, _CURRENT.paused_s = self, 0.0
        cancel = self._cancel_stepping_aside if self.step_aside else self._cancel.is_set
        try:
            res = self.fn(progress=lambda f, m: self._emit("progress", f, m), cancel=cancel)
        except (Cancelled, SubdivisionCancelled):
            self._emit("failed", self.token, "cancelled")
        except Exception as exc:  # noqa: BLE001 - reported in the window, never a crash
            self._emit("failed", self.token, f"{type(exc).__name__}: {exc}")
        else:
            self._emit("done", self.token, res)
        finally:
            _CURRENT.job = None
            self._emit("finished", self)


class Flag:
    """A flag set and cleared by the GUI thread (``set``, ``clear``, ``is_set`` as a ``threading.Event``)
    that worker threads wait on until it is *cleared*, blocked with the GIL released and woken once, not
    polling: a worker that woke up to look would take the GIL from the frame it waits for."""

    def __init__(self):
        self._on, self._off = threading.Event(), threading.Event()
        self._off.set()

    def set(self):
        self._off.clear()
        self._on.set()

    def clear(self):
        self._on.clear()
        self._off.set()

    def is_set(self) -> bool:
        return self._on.is_set()

    def wait_clear(self, timeout: float) -> bool:
        return self._off.wait(timeout)


#: set while the pointer drags a control point (cleared when it rests or is released): the panel renders
#: (matplotlib on the render thread, holding the GIL for up to tens of ms at a time, and the GUI thread
#: needs it dozens of times per frame) wait for it, so that drag frames are not slowed by them
POINTER_MOVING = Flag()


#: set while the GUI thread computes and draws a frame (``gui_frame``): the panel render thread yields the
#: GIL to it between matplotlib's drawing calls (``yield_to_gui``).  Each VTK call the GUI thread makes
#: hands the GIL over and takes it back; with matplotlib running beside it, every take-back would wait
#: for the render thread's next switch, hundreds of times a frame
GUI_FRAME = Flag()
YIELD_LIMIT_S = 0.25  # a render thread waits at most this long per call: panels are never starved
#: jobs started during a GUI frame, started when it ends: a worker that began at once would compete for
#: the GIL with the rest of the frame (at the end of a drag the panels' renders, the scheme analysis and
#: the regularity run all begin inside the frame)
_DEFERRED = []


@contextmanager
def gui_frame():
    """On the GUI thread, around a frame's work: render threads keep out of its way meanwhile, and jobs
    it starts begin when it ends."""
    outer = GUI_FRAME.is_set()
    GUI_FRAME.set()
    try:
        yield
    finally:
        if not outer:
            GUI_FRAME.clear()
            start_deferred()


def start_deferred() -> None:
    """Start the jobs held back during a GUI frame (in the order they were started)."""
    while _DEFERRED:
        pool, job = _DEFERRED.pop(0)
        pool.start(job)


_HOLDS = [0]  # hold_jobs() calls not yet released


def hold_jobs() -> None:
    """From now until ``release_jobs``, as during a frame: jobs the GUI thread starts wait, and render
    threads step aside at their drawing calls.  For the window's first moments on screen
    (``main_window.show_at_start``), where the panels' renders and the scheme's analyses, begun at once,
    competed with Qt's first paint of the window for the GIL and the two cores."""
    _HOLDS[0] += 1
    GUI_FRAME.set()


def release_jobs() -> None:
    """End one ``hold_jobs``; the last one starts the jobs held meanwhile (in the order they were started)."""
    if _HOLDS[0] == 0:
        return
    _HOLDS[0] -= 1
    if _HOLDS[0] == 0:
        GUI_FRAME.clear()
        start_deferred()


def _wait_while(flag: Flag, limit_s: float) -> float:
    """Block this worker thread (GIL released) while ``flag`` is set, at most ``limit_s``; the GUI
    thread never waits.  Returns the seconds waited."""
    if not flag.is_set() or threading.current_thread() is threading.main_thread():
        return 0.0
    t0 = time.monotonic()
    flag.wait_clear(limit_s)
    return time.monotonic() - t0


#: the longest a job pauses for drags, all its waits together (panels never starve)
DRAG_PAUSE_S = 5.0


def _pause_for_drag() -> None:
    """Wait while the pointer drags, within what is left of this job's DRAG_PAUSE_S (a thread outside a
    job has the whole of it at each call)."""
    if not POINTER_MOVING.is_set():
        return
    in_job = getattr(_CURRENT, "job", None) is not None
    left = DRAG_PAUSE_S - (_CURRENT.paused_s if in_job else 0.0)
    if left > 0:
        waited = _wait_while(POINTER_MOVING, left)
        if in_job:
            _CURRENT.paused_s += waited


def yield_to_gui() -> None:
    """On a worker thread, between two drawing calls of a panel render: wait while the GUI thread is in a
    frame (at most YIELD_LIMIT_S), and while the pointer drags (``_pause_for_drag``: a render started on
    one release and still going when the user grabs again would take a core from the software
    rasterizer and slow the drag's frames); a job cancelled meanwhile (a newer render superseded it) stops here
    instead of
    drawing a picture nobody will see."""
    _wait_while(GUI_FRAME, YIELD_LIMIT_S)
    job = getattr(_CURRENT, "job", None)
    if job is None:
        return
    _pause_for_drag()
    if job.cancelled:
        raise Cancelled("superseded")


def wait_for_pointer_rest() -> None:
    """Block this (worker) thread while the pointer drags, within the job's DRAG_PAUSE_S (the same budget
    as its ``yield_to_gui`` calls)."""
    _pause_for_drag()


_ALIVE = set()  # every started job, until it has finished: never freed while a thread runs it


class Runner(QObject):
    """Runs one job at a time per name; starting a new one cancels the old."""

    def __init__(self, parent=None, pool=None, nice: int = WORKER_NICE):
        super().__init__(parent)
        self.pool = pool or QThreadPool.globalInstance()
        self.nice = nice
        self.jobs = {}
        self._running = set()  # this runner's jobs that have not finished
        _reports()  # made here, on the GUI thread: it must live there

    def start(self, name, token, fn, on_done, on_failed, on_progress=None, step_aside=False) -> Job:
        """Run ``fn(progress, cancel)`` as job ``name`` (cancelling the one before); ``step_aside``: its
        ``cancel()`` checks wait while the GUI thread draws a frame (analyses, not the curve itself)."""
        self.cancel(name)
        job = Job(
            token,
            fn,
            self.nice,
            step_aside,
            runner=self,
            callbacks={"done": on_done, "failed": on_failed, "progress": on_progress},
        )
        job.setAutoDelete(False)
        _ALIVE.add(job)
        self._running.add(job)
        self.jobs[name] = job
        if GUI_FRAME.is_set() and threading.current_thread() is threading.main_thread():
            _DEFERRED.append((self.pool, job))
        else:
            self.pool.start(job)
        return job

    def _finished(self, job):
        self._running.discard(job)
        for key, j in list(self.jobs.items()):
            if j is job:
                del self.jobs[key]

    def running(self, name) -> bool:
        return name in self.jobs

    def cancel(self, name=None):
        for key in [name] if name else list(self.jobs):
            job = self.jobs.pop(key, None)
            if job is not None:
                job.cancel()

    def wait(self, ms=10000):
        if threading.current_thread() is threading.main_thread():
            start_deferred()  # waiting inside a frame: what it started must run now
        return self.pool.waitForDone(ms)
