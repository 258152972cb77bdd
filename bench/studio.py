"""The studio's responsiveness: the longest GUI-thread stall and the drag-frame times.

A 2 ms QTimer heartbeat runs on the GUI thread while each scenario plays; the longest gap between two
beats (minus the interval) is the longest time the window could not react.  A drag frame is the time
from a mouse-move event on the viewport to the finished render of that move, with real mouse events at
about 60 moves per second.  Run under a display: ``make bench`` uses xvfb-run (software OpenGL)."""

from __future__ import annotations

import os
import statistics
import sys
import time

import numpy as np

BEAT_MS = 2
MOVE_MS = 16


class Heartbeat:
    def __init__(self, app):
        from qtpy.QtCore import QTimer

        self.app = app
        self.timer = QTimer(interval=BEAT_MS)
        self.timer.timeout.connect(self._beat)
        self.last = None
        self.worst = 0.0

    def _beat(self):
        now = time.perf_counter()
        if self.last is not None:
            self.worst = max(self.worst, now - self.last - BEAT_MS / 1000)
        self.last = now

    def start(self):
        self.worst, self.last = 0.0, None
        self.timer.start()

    def stop(self) -> float:
        self.timer.stop()
        return self.worst * 1000

    def run(self, seconds=None, until=None, limit=120.0):
        """Run the event loop for ``seconds`` or until ``until()`` is true."""
        from qtpy.QtCore import QEventLoop

        t_end = time.perf_counter() + (seconds if seconds is not None else limit)
        while time.perf_counter() < t_end:
            self.app.processEvents(QEventLoop.AllEvents, 5)
            if until is not None and until():
                return True
        return until is None


class FullCollections:
    """Every full (generation 2) collection of Python's collector while the bench runs: when, on which
    thread, how long (app/qt/heap.py moves them to the window's idle moments)."""

    def __init__(self):
        import gc
        import threading

        self.seen, self._start, self._threading = [], {}, threading
        gc.callbacks.append(self._callback)

    def _callback(self, phase, info):
        if info["generation"] != 2:
            return
        ident = self._threading.get_ident()
        if phase == "start":
            self._start[ident] = time.perf_counter()
        elif ident in self._start:
            t0 = self._start.pop(ident)
            self.seen.append((self._threading.current_thread().name, (time.perf_counter() - t0) * 1000))

    def report(self) -> str:
        if not self.seen:
            return "none"
        worst = max(ms for _, ms in self.seen)
        threads = sorted({name for name, _ in self.seen})
        return f"{len(self.seen)}, the longest {worst:.0f} ms (threads: {', '.join(threads)})"


def idle(win):
    return win._job is None and not win._pending and not win._timer.isActive() and not win.runner.running("scheme")


def settled(win):
    """Idle, and every job the window started has finished: its analyses, its panels' renders."""
    from subdivstudio.app.qt.figure_view import render_pool

    return (
        idle(win)
        and not win.runner.jobs
        and render_pool().activeThreadCount() == 0
        and not any(panel.runner.jobs for panel in win.panels.values())
    )


def drag(win, hb, point=1, moves=40):
    """Drag control point ``point`` with real mouse events; returns the frame times (ms)."""
    from qtpy.QtCore import QEvent, QPoint, Qt
    from qtpy.QtGui import QMouseEvent
    from qtpy.QtWidgets import QApplication

    w = win.viewport.plotter.interactor
    start = np.round(win.viewport.world_to_display(win.session.points[point : point + 1])[0])

    def send(kind, pos, button, buttons):
        QApplication.sendEvent(w, QMouseEvent(kind, QPoint(int(pos[0]), int(pos[1])), button, buttons, Qt.NoModifier))

    send(QEvent.MouseButtonPress, start, Qt.LeftButton, Qt.LeftButton)
    frames, curves_seen, cpu, gui_cpu = [], [win.results.curve], [], []
    for i in range(1, moves + 1):
        pos = start + [40 * np.sin(i / 6), 30 * (1 - np.cos(i / 6))]
        t0, c0, g0 = time.perf_counter(), time.process_time(), time.thread_time()
        send(QEvent.MouseMove, pos, Qt.NoButton, Qt.LeftButton)
        while win._timer.isActive() or win._pending:  # the update of this move, to its render
            QApplication.processEvents()
        frames.append((time.perf_counter() - t0) * 1000)
        cpu.append((time.process_time() - c0) * 1000)  # every thread of the process (llvmpipe's, workers')
        gui_cpu.append((time.thread_time() - g0) * 1000)  # the GUI thread's own
        hb.run(seconds=max(0.0, MOVE_MS / 1000 - frames[-1] / 1000))
        curves_seen.append(win.results.curve)  # the main curve on screen (a new one: it followed)
    send(QEvent.MouseButtonRelease, pos, Qt.LeftButton, Qt.NoButton)
    t_release = time.perf_counter()
    hb.run(until=lambda: idle(win))
    win.bench_catch_up_ms = (time.perf_counter() - t_release) * 1000
    win.bench_curves_in_drag = len({id(c) for c in curves_seen}) - 1
    win.bench_cpu = (float(np.median(cpu)), float(np.median(gui_cpu)))
    return frames


