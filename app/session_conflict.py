"""Saving a session that another studio (or an editor) changed on disk since it was opened: both are kept
(docs/limits.md).

:func:`stamp` is the SHA-256 of a session file's bytes as opened (or as last saved).  :func:`save`
compares the file's current bytes with it under a lock on the folder (``flock``, which concurrent savers
of the same folder through this function take too); if they differ, the file is left as it is, this
studio's session is written beside it as ``<name>.conflict-<UTC time>.json``, and
:class:`ConflictError` says where.  The saved file's new stamp is returned for the next save.
"""

from __future__ import annotations

import contextlib
import hashlib
import os
import time
from pathlib import Path

from .session_io import SessionError, write_session

try:
    import fcntl
except ImportError:  # pragma: no cover - no advisory locks: the check alone
    fcntl = None


class ConflictError(SessionError):
    """The file changed on disk since it was opened; ``kept_as`` is where this session was saved."""

    def __init__(self, message: str, kept_as: Path):
        super().__init__(message)
        self.kept_as = kept_as


def stamp(path) -> str | None:
    """SHA-256 of the file's bytes (None if there is no such file)."""
    h = hashlib.sha256()
    try:
        with open(path, "rb") as f:
            for b in iter(lambda: f.read(1 << 20), b""):
                h.update(b)
    except FileNotFoundError:
        return None
    except OSError:
        return None
    return h.hexdigest()


@contextlib.contextmanager
def _folder_lock(folder: Path):
    if fcntl is None:
        yield
        return
    try:
        fd = os.open(folder, os.O_RDONLY | getattr(os, "O_DIRECTORY", 0))
    except OSError:
        yield
        return
    try:
        with contextlib.suppress(OSError):
            fcntl.flock(fd, fcntl.LOCK_EX)
        yield
    finally:
        os.close(fd)


def conflict_path(path: Path) -> Path:
    """``<stem>.conflict-<UTC time>.json`` beside ``path``, a name not taken yet."""
    t = time.strftime("%Y%m%dT%H%M%SZ", time.gmtime())
    dest, i = path.with_name(f"{path.stem}.conflict-{t}{path.suffix or '.json'}"), 1
    while dest.exists():
        dest = path.with_name(f"{path.stem}.conflict-{t}-{i}{path.suffix or '.json'}")
        i += 1
    return dest


def save(path, state: dict, expect: str | None) -> str | None:
    """Write ``state`` to ``path`` unless the file changed since ``expect`` (its stamp when opened or
    last saved; None: no check).  Returns the new stamp; raises :class:`ConflictError` (both kept)."""
    path = Path(path)
    with _folder_lock(Path(os.path.realpath(path)).parent):
        now = stamp(path)
        if expect is not None and now is not None and now != expect:
            dest = conflict_path(path)
            write_session(dest, state)
            raise ConflictError(
                f"{path} changed on disk since you opened it (another studio or program "
                f"saved it); it was left as it is and your session was saved beside it "
                f"as {dest.name}",
                dest,
            )
        write_session(path, state)
        return stamp(path)
