"""Autosave of unsaved work, so a crash loses at most the last interval; offered back at the next start.

Each studio process writes its own file, ``autosave-<pid>-<token>.json``, and holds an operating-system
lock (``filelock``: ``flock`` on POSIX, ``msvcrt.locking`` on Windows) on ``autosave-<pid>-<token>.lock``
from its first autosave until it exits; the system drops the lock when the process dies, however it
dies.  So a studio offers back only the work of studios that are gone (their lock is free), never that
of one still running beside it, and its clean exit removes only its own file.  An autosave it offers is claimed
(its lock taken) until restored or declined, so two
studios starting together cannot both restore it.  ``autosave.json`` of earlier versions is offered too.

The folder is the user's state directory (``platformdirs.user_state_dir``: ``$XDG_STATE_HOME`` or
``~/.local/state`` on Linux, ``~/Library/Application Support`` on macOS, ``%LOCALAPPDATA%`` on Windows),
``subdivision-studio`` in it; ``SUBDIV_AUTOSAVE_DIR`` overrides it.

A user's autosave is never deleted because it cannot be read: an unreadable one (bad JSON, failed
validation) is moved aside to ``autosave.json.unreadable-<time>`` next to it, one written by a newer
version of the studio to ``autosave.json.version-<v>-<time>`` (kept for that version, and safe from this
one's next autosave); :func:`problem` says which, and where (the window shows it).
"""

from __future__ import annotations

import json
import os
import secrets
import time
from pathlib import Path

import filelock

from . import session_child
from .fileio import ReadError, atomic_write, read_limited
from .session_io import MAX_SESSION_BYTES, VERSION, SessionError, parse_session, session_json, session_text

_problem = ""
_ID = f"{os.getpid()}-{secrets.token_hex(4)}"
_locks: dict = {}  # lock path -> the FileLock held (ours and claimed ones)
_claimed: Path | None = None  # the left-over autosave read() returned, locked until resolved


def folder() -> Path:
    env = os.environ.get("SUBDIV_AUTOSAVE_DIR")
    if env:
        return Path(env)
    from subdivstudio.schemes.userdirs import base

    return base("state") / "subdivision-studio"


def path() -> Path:
    """This process's autosave file."""
    return folder() / f"autosave-{_ID}.json"


def _lock_of(p: Path) -> Path:
    return p.with_suffix(".lock")


def _take(lock: Path) -> bool:
    """Lock ``lock`` for this process (kept until :func:`_drop`); False if another process holds it."""
    if lock in _locks:
        return True
    f = filelock.FileLock(str(lock), thread_local=False)
    try:
        f.acquire(timeout=0)
    except filelock.Timeout:
        return False
    except OSError:
        return True  # a folder we cannot lock in: no way to tell, offer it
    _locks[lock] = f
    return True


def _drop(lock: Path, remove: bool) -> None:
    f = _locks.pop(lock, None)
    if remove:  # while still holding it: no other studio takes a file we then delete
        try:
            lock.unlink()
        except OSError:
            pass
    if f is not None:
        f.release()


def _candidates() -> list[Path]:
    """Autosave files in the folder: this process's own first, then the others, newest first."""
    try:
        files = [p for p in folder().glob("autosave*.json") if p.is_file()]
    except OSError:
        return []
    own = path()
    others = sorted((p for p in files if p != own), key=lambda p: p.stat().st_mtime, reverse=True)
    return ([own] if own in files else []) + others


def _claim(p: Path) -> bool:
    """Whether ``p`` may be offered: ours, an earlier version's ``autosave.json``, or one whose studio is
    gone (then its lock is taken, so no other studio offers it meanwhile)."""
    return p == path() or p.name == "autosave.json" or _take(_lock_of(p))


def _said(text: str) -> None:
    """Add one file's problem to :func:`problem` (each autosave moved aside is named, not only the last)."""
    global _problem
    _problem = f"{_problem}; {text}" if _problem else text


def problem() -> str:
    """Why the last :func:`read` found no usable autosave although there was a file ("" if none)."""
    return _problem