def ring(n, seed=0):
    t = np.linspace(0, 2 * np.pi, n, endpoint=False)
    r = 1 + 0.25 * np.sin(5 * t) + 0.05 * np.random.default_rng(seed).random(n)
    return np.c_[r * np.cos(t), r * np.sin(t)]


def scenario(win, hb, label, setup, drag_moves=40):
    hb.start()
    setup(win)
    hb.run(until=lambda: idle(win))
    hb.run(seconds=0.3)
    stall = hb.stop()
    hb.start()
    frames = drag(win, hb, moves=drag_moves) if drag_moves else []
    stall_drag = hb.stop()
    from subdivstudio.app.qt.figure_view import render_pool

    hb.run(until=lambda: render_pool().activeThreadCount() == 0, limit=10.0)  # the panels' redraw done
    renders, shown = [], []
    for _ in range(9):  # the software-GL floor: a bare render of the same scene ...
        t0 = time.perf_counter()
        win.viewport.plotter.render()
        renders.append((time.perf_counter() - t0) * 1000)
        for _ in range(2):  # ... and until Qt has composed it into the window
            hb.app.processEvents()
        shown.append((time.perf_counter() - t0) * 1000)
    empty = empty_frame(win)
    N = len(win.results.curve.Q)
    drawn = len(win.results.drawn.Q)
    out = f"studio {label:<34} {N:>9,} points (drawn {drawn:>6,}): longest stall {stall:6.1f} ms"
    if frames:
        p50, p95 = np.percentile(frames, [50, 95])
        out += (
            f"; dragging: stall {stall_drag:6.1f} ms, frame p50 {p50:5.1f} ms, p95 {p95:5.1f} ms "
            f"(CPU per frame p50 {win.bench_cpu[0]:5.1f} ms, of the GUI thread {win.bench_cpu[1]:5.1f} ms; "
            f"bare VTK render {statistics.median(renders):5.1f} ms, with the window's composition "
            f"{statistics.median(shown):5.1f} ms; an empty frame of the same view {empty:4.1f} ms); "
            f"main curves shown during the drag {win.bench_curves_in_drag}, the last one "
            f"{win.bench_catch_up_ms:.0f} ms after the release"
        )
    print(out, flush=True)
    return stall, stall_drag, frames


def space_ring(n, seed=0):
    """A closed space curve of n points: ``ring`` lifted by a wave in z (non-planar: torsion everywhere)."""
    P = ring(n, seed)
    t = np.linspace(0, 2 * np.pi, n, endpoint=False)
    return np.c_[P, 0.3 * np.sin(3 * t)]


def space_scenarios(win, hb):
    """3-D sessions (app/qt/viewport3d.py): the default session made 3-D, its tube drawn, dragged; then a
    space curve of 1M points (64 points, 14 levels of the L-scheme) whose tube is drawn from a decimated
    copy (app/scene3d.py)."""
    from subdivstudio.app.session_io import DEFAULT_SESSION, read_session

    d = read_session(DEFAULT_SESSION)
    scenario(
        win,
        hb,
        "3-D default session (tube)",
        lambda w: (
            w.session.set_scheme(d["scheme"]["name"], d["scheme"]["params"]),
            w.session.set_levels(d["levels"]),
            w.session.set_polygon(d["points"], d["closed"]),
            w.session.set_view(overlay_k=False),
            w.toggle_dimension(),
        ),
    )
    scenario(
        win,
        hb,
        "3-D space curve, 64 points, 14 levels",
        lambda w: (w.session.set_scheme("L", {"k": 2}), w.session.set_points(space_ring(64)), w.session.set_levels(14)),
        drag_moves=25,
    )


def empty_frame(win) -> float:
    """Median ms of a render of the viewport with every actor hidden: this display's floor for a frame
    (on llvmpipe mostly VTK's copy of its framebuffer into the window's, a format conversion), which no
    change to the scene can remove; it says how fast the machine is on the day of the run."""
    ren = win.viewport.plotter.renderer
    props = [ren.GetViewProps().GetItemAsObject(i) for i in range(ren.GetViewProps().GetNumberOfItems())]
    shown = [p for p in props if p.GetVisibility()]
    for p in shown:
        p.SetVisibility(False)
    times = []
    try:
        for _ in range(9):
            t0 = time.perf_counter()
            win.viewport.plotter.render()
            times.append((time.perf_counter() - t0) * 1000)
    finally:
        for p in shown:
            p.SetVisibility(True)
        win.viewport.plotter.render()
    return statistics.median(times)


