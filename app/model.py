"""The studio's state: control polygon, scheme settings, view options.  No Qt: views subscribe to the
``changed`` signal (psygnal), so the model is testable headless.  Every edit can be undone."""

from __future__ import annotations

import copy

import numpy as np
from psygnal import Signal

from subdivstudio import schemes

#: families the studio offers, with their parameters and defaults
FAMILIES = {
    "L": {"k": 2},
    "C": {"k": 2},
    "DD": {"n": 3, "k": 1},
    "kappa": {"k": 2},
    "variational": {"order": 3},
    "implicit": {"beta": [1.0, 0.0, -9.0, 16.0, -9.0, 0.0, 1.0]},
    "mask": {"coeffs": [0.125, 0.5, 0.75, 0.5, 0.125], "offset": -2},  # schemes.from_mask: cubic B-spline
    # a mask with named parameters (schemes.family): the four-point family, w = 1/16 the DD four-point
    "family": {"coeffs": "-w, 0, 1/2+w, 1, 1/2+w, 0, -w", "offset": -3, "arity": 2, "values": {"w": "1/16"}},
    "ternary-bspline": {"degree": 3},
    "ternary-4point": {"mu": "1/11"},
    "exp-bspline": {"n": 8},  # non-stationary: reproduces the circle through 8 uniform samples
    "exp-4point": {"n": 8},
}

DEFAULT_VIEW = {
    "show_polygon": True,
    "show_comb": False,
    "comb_scale": 0.3,
    "overlay_k": False,
    "show_scalar_bar": True,
    "camera": None,  # camera: [centre x, centre y, half height]
    "colour_by": "kappa",
    "colour_range": "full",
    "show_grid": False,  # the 2-D viewport's grid and axes (app.grid)
    "snap_to_grid": False,  # placed and dragged points land on the grid
    "grid_step": 0.0,  # the grid's step in world units; 0: automatic (1-2-5, about 10 lines a view)
}
#: the comb's length relative to its automatic scale (app.plots.auto_comb_scale): the studio's field and
#: what a session may hold (1e308 made the teeth overflow to inf)
COMB_SCALE_RANGE = (0.01, 10.0)
#: the view options that are one of a few words (app.colouring: what the curve is coloured by, over which
#: range)
VIEW_CHOICES = {"colour_by": ("kappa", "abs_kappa", "kappa_prime", "edge"), "colour_range": ("full", "robust")}
#: view options of 3-D sessions only (saved under "view3d", so 2-D session files are as before):
#: camera3d = [position xyz, focal point xyz, view up xyz, parallel scale]; frenet_at = where the Frenet
#: frame is drawn, as a fraction of the curve's arc length (0 .. 1), or None for no frame.  The tube's
#: ``colour_by`` is spelled as the 2-D option and takes the 3-D words (``COLOUR_BY_3D``): a 3-D session's
#: view shows its own, and ``set_view`` routes a value by the words (the two lists have none in common)
DEFAULT_VIEW3D = {"colour_by": "curvature", "show_tube": True, "perspective": True, "camera3d": None, "frenet_at": None}
COLOUR_BY_3D = ("curvature", "torsion")
#: the spelling of ``colour_by`` in 3-D session files written before it was one (read as ``colour_by``)
OLD_VIEW3D_NAMES = {"color_by": "colour_by"}


def split_view(view: dict) -> tuple:
    """(2-D options, 3-D options) of a dict of view options: the keys of ``DEFAULT_VIEW3D`` are 3-D,
    ``colour_by`` is 3-D when it is one of ``COLOUR_BY_3D``."""
    view2, view3 = {}, {}
    for key, val in view.items():
        three = key in DEFAULT_VIEW3D and (key != "colour_by" or val in COLOUR_BY_3D)
        (view3 if three else view2)[key] = val
    return view2, view3


def frenet_position(value) -> float:
    """``value`` as the Frenet frame's arc-length fraction (a number in [0, 1])."""
    if isinstance(value, bool) or not isinstance(value, (int, float, np.floating, np.integer)):
        raise TypeError(f"frenet_at: expected a number in [0, 1] or None, got {value!r}")
    f = float(value)
    if not 0.0 <= f <= 1.0:
        raise ValueError(f"frenet_at: expected a fraction of the curve's length in [0, 1], got {value!r}")
    return f


