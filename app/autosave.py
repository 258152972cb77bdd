"""Autosave of unsaved work, so a crash loses at most the last interval; offered back at the next start."""
from __future__ import annotations

import json
import os
import time
from pathlib import Path

from .session_io import SessionError, atomic_write, session_json, validate_session


def folder() -> Path:
    env = os.environ.get("SUBDIV_AUTOSAVE_DIR")
    if env:
        return Path(env)
    base = os.environ.get("XDG_STATE_HOME") or str(Path.home() / ".local" / "state")
    return Path(base) / "subdivision-studio"


def path() -> Path:
    return folder() / "autosave.json"


def write(state: dict, source: str | None = None) -> Path:
    p = path()
    p.parent.mkdir(parents=True, exist_ok=True)
    d = json.loads(session_json(state))
    d["autosave"] = {"time": time.time(), "source": source}
    atomic_write(p, json.dumps(d, indent=1))
    return p


def read():
    """(state, info) of a valid autosave, or None (an unreadable one is removed)."""
    p = path()
    if not p.exists():
        return None
    try:
        d = json.loads(p.read_text(encoding="utf-8"))
        return validate_session(d), d.get("autosave", {})
    except (OSError, ValueError, SessionError):
        clear()
        return None


def clear() -> None:
    try:
        path().unlink()
    except OSError:
        pass