def idle_after_edit(win, hb, collections, idle_ms):
    """The window left idle after the drag: the full collection it runs then (app/qt/heap.py) collects
    what that edit left, and is what a user who starts moving at that moment waits for."""
    seen = len(collections.seen)
    hb.start()
    hb.run(seconds=idle_ms / 1000 + 0.6)
    stall = hb.stop()
    ran = [f"{ms:.0f} ms" for _, ms in collections.seen[seen:]]
    print(
        f"studio idle after that drag: full collection {', '.join(ran) or 'none'}; longest stall {stall:6.1f} ms",
        flush=True,
    )


def composition_floor(app, size) -> float:
    """Median ms from ``update()`` of an empty QOpenGLWidget filling a window of ``size`` to its painted
    frame: what Qt's OpenGL composition of such a window costs on this display whatever is drawn.  A
    framebuffer viewport (pyvistaqt's QOpenGLWidget, ``SUBDIV_VIEWPORT=fbo``) pays it on every frame; the
    native viewport (app/qt/native_view.py, the default under X11) does not."""
    from qtpy.QtWidgets import QMainWindow, QOpenGLWidget

    class Empty(QOpenGLWidget):
        painted = 0

        def paintGL(self):
            Empty.painted += 1

    win, gl = QMainWindow(), Empty()
    win.setCentralWidget(gl)
    win.resize(size)
    win.show()
    Heartbeat(app).run(seconds=0.5)
    times = []
    for _ in range(30):
        t0, n0 = time.perf_counter(), Empty.painted
        gl.update()
        while Empty.painted == n0 and time.perf_counter() - t0 < 2:
            app.processEvents()
        app.processEvents()
        times.append((time.perf_counter() - t0) * 1000)
        Heartbeat(app).run(seconds=0.02)
    win.close()
    return statistics.median(times)


def compare_on(win, hb, family="C", k=2):
    """Tick "compare with" (``family``, k) and wait for its first comparison."""
    panel = win.panels["ComparePanel"]
    win.docks["ComparePanel"].raise_()
    panel.family.setCurrentIndex(panel.family.findData(family))
    panel.k.setValue(k)
    panel.enabled.setChecked(True)
    hb.run(until=lambda: panel.comparison is not None and idle(win), limit=120.0)


def stale_comparison(win) -> bool:
    """A comparison on screen (panel or viewport) that is not of the session's present inputs."""
    comp = win.panels["ComparePanel"].comparison
    shown = comp is not None or "compare" in win.viewport.scene.meshes
    if not shown:
        return False
    if comp is None or comp.request is None:
        return True
    return comp.request.levels != win.session.levels or not np.array_equal(comp.request.points, win.session.points)


def type_levels(win, hb, text="14", key_ms=120):
    """Type ``text`` into *levels* key by key (``key_ms`` apart) with compare on; sample the window at every
    heartbeat until the comparison of the typed levels is shown: how many samples showed a stale one."""
    from qtpy.QtTest import QTest

    spin = win.scheme_panel.levels
    spin.setFocus()
    spin.selectAll()
    samples = stale = 0
    t0 = time.perf_counter()
    for ch in text:
        QTest.keyClicks(spin, ch)
        t_key = time.perf_counter()
        while time.perf_counter() - t_key < key_ms / 1000:
            hb.app.processEvents()
            samples += 1
            stale += stale_comparison(win)
    want = int(text)
    panel = win.panels["ComparePanel"]

    def done():
        nonlocal samples, stale
        samples += 1
        stale += stale_comparison(win)
        return panel.comparison is not None and panel.comparison.request.levels == want

    hb.start()
    hb.run(until=done, limit=180.0)
    worst = hb.stop()
    print(
        f"studio type {text!r} into levels, compare on: {stale} stale comparisons shown in {samples} samples; "
        f"the comparison of {want} levels shown {time.perf_counter() - t0:.1f} s after the first key; "
        f"longest stall {worst:.1f} ms",
        flush=True,
    )
    return stale


