"""The kernels' disk cache, verified, and its lock (docs/kernels.md).

- Every file the cache writes (numba's index ``.nbi`` and data ``.nbc``) gets a checksum beside it
  (``<file>.sha256``: SHA-256 of the file's name and bytes), written after the file; the loader compares
  before numba unpickles anything.  A missing or different checksum is a cache miss: the kernel is
  compiled again and the entry rewritten.  So a damaged file (zeros written into machine code, one
  flipped bit, a data file copied from another kernel) never runs.
- The lock is :mod:`filelock`'s (``flock`` on ``<dir>/.lock``); its holder writes its pid to
  ``<dir>/.lock.owner``.  A waiter stops waiting at once when the holder is stopped (SIGSTOP, state
  ``T``), traced or a zombie, and after :data:`LOCK_TIMEOUT` seconds in any case; it then says so in one
  line naming the holder's pid and state and compiles in memory (no cache).  A killed holder releases
  the lock (the system closes its files).
"""

from __future__ import annotations

import contextlib
import hashlib
import logging
import os
import pickle
import time
from pathlib import Path

LOG = logging.getLogger("subdivstudio.kernels")

#: seconds to wait for another process's compile, then compile in memory
LOCK_TIMEOUT = 120.0
#: process states (Linux /proc/<pid>/stat) of a holder that will not release the lock soon
_STUCK = {"T": "stopped", "t": "stopped by a debugger", "Z": "a zombie", "X": "dead"}


def _digest(path: str, data: bytes) -> str:
    h = hashlib.sha256(os.path.basename(path).encode() + b"\0")
    h.update(data)
    return h.hexdigest()


def write_checked(path: str, data: bytes, open_for_write) -> None:
    """Write ``data`` to ``path`` (numba's rename-into-place writer), then its checksum beside it."""
    with open_for_write(path) as f:
        f.write(data)
    with open_for_write(path + ".sha256") as f:
        f.write(_digest(path, data).encode())


def read_checked(path: str) -> bytes | None:
    """The bytes of ``path`` if its checksum matches, else None (FileNotFoundError if it is missing)."""
    with open(path, "rb") as f:
        data = f.read()
    try:
        with open(path + ".sha256", "rb") as f:
            recorded = f.read().decode("ascii", "replace").strip()
    except OSError:
        return None
    return data if recorded == _digest(path, data) else None


def checked_file_class(caching):
    """numba's ``IndexDataCacheFile`` with every file checksummed (see the module docstring)."""

    class CheckedFile(caching.IndexDataCacheFile):
        def _load_index(self):
            try:
                raw = read_checked(self._index_path)
            except FileNotFoundError:
                return {}
            if raw is None:
                LOG.info("kernel cache index %s fails its checksum: compiling anew", self._index_path)
                return {}
            try:
                import io

                f = io.BytesIO(raw)
                version = pickle.load(f)
                if version != self._version:
                    return {}
                stamp, overloads = pickle.loads(f.read())
            except Exception:  # noqa: BLE001 - whatever it holds: not an index we wrote
                return {}
            return overloads if stamp == self._source_stamp else {}

        def _save_index(self, overloads):
            data = pickle.dumps(self._version, protocol=-1) + self._dump((self._source_stamp, overloads))
            write_checked(self._index_path, data, self._open_for_write)

        def _load_data(self, name):
            path = self._data_path(name)
            raw = read_checked(path)
            if raw is None:  # load() treats an OSError as a miss
                LOG.info("kernel cache file %s fails its checksum: compiling anew", path)
                raise OSError(f"{path} fails its checksum")
            return pickle.loads(raw)

        def _save_data(self, name, data):
            write_checked(self._data_path(name), self._dump(data), self._open_for_write)

    return CheckedFile


# the lock ---------------------------------------------------------------------------------------------


def holder(path: Path) -> tuple[int | None, str]:
    """(pid, state) of the process that last took the lock of ``path`` (state in words; "unknown" when
    its /proc entry is not visible, e.g. another PID namespace)."""
    try:
        pid = int((path / ".lock.owner").read_text().split()[0])
    except (OSError, ValueError, IndexError):
        return None, "unknown"
    try:
        stat = Path(f"/proc/{pid}/stat").read_text()
        code = stat[stat.rindex(")") + 2]
    except (OSError, ValueError, IndexError):
        return pid, "unknown"
    return pid, _STUCK.get(code, {"R": "running", "S": "sleeping", "D": "waiting for the disk"}.get(code, code))


@contextlib.contextmanager
def file_lock(path: Path | None, timeout: float | None = None):
    """Hold ``path/.lock`` (yields True), or yield False: no directory, no :mod:`filelock`, a holder that
    is stuck (stopped, a zombie) or not done within ``timeout`` (:data:`LOCK_TIMEOUT`)."""
    if path is None:
        yield False
        return
    try:
        import filelock

        lock = filelock.FileLock(str(path / ".lock"), thread_local=False)
    except (ImportError, OSError, TypeError):
        yield False
        return
    wait = LOCK_TIMEOUT if timeout is None else timeout
    deadline = time.monotonic() + wait
    while True:
        try:
            lock.acquire(timeout=min(0.25, max(0.0, deadline - time.monotonic())))
            break
        except filelock.Timeout:
            pid, state = holder(path)
            stuck = state in _STUCK.values()
            if stuck or time.monotonic() >= deadline:
                if timeout != 0.0:
                    why = f"which is {state}" if stuck else f"for over {wait:g} s (it is {state})"
                    LOG.warning(
                        "the kernel cache %s is locked by process %s, %s; compiling in memory",
                        path,
                        pid if pid is not None else "(unknown)",
                        why,
                    )
                yield False
                return
        except OSError:
            yield False
            return
    try:
        with contextlib.suppress(OSError):
            (path / ".lock.owner").write_text(f"{os.getpid()}\n")
        yield True
    finally:
        lock.release()