def write(state: dict, source: str | None = None) -> Path:
    """Write ``state`` (its points a list or an array) to this process's autosave file, atomically and
    read back; a big one in a child process (app.session_child), so that a thread may call this without
    holding the GIL for the seconds the text of a million points takes."""
    p = path()
    p.parent.mkdir(parents=True, exist_ok=True)
    _take(_lock_of(p))
    record = {"time": time.time(), "source": source}
    if len(state.get("points", ())) > session_child.CHILD_POINTS:
        session_child.write_session(p, {**state, "autosave": record})
        return p
    pts = state.get("points")
    d = json.loads(session_json({**state, "points": pts.tolist() if hasattr(pts, "tolist") else pts}))
    d["autosave"] = record
    atomic_write(p, session_text(d), verify=lambda b: parse_session(b, p))
    return p


def _info(raw) -> dict:
    """The autosave's own record, with only well-typed values (time: finite seconds, source: a path)."""
    raw = raw if isinstance(raw, dict) else {}
    t, src = raw.get("time"), raw.get("source")
    ok_time = isinstance(t, (int, float)) and not isinstance(t, bool) and 0 <= t < 1e11
    return {
        "time": float(t) if ok_time else time.time(),
        "source": src if isinstance(src, str) and src and "\0" not in src else None,
    }


def _newer_version(data: bytes):
    try:
        v = json.loads(data.decode("utf-8-sig")).get("version")
    except (ValueError, AttributeError, RecursionError):
        return None
    return v if isinstance(v, int) and not isinstance(v, bool) and v > VERSION else None


def move_aside(p: Path, tag: str = "unreadable") -> Path:
    """Rename an autosave to ``<name>.<tag>-<UTC time>`` (never overwriting another)."""
    stamp = time.strftime("%Y%m%dT%H%M%SZ", time.gmtime())
    dest = p.with_name(f"{p.name}.{tag}-{stamp}")
    i = 1
    while dest.exists():
        dest = p.with_name(f"{p.name}.{tag}-{stamp}-{i}")
        i += 1
    os.replace(p, dest)
    return dest


def read():
    """(state, info) of the newest valid autosave of a studio that is gone (or this process's own), or
    None; see :func:`problem` for why a file was not used.  The file stays claimed until :func:`resolve`
    or :func:`clear`."""
    global _problem, _claimed
    _problem = ""
    _release_claim()
    for p in _candidates():
        if not _claim(p):
            continue  # a studio running beside this one
        found = _read_one(p)
        if found is not None:
            _claimed = p
            return found
        if p != path():  # moved aside: its lock (taken above, if any) goes with it
            _drop(_lock_of(p), remove=not p.exists())
    return None


def _read_one(p: Path):
    global _problem
    try:
        data = read_limited(p, MAX_SESSION_BYTES, "autosave file")
        state = parse_session(data, p)
        return state, _info(json.loads(data.decode("utf-8-sig")).get("autosave"))
    except (ReadError, SessionError, ValueError) as exc:
        reason = str(exc)
        newer = _newer_version(data) if "data" in locals() else None
        tag = "unreadable" if newer is None else f"version-{newer}"
        try:
            dest = move_aside(p, tag)
        except OSError as mv:
            _said(
                f"the autosave {p} cannot be read ({reason}) nor moved aside "
                f"({mv.strerror or mv}); it was left where it is"
            )
            return None
        if newer is not None:
            _said(f"the autosave was written by a newer version of the studio (format {newer}); it was kept as {dest}")
        else:
            _said(f"the autosave could not be read ({reason}); it was moved to {dest}")
        return None


def _release_claim() -> None:
    global _claimed
    if _claimed is not None and _claimed != path():
        _drop(_lock_of(_claimed), remove=False)
    _claimed = None


def resolve() -> None:
    """The claimed autosave was restored (and this process autosaved it as its own) or declined:
    remove it and its lock."""
    global _claimed
    p, _claimed = _claimed, None
    if p is None or p == path():
        return
    try:
        p.unlink()
    except OSError:
        pass
    _drop(_lock_of(p), remove=True)


def clear() -> None:
    """Remove this process's autosave and a claimed one (after the work was saved or deliberately
    discarded); other studios' autosaves stay."""
    resolve()
    try:
        path().unlink()
    except OSError:
        pass


def release() -> None:
    """At a clean exit: give up this process's lock (and its file, which :func:`clear` removed if the
    work was saved or discarded)."""
    _release_claim()
    _drop(_lock_of(path()), remove=not path().exists())
