"""The studio's compiled kernels, which never delay its window (docs/kernels.md, docs/performance.md).

The window opens at once on the engine's numpy forms (``schemes.glr.use_kernels(False)``: no request
imports numba or compiles in this process).  Once the window is on screen a child process
(``python -m subdivstudio.schemes.prepare``, no GUI toolkit loaded) loads the kernels, or compiles them
into the per-user cache on a cold one (the first start of a version); its first line says which,
and the studio says it on stderr and in the status bar.  When the child has exited, the studio switches:
on its GUI thread, at a moment when nothing renders and no job runs (no panel render, no analysis, no
drag, no mouse button down), it imports numba and the kernels' module, freezes compiling
(``kernels.freeze``) and loads them from the cache (``kernels.load_cached``: a load, never a compile), in
the short steps of ``schemes.kernel_steps`` (a few at each idle moment, the longest numba's import), then
lets the engine use them.  A cache that is off or cannot be written, numba missing or disabled, a child
that fails or a kernel that does not load: the studio stays on the numpy forms and says why."""

from __future__ import annotations

import importlib.util
import json
import os
import subprocess
import sys
import time

from qtpy.QtCore import QObject, Qt, QTimer
from qtpy.QtWidgets import QApplication, QLabel

from subdivstudio.schemes import glr
from . import workers

CHILD = [sys.executable, "-m", "subdivstudio.schemes.prepare"]
OFF = ("", "0", "off", "no", "none")
POLL_MS = 100  # how often the child's output and the window's idleness are looked at
LOAD_POLL_MS = 30  # ... once the child is done: how often an idle moment may run the load's next steps
SLICE_MS = 20  # an idle moment runs the load's steps until this much time has passed (at least one step)
START_AFTER_MS = 0  # the child starts this long after the window's first frame
NUMPY = "computes with: numpy"
FAST = "computes with: compiled kernels"


def notice(state: str, cache) -> str:
    """The line said on stderr when the kernels will not be ready soon: compiled in the background (once
    per version), or never (no cache to keep them in).  "" for the other states."""
    if state == "compiling":
        return (
            "subdiv: compiling the fast kernels for this machine in the background (first start of this "
            "version only; 5-40 s); the studio computes with its numpy forms meanwhile\n"
        )
    if state == "uncached":
        where = "is off (SUBDIV_KERNEL_CACHE)" if cache is None else f"cannot be written ({cache})"
        return (
            f"subdiv: the kernel cache {where}, so the studio computes with its numpy forms: set "
            f"SUBDIV_KERNEL_CACHE to a writable folder to have the fast kernels\n"
        )
    return ""


def why_not() -> str:
    """Why no child is started ("" when one is): numba disabled or missing, the cache off; all known without
    importing numba."""
    if os.environ.get("SUBDIV_NO_NUMBA") or os.environ.get("NUMBA_DISABLE_JIT", "0") not in ("", "0"):
        return "numba disabled (SUBDIV_NO_NUMBA / NUMBA_DISABLE_JIT)"
    env = os.environ.get("SUBDIV_KERNEL_CACHE")
    if env is not None and env.strip().lower() in OFF:
        return "uncached"
    if importlib.util.find_spec("numba") is None:
        return "numba is not installed (the 'fast' extra)"
    return ""


