"""The mode of a file the studio writes: what ``open()`` would give it (0666 less the user's umask), or the
mode of the file it replaces.  ``tempfile.mkstemp``, which every atomic writer uses, creates 0600."""

from __future__ import annotations

import os
import stat


def current_umask() -> int:
    """The process's umask, read without changing it where the system says it (Linux /proc); elsewhere
    set and restored at once."""
    try:
        with open("/proc/self/status", encoding="ascii") as f:
            for line in f:
                if line.startswith("Umask:"):
                    return int(line.split()[1], 8)
    except (OSError, ValueError):
        pass
    mask = os.umask(0o022)
    os.umask(mask)
    return mask


def give_final_mode(tmp, path) -> None:
    """Before ``tmp`` replaces ``path``: the existing file's mode, or else 0666 & ~umask."""
    try:
        mode = stat.S_IMODE(os.stat(path).st_mode)
    except OSError:
        mode = 0o666 & ~current_umask()
    os.chmod(tmp, mode)
