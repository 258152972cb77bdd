"""When a studio start reaches its milestones, for the start benchmarks (bench/starts.py,
docs/performance.md): with ``SUBDIV_START_TIMES=FILE`` in the environment, ``run`` writes FILE as JSON
``{"first_frame": T, "panels": T, "kernels": [T, STATE], "loaded": [...]}`` with T wall-clock times
(``time.time()``), ``loaded`` the modules of WATCH imported at the first frame and ``first_frame_cpu`` the
CPU seconds (user + system, all threads) the process had used by then: on a loaded machine the wall times
stretch with the load, the CPU much less.

- ``first_frame``: the end of the viewport's first render after the window was shown, in the event loop
  (from then on the window answers input);
- ``panels``: the first moment every analysis panel on screen shows its picture and no job is left;
- ``kernels``: when the kernel switch settled (app.qt.kernel_start: "fast" or "numpy").

Without the variable nothing is recorded."""

from __future__ import annotations

import json
import os
import sys
import time

from qtpy.QtCore import QObject, QTimer

from ..fileio import atomic_write
from . import workers

POLL_MS = 20
#: what the first frame does not need (docs/performance.md): the kernels, the regularity's LP and
#: transforms, scipy.signal, matplotlib's figures (a module deferred by app/qt/deferred.py and not yet
#: used is not loaded)
WATCH = (
    "numba",
    "llvmlite",
    "scipy.optimize",
    "scipy.fft",
    "scipy.signal",
    "scipy.linalg",
    "matplotlib.figure",
    "matplotlib.pyplot",
    "matplotlib.backends.backend_agg",
    "pyvista",
    "vtkmodules",
    "matplotlib",
)


def _loaded(module) -> bool:
    loaded = getattr(type(module), "loaded", None)  # a deferred module's stand-in (app/qt/deferred.py)
    return loaded(module) if callable(loaded) else True


class StartTimes(QObject):
    def __init__(self, win, path):
        super().__init__(win)
        self.win, self.path, self.times = win, path, {}
        self._shown = False
        self._switch = None
        self._observer = win.viewport.plotter.ren_win.AddObserver("EndEvent", self._rendered)
        self._timer = QTimer(self, interval=POLL_MS)
        self._timer.timeout.connect(self._poll)
        self._timer.start()

    @classmethod
    def from_env(cls, win):
        path = os.environ.get("SUBDIV_START_TIMES")
        return cls(win, path) if path else None

    def _rendered(self, *_):
        if self.win.isVisible() and "first_frame" not in self.times:
            self.times["loaded"] = [m for m in WATCH if m in sys.modules and _loaded(sys.modules[m])]
            cpu = os.times()
            self.times["first_frame_cpu"] = cpu.user + cpu.system
            self._mark("first_frame", time.time())

    def _poll(self):
        win = self.win
        if (
            "first_frame" in self.times
            and "panels" not in self.times
            and not workers._ALIVE
            and not workers._DEFERRED
            and not workers._HOLDS[0]
            and win._job is None
            and not win._pending
        ):
            panels = [p for p in win.panels.values() if p.isVisible()]
            if panels and all(p.view.image is not None or p.view.message for p in panels):
                self._mark("panels", time.time())
        if self._switch is None:  # found once: a search of the window's children at each poll cost the start
            self._switch = next((c for c in win.children() if type(c).__name__ == "KernelSwitch"), None)
        switch = self._switch
        if switch is not None and switch.state in ("fast", "numpy") and "kernels" not in self.times:
            self.times["switch_ms"] = switch.stalls_ms
            self._mark("kernels", [time.time(), switch.state])
        if {"panels", "kernels"} <= set(self.times):
            self._timer.stop()

    def _mark(self, key, value):
        self.times[key] = value
        try:
            atomic_write(self.path, json.dumps(self.times))
        except (OSError, ValueError):
            pass
