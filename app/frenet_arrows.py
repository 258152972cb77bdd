"""The Frenet frame drawn in the 3-D viewport: three arrows (tangent T red, principal normal N green,
binormal B blue) at a point of the subdivided curve, the discrete frame of analysis.space_curves
(``frenet_frame``: T along the chord of the vertex's neighbours, N towards the centre of the circle through
the vertex and its neighbours, B = T x N).

One unit arrow mesh is made once per arrow; placing the frame sets each actor's matrix (position,
direction, length), so that a frame following a drag or the mouse changes three 4 x 4 matrices and
nothing else (no new meshes, actors or shaders)."""

from __future__ import annotations

import numpy as np
import pyvista as pv
from vtkmodules.vtkCommonMath import vtkMatrix4x4
from vtkmodules.vtkRenderingCore import vtkActor, vtkPolyDataMapper

from subdivstudio.analysis import space_curves

COLOURS = ("#d62728", "#2ca02c", "#1f4fd6")  # T, N, B
NAMES = ("T", "N", "B")


def total_length(curve) -> float:
    """The curve's length (a closed curve's closing edge included)."""
    if not len(curve.edges):
        return 0.0
    return float(np.sum(curve.edges))


def index_at(curve, fraction: float) -> int:
    """The vertex of ``curve`` nearest to the arc length s = ``fraction`` x its length, s measured from
    the curve's origin s = 0 (``CurveResult.arc``, docs/conventions.md); a closed curve wraps around."""
    f = float(fraction)
    if not np.isfinite(f):
        raise ValueError(f"the Frenet frame's position must be a number in [0, 1], got {fraction!r}")
    f = min(max(f, 0.0), 1.0)
    arc = np.asarray(curve.arc, dtype=float)
    n = len(arc)
    L = total_length(curve)
    if n == 0:
        raise ValueError("there is no curve to place a Frenet frame on")
    s = f * L
    if curve.closed and L > 0:
        d = np.abs((arc - s + 0.5 * L) % L - 0.5 * L)  # the distance around the loop
        return int(np.argmin(d))
    return int(np.argmin(np.abs(arc - s)))


def frame_at(curve, i: int):
    """(point, T, N, B) at vertex ``i`` of ``curve`` from the five vertices around it (the discrete frame
    only reads a vertex's neighbours: the whole curve is not differenced for one point)."""
    Q = np.asarray(curve.Q, dtype=float)
    n = len(Q)
    if curve.closed:
        idx = np.arange(i - 2, i + 3) % n
    else:
        lo = int(np.clip(i - 2, 0, max(n - 5, 0)))
        idx = np.arange(lo, min(lo + 5, n))
    j = int(np.flatnonzero(idx == i)[0])
    return space_curves.frenet_frame(Q[idx], closed=False, i=j)


def _basis_matrix(origin, direction, length) -> vtkMatrix4x4:
    """The matrix that maps the unit arrow along +x at the origin onto the arrow from ``origin`` along
    ``direction`` (a unit vector) of ``length``, its cross-section scaled alike."""
    d = np.asarray(direction, dtype=float)
    helper = np.eye(3)[int(np.argmin(np.abs(d)))]
    u = np.cross(d, helper)
    u /= np.linalg.norm(u) or 1.0
    w = np.cross(d, u)
    M = np.eye(4)
    M[:3, 0], M[:3, 1], M[:3, 2], M[:3, 3] = length * d, length * u, length * w, origin
    m = vtkMatrix4x4()
    m.DeepCopy(M.ravel())
    return m


class FrameArrows:
    """Three arrow actors in ``renderer``, hidden until placed."""

    def __init__(self, renderer):
        self.renderer = renderer
        self.frame = None  # (point, T, N, B) drawn, or None
        self.length = 0.0
        self.actors = []
        unit = pv.Arrow(start=(0.0, 0.0, 0.0), direction=(1.0, 0.0, 0.0), scale=1.0)
        for colour in COLOURS:
            mapper = vtkPolyDataMapper()
            mapper.SetInputData(unit)
            mapper.ScalarVisibilityOff()
            actor = vtkActor()
            actor.SetMapper(mapper)
            actor.GetProperty().SetColor(pv.Color(colour).float_rgb)
            actor.SetPickable(False)
            actor.SetVisibility(False)
            renderer.AddActor(actor)
            self.actors.append(actor)

    @property
    def visible(self) -> bool:
        return self.frame is not None

    def place(self, frame, length: float) -> bool:
        """Draw ``frame`` = (point, T, N, B) with arrows ``length`` long, or hide them (None); True when
        the picture changed."""
        if frame is None:
            if self.frame is None:
                return False
            self.frame = None
            for actor in self.actors:
                actor.SetVisibility(False)
            return True
        point = np.asarray(frame[0], dtype=float)
        for actor, direction in zip(self.actors, frame[1:]):
            actor.SetUserMatrix(_basis_matrix(point, direction, length))
            actor.SetVisibility(True)
        self.frame, self.length = tuple(np.asarray(v, dtype=float).copy() for v in frame), float(length)
        return True

    def drawn(self) -> list:
        """The arrows as VTK draws them: for each of T, N, B the (m, 3) world points of its mesh (the
        unit arrow through the actor's matrix)."""
        out = []
        for actor in self.actors:
            pts = pv.wrap(actor.GetMapper().GetInput()).points
            M = np.array([[actor.GetMatrix().GetElement(r, c) for c in range(4)] for r in range(4)])
            out.append(pts @ M[:3, :3].T + M[:3, 3])
        return out

    def remove(self):
        for actor in self.actors:
            self.renderer.RemoveActor(actor)
        self.actors = []
        self.frame = None
