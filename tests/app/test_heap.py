"""app/qt/heap.py: the collector's full collections are moved to the window's idle moments."""

import gc

from subdivstudio.app.qt import heap


class Cycle:
    def __init__(self):
        self.me = self


def test_settle_freezes_what_lives_and_stops_automatic_full_collections():
    before = gc.get_threshold()
    try:
        frozen = heap.settle()
        assert frozen == gc.get_freeze_count() > 1000
        assert gc.get_threshold()[2] == heap.NO_AUTO_FULL
        assert gc.get_threshold()[:2] == before[:2]  # young collections as before
    finally:
        heap.thaw()
    assert gc.get_freeze_count() == 0 and gc.get_threshold()[2] == 10


def test_idle_collector_collects_when_idle_and_never_while_busy(qtbot, monkeypatch):
    monkeypatch.setattr(heap, "IDLE_MS", 50)
    busy = [True]
    c = heap.IdleCollector(lambda: busy[0])
    keep = [Cycle() for _ in range(50)]
    gc.collect(1)
    gc.collect(1)  # survivors: now in the oldest generation
    del keep  # ... and garbage only a full collection frees
    c.poke()
    qtbot.wait(300)
    assert c.collections == 0  # busy: it waits
    busy[0] = False
    qtbot.waitUntil(lambda: c.collections == 1, timeout=2000)
    assert not any(isinstance(o, Cycle) for o in gc.get_objects())  # a full collection ran
    qtbot.wait(300)
    assert c.collections == 1  # once: nothing new since


def test_idle_collector_collects_at_once_when_garbage_has_piled_up(qtbot, monkeypatch):
    monkeypatch.setattr(heap, "FORCE_AFTER", 3)
    c = heap.IdleCollector(lambda: True)  # never idle
    for _ in range(3):
        gc.collect(1)
    c.poke()
    assert c.collections == 1