class KernelSwitch(QObject):
    """Made before the window (the engine is set to its numpy forms at once); ``attach(win)`` after it
    exists, ``start()`` once it is on screen.  ``state``: "waiting" (no child yet), "checking" (child
    running, first line not read), "cached" / "compiling" (child running), "loading" (child done, the
    switch waits for an idle moment), "fast" (switched), "numpy" (for good; ``reason`` says why)."""

    #: the states that end in a switch within a second or two (a warm cache)
    SOON = ("waiting", "checking", "cached", "loading")

    def __init__(self, command=None):
        super().__init__()
        glr.use_kernels(False)
        self.command = command or CHILD
        self.state, self.reason, self.cache = "waiting", "", None
        self.child = None
        self.win = None
        self.label = QLabel(NUMPY)
        self.label.setStyleSheet("padding-left: 8px")
        self._buffer = b""
        self._streaming = False
        self._steps = None  # the load's steps not run yet (schemes.kernel_steps), once the child is done
        self.stalls_ms = []  # how long each idle moment of the switch held the GUI thread
        self._timer = QTimer(self, interval=POLL_MS)
        self._timer.timeout.connect(self._poll)

    def attach(self, win):
        self.win = win
        self.setParent(win)
        self.label.setObjectName("kernel-state")
        win.statusBar().addPermanentWidget(self.label)
        self._show()

    def start(self, delay_ms: int = START_AFTER_MS):
        QTimer.singleShot(delay_ms, self._start_child)

    # the child -------------------------------------------------------------------------------------------
    def _start_child(self):
        if self.state != "waiting":
            return
        reason = why_not()
        if reason == "uncached":
            self._numpy("the kernel cache is off (SUBDIV_KERNEL_CACHE)", notice("uncached", None))
            return
        if reason:
            self._numpy(reason)
            return
        try:
            self.child = subprocess.Popen(
                self.command,
                stdin=subprocess.DEVNULL,
                stdout=subprocess.PIPE,
                stderr=subprocess.DEVNULL,
                env=dict(os.environ),
            )
        except OSError as exc:
            self._numpy(f"the kernels' process could not start ({exc})")
            return
        try:
            os.set_blocking(self.child.stdout.fileno(), False)
            self._streaming = True
        except (OSError, AttributeError):  # a pipe that cannot be non-blocking: read once it has exited
            self._streaming = False
        self.state = "checking"
        self._show()
        self._timer.start()

    def _read(self):
        try:
            chunk = self.child.stdout.read()
        except (OSError, ValueError):
            chunk = None
        if chunk:
            self._buffer += chunk
        while b"\n" in self._buffer:
            line, self._buffer = self._buffer.split(b"\n", 1)
            if self.state == "checking":
                try:
                    first = json.loads(line)
                except ValueError:
                    continue
                self.state, self.cache = first.get("state", "?"), first.get("cache")
                if self.state == "uncached":
                    self._numpy(f"the kernel cache cannot be written ({self.cache})", notice("uncached", self.cache))
                elif self.state == "off":
                    self._numpy("numba is not available")
                else:
                    sys.stderr.write(notice(self.state, self.cache))
                    self._show()

    def _poll(self):
        if self.child is not None and self.state in ("checking", "cached", "compiling"):
            if self._streaming:
                self._read()
            rc = self.child.poll()
            if rc is not None:
                self._read()
                self.child.stdout.close()
                if rc == 0 and self.state in ("cached", "compiling"):
                    self.state = "loading"
                    self._timer.setInterval(LOAD_POLL_MS)  # the load's steps come at shorter intervals
                    self._show()
                elif self.state not in ("numpy",):
                    self._numpy(f"the kernels' process failed (exit {rc})")
            return
        if self.state == "loading" and self.idle():
            self._switch_step()

    # the switch --------------------------------------------------------------------------------------------
    def idle(self) -> bool:
        """Nothing renders or computes and nobody drags: no job alive or held, no pending update, no mouse
        button down."""
        win = self.win
        if win is None or workers._ALIVE or workers._DEFERRED or workers._HOLDS[0]:
            return False
        if QApplication.mouseButtons() != Qt.NoButton or win.viewport.dragging:
            return False
        return getattr(win, "_job", None) is None and not getattr(win, "_pending", None)

    def _switch_step(self):
        """One idle moment of the switch: the next steps of the load (schemes.kernel_steps), as many as fit
        in SLICE_MS (at least one), then back to the event loop; the last step loads the kernels, and the
        engine uses them from then on."""
        if self._steps is None:
            from subdivstudio.schemes import kernel_steps

            self._steps = kernel_steps.steps()
        t0 = time.perf_counter()
        loaded = None
        try:
            while self._steps:
                what, call = self._steps.pop(0)
                value = call()
                if not self._steps:
                    loaded = bool(value)
                if (time.perf_counter() - t0) * 1000 >= SLICE_MS or not self.idle():
                    break
        except Exception as exc:  # noqa: BLE001 - the numpy forms stay
            self.stalls_ms.append((time.perf_counter() - t0) * 1000)
            self._steps = []
            self._numpy(f"the kernels did not load ({what}: {type(exc).__name__}: {exc})")
            return
        self.stalls_ms.append((time.perf_counter() - t0) * 1000)
        if self._steps:
            return
        self._timer.stop()
        if loaded:
            glr.use_kernels(True)
            self.state, self.reason = "fast", ""
            self._show()
        else:
            from subdivstudio.schemes import kernels

            st = kernels.status()
            self._numpy(
                "the kernels did not load from the cache ("
                + ", ".join(f"{k}: {v}" for k, v in st.items() if k in ("linear", "kappa"))
                + ")"
            )

    def _numpy(self, reason: str, say: str = ""):
        self._timer.stop()
        self.state, self.reason = "numpy", reason
        if say:
            sys.stderr.write(say)
        self._show()

    def _show(self):
        if self.state == "fast":
            text, tip = FAST, "The engine refines closed polygons with the compiled kernels (numba)."
        elif self.state == "numpy":
            text, tip = NUMPY, f"The engine uses its numpy forms: {self.reason}."
        elif self.state == "compiling":
            text, tip = (
                NUMPY + " (kernels compiling)",
                (
                    "The fast kernels are being compiled in a separate "
                    "process (first start of this version only); the "
                    "studio switches to them when they are ready."
                ),
            )
        else:
            text, tip = (
                NUMPY + " (kernels on their way)",
                (
                    "The fast kernels are being loaded in a separate "
                    "process; the studio switches to them when "
                    "nothing is drawing."
                ),
            )
        self.label.setText(text)
        self.label.setToolTip(tip)
