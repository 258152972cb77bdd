"""The per-user folders (XDG base directories) the project keeps its cache and state in, found without
failing where there is no home (docs/limits.md): ``docker --user 4242`` has no passwd entry and no HOME.

A relative ``XDG_*_HOME`` is ignored, as the XDG specification says (it would put the folder under the
current directory).  Without a usable home: a private folder (mode 0700, owned by this user) under the
system's temporary folder, ``subdivstudio-<uid>``.
"""

from __future__ import annotations

import os
import stat
import sys
import tempfile
from pathlib import Path

_XDG = {
    "cache": ("XDG_CACHE_HOME", ".cache"),
    "state": ("XDG_STATE_HOME", ".local/state"),
    "config": ("XDG_CONFIG_HOME", ".config"),
}


def home() -> Path | None:
    """The user's home folder (HOME, else the passwd entry), or None if there is none."""
    h = os.environ.get("HOME", "")
    if h and os.path.isabs(h):
        return Path(h)
    try:
        import pwd

        d = pwd.getpwuid(os.getuid()).pw_dir
        return Path(d) if d and os.path.isabs(d) else None
    except (ImportError, KeyError, AttributeError, OSError):
        return None


def private_temp() -> Path:
    """``<tmp>/subdivstudio-<uid>``, created 0700; OSError if it exists and is not this user's own."""
    uid = os.getuid() if hasattr(os, "getuid") else 0
    d = Path(tempfile.gettempdir()) / f"subdivstudio-{uid}"
    try:
        d.mkdir(mode=0o700)
    except FileExistsError:
        st = os.lstat(d)
        if (
            not stat.S_ISDIR(st.st_mode)
            or (hasattr(os, "getuid") and st.st_uid != uid)
            or stat.S_IMODE(st.st_mode) & 0o077
        ):
            raise OSError(f"{d} is not a private folder of this user") from None
    return d


def base(kind: str) -> Path:
    """The base folder of ``kind`` ("cache", "state", "config"); OSError if none can be had.

    On Linux and the other XDG systems: an absolute ``XDG_*_HOME``, else the XDG default under the home;
    on macOS and Windows the platform's own folder (platformdirs: ``~/Library/Caches``, ``%LOCALAPPDATA%``
    ...).  Without a usable home, :func:`private_temp`."""
    var, rel = _XDG[kind]
    v = os.environ.get(var, "")
    if v and os.path.isabs(v):
        return Path(v)
    h = home()
    if h is None:
        return private_temp() / kind
    if sys.platform in ("darwin", "win32"):
        import platformdirs

        return Path(
            {
                "cache": platformdirs.user_cache_dir,
                "state": platformdirs.user_state_dir,
                "config": platformdirs.user_config_dir,
            }[kind]()
        )
    return h / rel
