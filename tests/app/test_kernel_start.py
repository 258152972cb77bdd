"""The first start on a machine: while the kernels compile, a splash says so and counts the seconds
(the event loop runs: the compile is in a child process); on a warm cache nothing is shown.  The cache
directories of other kernel versions are pruned after a month unused."""
import os
import sys
import time

import pytest

pytest.importorskip("pytestqt")
from qtpy.QtCore import QTimer  # noqa: E402
from qtpy.QtWidgets import QApplication, QSplashScreen  # noqa: E402

from subdivstudio.app.qt import kernel_start  # noqa: E402
from subdivstudio.schemes import jit, kernels  # noqa: E402


@pytest.fixture
def unfrozen(monkeypatch):
    monkeypatch.setattr(jit, "_frozen", jit._frozen)        # prepare_kernels freezes; restored after


def splashes():
    return [w for w in QApplication.topLevelWidgets()
            if isinstance(w, QSplashScreen) and w.objectName() == "kernel-splash" and w.isVisible()]


def test_cold_cache_shows_a_counting_splash_while_a_child_compiles(qtbot, unfrozen, monkeypatch, tmp_path):
    monkeypatch.setattr(kernels, "AVAILABLE", True)
    monkeypatch.setattr(kernels, "cached", lambda: False)
    monkeypatch.setattr(kernels, "cache_dir", lambda: tmp_path)
    done = tmp_path / "child-ran"
    child = [sys.executable, "-c", f"import time, pathlib; time.sleep(2.5); pathlib.Path({str(done)!r}).touch()"]
    seen = []

    def look():
        seen.append([s.message() for s in splashes()])
    timers = [QTimer.singleShot(ms, look) for ms in (300, 2200)]
    assert timers == [None, None]
    t0 = time.monotonic()
    st = kernel_start.prepare_kernels(QApplication.instance(), command=child)
    assert time.monotonic() - t0 >= 2.5 and done.exists()            # it waited for the child
    assert len(seen) == 2 and all(len(m) == 1 for m in seen), seen      # the event loop ran meanwhile
    assert "Preparing the fast kernels" in seen[0][0] and "first start of this version only" in seen[0][0]
    secs = [int(m[0].rsplit("...", 1)[1].split()[0]) for m in seen]
    assert secs[0] <= 1 and secs[1] >= 1 and secs[1] > secs[0]          # the counter counts
    assert splashes() == []
    assert jit.frozen() and set(st) >= {"linear", "kappa"}


def test_the_splash_says_every_start_when_the_cache_is_off(qtbot, unfrozen, monkeypatch):
    """With the cache off, no child runs (it could keep nothing) and the splash says what the notice says."""
    monkeypatch.setattr(kernels, "AVAILABLE", True)
    monkeypatch.setattr(kernels, "cached", lambda: False)
    monkeypatch.setattr(kernels, "cache_dir", lambda: None)
    seen = []
    monkeypatch.setattr(kernels, "warm_up", lambda: seen.append([s.message() for s in splashes()]) or {"x": 1})
    monkeypatch.setattr(kernel_start.subprocess, "Popen", None)            # would raise if called
    assert kernel_start.prepare_kernels(QApplication.instance()) == {"x": 1}
    assert len(seen) == 1 and len(seen[0]) == 1, seen
    assert "at every start" in seen[0][0] and "first start" not in seen[0][0]
    assert splashes() == []


def test_warm_cache_shows_nothing(qtbot, unfrozen, monkeypatch):
    monkeypatch.setattr(kernels, "cached", lambda: True)
    seen = []
    QTimer.singleShot(0, lambda: seen.append(splashes()))
    kernel_start.prepare_kernels(QApplication.instance(), command=[sys.executable, "-c", "raise SystemExit(1)"])
    qtbot.wait(20)
    assert seen == [[]] and splashes() == []


@pytest.mark.skipif(not jit.AVAILABLE, reason="numba is not installed: there is no kernel cache")
def test_old_cache_directories_are_pruned(monkeypatch, tmp_path):
    monkeypatch.setenv("SUBDIV_KERNEL_CACHE", str(tmp_path))
    current = jit.cache_dir()
    current.mkdir(parents=True)
    old_time = time.time() - 40 * 86400
    old = tmp_path / "0.1.0-numba0.60.0-py311-0123456789abcdef"
    recent = tmp_path / "0.1.9-numba0.60.0-py311-fedcba9876543210"
    foreign = tmp_path / "my-notes"
    for d in (old, recent, foreign):
        d.mkdir()
        (d / "x.nbi").write_bytes(b"x")
    for d in (old, foreign, current):
        os.utime(d, (old_time, old_time))
    removed = jit.prune()
    assert removed == [old]
    assert not old.exists() and recent.exists() and foreign.exists() and current.exists()
    assert current.stat().st_mtime > time.time() - 60                    # used now: touched


def test_the_notice_says_when_the_kernels_will_be_compiled_at_every_start(tmp_path, monkeypatch):
    from subdivstudio.app.qt import kernel_start
    once = kernel_start.notice(tmp_path / "cache" / "tag")
    assert "first start of this version only" in once and "every start" not in once
    off = kernel_start.notice(None)
    assert "every start" in off and "SUBDIV_KERNEL_CACHE" in off and "first start" not in off
    monkeypatch.setattr(kernel_start.os, "access", lambda p, mode: False)     # a read-only cache folder
    ro = kernel_start.notice(tmp_path / "cache" / "tag")
    assert f"cannot be written ({tmp_path / 'cache' / 'tag'})" in ro and "every start" in ro
