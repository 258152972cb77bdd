"""The temporaries of the atomic writer (:mod:`fileio`): named beside their target, locked while written,
removed when stale.

A writer creates ``.<name>.<pid>.<random>.tmp`` in the target's folder and holds an advisory lock
(``flock``) on it until it has been renamed over the target (or removed).  A temporary left by a killed
writer is removed by the next write of the same target once it is both *unlocked* (the system releases
a dead process's locks) and *old* (not modified for :data:`STALE_AFTER` seconds).  A process id says
nothing here: a writer in another PID namespace (a container sharing the folder) or on another NFS
client has a pid this process cannot see, but its lock and its file's time are shared.
"""

from __future__ import annotations

import contextlib
import os
import re
import tempfile
import time
from pathlib import Path

try:
    import fcntl
except ImportError:  # pragma: no cover - no advisory locks: age alone decides
    fcntl = None

#: seconds a temporary must be left unmodified (and unlocked) before another writer removes it
STALE_AFTER = 600.0

_TEMP = re.compile(r"^\.(?P<name>.+)\.(?P<pid>\d+)\.[^.]+\.tmp$")


def make_temp(target: Path) -> tuple[int, str]:
    """(descriptor, path) of a new temporary beside ``target``, locked by this process."""
    fd, tmp = tempfile.mkstemp(prefix=f".{target.name}.{os.getpid()}.", suffix=".tmp", dir=target.parent)
    if fcntl is not None:
        with contextlib.suppress(OSError):  # a folder without locks: the age still protects
            fcntl.flock(fd, fcntl.LOCK_EX | fcntl.LOCK_NB)
    return fd, tmp


def _unlocked(path: str) -> bool:
    """Whether no process holds the lock of the temporary ``path`` (taking and dropping it)."""
    if fcntl is None:
        return True
    try:
        fd = os.open(path, os.O_RDONLY | getattr(os, "O_CLOEXEC", 0) | getattr(os, "O_NOFOLLOW", 0))
    except OSError:
        return False
    try:
        fcntl.flock(fd, fcntl.LOCK_EX | fcntl.LOCK_NB)
        return True
    except OSError:
        return False
    finally:
        os.close(fd)


def remove_stale_temps(folder: Path, name: str, now: float | None = None) -> int:
    """Remove the temporaries of ``name`` in ``folder`` that are unlocked and older than
    :data:`STALE_AFTER`; returns how many."""
    now = time.time() if now is None else now
    removed = 0
    try:
        entries = list(os.scandir(folder))
    except OSError:
        return 0
    for e in entries:
        m = _TEMP.match(e.name)
        if not m or m.group("name") != name:
            continue
        try:
            st = e.stat(follow_symlinks=False)
        except OSError:
            continue
        if now - st.st_mtime < STALE_AFTER or not _unlocked(e.path):
            continue
        with contextlib.suppress(OSError):
            os.unlink(e.path)
            removed += 1
    return removed
