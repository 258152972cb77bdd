"""What the engine takes as a control polygon, before its values are checked (validate.points).

* an array-like of real numbers of shape (n, d), or a batch (m, n, d) of m polygons of n points each;
* anything with a ``.points`` attribute (a ``pyvista.PolyData``, a mesh of another library): its points,
  in the order and with the open/closed kind its line connectivity gives when it has one (VTK's cell
  arrays: ``lines`` as ``[k, i0, i1, ..., i(k-1), k, ...]``, ``faces`` likewise).  A single polyline is
  closed when its last index repeats its first (``pyvista.PolyData(P, lines=[n + 1, 0, 1, ..., n - 1, 0])``,
  ``pyvista.Polygon``); two-point segments (``pyvista.lines_from_points``) are chained, closed when they
  form a loop; a single polygon face (``pyvista.Circle``) is closed.  No connectivity: the points as given.

Wrong types are a ``TypeError`` (None, a string, a mapping, complex or non-numeric values), wrong shapes or
values a ``ValueError``, as numpy and scipy do.  Nothing here imports pyvista or VTK."""

from __future__ import annotations

import numbers

import numpy as np

_NOT_POINTS = (str, bytes, bytearray, dict, set, frozenset)


def type_error(P) -> TypeError:
    return TypeError(
        f"points must be an (n, d) array-like of real numbers (or have .points), "
        f"got {type(P).__name__}{'' if P is None else ' ' + _short(P)}"
    )


def _short(x, n: int = 40) -> str:
    s = repr(x)
    return s if len(s) <= n else s[: n - 3] + "..."


def _cells(flat) -> list[np.ndarray]:
    """VTK's flat cell array ``[k, i0 .. i(k-1), k, ...]`` as a list of index arrays."""
    flat = np.asarray(flat, dtype=np.int64).ravel()
    out, i = [], 0
    while i < flat.size:
        k = int(flat[i])
        if k < 0 or i + 1 + k > flat.size:
            raise ValueError(f"points: the line connectivity is not a VTK cell array (cell size {k} at {i})")
        out.append(flat[i + 1 : i + 1 + k])
        i += 1 + k
    return out


def _chain(segments: list[np.ndarray]):
    """Order two-point segments into one path: (indices, closed); a ValueError if they are not one."""
    nxt: dict[int, list[int]] = {}
    for a, b in segments:
        nxt.setdefault(int(a), []).append(int(b))
        nxt.setdefault(int(b), []).append(int(a))
    if any(len(v) > 2 for v in nxt.values()):
        raise ValueError("points: the lines branch (a point on more than two segments); give one polyline")
    ends = [p for p, v in nxt.items() if len(v) == 1]
    start = ends[0] if ends else int(segments[0][0])
    order, prev, cur = [start], None, start
    while True:
        options = [q for q in nxt[cur] if q != prev] if prev is not None else nxt[cur][:1]
        if not options or options[0] == start:
            break
        prev, cur = cur, options[0]
        order.append(cur)
    if len(order) != len(nxt):
        raise ValueError("points: the line segments form more than one piece; give one polyline at a time")
    return np.array(order), not ends


def from_points_attribute(obj):
    """(points (n, d) array, closed or None) of an object with ``.points`` (see the module docstring)."""
    pts = np.asarray(obj.points)
    if pts.ndim != 2:
        raise ValueError(f"points: {type(obj).__name__}.points must be an (n, d) array, got shape {pts.shape}")
    lines = getattr(obj, "lines", None)
    faces = getattr(obj, "faces", None)
    cells = _cells(lines) if lines is not None and np.size(lines) else []
    if not cells and faces is not None and np.size(faces):
        polygons = _cells(faces)
        if len(polygons) != 1:
            raise ValueError(
                f"points: {type(obj).__name__} has {len(polygons)} faces and no lines; give one polyline or one polygon"
            )
        return pts[polygons[0]], True
    if not cells:
        return pts, None
    if len(cells) == 1:
        ids = cells[0]
        if len(ids) > 2 and ids[0] == ids[-1]:
            return pts[ids[:-1]], True
        return pts[ids], False
    if all(len(c) == 2 for c in cells):
        ids, closed = _chain(cells)
        return pts[ids], closed
    raise ValueError(f"points: {type(obj).__name__} has {len(cells)} polylines; give one at a time")


def polygon_input(P, closed):
    """(array-like, closed: bool) for ``subdivide``: ``.points`` objects unpacked, ``closed=None`` taken
    from their connectivity, else True; wrong types refused with a TypeError."""
    if closed is not None and not isinstance(closed, (bool, np.bool_)):
        raise TypeError(f"closed must be True or False, got {_short(closed)}")
    if P is None or isinstance(P, _NOT_POINTS):
        raise type_error(P)
    if not isinstance(P, np.ndarray) and hasattr(P, "points"):
        P, found = from_points_attribute(P)
        if closed is None:
            closed = found
    return P, True if closed is None else bool(closed)


def count(value, name: str) -> int:
    """An integer count (a Python or numpy integer; not a bool, not a float, even 2.0): a TypeError
    otherwise.  Its range is checked by the caller (validate.nonneg_int)."""
    if isinstance(value, (bool, np.bool_)) or not isinstance(value, numbers.Integral):
        kind = "a bool" if isinstance(value, (bool, np.bool_)) else type(value).__name__
        raise TypeError(f"{name} must be an integer, got {_short(value)} ({kind})")
    return int(value)
