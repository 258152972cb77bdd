"""The kernels never delay the window (app.qt.kernel_start): it opens on the numpy forms, a child process
says what it does (loads or compiles) and the studio says it; once the child has exited the studio loads the
kernels on its GUI thread at a moment when no job runs and nothing renders, then the engine uses them.  A
cache that is off, a child that fails, a cache that cannot be written: the numpy forms, said.  The children
here are stand-ins that print what the real one prints (schemes/prepare.py); the real one runs in
tests/schemes/test_kernel_safety.py.  The cache directories of other kernel versions are pruned after a
month unused."""

import json
import os
import sys
import threading
import time

import pytest

pytest.importorskip("pytestqt")

from subdivstudio.app.qt import kernel_start, workers  # noqa: E402
from subdivstudio.app.qt.main_window import MainWindow  # noqa: E402
from subdivstudio.app.session_io import DEFAULT_SESSION  # noqa: E402
from subdivstudio.schemes import glr, jit, kernels  # noqa: E402
from .window_helpers import WAIT, dispose  # noqa: E402


def child(state, seconds=0.3, rc=0, cache="/nowhere"):
    """A stand-in for ``python -m subdivstudio.schemes.prepare``: its first line, then ``seconds``, then exit."""
    first = json.dumps({"state": state, "cache": cache})
    return [
        sys.executable,
        "-c",
        f"import time; print({first!r}, flush=True); time.sleep({seconds}); raise SystemExit({rc})",
    ]


@pytest.fixture
def switch_env(monkeypatch):
    """The engine's and jit's process state restored after; a fake load that records its moment."""
    monkeypatch.setattr(glr, "_use_kernels", glr._use_kernels)
    monkeypatch.setattr(jit, "_frozen", jit._frozen)
    for var in ("SUBDIV_NO_NUMBA", "NUMBA_DISABLE_JIT", "SUBDIV_KERNEL_CACHE"):
        monkeypatch.delenv(var, raising=False)
    loads = []

    def load_cached():
        loads.append(
            {
                "thread": threading.current_thread() is threading.main_thread(),
                "frozen": jit.frozen(),
                "jobs": len(workers._ALIVE) + len(workers._DEFERRED),
                "held": workers._HOLDS[0],
                "engine_on": glr._use_kernels,
            }
        )
        return True

    monkeypatch.setattr(kernels, "load_cached", load_cached)
    return loads


def window(qtbot, switch):
    w = MainWindow(ask_on_close=False)
    switch.attach(w)
    w.load(DEFAULT_SESSION)
    with qtbot.waitExposed(w, timeout=WAIT):
        w.show()
    return w


def test_the_window_opens_on_numpy_and_switches_when_nothing_runs(qtbot, switch_env):
    switch = kernel_start.KernelSwitch(command=child("cached", seconds=0.5))
    assert glr._use_kernels is False  # before the window exists
    w = window(qtbot, switch)
    try:
        assert switch.label.text().startswith(kernel_start.NUMPY)
        t0 = time.monotonic()
        switch.start()
        assert time.monotonic() - t0 < 0.05  # nothing waits for the child
        qtbot.waitUntil(lambda: switch.state == "fast", timeout=WAIT)
        assert switch_env == [{"thread": True, "frozen": True, "jobs": 0, "held": 0, "engine_on": False}]
        assert glr._use_kernels is True and switch.label.text() == kernel_start.FAST
        assert switch.child.returncode == 0
    finally:
        dispose(qtbot, w)


def test_the_switch_waits_for_a_running_job(qtbot, switch_env):
    """A job still running when the child is done (an analysis, a panel render): the load waits for it."""
    switch = kernel_start.KernelSwitch(command=child("cached", seconds=0.1))
    w = window(qtbot, switch)
    gate = threading.Event()
    try:
        qtbot.waitUntil(lambda: not workers._ALIVE and not workers._HOLDS[0], timeout=WAIT)
        runner = workers.Runner(w)
        runner.start("slow", 0, lambda progress, cancel: gate.wait(20), lambda *a: None, lambda *a: None)
        switch.start()
        qtbot.waitUntil(lambda: switch.state == "loading", timeout=WAIT)
        qtbot.wait(600)
        assert switch.state == "loading" and switch_env == [] and glr._use_kernels is False
        gate.set()
        qtbot.waitUntil(lambda: switch.state == "fast", timeout=WAIT)
        assert switch_env[0]["jobs"] == 0
    finally:
        gate.set()
        dispose(qtbot, w)


