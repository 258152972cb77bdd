"""Autosave of unsaved work, so a crash loses at most the last interval; offered back at the next start.

A user's autosave is never deleted because it cannot be read: an unreadable one (bad JSON, failed
validation) is moved aside to ``autosave.json.unreadable-<time>`` next to it, one written by a newer
version of the studio to ``autosave.json.version-<v>-<time>`` (kept for that version, and safe from this
one's next autosave); :func:`problem` says which, and where (the window shows it).
"""
from __future__ import annotations

import json
import os
import time
from pathlib import Path

from .fileio import MAX_SESSION_BYTES, ReadError, atomic_write, read_limited
from .session_io import VERSION, SessionError, parse_session, session_json

_problem = ""


def folder() -> Path:
    env = os.environ.get("SUBDIV_AUTOSAVE_DIR")
    if env:
        return Path(env)
    base = os.environ.get("XDG_STATE_HOME") or str(Path.home() / ".local" / "state")
    return Path(base) / "subdivision-studio"


def path() -> Path:
    return folder() / "autosave.json"


def problem() -> str:
    """Why the last :func:`read` found no usable autosave although there was a file ("" if none)."""
    return _problem


def write(state: dict, source: str | None = None) -> Path:
    p = path()
    p.parent.mkdir(parents=True, exist_ok=True)
    d = json.loads(session_json(state))
    d["autosave"] = {"time": time.time(), "source": source}
    atomic_write(p, json.dumps(d, indent=1, allow_nan=False), verify=lambda b: parse_session(b, p))
    return p


def _info(raw) -> dict:
    """The autosave's own record, with only well-typed values (time: finite seconds, source: a path)."""
    raw = raw if isinstance(raw, dict) else {}
    t, src = raw.get("time"), raw.get("source")
    ok_time = isinstance(t, (int, float)) and not isinstance(t, bool) and 0 <= t < 1e11
    return {"time": float(t) if ok_time else time.time(),
            "source": src if isinstance(src, str) and src and "\0" not in src else None}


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
    """(state, info) of a valid autosave, or None; see :func:`problem` for why a file was not used."""
    global _problem
    _problem = ""
    p = path()
    if not p.exists():
        return None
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
            _problem = (f"the autosave {p} cannot be read ({reason}) nor moved aside "
                        f"({mv.strerror or mv}); it was left where it is")
            return None
        if newer is not None:
            _problem = (f"the autosave was written by a newer version of the studio (format {newer}); "
                        f"it was kept as {dest}")
        else:
            _problem = f"the autosave could not be read ({reason}); it was moved to {dest}"
        return None


def clear() -> None:
    """Remove the autosave (after the work was saved or deliberately discarded)."""
    try:
        path().unlink()
    except OSError:
        pass
