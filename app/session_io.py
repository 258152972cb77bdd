"""Files: JSON sessions (format version, validated on load, never pickle), atomic saves, CSV points,
VTK PolyData curves."""
from __future__ import annotations

import csv
import importlib.resources
import io
import json
import math
import os
import tempfile
from pathlib import Path

import numpy as np

FORMAT = "subdivision-studio-session"
VERSION = 1
RESOURCES = Path(str(importlib.resources.files("subdivstudio.resources")))   # package data, installed or not
DEFAULT_SESSION = RESOURCES / "default_session.json"


class SessionError(ValueError):
    """A session or points file that cannot be read; the message says what and where."""


def atomic_write(path, data: bytes | str) -> None:
    """Write to a temporary file in the same folder, fsync, then rename over ``path``: a failure at any
    point leaves the previous file intact."""
    path = Path(path)
    mode = "wb" if isinstance(data, bytes) else "w"
    fd, tmp = tempfile.mkstemp(prefix=f".{path.name}.", suffix=".tmp", dir=path.parent or ".")
    try:
        with os.fdopen(fd, mode, **({} if mode == "wb" else {"encoding": "utf-8"})) as f:
            f.write(data)
            f.flush()
            os.fsync(f.fileno())
        os.replace(tmp, path)
    except BaseException:
        try:
            os.unlink(tmp)
        except OSError:
            pass
        raise


def _number(x, where: str) -> float:
    if isinstance(x, bool) or not isinstance(x, (int, float)) or not math.isfinite(x):
        raise SessionError(f"{where}: expected a finite number, got {x!r}")
    return float(x)


def validate_session(d) -> dict:
    """Check a parsed session against the schema; returns a normalized copy or raises SessionError."""
    from subdivstudio import schemes
    from .model import DEFAULT_VIEW, FAMILIES
    if not isinstance(d, dict):
        raise SessionError("a session must be a JSON object")
    if d.get("format") != FORMAT:
        raise SessionError(f"not a Subdivision Studio session (format is {d.get('format')!r})")
    version = d.get("version")
    if not isinstance(version, int) or isinstance(version, bool):
        raise SessionError(f"version must be an integer, got {version!r}")
    if version > VERSION:
        raise SessionError(f"session version {version} is newer than this studio reads ({VERSION})")
    pts = d.get("points")
    if not isinstance(pts, list) or len(pts) < 2:
        raise SessionError("points: expected a list of at least 2 [x, y] pairs")
    dim = None
    out_pts = []
    for i, p in enumerate(pts):
        if not isinstance(p, list) or len(p) not in (2, 3):
            raise SessionError(f"points[{i}]: expected [x, y] or [x, y, z], got {p!r}")
        dim = dim or len(p)
        if len(p) != dim:
            raise SessionError(f"points[{i}]: has {len(p)} coordinates, the others {dim}")
        out_pts.append([_number(x, f"points[{i}][{j}]") for j, x in enumerate(p)])
    closed = d.get("closed", True)
    if not isinstance(closed, bool):
        raise SessionError(f"closed: expected true or false, got {closed!r}")
    sch = d.get("scheme", {})
    if not isinstance(sch, dict) or sch.get("name") not in FAMILIES:
        raise SessionError(f"scheme.name: expected one of {', '.join(FAMILIES)}, got {sch!r}")
    params = sch.get("params", {})
    if not isinstance(params, dict):
        raise SessionError("scheme.params: expected an object")
    clean = {}
    for key, val in params.items():
        if key in ("beta", "coeffs"):
            if not isinstance(val, list):
                raise SessionError(f"scheme.params.{key}: expected a list of numbers")
            clean[key] = [_number(x, f"scheme.params.{key}[{i}]") for i, x in enumerate(val)]
        elif val is None:
            continue
        elif isinstance(val, int) and not isinstance(val, bool):
            clean[key] = val
        else:
            raise SessionError(f"scheme.params.{key}: expected an integer, got {val!r}")
    try:
        schemes.make(sch["name"], **clean)
    except ValueError as exc:
        raise SessionError(f"scheme: {exc}") from None
    levels = d.get("levels", 6)
    if not isinstance(levels, int) or isinstance(levels, bool) or not 0 <= levels <= 14:
        raise SessionError(f"levels: expected an integer from 0 to 14, got {levels!r}")
    view = d.get("view", {})
    if not isinstance(view, dict):
        raise SessionError("view: expected an object")
    v = {}
    for key, val in view.items():
        if key not in DEFAULT_VIEW:
            continue                               # unknown view options from other versions: ignored
        if key == "camera":
            if val is not None:
                if not isinstance(val, list) or len(val) != 3:
                    raise SessionError("view.camera: expected [centre x, centre y, half height] or null")
                val = [_number(x, f"view.camera[{i}]") for i, x in enumerate(val)]
                if val[2] <= 0:
                    raise SessionError("view.camera[2]: the half height must be positive")
            v[key] = val
        elif isinstance(DEFAULT_VIEW[key], bool):
            if not isinstance(val, bool):
                raise SessionError(f"view.{key}: expected true or false, got {val!r}")
            v[key] = val
        else:
            v[key] = _number(val, f"view.{key}")
    return {"points": out_pts, "closed": closed, "scheme": {"name": sch["name"], "params": clean},
            "levels": levels, "view": v}