def test_the_load_comes_in_short_steps_each_at_an_idle_moment(qtbot, switch_env, monkeypatch):
    """The real steps (schemes.kernel_steps: numba's import, its runtime and registries, the load) run a
    few at a time at idle moments; a job started between two of them holds the rest until it ends; the
    engine switches after the last one only."""
    from subdivstudio.schemes import kernel_steps

    real = kernel_steps.steps()
    seen, gate = [], threading.Event()
    switch = kernel_start.KernelSwitch(command=child("cached", seconds=0.1))
    w = window(qtbot, switch)

    def step(i, what, call):
        def run():
            seen.append((i, switch.idle(), glr._use_kernels, threading.current_thread() is threading.main_thread()))
            value = call()
            if i == 3:  # a job begins between two steps: the rest wait for it
                runner.start("slow", 0, lambda progress, cancel: gate.wait(20), lambda *a: None, lambda *a: None)
            return value

        return what, run

    monkeypatch.setattr(kernel_steps, "steps", lambda: [step(i, *st) for i, st in enumerate(real)])
    runner = workers.Runner(w)
    try:
        qtbot.waitUntil(lambda: not workers._ALIVE and not workers._HOLDS[0], timeout=WAIT)
        switch.start()
        qtbot.waitUntil(lambda: len(seen) >= 4, timeout=WAIT)
        qtbot.wait(400)
        assert len(seen) == 4 and switch.state == "loading"  # held by the job
        gate.set()
        qtbot.waitUntil(lambda: switch.state == "fast", timeout=WAIT)
        assert [i for i, *_ in seen] == list(range(len(real)))
        assert all(idle and not on and gui for _, idle, on, gui in seen)  # each at an idle moment, engine off
        assert 2 <= len(switch.stalls_ms) <= len(real)  # the job's end began another moment
        assert switch_env[0]["frozen"] and glr._use_kernels is True
    finally:
        gate.set()
        dispose(qtbot, w)


def test_a_step_that_fails_leaves_the_numpy_forms_and_says_which(qtbot, switch_env, monkeypatch):
    from subdivstudio.schemes import kernel_steps

    def broken():
        raise ImportError("no such registry")

    monkeypatch.setattr(kernel_steps, "steps", lambda: [("a step", lambda: None), ("the registries", broken)])
    switch = kernel_start.KernelSwitch(command=child("cached", seconds=0.1))
    w = window(qtbot, switch)
    try:
        switch.start()
        qtbot.waitUntil(lambda: switch.state == "numpy", timeout=WAIT)
        assert "the registries: ImportError: no such registry" in switch.reason
        assert glr._use_kernels is False and switch_env == [] and switch.label.text() == kernel_start.NUMPY
    finally:
        dispose(qtbot, w)


def test_a_cold_cache_is_said_and_the_window_computes_meanwhile(qtbot, switch_env, capsys):
    switch = kernel_start.KernelSwitch(command=child("compiling", seconds=2.0))
    w = window(qtbot, switch)
    try:
        switch.start()
        qtbot.waitUntil(lambda: switch.state == "compiling", timeout=WAIT)
        assert "compiling the fast kernels" in capsys.readouterr().err
        assert "kernels compiling" in switch.label.text() and switch_env == []
        levels = w.session.levels + 1
        w.session.set_levels(levels)  # the window computes while the child compiles
        qtbot.waitUntil(
            lambda: (
                w.results is not None
                and w.results.curve is not None
                and len(w.results.curve.Q) == len(w.session.points) << levels
            ),
            timeout=WAIT,
        )
        assert switch.state == "compiling"
        qtbot.waitUntil(lambda: switch.state == "fast", timeout=WAIT)
        assert len(switch_env) == 1
    finally:
        dispose(qtbot, w)


@pytest.mark.parametrize("how", ["failed", "uncached", "off-env"])
def test_no_kernels_means_numpy_forms_said(qtbot, switch_env, monkeypatch, capsys, how):
    if how == "off-env":
        monkeypatch.setenv("SUBDIV_KERNEL_CACHE", "off")
        monkeypatch.setattr(kernel_start.subprocess, "Popen", None)  # would raise if called
        command = None
    else:
        command = child("compiling", rc=3) if how == "failed" else child("uncached", cache="/ro/cache")
    switch = kernel_start.KernelSwitch(command=command)
    w = window(qtbot, switch)
    try:
        switch.start()
        qtbot.waitUntil(lambda: switch.state == "numpy", timeout=WAIT)
        qtbot.wait(300)
        assert switch_env == [] and glr._use_kernels is False
        assert switch.label.text() == kernel_start.NUMPY
        err = capsys.readouterr().err
        if how == "failed":
            assert "exit 3" in switch.reason
        elif how == "uncached":
            assert "/ro/cache" in switch.reason and "cannot be written (/ro/cache)" in err
        else:
            assert "is off (SUBDIV_KERNEL_CACHE)" in err and switch.child is None
    finally:
        dispose(qtbot, w)


def test_the_notice_says_what_happens_to_the_kernels(tmp_path):
    cold = kernel_start.notice("compiling", tmp_path)
    assert "first start of this version only" in cold and "numpy forms meanwhile" in cold
    off = kernel_start.notice("uncached", None)
    assert "is off (SUBDIV_KERNEL_CACHE)" in off and "SUBDIV_KERNEL_CACHE to a writable folder" in off
    ro = kernel_start.notice("uncached", tmp_path / "tag")
    assert f"cannot be written ({tmp_path / 'tag'})" in ro
    assert kernel_start.notice("cached", tmp_path) == ""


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
    assert current.stat().st_mtime > time.time() - 60  # used now: touched
