"""Files: JSON sessions (format version, validated on load, never pickle), atomic saves, CSV points,
VTK PolyData curves."""

from __future__ import annotations

import importlib.resources
import itertools
import json
import math
import re
from pathlib import Path

import numpy as np

from .fileio import ReadError, WriteError, atomic_write, read_limited  # noqa: F401
from .points_csv import CSVError, points_csv_chunks
from .points_csv import read_points_csv as _read_points_csv

FORMAT = "subdivision-studio-session"
VERSION = 1
RESOURCES = Path(str(importlib.resources.files("subdivstudio.resources")))  # package data, installed or not
DEFAULT_SESSION = RESOURCES / "default_session.json"


#: most control points a session holds; the studio refuses to import more (what it saves it can open)
MAX_SESSION_POINTS = 2**21
#: most bytes one control point takes in a session file: "    [x, y, z],\n" with 24-character reprs
BYTES_PER_POINT = 4 + 1 + 3 * 24 + 2 * 2 + 1 + 2
#: largest session / autosave JSON file read: the largest session the studio writes, and room for the
#: scheme (up to 65 beta coefficients), the view and the autosave's record
MAX_SESSION_BYTES = MAX_SESSION_POINTS * BYTES_PER_POINT + 2**20


class SessionError(ValueError):
    """A session or points file that cannot be read; the message says what and where."""


def _number(x, where: str) -> float:
    if isinstance(x, bool) or not isinstance(x, (int, float)):
        raise SessionError(f"{where}: expected a finite number, got {_short(x)}")
    try:
        v = float(x)
    except OverflowError:
        raise SessionError(f"{where}: the integer {_short(x)} is too large for a float64") from None
    if not math.isfinite(v):
        raise SessionError(f"{where}: expected a finite number, got {x!r}")
    return v


def _short(x, n: int = 60) -> str:
    """repr(x) cut to n characters (a 400-digit number or a huge list is not repeated in full)."""
    try:
        r = repr(x)
    except ValueError:  # ints over sys.get_int_max_str_digits
        return f"an integer of over {4300} digits"
    return r if len(r) <= n else r[:n] + "..."


def validate_session(d) -> dict:
    """Check a parsed session against the schema; returns a normalized copy or raises SessionError."""
    from .model import COMB_SCALE_RANGE, DEFAULT_VIEW, VIEW_CHOICES

    if not isinstance(d, dict):
        raise SessionError("a session must be a JSON object")
    if d.get("format") != FORMAT:
        raise SessionError(f"not a Subdivision Studio session (format is {d.get('format')!r})")
    version = d.get("version")
    if not isinstance(version, int) or isinstance(version, bool):
        raise SessionError(f"version must be an integer, got {_short(version)}")
    if version < 1:
        raise SessionError(f"version must be 1 or more, got {version}")
    if version > VERSION:
        raise SessionError(f"session version {version} is newer than this studio reads ({VERSION})")
    pts = d.get("points")
    if not isinstance(pts, list) or len(pts) < 2:
        raise SessionError("points: expected a list of at least 2 [x, y] pairs")
    if len(pts) > MAX_SESSION_POINTS:
        raise SessionError(f"points: {len(pts):,} control points, over the {MAX_SESSION_POINTS:,} a session holds")
    out_pts, dim = _points(pts)
    closed = d.get("closed", True)
    if not isinstance(closed, bool):
        raise SessionError(f"closed: expected true or false, got {closed!r}")
    sch = d.get("scheme", {})
    clean = _scheme_params(sch, "scheme")
    levels = d.get("levels", 6)
    if not isinstance(levels, int) or isinstance(levels, bool) or not 0 <= levels <= 14:
        raise SessionError(f"levels: expected an integer from 0 to 14, got {_short(levels)}")
    view = d.get("view", {})
    if not isinstance(view, dict):
        raise SessionError("view: expected an object")
    v = {}
    for key, val in view.items():
        if key not in DEFAULT_VIEW:
            continue  # unknown view options from other versions: ignored
        if key == "camera":
            if val is not None:
                if not isinstance(val, list) or len(val) != 3:
                    raise SessionError("view.camera: expected [centre x, centre y, half height] or null")
                val = [_number(x, f"view.camera[{i}]") for i, x in enumerate(val)]
                if val[2] <= 0:
                    raise SessionError("view.camera[2]: the half height must be positive")
            v[key] = val
        elif key in VIEW_CHOICES:
            if val not in VIEW_CHOICES[key]:
                raise SessionError(f"view.{key}: expected one of {', '.join(VIEW_CHOICES[key])}, got {_short(val)}")
            v[key] = val
        elif isinstance(DEFAULT_VIEW[key], bool):
            if not isinstance(val, bool):
                raise SessionError(f"view.{key}: expected true or false, got {_short(val)}")
            v[key] = val
        else:
            v[key] = _number(val, f"view.{key}")
            if key == "grid_step" and v[key] < 0:
                raise SessionError(f"view.grid_step: expected a number >= 0 (0: automatic), got {_short(val)}")
            if key == "comb_scale" and not COMB_SCALE_RANGE[0] <= v[key] <= COMB_SCALE_RANGE[1]:
                raise SessionError(
                    f"view.comb_scale: expected a number from {COMB_SCALE_RANGE[0]:g} to {COMB_SCALE_RANGE[1]:g} "
                    f"(the comb's length relative to its automatic scale), got {v[key]:g}"
                )
    out = {
        "points": out_pts,
        "closed": closed,
        "scheme": {"name": sch["name"], "params": clean},
        "levels": levels,
        "view": v,
    }
    if d.get("compare") is not None:
        out["compare"] = _compare(d["compare"])
    return with_view3d(out, d, dim)


