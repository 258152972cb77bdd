"""When a studio start reaches its milestones, for the start benchmarks (bench/starts.py,
docs/performance.md): with ``SUBDIV_START_TIMES=FILE`` in the environment, ``run`` writes FILE as JSON
``{"first_frame": T, "panels": T, "kernels": [T, STATE]}`` with T wall-clock times (``time.time()``).

- ``first_frame``: the end of the viewport's first render after the window was shown, in the event loop
  (from then on the window answers input);
- ``panels``: the first moment every analysis panel on screen shows its picture and no job is left;
- ``kernels``: when the kernel switch settled (app.qt.kernel_start: "fast" or "numpy").

Without the variable nothing is recorded."""
from __future__ import annotations

import json
import os
import time

from qtpy.QtCore import QObject, QTimer

from ..fileio import atomic_write
from . import workers

POLL_MS = 20


class StartTimes(QObject):
    def __init__(self, win, path):
        super().__init__(win)
        self.win, self.path, self.times = win, path, {}
        self._shown = False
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
            self._mark("first_frame", time.time())

    def _poll(self):
        win = self.win
        if "first_frame" in self.times and "panels" not in self.times and not workers._ALIVE \
                and not workers._DEFERRED and not workers._HOLDS[0] and win._job is None and not win._pending:
            panels = [p for p in win.panels.values() if p.isVisible()]
            if panels and all(p.view.image is not None or p.view.message for p in panels):
                self._mark("panels", time.time())
        switch = next((c for c in win.children() if type(c).__name__ == "KernelSwitch"), None)
        if switch is not None and switch.state in ("fast", "numpy") and "kernels" not in self.times:
            self._mark("kernels", [time.time(), switch.state])
        if {"panels", "kernels"} <= set(self.times):
            self._timer.stop()

    def _mark(self, key, value):
        self.times[key] = value
        try:
            atomic_write(self.path, json.dumps(self.times))
        except (OSError, ValueError):
            pass
