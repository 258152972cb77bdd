"""The ways compiled kernels can crash, each run in fresh processes (docs/kernels.md): several
processes starting on a cold cache at once, a process killed in the middle of compiling, a corrupted cache,
a different thread count or threading layer from one run to the next, an unwritable cache directory and a
read-only package, two threads refining at once, and the studio starting on a busy machine.  A crash
shows as a negative return code (-11 SIGSEGV, -6 SIGABRT); every run must also give the numpy forms'
points to 1e-12.  Not timing tests."""

import importlib.util
import json
import os
import shutil
import signal
import subprocess
import sys
import time
from pathlib import Path

import pytest

from subdivstudio.schemes import jit

ROOT = Path(__file__).resolve().parents[2]
pytestmark = pytest.mark.skipif(importlib.util.find_spec("numba") is None, reason="numba not installed")


def env_for(cache, **extra):
    env = {k: v for k, v in os.environ.items() if not k.startswith(("NUMBA_", "SUBDIV_NO_NUMBA"))}
    env.update(SUBDIV_KERNEL_CACHE=str(cache), PYTHONFAULTHANDLER="1", **extra)
    return env


def start(cache, *args, cwd=ROOT, **extra):
    return subprocess.Popen(
        [sys.executable, "-m", "tests.schemes.kernel_worker", *args],
        cwd=cwd,
        env=env_for(cache, **extra),
        stdout=subprocess.PIPE,
        stderr=subprocess.PIPE,
        text=True,
    )


def finish(proc, used=("linear", "kappa"), timeout=180):
    out, err = proc.communicate(timeout=timeout)
    assert proc.returncode == 0, f"worker exited with {proc.returncode}:\n{err[-3000:]}"
    report = json.loads(out.strip().splitlines()[-1])
    assert report["results"] > 0 and report["max_error"] < 1e-12, report
    assert all(report["status"][name].startswith("ready") for name in used), report
    return report


def cache_files(cache):
    return sorted(p for p in Path(cache).rglob("*") if p.suffix in (".nbi", ".nbc"))


@pytest.fixture(scope="module")
def shared_cache(tmp_path_factory):
    return tmp_path_factory.mktemp("kernel-cache")


def test_processes_starting_together_on_a_cold_cache(shared_cache):
    """Three processes, two threads each, on an empty cache: one compiles, the others wait for its lock
    and load what it wrote (or compile themselves); none crashes, all agree with numpy."""
    procs = [start(shared_cache) for _ in range(3)]
    reports = [finish(p) for p in procs]
    assert len(cache_files(shared_cache)) == 4  # one index and one data file per kernel
    assert any("cache" in r["status"]["linear"] for r in reports)


def test_thread_count_and_threading_layer_change_between_runs(shared_cache):
    """The cache written by runs with the default thread count serves a run with NUMBA_NUM_THREADS=1 and
    NUMBA_THREADING_LAYER=workqueue, three threads refining at once (no kernel is parallel)."""
    finish(start(shared_cache, "--threads", "1"))
    r = finish(start(shared_cache, "--threads", "3", NUMBA_NUM_THREADS="1", NUMBA_THREADING_LAYER="workqueue"))
    assert r["status"]["linear"] == "ready (cache)" and r["status"]["kappa"] == "ready (cache)"


def test_no_index_leaves_its_buffer(tmp_path):
    """With numba's bounds checking on, every array access of both kernels is checked (an index outside a
    buffer would raise IndexError instead of corrupting memory) on tiny and multi-block polygons."""
    finish(start("off", "--threads", "1", NUMBA_BOUNDSCHECK="1"))


def _lock_held(path):
    import fcntl

    lock = next(Path(path).rglob(".lock"), None)
    if lock is None:
        return False
    with open(lock, "rb") as f:
        try:
            fcntl.flock(f, fcntl.LOCK_EX | fcntl.LOCK_NB)
        except OSError:
            return True
        fcntl.flock(f, fcntl.LOCK_UN)
        return False