def _points_at_once(pts: list):
    """The rows as a float array when every row is a list of 2 (or every row of 3) finite JSON numbers,
    checked by whole-list operations (``set(map(type, ...))``, one ``np.array``), not a Python step per
    coordinate; None when any row is not (then :func:`_points` names the first bad one)."""
    if set(map(type, pts)) != {list} or len(lens := set(map(len, pts))) != 1 or not lens <= {2, 3}:
        return None
    if not set(map(type, itertools.chain.from_iterable(pts))) <= {float, int}:  # bool is neither
        return None
    try:
        A = np.array(pts, dtype=float)
    except OverflowError:
        return None
    return A if np.isfinite(A).all() else None


def _points(pts: list):
    """(rows as lists of floats, dimension) of a session's "points", or SessionError naming the first
    entry that is not [x, y] or [x, y, z] of finite numbers, all of one length."""
    A = _points_at_once(pts)
    if A is not None:
        return A.tolist(), A.shape[1]
    dim = None
    out_pts = []
    for i, p in enumerate(pts):
        if not isinstance(p, list) or len(p) not in (2, 3):
            raise SessionError(f"points[{i}]: expected [x, y] or [x, y, z], got {_short(p)}")
        dim = dim or len(p)
        if len(p) != dim:
            raise SessionError(f"points[{i}]: has {len(p)} coordinates, the others {dim}")
        out_pts.append([_number(x, f"points[{i}][{j}]") for j, x in enumerate(p)])
    return out_pts, dim


