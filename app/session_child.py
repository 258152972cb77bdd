"""Big sessions read and written in a child process, so that the studio's process never holds its GIL for
the seconds a JSON parse or a text of a million points takes (``json.loads`` and ``str.join`` are single
C calls: a worker thread running them stalls the GUI thread just as much).

The child (``python -m subdivstudio.app.session_child read PATH`` or ``write PATH``) does what
:func:`session_io.read_session` and :func:`session_io.write_session` do; the points cross the pipe as raw
float64 bytes (a header of one JSON line says their shape), never as pickle.  Errors come back as the
same exceptions with the same one-line messages: :class:`session_io.SessionError` (exit 2) and
:class:`OSError` (exit 3, its errno kept).  Files under :data:`CHILD_BYTES` (sessions under ~40,000
points) are read in the studio's process as before: a child costs about a second to start.
"""

from __future__ import annotations

import json
import os
import subprocess
import sys

import numpy as np

#: sessions of more bytes than this are read in a child process (and states of more points written)
CHILD_BYTES = 4 * 2**20
CHILD_POINTS = 40_000
_SESSION_ERROR, _OS_ERROR = 2, 3


def _child_env() -> dict:
    """The studio's environment for the child, without a display (it loads no GUI toolkit)."""
    env = dict(os.environ)
    env["PYTHONIOENCODING"] = "utf-8"
    return env


def _pack(state: dict) -> bytes:
    """A state as one JSON line (its points replaced by their shape) followed by the points' bytes."""
    P = np.ascontiguousarray(np.asarray(state.get("points", ()), dtype="<f8").reshape(-1, _width(state)))
    head = {**state, "points": list(P.shape)}
    return json.dumps(head).encode() + b"\n" + P.tobytes()


def _width(state) -> int:
    pts = state.get("points")
    if isinstance(pts, np.ndarray) and pts.ndim == 2:
        return pts.shape[1]
    return len(pts[0]) if pts is not None and len(pts) else 2


def _unpack(data: bytes) -> dict:
    """The state :func:`_pack` made (the points an (n, d) float64 array)."""
    at = data.index(b"\n")
    head = json.loads(data[:at])
    n, d = head["points"]
    P = np.frombuffer(data, dtype="<f8", count=n * d, offset=at + 1).reshape(n, d).copy()
    return {**head, "points": P}


def _run(args: list, stdin: bytes | None) -> bytes:
    """Run the child; its stdout, or the exception it reported (the GIL is free while it works)."""
    from .session_io import SessionError

    try:
        r = subprocess.run(
            [sys.executable, "-m", "subdivstudio.app.session_child", *args],
            input=stdin if stdin is not None else b"",
            capture_output=True,
            env=_child_env(),
        )
    except OSError as exc:  # no interpreter to start (a full process table, memory): the caller falls back
        raise ChildUnavailable(str(exc)) from None
    message = r.stderr.decode("utf-8", "replace").strip().splitlines()
    message = message[-1] if message else f"the child process exited with code {r.returncode}"
    if r.returncode == 0:
        return r.stdout
    if r.returncode == _SESSION_ERROR:
        raise SessionError(message)
    if r.returncode == _OS_ERROR:
        from .fileio import WriteError

        errno, _, text = message.partition(" ")
        raise WriteError(text, int(errno) if errno.isdigit() and int(errno) else None)
    raise ChildUnavailable(message)


class ChildUnavailable(RuntimeError):
    """The child could not run (not an answer about the file): the caller does the work itself."""


def read_session(path) -> dict:
    """:func:`session_io.read_session` of a big file in a child process (a small one here)."""
    from . import session_io

    try:
        big = os.stat(path).st_size > CHILD_BYTES
    except OSError:
        big = False  # said by the reader, in its words
    if not big:
        return session_io.read_session(path)
    try:
        return _unpack(_run(["read", os.fspath(path)], None))
    except ChildUnavailable:
        return session_io.read_session(path)


def write_session(path, state: dict) -> None:
    """:func:`session_io.write_session` (validated, atomic, read back) of a big state in a child process
    (keys a session does not know, e.g. the autosave's record, are written as they are)."""
    if len(state.get("points", ())) <= CHILD_POINTS:
        return _write_here(path, state)
    try:
        _run(["write", os.fspath(path)], _pack(state))
    except ChildUnavailable:
        _write_here(path, state)


def _write_here(path, state: dict) -> None:
    from . import session_io

    session_io.write_session(path, {**state, "points": np.asarray(state["points"], dtype=float).tolist()})


def main(argv: list) -> int:
    from .session_io import SessionError
    from . import session_io

    what, path = argv
    try:
        if what == "read":
            state = session_io.read_session(path)
            sys.stdout.buffer.write(_pack(state))
            sys.stdout.buffer.flush()
        elif what == "write":
            _write_here(path, _unpack(sys.stdin.buffer.read()))
        else:
            print(f"unknown request {what!r}", file=sys.stderr)
            return 1
    except SessionError as exc:
        print(str(exc).replace("\n", " "), file=sys.stderr)
        return _SESSION_ERROR
    except OSError as exc:
        print(f"{exc.errno or 0} {str(exc.strerror or exc).replace(chr(10), ' ')}", file=sys.stderr)
        return _OS_ERROR
    return 0


if __name__ == "__main__":
    sys.exit(main(sys.argv[1:]))
