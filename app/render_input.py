"""What ``subdiv render`` takes, as a validated session state (session_io.validate_session).

* a session file (``.json`` with ``"format": "subdivision-studio-session"``);
* ``subdiv refine``'s JSON output (``scheme``, ``levels``, ``closed``, ``points``): rendered as it is, the
  points being the refined curve (no further level, no control polygon drawn);
* points: a CSV file (``x,y[,z]`` per line, ``-`` for standard input; session_io.read_points_csv) or a
  JSON file holding ``[[x, y], ...]`` or ``{"points": [[x, y], ...], "closed": ...}``;
* ``--example NAME``: one of the bundled example polygons (resources/examples).

For points and examples the scheme, its parameters, the levels and open/closed come from the command's
options (``--scheme`` ..., ``--levels``, ``--open``/``--closed``), each defaulting to the bundled default
session's; for a session the options given replace the session's own."""

from __future__ import annotations

import json
from pathlib import Path

from .console import UsageError
from .fileio import ReadError, read_limited
from .session_io import (
    DEFAULT_SESSION,
    FORMAT,
    MAX_SESSION_BYTES,
    VERSION,
    SessionError,
    examples,
    read_points_csv,
    read_session,
    validate_session,
)

#: the command's options that describe the scheme (cli.py adds them to ``render``)
SCHEME_OPTIONS = ("scheme", "mask", "k", "n", "order", "window", "beta", "levels", "closed")


def _given(a) -> dict:
    return {key: getattr(a, key) for key in SCHEME_OPTIONS if getattr(a, key, None) is not None}


def _scheme(a, base: dict) -> dict:
    """The scheme of ``base`` (a session state), with the options given replacing it."""
    if a.scheme is None:
        scheme = {"name": base["scheme"]["name"], "params": dict(base["scheme"]["params"])}
        extra = {
            key: getattr(a, key) for key in ("k", "n", "order", "window", "beta") if getattr(a, key, None) is not None
        }
        scheme["params"].update(extra)
        return scheme
    if a.scheme == "mask":
        if not getattr(a, "mask", None):
            raise UsageError("--scheme mask needs --mask, e.g. `--scheme mask --mask 1,4,6,4,1 --offset -2`")
        from subdivstudio import schemes

        return {"name": "mask", "params": schemes.from_mask(a.mask.strip(), offset=a.offset).params}
    params = {
        key: getattr(a, key) for key in ("k", "n", "order", "window", "beta") if getattr(a, key, None) is not None
    }
    if a.scheme in ("L", "C", "DD", "kappa"):
        params.setdefault("k", 0)
    return {"name": a.scheme, "params": params}


def _state(points, closed, scheme, levels, view=None) -> dict:
    d = {
        "format": FORMAT,
        "version": VERSION,
        "points": points.tolist() if hasattr(points, "tolist") else points,
        "closed": closed,
        "scheme": scheme,
        "levels": levels,
        "view": view or {},
    }
    return validate_session(d)


def _read_json(path):
    try:
        data = read_limited(path, MAX_SESSION_BYTES, "JSON file")
    except ReadError as exc:
        raise SessionError(str(exc)) from None
    try:
        return json.loads(data.decode("utf-8-sig"))
    except (UnicodeDecodeError, ValueError, RecursionError) as exc:
        raise SessionError(f"{path}: not valid JSON ({exc})") from None


def render_state(a) -> tuple[dict, str]:
    """(session state, what it is, for the message) of ``render``'s arguments ``a``."""
    if (a.input is None) == (a.example is None):
        raise UsageError(
            "render takes one input: a file (session, points CSV/JSON, refine's JSON output) or --example NAME"
        )
    default = read_session(DEFAULT_SESSION)
    levels = default["levels"] if a.levels is None else a.levels
    if a.example is not None:
        found = examples()
        if a.example not in found:
            raise UsageError(f"unknown example {a.example!r}; the examples are: {', '.join(sorted(found))}")
        P, closed = found[a.example]
        closed = closed if a.closed is None else a.closed
        return _state(P, closed, _scheme(a, default), levels), f"the example {a.example}"
    path = a.input
    if path == "-" or Path(path).suffix.lower() != ".json":
        P = read_points_csv(path)
        return _state(P, True if a.closed is None else a.closed, _scheme(a, default), levels), path
    d = _read_json(path)
    if isinstance(d, dict) and "format" in d:
        state = read_session(path)
        if not _given(a):
            return state, path
        return _state(
            state["points"],
            state["closed"] if a.closed is None else a.closed,
            _scheme(a, state),
            state["levels"] if a.levels is None else a.levels,
            state["view"],
        ), path
    if isinstance(d, dict) and {"scheme", "levels", "points"} <= set(d):  # subdiv refine's output
        if _given(a):
            raise UsageError(
                f"{path} is `subdiv refine` output, already refined: it is rendered as it is "
                f"(without --{', --'.join(_given(a))})"
            )
        closed = d.get("closed", True)
        if not isinstance(closed, bool):
            raise SessionError(f"{path}: closed: expected true or false, got {closed!r}")
        view = {"show_polygon": False}
        return _state(_points_of(d["points"], path), closed, d["scheme"], 0, view), path
    if isinstance(d, dict) and "points" in d:
        closed = d.get("closed", True) if a.closed is None else a.closed
        return _state(_points_of(d["points"], path), closed, _scheme(a, default), levels), path
    if isinstance(d, list):
        return _state(_points_of(d, path), True if a.closed is None else a.closed, _scheme(a, default), levels), path
    raise SessionError(
        f'{path}: expected a session, `subdiv refine` output, or points ([[x, y], ...] or {{"points": ...}})'
    )


def _points_of(pts, path) -> list:
    if not isinstance(pts, list) or not all(isinstance(p, list) for p in pts):
        raise SessionError(f"{path}: points: expected a list of [x, y] or [x, y, z]")
    return pts