def _scheme_params(sch, where: str) -> dict:
    """The checked parameters of a scheme object ``{"name": ..., "params": {...}}`` (``where``: its key)."""
    from subdivstudio import schemes
    from .model import FAMILIES

    if not isinstance(sch, dict) or sch.get("name") not in FAMILIES:
        raise SessionError(f"{where}.name: expected one of {', '.join(FAMILIES)}, got {_short(sch)}")
    params = sch.get("params", {})
    if not isinstance(params, dict):
        raise SessionError(f"{where}.params: expected an object")
    clean = {}
    for key, val in params.items():
        if key == "coeffs" and isinstance(val, str):  # a parameter family's expressions
            clean[key] = _text(val, f"{where}.params.{key}")
        elif key in ("beta", "coeffs"):
            if not isinstance(val, list):
                raise SessionError(f"{where}.params.{key}: expected a list of numbers")
            clean[key] = [_number(x, f"{where}.params.{key}[{i}]") for i, x in enumerate(val)]
        elif key == "values":  # a parameter family's values: name -> number or exact text ("1/16")
            if not isinstance(val, dict):
                raise SessionError(f"{where}.params.values: expected an object of parameter values")
            clean[key] = {
                _text(n, f"{where}.params.values key"): _number_or_text(x, f"{where}.params.values.{_short(n, 30)}")
                for n, x in val.items()
            }
        elif val is None:
            continue
        elif isinstance(val, int) and not isinstance(val, bool):
            clean[key] = val
        elif key in TEXT_OR_NUMBER:
            clean[key] = _number_or_text(val, f"{where}.params.{key}")
        else:
            raise SessionError(f"{where}.params.{_short(key, 30)}: expected an integer, got {_short(val)}")
    try:
        schemes.make(sch["name"], **clean)
    except ValueError as exc:
        raise SessionError(f"{where}: {exc}") from None
    return clean


#: scheme parameters that are a number or its exact text (ternary-4point's mu "1/11", the exponential
#: schemes' v0 and theta)
TEXT_OR_NUMBER = ("mu", "v0", "theta")
#: the longest text a scheme parameter holds (a family's mask of MAX_COEFFS expressions)
MAX_PARAM_TEXT = 20000


def _text(val, where: str) -> str:
    if not isinstance(val, str):
        raise SessionError(f"{where}: expected text, got {_short(val)}")
    if len(val) > MAX_PARAM_TEXT:
        raise SessionError(f"{where}: {len(val)} characters, over the {MAX_PARAM_TEXT} a session parameter holds")
    return val


def _number_or_text(val, where: str):
    """A finite number (an integer kept as one), or text (an exact number such as "1/16"; the engine
    reads it)."""
    if isinstance(val, str):
        return _text(val, where)
    if isinstance(val, int) and not isinstance(val, bool):
        return val
    return _number(val, where)


def _compare(comp) -> dict:
    """The comparison a session keeps: ``{"enabled": bool, "name": ..., "params": {...}}``."""
    if not isinstance(comp, dict):
        raise SessionError("compare: expected an object")
    enabled = comp.get("enabled", False)
    if not isinstance(enabled, bool):
        raise SessionError(f"compare.enabled: expected true or false, got {_short(enabled)}")
    return {"enabled": enabled, "name": comp.get("name"), "params": _scheme_params(comp, "compare")}


def with_view3d(out: dict, d: dict, dim: int) -> dict:
    """``out`` with the validated 3-D view options of session ``d`` ("view3d", for 3-D sessions only;
    ignored in a 2-D one, so a 2-D session is read and written as before)."""
    view3d = d.get("view3d")
    if dim != 3 or view3d is None:
        return out
    from .model import COLOUR_BY_3D, DEFAULT_VIEW3D, OLD_VIEW3D_NAMES

    if not isinstance(view3d, dict):
        raise SessionError("view3d: expected an object")
    v = {}
    for name, val in view3d.items():
        key = OLD_VIEW3D_NAMES.get(name, name)
        if key not in DEFAULT_VIEW3D or (key != name and key in view3d):
            continue  # unknown options from other versions, or an old spelling beside the new: ignored
        if key == "colour_by":
            if val not in COLOUR_BY_3D:
                raise SessionError(f"view3d.{name}: expected one of {', '.join(COLOUR_BY_3D)}, got {_short(val)}")
        elif key == "frenet_at":
            if val is not None:
                val = _number(val, "view3d.frenet_at")
                if not 0.0 <= val <= 1.0:
                    raise SessionError(f"view3d.frenet_at: expected a fraction in [0, 1] or null, got {_short(val)}")
        elif key == "camera3d":
            if val is not None:
                if not isinstance(val, list) or len(val) != 10:
                    raise SessionError(
                        "view3d.camera3d: expected [position xyz, focal point xyz, view up xyz, parallel scale] or null"
                    )
                val = [_number(x, f"view3d.camera3d[{i}]") for i, x in enumerate(val)]
                if val[9] <= 0 or not any(val[6:9]) or val[0:3] == val[3:6]:
                    raise SessionError(
                        "view3d.camera3d: needs a positive scale, a view-up vector and a "
                        "position away from the focal point"
                    )
        elif not isinstance(val, bool):
            raise SessionError(f"view3d.{key}: expected true or false, got {_short(val)}")
        v[key] = val
    return {**out, "view3d": v}