@pytest.mark.skipif(sys.platform == "win32", reason="kill -9 and flock are POSIX")
def test_killed_while_compiling_then_corrupted_cache(tmp_path):
    """kill -9 while a process compiles (it holds the cache lock): the next run works.  Then the cache
    files are truncated and filled with garbage: the next run compiles anew and rewrites them."""
    lin = ("linear",)
    p = start(tmp_path, "--announce", "--only", "linear")
    assert p.stdout.readline().strip() == "compiling"
    deadline = time.monotonic() + 60
    while not _lock_held(tmp_path) and p.poll() is None and time.monotonic() < deadline:
        time.sleep(0.02)
    time.sleep(0.5)
    assert p.poll() is None, "the worker finished before it could be killed"
    p.send_signal(signal.SIGKILL)
    p.communicate()
    assert p.returncode == -signal.SIGKILL
    finish(start(tmp_path, "--threads", "1", "--only", "linear"), lin)
    files = cache_files(tmp_path)
    assert len(files) == 2
    for f in files:
        data = f.read_bytes()
        f.write_bytes(data[: len(data) // 2] if f.suffix == ".nbc" else os.urandom(64))
    r = finish(start(tmp_path, "--threads", "1", "--only", "linear"), lin)
    assert r["status"]["linear"] == "ready (compiled)"
    r = finish(start(tmp_path, "--threads", "1", "--only", "linear"), lin)
    assert r["status"]["linear"] == "ready (cache)"  # the broken entry was written afresh


LOADS = (("--load-only",), ("--load-only", "--steps"))  # at once, and in the studio's steps


@pytest.mark.skipif(sys.platform == "win32", reason="flock is POSIX")
def test_the_studios_load_never_compiles(tmp_path):
    """The studio's switch (kernels.load_cached after freeze): on an empty cache it loads nothing, writes
    nothing and the numpy forms compute; while another process holds the cache's lock (it is writing) it
    does not wait and loads nothing; once the child has filled the cache it loads both kernels; from a
    corrupted cache it loads nothing and rewrites nothing.  Every run agrees with numpy to 1e-12.  Each
    load runs both at once and in the studio's steps (schemes.kernel_steps)."""
    import fcntl

    for mode in LOADS:
        r = finish(start(tmp_path, *mode), used=())
        assert r["loaded"] is False and r["status"]["linear"] == r["status"]["kappa"] == "cold"
        assert cache_files(tmp_path) == []
    child = subprocess.run(
        [sys.executable, "-m", "subdivstudio.schemes.prepare"],
        cwd=ROOT,
        env=env_for(tmp_path),
        capture_output=True,
        text=True,
        timeout=240,
    )
    first, last = (json.loads(line) for line in child.stdout.strip().splitlines())
    assert child.returncode == 0 and first["state"] == "compiling" and last["linear"] == "ready (compiled)"
    assert len(cache_files(tmp_path)) == 4
    lock = next(tmp_path.rglob(".lock"))
    with open(lock, "rb") as held:
        fcntl.flock(held, fcntl.LOCK_EX)
        for mode in LOADS:
            t0 = time.monotonic()
            r = finish(start(tmp_path, *mode), used=())
            assert r["loaded"] is False and r["status"]["linear"] == "cold"
            assert time.monotonic() - t0 < jit.LOCK_TIMEOUT / 4  # it did not wait for the lock
        fcntl.flock(held, fcntl.LOCK_UN)
    for mode in LOADS:
        r = finish(start(tmp_path, *mode))
        assert r["loaded"] is True and r["status"]["linear"] == r["status"]["kappa"] == "ready (cache)"
    for f in cache_files(tmp_path):
        data = f.read_bytes()
        f.write_bytes(data[: len(data) // 2] if f.suffix == ".nbc" else os.urandom(64))
    broken = {f: f.read_bytes() for f in cache_files(tmp_path)}
    for mode in LOADS:
        r = finish(start(tmp_path, *mode), used=())
        assert r["loaded"] is False and "ready" not in r["status"]["linear"] + r["status"]["kappa"]
        assert {f: f.read_bytes() for f in cache_files(tmp_path)} == broken


def test_read_only_package_and_unwritable_cache(tmp_path):
    """An installed, read-only package (a copy, write permission removed) and a cache directory that
    cannot be created (below a regular file): the kernels compile in memory, nothing is written."""
    pkg = tmp_path / "site" / "subdivstudio"
    shutil.copytree(ROOT / "subdivstudio", pkg, ignore=shutil.ignore_patterns("__pycache__"))
    before = sorted(p.relative_to(pkg) for p in pkg.rglob("*"))
    for p in [pkg, *pkg.rglob("*")]:
        p.chmod(p.stat().st_mode & ~0o222)
    blocker = tmp_path / "not-a-directory"
    blocker.write_text("")
    try:
        p = start(
            blocker / "cache",
            "--threads",
            "1",
            "--only",
            "kappa",
            cwd=tmp_path,
            PYTHONPATH=f"{tmp_path / 'site'}{os.pathsep}{ROOT}",
            PYTHONDONTWRITEBYTECODE="1",
        )
        r = finish(p, ("kappa",))
        assert r["status"]["kappa"] == "ready (compiled)"
        assert sorted(p.relative_to(pkg) for p in pkg.rglob("*")) == before
        assert r["module"].startswith(str(pkg))
    finally:
        for p in [pkg, *pkg.rglob("*")]:
            p.chmod(p.stat().st_mode | 0o200)


@pytest.mark.skipif(not os.environ.get("DISPLAY"), reason="needs an X display (pytest-xvfb provides one)")
def test_studio_starts_on_a_busy_machine(tmp_path):
    """Two CPU-bound processes run while the studio starts and takes a screenshot.  First on a cold kernel
    cache: the window opens on the numpy forms, the child compiles in the background (the notice says
    so) and the studio exits after its screenshot without waiting for it; the child goes on and fills the
    cache.  Then on the warm cache: no notice, and the studio switches to the kernels loaded from the
    cache before its screenshot.  Each start must exit 0 and draw its first frame."""
    notice = "compiling the fast kernels"
    cache = tmp_path / "cache"
    hogs = [subprocess.Popen([sys.executable, "-c", "while True: pass"]) for _ in range(2)]
    try:
        for i in range(2):
            shot, times = tmp_path / f"studio-{i}.png", tmp_path / f"times-{i}.json"
            p = subprocess.run(
                [sys.executable, "-m", "subdivstudio", "studio", "--screenshot", str(shot)],
                cwd=ROOT,
                env=env_for(cache, SUBDIV_START_TIMES=str(times)),
                capture_output=True,
                text=True,
                timeout=240,
            )
            assert p.returncode == 0, f"start {i}: exit {p.returncode}\n{p.stderr[-3000:]}"
            assert shot.stat().st_size > 10000
            assert (notice in p.stderr) == (i == 0), p.stderr[-3000:]
            t = json.loads(times.read_text())
            assert "first_frame" in t  # nothing the first frame does not need came before it
            later = {"numba", "llvmlite", "scipy.optimize", "scipy.signal", "matplotlib.figure", "matplotlib.pyplot"}
            assert not later & set(t["loaded"]), t["loaded"]
            if i == 0:
                deadline = time.monotonic() + 240  # the child outlives the studio: wait for it
                while (len(cache_files(cache)) < 4 or _lock_held(cache)) and time.monotonic() < deadline:
                    time.sleep(0.2)
            else:
                assert t["kernels"][1] == "fast", t
            entries = sorted(f.name.split("-")[0] for f in cache.glob("*/*.nbi"))
            assert entries == ["fused.kappa_levels", "fused.polyphase_levels"]
    finally:
        for h in hogs:
            h.kill()
            h.wait()