def read_session(path) -> dict:
    try:
        text = Path(path).read_text(encoding="utf-8")
    except OSError as exc:
        raise SessionError(f"cannot read {path}: {exc.strerror or exc}") from None
    except UnicodeDecodeError:
        raise SessionError(f"{path} is not a text (UTF-8) file") from None
    try:
        d = json.loads(text)
    except json.JSONDecodeError as exc:
        raise SessionError(f"{path}: not valid JSON (line {exc.lineno}, column {exc.colno}: {exc.msg})") from None
    try:
        return validate_session(d)
    except SessionError as exc:
        raise SessionError(f"{path}: {exc}") from None


def session_json(state: dict) -> str:
    return json.dumps({"format": FORMAT, "version": VERSION, **state}, indent=2) + "\n"


def write_session(path, state: dict) -> None:
    atomic_write(path, session_json(state))


def read_points_csv(path) -> np.ndarray:
    """x,y[,z] per line; an optional header line; '#' comments.  Errors name the line and column."""
    try:
        text = Path(path).read_text(encoding="utf-8")
    except (OSError, UnicodeDecodeError) as exc:
        raise SessionError(f"cannot read {path}: {exc}") from None
    rows, dim = [], None
    for lineno, row in enumerate(csv.reader(io.StringIO(text)), start=1):
        if not row or not "".join(row).strip() or row[0].lstrip().startswith("#"):
            continue
        vals = []
        for col, cell in enumerate(row, start=1):
            try:
                v = float(cell)
            except ValueError:
                if not rows and dim is None and lineno == 1:
                    vals = None                    # a header line
                    break
                raise SessionError(f"{path}: line {lineno}, column {col}: {cell.strip()!r} is not a number") from None
            if not math.isfinite(v):
                raise SessionError(f"{path}: line {lineno}, column {col}: {cell.strip()!r} is not finite")
            vals.append(v)
        if vals is None:
            continue
        if len(vals) not in (2, 3):
            raise SessionError(f"{path}: line {lineno}: expected 2 or 3 values, got {len(vals)}")
        if dim is not None and len(vals) != dim:
            raise SessionError(f"{path}: line {lineno}: expected {dim} values like the lines before, got {len(vals)}")
        dim = len(vals)
        rows.append(vals)
    if len(rows) < 2:
        raise SessionError(f"{path}: needs at least 2 points, found {len(rows)}")
    return np.array(rows)


def write_points_csv(path, P) -> None:
    P = np.asarray(P, dtype=float)
    head = "x,y" if P.shape[1] == 2 else "x,y,z"
    lines = [head] + [",".join(repr(float(v)) for v in row) for row in P]
    atomic_write(path, "\n".join(lines) + "\n")


def write_vtp(path, Q, closed: bool, scalars: dict | None = None) -> None:
    """The curve as VTK PolyData (XML .vtp), with point data arrays (e.g. curvature)."""
    from .scene import curve_polydata
    mesh = curve_polydata(Q, closed, scalars)
    fd, tmp = tempfile.mkstemp(suffix=".vtp", dir=Path(path).parent or ".")
    os.close(fd)
    try:
        mesh.save(tmp)
        os.replace(tmp, path)
    except BaseException:
        if os.path.exists(tmp):
            os.unlink(tmp)
        raise


def examples() -> dict:
    """Example control polygons shipped in resources/examples (name -> (points, closed))."""
    out = {}
    for p in sorted((RESOURCES / "examples").glob("*.json")):
        d = json.loads(p.read_text(encoding="utf-8"))
        out[d["name"]] = (np.array(d["points"], dtype=float), bool(d.get("closed", True)))
    return out