def parse_session(data: bytes, where) -> dict:
    """Parse and validate the bytes of a session file (UTF-8 JSON, optional BOM)."""
    try:
        text = data.decode("utf-8-sig")
    except UnicodeDecodeError:
        raise SessionError(f"{where} is not a text (UTF-8) file") from None
    try:
        d = json.loads(text, parse_constant=_no_constant)
    except json.JSONDecodeError as exc:
        raise SessionError(f"{where}: not valid JSON (line {exc.lineno}, column {exc.colno}: {exc.msg})") from None
    except RecursionError:
        raise SessionError(f"{where}: the JSON is nested too deeply to be a session") from None
    except ValueError as exc:  # Infinity/NaN literals, integers over Python's digit limit
        raise SessionError(f"{where}: not a valid session: {exc}") from None
    try:
        return validate_session(d)
    except SessionError as exc:
        raise SessionError(f"{where}: {exc}") from None


def _no_constant(name):
    raise ValueError(f"{name} is not a number a session may hold")


def read_session(path) -> dict:
    """Read and validate a session (at most ``MAX_SESSION_BYTES``; regular files only, never blocks)."""
    try:
        data = read_limited(path, MAX_SESSION_BYTES, "session file")
    except ReadError as exc:
        raise SessionError(str(exc)) from None
    return parse_session(data, path)


def session_json(state: dict) -> str:
    """The session file's text: strict JSON (no NaN or Infinity), validated as a reader would."""
    state = dict(state)
    view = dict(state.get("view") or {})
    cam = view.get("camera")
    if cam is not None:
        try:
            ok = len(cam) == 3 and all(math.isfinite(float(x)) for x in cam) and float(cam[2]) > 0
        except (TypeError, ValueError, OverflowError):
            ok = False
        if not ok:
            view["camera"] = None  # a view that cannot be stored is reset on reopening
    state["view"] = view
    d = {"format": FORMAT, "version": VERSION, **state}
    n = len(d.get("points") or ())
    if n > MAX_SESSION_POINTS:
        raise SessionError(
            f"cannot save this session: {n:,} control points, over the {MAX_SESSION_POINTS:,} "
            "a session holds (export the points as CSV instead)"
        )
    try:
        pts = d.get("points")
        if pts is not None and len(pts) > 2:  # the rows checked at once, the rest round-tripped with two of them
            if _points_at_once(pts if isinstance(pts, list) else list(pts)) is None:
                _points(json.loads(json.dumps(list(pts))))  # names the first bad row
            pts = list(pts[:2])
        validate_session(json.loads(json.dumps({**d, "points": pts})))
    except SessionError as exc:
        raise SessionError(f"cannot save this session: {exc}") from None
    except ValueError as exc:
        raise SessionError(f"cannot save this session: {exc}") from None
    return session_text(d)


def session_text(d: dict) -> str:
    """The text of a session dict: indented JSON with one control point per line, so that a session
    of :data:`MAX_SESSION_POINTS` points is at most :data:`MAX_SESSION_BYTES` bytes (at most
    :data:`BYTES_PER_POINT` a point, the shortest round-trip repr of each coordinate)."""
    rest = {k: v for k, v in d.items() if k != "points"}
    head = json.dumps({**rest, "points": None}, indent=2, allow_nan=False)
    pts = d.get("points") or ()
    # repr of a list of floats is "[x, y]" with each float's shortest round-trip repr
    rows = ",\n    ".join(map(repr, np.asarray(pts, dtype=float).tolist())) if len(pts) else ""
    body = "[\n    " + rows + "\n  ]" if rows else "[]"
    at = head.rindex('"points": null')
    return head[:at] + '"points": ' + body + head[at + len('"points": null') :] + "\n"