class Session:
    """Evented state.  ``changed`` emits one of "points", "scheme", "view", "all"."""

    changed = Signal(str)
    MAX_UNDO = 500
    #: the undo history keeps at most this many bytes of point arrays (500 steps of 16 bytes a point are
    #: 8 GB at a million points; 512 MiB are 32 steps there, all 500 up to 65,000 points)
    MAX_UNDO_BYTES = 2**29

    def __init__(self, points=None, closed=True, scheme=("kappa", {"k": 2}), levels=6, view=None):
        self._points = np.zeros((0, 2)) if points is None else np.array(points, dtype=float)
        self._closed = bool(closed)
        self._scheme = (scheme[0], dict(scheme[1]))
        self._levels = int(levels)
        view2, view3 = split_view(view or {})
        self._view = {**DEFAULT_VIEW, **view2}
        self._view3d = {**DEFAULT_VIEW3D, **view3}
        self._undo, self._redo = [], []
        self._drag_snapshot = None
        self.dirty = False
        self.path = None

    # state --------------------------------------------------------------------------------------------
    @property
    def points(self) -> np.ndarray:
        return self._points.copy()

    @property
    def closed(self) -> bool:
        return self._closed

    @property
    def scheme_name(self) -> str:
        return self._scheme[0]

    @property
    def scheme_params(self) -> dict:
        return copy.deepcopy(self._scheme[1])

    @property
    def levels(self) -> int:
        return self._levels

    @property
    def view(self) -> dict:
        """The view options; a 3-D session's include its ``DEFAULT_VIEW3D`` options."""
        return {**self._view, **self._view3d} if self.dim == 3 else dict(self._view)

    @property
    def dim(self) -> int:
        """2 or 3: the number of coordinates of the control points."""
        return 3 if self._points.ndim == 2 and self._points.shape[1] == 3 else 2

    def scheme(self):
        """The scheme object (may raise ValueError for bad parameters)."""
        return schemes.make(self._scheme[0], **self._scheme[1])

    def _snapshot(self):
        """The undoable state.  The points array is shared, not copied: every edit makes a new array and
        never writes into the old one (made read-only here, so that nothing can), so a snapshot of a
        million points costs nothing and an undo step of one moved point holds one array, not two."""
        self._points.flags.writeable = False
        return (self._points, self._closed, copy.deepcopy(self._scheme), self._levels)

    def _restore(self, snap):
        self._points, self._closed, self._scheme, self._levels = (snap[0], snap[1], copy.deepcopy(snap[2]), snap[3])

    def _record(self):
        self._undo.append(self._snapshot())
        del self._undo[: -self.MAX_UNDO]
        held, first, seen = 0, 0, set()  # the newest steps whose arrays fit MAX_UNDO_BYTES (the newest always)
        for j in range(len(self._undo) - 1, -1, -1):
            arr = self._undo[j][0]
            if id(arr) not in seen:
                seen.add(id(arr))
                held += arr.nbytes
            if held > self.MAX_UNDO_BYTES and j < len(self._undo) - 1:
                first = j + 1
                break
        del self._undo[:first]
        self._redo.clear()
        self.dirty = True

    # edits ------------------------------------------------------------------------------------------
    def set_points(self, P, record: bool = True):
        P = np.array(P, dtype=float)
        if P.ndim != 2 or P.shape[1] not in (2, 3):
            raise ValueError(f"points must be an (n, 2) or (n, 3) array, got shape {P.shape}")
        if record:
            self._record()
        self._points = P
        self.changed.emit("points")

    def set_polygon(self, P, closed: bool):
        """Replace the polygon and its topology in one undoable edit (loading an example)."""
        P = np.array(P, dtype=float)
        if P.ndim != 2 or P.shape[1] not in (2, 3):
            raise ValueError(f"points must be an (n, 2) or (n, 3) array, got shape {P.shape}")
        self._record()
        self._points, self._closed = P, bool(closed)
        self.changed.emit("scheme")

    def set_point(self, i: int, xyz):
        """Set the coordinates of point i (typed into the table); one undoable edit."""
        xyz = np.asarray(xyz, dtype=float).ravel()
        if not np.all(np.isfinite(xyz)):
            raise ValueError(f"point {i}: coordinates must be finite numbers, got {xyz.tolist()}")
        if not 0 <= i < len(self._points):
            raise ValueError(f"there is no point {i}; the polygon has {len(self._points)} points")
        self._record()
        P = self._points.copy()
        P[i, : len(xyz)] = xyz[: P.shape[1]]
        self._points = P
        self.changed.emit("points")

    def move_point(self, i: int, xy):
        """Move point i (during a drag the undo entry is made once, in begin_drag)."""
        if self._drag_snapshot is None:
            self._record()
        P = self._points.copy()
        m = min(len(xy), P.shape[1])  # (x, y) in 2-D; (x, y, z) in 3-D
        P[i, :m] = np.asarray(xy, dtype=float)[:m]
        self._points = P
        self.changed.emit("points")

    def begin_drag(self):
        self._record()
        self._drag_snapshot = True

    def end_drag(self):
        self._drag_snapshot = None

    def insert_point(self, edge: int, xy):
        """Insert a point after vertex ``edge`` (on the edge edge -> edge+1)."""
        self._record()
        p = np.zeros(self._points.shape[1])
        m = min(len(xy), len(p))
        p[:m] = np.asarray(xy, dtype=float)[:m]
        self._points = np.insert(self._points, edge + 1, p, axis=0)
        self.changed.emit("points")

    def add_point(self, xy, at_start: bool = False):
        """A new point at the end of the polygon (``at_start``: before its first point: an open polygon
        extends at either end); one undoable edit."""
        xy = np.asarray(xy, dtype=float).ravel()
        if xy.size < 2 or not np.all(np.isfinite(xy[:2])):
            raise ValueError(f"a new point needs two finite coordinates, got {xy.tolist()}")
        self._record()
        dim = self._points.shape[1] if self._points.ndim == 2 and self._points.shape[1] in (2, 3) else 2
        p = np.zeros((1, dim))
        p[0, :2] = xy[:2]
        self._points = np.vstack([p, self._points] if at_start else [self._points.reshape(-1, dim), p])
        self.changed.emit("points")

    def delete_point(self, i: int):
        if len(self._points) <= 2:
            raise ValueError("a polygon needs at least two points")
        self._record()
        self._points = np.delete(self._points, i, axis=0)
        self.changed.emit("points")

    def set_scheme(self, name: str, params: dict | None = None, record: bool = True):
        """Change the scheme (validated first, ValueError when the engine refuses it); ``record=False``:
        no undo entry of its own (a slider's moves after the first of one drag, app.qt.param_dock)."""
        if name not in FAMILIES:
            raise ValueError(f"unknown scheme {name!r}; valid names: {', '.join(FAMILIES)}")
        params = dict(FAMILIES[name] if params is None else params)
        schemes.make(name, **params)  # validate before changing anything
        if (name, params) == self._scheme:
            return
        if record:
            self._record()
        else:
            self.dirty = True
        self._scheme = (name, params)
        self.changed.emit("scheme")

    def set_param(self, key: str, value):
        params = self.scheme_params
        if value is None:
            params.pop(key, None)
        else:
            params[key] = value
        self.set_scheme(self.scheme_name, params)

    def set_levels(self, levels: int):
        levels = int(levels)
        if not 0 <= levels <= 14:
            raise ValueError(f"levels must be between 0 and 14, got {levels}")
        if levels != self._levels:
            self._record()
            self._levels = levels
            self.changed.emit("scheme")

    def set_closed(self, closed: bool):
        if bool(closed) != self._closed:
            self._record()
            self._closed = bool(closed)
            self.changed.emit("scheme")

    def set_dimension(self, dim: int):
        """Make the session 2-D or 3-D, one undoable edit: 2 -> 3 puts the polygon in the plane z = 0;
        3 -> 2 drops z, refused (ValueError) unless every point has the same z (the plane z = c is
        dropped with it)."""
        if dim not in (2, 3):
            raise ValueError(f"a session is 2-D or 3-D, not {dim!r}-D")
        if dim == self.dim:
            return
        P = self._points
        if dim == 3:
            Q = np.c_[P, np.zeros(len(P))]
        else:
            z = P[:, 2]
            if len(z) and np.any(z != z[0]):
                far = int(np.argmax(np.abs(z - z[0])))
                raise ValueError(
                    f"cannot make this session 2-D: its points are not in one plane z = const "
                    f"(point {far} has z = {z[far]:.6g}, point 0 has z = {z[0]:.6g}); "
                    "set their z in the point table first"
                )
            Q = P[:, :2].copy()
        self._record()
        self._points = Q
        self.changed.emit("all")

    def set_view(self, **kw):
        unknown = set(kw) - set(DEFAULT_VIEW) - set(DEFAULT_VIEW3D)
        if unknown:
            raise ValueError(f"unknown view option(s): {', '.join(sorted(unknown))}")
        for key, val in kw.items():
            if key == "grid_step" and not (
                isinstance(val, (int, float)) and not isinstance(val, bool) and np.isfinite(val) and val >= 0
            ):
                raise ValueError(f"grid_step: expected a number >= 0 (0: automatic), got {val!r}")
            if key == "colour_by" and val in COLOUR_BY_3D:
                continue
            if key in VIEW_CHOICES and val not in VIEW_CHOICES[key]:
                words = VIEW_CHOICES[key] + (COLOUR_BY_3D if key == "colour_by" else ())
                raise ValueError(f"{key}: expected one of {', '.join(words)}, got {val!r}")
        if "comb_scale" in kw:
            c = kw["comb_scale"]
            lo, hi = COMB_SCALE_RANGE
            if isinstance(c, bool) or not isinstance(c, (int, float)) or not lo <= c <= hi:
                raise ValueError(f"comb_scale: expected a number from {lo:g} to {hi:g}, got {c!r}")
        if kw.get("frenet_at") is not None:
            kw["frenet_at"] = frenet_position(kw["frenet_at"])
        view2, view3 = split_view(kw)
        self._view3d.update(view3)
        self._view.update(view2)
        self.dirty = True
        self.changed.emit("view")

    def load_view_camera(self, camera):
        """Record the camera the views show (no change signal: the view already shows it)."""
        self._view["camera"] = None if camera is None else [float(x) for x in camera]

    # history ----------------------------------------------------------------------------------------
    @property
    def can_undo(self) -> bool:
        return bool(self._undo)

    @property
    def can_redo(self) -> bool:
        return bool(self._redo)

    def undo(self):
        if self._undo:
            self._redo.append(self._snapshot())
            self._restore(self._undo.pop())
            self._dirty = not self._as_saved()
            self.changed.emit("all")

    def redo(self):
        if self._redo:
            self._undo.append(self._snapshot())
            self._restore(self._redo.pop())
            self._dirty = not self._as_saved()
            self.changed.emit("all")

    @property
    def dirty(self) -> bool:
        """Changed since the last save or load (undoing back to the saved state is not a change)."""
        return self._dirty

    @dirty.setter
    def dirty(self, value):
        self._dirty = bool(value)
        if not value:  # saved or loaded: the state an undo may come back to
            self._saved = (self._snapshot(), self._view_key())

    def _view_key(self) -> dict:
        return {k: v for k, v in self._view.items() if k != "camera"}

    def _as_saved(self) -> bool:
        saved = getattr(self, "_saved", None)
        if saved is None:
            return False
        (P, closed, scheme, levels), view = saved
        return (
            P.shape == self._points.shape
            and np.array_equal(P, self._points)
            and closed == self._closed
            and scheme == self._scheme
            and levels == self._levels
            and view == self._view_key()
        )

    # whole-state ------------------------------------------------------------------------------------
    def load_view_camera3d(self, camera):
        """Record the 3-D camera the viewport shows (no change signal)."""
        self._view3d["camera3d"] = None if camera is None else [float(x) for x in camera]

    def to_dict(self, arrays: bool = False) -> dict:
        """The state as a session's dict; ``arrays``: the points as the (read-only, shared) array, a
        snapshot that costs nothing however many points (for an autosave written off the GUI thread)."""
        if arrays:
            self._points.flags.writeable = False
        d = {
            "points": self._points if arrays else self._points.tolist(),
            "closed": self._closed,
            "scheme": {"name": self._scheme[0], "params": copy.deepcopy(self._scheme[1])},
            "levels": self._levels,
            "view": dict(self._view),
        }
        if self.dim == 3:
            d["view3d"] = dict(self._view3d)
        return d

    def load_dict(self, d: dict):
        """Replace the whole state (``d`` as validated by app.session_io)."""
        self._points = np.array(d["points"], dtype=float)
        if self._points.size == 0:
            self._points = np.zeros((0, 2))  # an empty canvas
        self._closed = bool(d["closed"])
        self._scheme = (d["scheme"]["name"], dict(d["scheme"]["params"]))
        self._levels = int(d["levels"])
        self._view = {**DEFAULT_VIEW, **d.get("view", {})}
        self._view3d = {**DEFAULT_VIEW3D, **d.get("view3d", {})}
        self._undo.clear()
        self._redo.clear()
        self.dirty = False
        self.changed.emit("all")
