"""The kernel cache is verified before its code runs, and a stuck lock holder is not waited for
(schemes/jit_cache.py).  Found at 90eb35f: 512 zero bytes in the kappa kernel's .nbc made every later run
die with SIGSEGV; a flipped bit made a refine hang; a data file copied from the other kernel gave a
permanent "No matching definition"; a SIGSTOPped process holding the lock made the others wait 123 s."""

import importlib.util
import os
import signal
import time
from pathlib import Path

import pytest

from tests.schemes.test_kernel_safety import _lock_held, cache_files, finish, start

pytestmark = pytest.mark.skipif(importlib.util.find_spec("numba") is None, reason="numba not installed")


def _warm(cache):
    """A cache holding both kernel families, written by one worker."""
    finish(start(cache, "--threads", "1"))
    return {f.name: f for f in cache_files(cache)}


def _damage(kind, files):
    kappa = [f for n, f in files.items() if "kappa" in n and n.endswith(".nbc")]
    other = [f for n, f in files.items() if "kappa" not in n and n.endswith(".nbc")]
    assert kappa and other
    target = kappa[0]
    data = bytearray(target.read_bytes())
    if kind == "zeros":
        at = len(data) // 2
        data[at : at + 512] = bytes(512)
    elif kind == "bit":
        data[len(data) * 2 // 3] ^= 0x10
    else:  # the data file of another kernel, copied over
        data = bytearray(other[0].read_bytes())
    target.write_bytes(bytes(data))


@pytest.mark.parametrize("kind", ["zeros", "bit", "copied"])
def test_a_damaged_cache_file_is_compiled_anew_never_run(tmp_path, kind):
    _damage(kind, _warm(tmp_path))
    r = finish(start(tmp_path, "--threads", "1", "--only", "kappa"), ("kappa",))
    assert r["status"]["kappa"] == "ready (compiled)"
    r = finish(start(tmp_path, "--threads", "1", "--only", "kappa"), ("kappa",))
    assert r["status"]["kappa"] == "ready (cache)"  # the entry was written afresh


def test_every_cache_file_has_its_checksum(tmp_path):
    files = _warm(tmp_path)
    index = sorted(p for p in Path(tmp_path).rglob("*.nbi"))
    assert index and all(Path(str(f) + ".sha256").is_file() for f in [*files.values(), *index])


def test_a_stopped_lock_holder_is_named_and_not_waited_for(tmp_path):
    p = start(tmp_path, "--announce", "--only", "linear")
    try:
        assert p.stdout.readline().strip() == "compiling"
        deadline = time.monotonic() + 60
        while not _lock_held(tmp_path) and p.poll() is None and time.monotonic() < deadline:
            time.sleep(0.02)
        assert p.poll() is None, "the worker finished before it could be stopped"
        os.kill(p.pid, signal.SIGSTOP)
        q = start(tmp_path, "--threads", "1", "--only", "linear")
        out, err = q.communicate(timeout=60)  # far below the lock's 120 s timeout
        assert q.returncode == 0, err[-2000:]
        assert f"locked by process {p.pid}, which is stopped; compiling in memory" in err
        assert '"linear": "ready (compiled)"' in out
    finally:
        os.kill(p.pid, signal.SIGKILL)
        p.communicate()