def write_session(path, state: dict) -> None:
    """Validate, write atomically, and check that the file written reads back as the same session."""
    text = session_json(state)
    atomic_write(path, text, verify=lambda b: parse_session(b, path))


def read_points_csv(path, max_points: int | None = None) -> np.ndarray:
    """The points of a CSV file as a float64 (n, 2|3) array (:func:`points_csv.read_points_csv`);
    errors are :class:`SessionError` naming the line and column."""
    try:
        return _read_points_csv(path, max_points)
    except CSVError as exc:
        raise SessionError(str(exc)) from None


def points_csv(P) -> str:
    """Points as CSV text (shortest round-trip reprs); only finite real (n, 2|3) arrays."""
    return "".join(points_csv_chunks(_finite_points(P)))


def write_points_csv(path, P) -> None:
    """Points as CSV, atomically, verified by reading them back."""
    P = _finite_points(P)
    atomic_write(path, points_csv_chunks(P))


def _finite_points(P) -> np.ndarray:
    A = np.asarray(P)
    if A.dtype.kind not in "biuf" or A.ndim != 2 or A.shape[1] not in (2, 3) or len(A) < 1:
        raise SessionError(f"cannot save points of shape {A.shape} and type {A.dtype}: expected real (n, 2|3)")
    A = A.astype(float)
    if not np.all(np.isfinite(A)):
        raise SessionError("cannot save points that are not finite")
    return A


#: curves of more points are written to .vtp as a stream (app.vtp_stream), not encoded in memory by VTK
VTP_STREAM_POINTS = 2**20


def write_vtp(path, Q, closed: bool, scalars: dict | None = None) -> None:
    """The curve as VTK PolyData (XML .vtp), with point data arrays (e.g. curvature).  Written to memory
    by VTK (never to a file VTK could leave half written, or crash on when the disk fills), parsed back,
    then written atomically; a curve of more than ``VTP_STREAM_POINTS`` points is streamed in chunks
    (raw appended data, app.vtp_stream) and compared as written."""
    import vtk
    from .fileio import check_target
    from .meshes import curve_polydata

    Q = _finite_points(Q)
    check_target(path)
    if len(Q) > VTP_STREAM_POINTS:  # streamed: VTK's in-memory text and its checks took 4.7 GB at 16.7M points
        from .vtp_stream import vtp_chunks

        atomic_write(path, vtp_chunks(Q, closed, scalars))  # compared by SHA-256 as written
        return
    mesh = curve_polydata(Q, closed, scalars)
    w = vtk.vtkXMLPolyDataWriter()
    w.SetInputData(mesh)
    w.SetWriteToOutputString(True)
    w.SetDataModeToBinary()  # base64 inline: the output string is text
    if not w.Write():
        raise WriteError(f"cannot write {path}: VTK could not encode the curve; nothing was changed")
    # the writer caches each array's L2 norm range, inf for coordinates near 1e300, which VTK's reader
    # then refuses noisily: it is optional metadata, left out
    text = re.sub(r'\s*<InformationKey name="L2_NORM_RANGE".*?</InformationKey>', "", w.GetOutputString(), flags=re.S)
    data = text.encode("ascii")
    atomic_write(path, data, verify=lambda b: _vtp_check(b, len(Q)))


def _vtp_check(data: bytes, n_points: int):
    import vtk

    r = vtk.vtkXMLPolyDataReader()
    r.SetReadFromInputString(True)
    r.SetInputString(data.decode("ascii"))
    r.Update()
    got = r.GetOutput().GetNumberOfPoints()
    if got != n_points:
        raise ValueError(f"it holds {got} points instead of {n_points}")


def examples() -> dict:
    """Example control polygons shipped in resources/examples (name -> (points, closed))."""
    out = {}
    for p in sorted((RESOURCES / "examples").glob("*.json")):
        d = json.loads(p.read_text(encoding="utf-8"))
        out[d["name"]] = (np.array(d["points"], dtype=float), bool(d.get("closed", True)))
    return out