def compare_scenarios(win, hb):
    """Compare on (C, k = 2) on 8 points: "14" typed into levels (no stale comparison at any sample), then
    a drag at 14 levels (the main curve's frames, and how often it followed)."""
    win.session.set_view(overlay_k=False)
    win.session.set_points(ring(8))
    win.session.set_levels(6)
    hb.run(until=lambda: settled(win), limit=60.0)
    compare_on(win, hb)
    type_levels(win, hb, "14")
    hb.run(until=lambda: settled(win), limit=60.0)
    win.panels["ComparePanel"].enabled.setChecked(False)  # the same drag without the comparison first:
    hb.run(until=lambda: settled(win), limit=60.0)  # the ratio of the two in one run
    scenario(win, hb, "compare off, 14 levels, drag", lambda w: None)
    win.panels["ComparePanel"].enabled.setChecked(True)
    hb.run(until=lambda: settled(win) and win.panels["ComparePanel"].comparison is not None, limit=120.0)
    scenario(win, hb, "compare on, 14 levels, drag", lambda w: None)


def main():
    if not os.environ.get("DISPLAY"):
        print("\nstudio: skipped (no DISPLAY; `make bench` runs it under xvfb-run)")
        return
    from qtpy.QtWidgets import QApplication
    from subdivstudio.app.qt.main_window import START_HOLD_MS, MainWindow, show_at_start
    from subdivstudio.app.qt.process import install

    install()  # the process-wide settings app.qt.main_window.run makes
    app = QApplication.instance() or QApplication([])
    from subdivstudio.schemes import kernels

    kernels.warm_up()  # compiled or loaded before timing: the studio's state once it has switched
    kernels.freeze()
    from subdivstudio.app.qt import heap
    from subdivstudio.app.qt.help import viewport_kind

    win = MainWindow(ask_on_close=False)
    print(
        f"\nstudio under {os.environ.get('DISPLAY')} (software OpenGL), viewport: "
        f"{viewport_kind(win.viewport.plotter)}; load average {os.getloadavg()[0]:.1f} on {os.cpu_count()} "
        f"cores; heartbeat {BEAT_MS} ms, moves every {MOVE_MS} ms"
    )
    hb = Heartbeat(app)
    show_at_start(win)  # as app.qt.main_window.run opens and shows the window
    collections = FullCollections()  # from here: heap.settle's own, before show, is not one of them
    hb.start()
    hb.last = time.perf_counter()  # counted from here: the first render may come before the first beat
    hb.run(until=lambda: idle(win))
    hb.run(seconds=0.5)
    print(
        f"studio start (default session): longest stall {hb.stop():.1f} ms from show() (first renders "
        f"included; show() itself {win.start_ms['show']:.0f} ms, the window's first paint and render off "
        f"screen before it {win.start_ms['prepare']:.0f} ms; the window's jobs held until "
        f"{START_HOLD_MS} ms after show())"
    )
    hb.run(until=lambda: settled(win), limit=60.0)  # the drags begin on a window whose start is done
    if "--compare" in sys.argv:  # `python -m bench.studio --compare`: the comparison's scenarios only
        compare_scenarios(win, hb)
        win.close()
        return
    if "--space" in sys.argv:  # `python -m bench.studio --space`: the 3-D scenarios only
        space_scenarios(win, hb)
        win.close()
        return
    scenario(win, hb, "default session", lambda w: None)
    idle_after_edit(win, hb, collections, heap.IDLE_MS)
    scenario(
        win, hb, "DD n = 8 (switching the scheme)", lambda w: w.session.set_scheme("DD", {"n": 8, "k": 1}), drag_moves=0
    )
    scenario(
        win, hb, "8 points, 14 levels", lambda w: (w.session.set_scheme("kappa", {"k": 2}), w.session.set_levels(14))
    )
    scenario(win, hb, "64 points, 14 levels", lambda w: w.session.set_points(ring(64)), drag_moves=25)
    scenario(win, hb, "64 points, 14 levels, overlay k", lambda w: w.session.set_view(overlay_k=True), drag_moves=0)
    compare_scenarios(win, hb)
    space_scenarios(win, hb)
    size = win.size()
    win.runner.wait(30000)
    during = collections.report()
    import gc

    t0 = time.perf_counter()
    gc.collect()
    idle_ms = (time.perf_counter() - t0) * 1000
    win.close()
    print(
        f"studio: full collections of Python's collector during the scenarios: {during}; the window runs "
        f"them after {heap.IDLE_MS} ms without an update (the scenarios after the default session follow "
        f"each other without such a pause), and one after them all took {idle_ms:.0f} ms"
    )
    print(
        f"studio: Qt's composition of an empty OpenGL window of the same size ({size.width()}x{size.height()}): "
        f"{composition_floor(app, size):.1f} ms a frame (what a framebuffer viewport, SUBDIV_VIEWPORT=fbo, "
        f"adds to every frame on this display; the native one does not pay it)"
    )


if __name__ == "__main__":
    main()
