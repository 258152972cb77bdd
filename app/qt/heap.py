"""Python's cyclic garbage collector, kept from freezing the window.

A full (generation 2) collection looks at every object the process holds; once the studio is up that is
about 330,000 (VTK's and Qt's wrappers, matplotlib, numba, the window), and one full collection took
about 250 ms on this machine's 2-core VM, holding the GIL: whichever thread triggers it, the GUI thread
waits (``make bench`` saw a 270 ms stall in the middle of a drag from one such collection on a panel
render thread).  Two measures:

* ``pause`` (the entry point, before its imports) and ``settle`` (once the window is built, before it
  shows): no collection during the start's imports; everything alive then is collected once and
  moved to the permanent generation (``gc.freeze``, as the CPython documentation suggests for
  long-lived processes), and the collector no longer starts full collections by itself.  The frozen
  objects are the libraries and the window, which live as long as the process; ``thaw`` gives them back
  before exit, so that they are finalized in order.
* ``IdleCollector`` (each window): the full collections the collector would have made now run on the
  GUI thread once the window has been idle for ``IDLE_MS`` (no update, no drag, nothing computing), when
  a pause (14-18 ms after a drag, bench/studio.py; about 100 ms for the garbage of many edits without
  a pause, mostly the panels' discarded matplotlib figures) cannot interrupt anything; or
  at once if ``FORCE_AFTER`` young collections have passed without one (a session of unbroken
  interaction never lets garbage pile up without bound).  Young collections stay automatic: they scan
  only new objects and take well under a millisecond."""

from __future__ import annotations

import gc

from qtpy.QtCore import QObject, QTimer

IDLE_MS = 1500
NO_AUTO_FULL = 1_000_000  # generation-2 threshold that the collector never reaches by itself
FORCE_AFTER = 2000  # young (generation-1) collections without a full one: collect anyway
_saved_threshold = None  # the generation-2 threshold ``settle`` replaced
_paused = [False]  # ``pause`` disabled the collector and ``settle`` has not resumed it yet


def pause() -> None:
    """No automatic collection until ``settle`` (the studio's entry point, before its imports): the
    imports of the start create hundreds of thousands of long-lived objects, and the collector,
    triggered by their allocations, scans them again and again (some 400 collections before the first
    frame); ``settle`` collects once and freezes them instead."""
    if gc.isenabled():
        gc.disable()
        _paused[0] = True


def settle() -> int:
    """Collect, freeze every object alive now and stop automatic full collections; returns how many
    objects were frozen.  After ``pause`` nothing is collected first: the collector is resumed and every
    object, the imports' little garbage included, frozen."""
    global _saved_threshold
    if _paused[0]:  # the start's imports: their garbage (some 2,000 objects, 0.4 MB) frozen with the rest
        gc.freeze()  # a full collection of every object alive would cost the first frame 0.1 s of CPU
        gc.enable()
        _paused[0] = False
    else:
        gc.collect()
        gc.freeze()
    t0, t1, t2 = gc.get_threshold()
    if _saved_threshold is None:
        _saved_threshold = t2
    gc.set_threshold(t0, t1, NO_AUTO_FULL)
    return gc.get_freeze_count()


def thaw() -> None:
    """Undo ``settle`` (before the interpreter exits)."""
    global _saved_threshold
    gc.unfreeze()
    if _saved_threshold is not None:
        t0, t1, _ = gc.get_threshold()
        gc.set_threshold(t0, t1, _saved_threshold)
        _saved_threshold = None
    gc.collect()


class IdleCollector(QObject):
    """Runs a full collection once ``busy()`` has been false for ``IDLE_MS`` after the last ``poke``."""

    def __init__(self, busy, parent=None):
        super().__init__(parent)
        self.busy = busy
        self.collections = 0
        self._timer = QTimer(self, singleShot=True, interval=IDLE_MS)
        self._timer.timeout.connect(self._idle)

    def poke(self):
        """Something happened: wait for quiet again (or collect now if garbage has piled up too long)."""
        if gc.get_count()[2] >= FORCE_AFTER:
            self._collect()
        self._timer.start()

    def _idle(self):
        if self.busy():
            self._timer.start()
            return
        if gc.get_count()[2] > 0:  # some young collection happened since the last full one
            self._collect()

    def _collect(self):
        gc.collect()
        self.collections += 1
