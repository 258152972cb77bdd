"""PyVista in and out: the engine's curves as ``pyvista.PolyData``, with their measurements as point data.

    import pyvista as pv
    from subdivstudio import schemes
    from subdivstudio import pyvista as spv

    polygon = pv.Polygon(n_sides=6)                      # or pv.MultipleLines, pv.Spline, pv.Circle, ...
    curve = spv.subdivide(schemes.make("C", k=2), polygon, levels=5)
    curve.plot(scalars="curvature", line_width=4)
    curve.save("curve.vtp")

The engine takes such a mesh directly as well (``s.subdivide(mesh)``: its points in its polyline's order,
closed when the polyline closes, see ``subdivstudio.schemes.inputs``); this module turns the result back
into a mesh.  It needs the ``vtk`` extra (``pip install 'subdivision-studio[vtk]'``); the engine does not.

Point data of the meshes made here:

``curvature``
    the discrete curvature at each vertex (circumcircle rule, ``analysis.curves.curvature``): signed,
    positive for counter-clockwise turning, for a curve in a plane z = constant (2-D input, or a PolyData
    of a planar drawing); unsigned for a space curve.
``arc_length``
    the cumulative arc length at each vertex, from 0 at the first (``analysis.curves.arc_length``).
"""

from __future__ import annotations

import numpy as np

try:
    import pyvista as pv
except ImportError as exc:  # one line naming the smallest extra that brings it
    raise ImportError(
        "subdivstudio.pyvista needs the 'vtk' extra (missing module "
        f"{exc.name!r}): pip install 'subdivision-studio[vtk]'",
        name=exc.name,
    ) from None

from subdivstudio.analysis import curves
from subdivstudio.schemes import inputs

__all__ = ["to_polydata", "from_polydata", "subdivide"]


def _planar_xy(Q: np.ndarray) -> np.ndarray | None:
    """The (n, 2) xy coordinates of a curve lying in a plane z = constant (2-D input included), else None."""
    if Q.shape[1] == 2:
        return Q
    if Q.shape[1] == 3 and np.all(Q[:, 2] == Q[0, 2]):
        return Q[:, :2]
    return None


def to_polydata(Q, closed: bool = True, *, z: float = 0.0) -> pv.PolyData:
    """The polygon ``Q`` (n, 2) or (n, 3) as a ``pyvista.PolyData`` of one polyline.

    Parameters
    ----------
    Q : array_like, shape (n, 2) or (n, 3)
        The curve's points (a subdivided curve, or a control polygon).
    closed : bool
        A closed polyline repeats its first point index at its end (VTK's convention; ``from_polydata``
        and the engine read it back as closed).
    z : float, keyword-only
        The z coordinate given to 2-D points.

    Returns
    -------
    pyvista.PolyData
        ``n`` points (float64), one line cell, point data ``curvature`` and ``arc_length`` (see the module
        docstring).
    """
    if not isinstance(closed, (bool, np.bool_)):
        raise TypeError(f"closed must be True or False, got {closed!r}")
    Q = np.asarray(Q, dtype=float)
    if Q.ndim != 2 or Q.shape[1] not in (2, 3) or len(Q) < 2:
        raise ValueError(f"expected an (n, 2) or (n, 3) polygon with n >= 2, got shape {Q.shape}")
    n = len(Q)
    xyz = Q if Q.shape[1] == 3 else np.c_[Q, np.full(n, float(z))]
    lines = np.r_[n + 1, np.arange(n), 0] if closed else np.r_[n, np.arange(n)]
    mesh = pv.PolyData(xyz, lines=lines)
    flat = _planar_xy(Q)
    mesh.point_data["curvature"] = curves.curvature(Q if flat is None else flat, closed=bool(closed))
    mesh.point_data["arc_length"] = curves.arc_length(Q, closed=bool(closed))
    return mesh


def from_polydata(mesh) -> tuple[np.ndarray, bool]:
    """(points (n, 3), closed) of a mesh with one polyline, one closed loop of segments or one polygon face
    (the rules of ``subdivstudio.schemes.inputs``); a mesh without cells gives its points and True."""
    P, closed = inputs.from_points_attribute(mesh)
    return np.array(P, dtype=float), True if closed is None else closed


def subdivide(scheme, mesh, levels: int = 1, *, closed: bool | None = None) -> pv.PolyData:
    """``scheme.subdivide`` of a mesh's polyline, returned as a mesh (``to_polydata``).

    Parameters
    ----------
    scheme : subdivstudio.schemes.Scheme
        From ``schemes.make`` or ``schemes.from_mask``.
    mesh : pyvista.PolyData or array_like
        One polyline (or a loop of segments, or one polygon face); an (n, d) array is taken as it is.
    levels : int
        Subdivision steps.
    closed : bool, optional, keyword-only
        Default: the mesh's connectivity (closed when its polyline closes), True without one.

    Returns
    -------
    pyvista.PolyData
        The refined curve with ``curvature`` and ``arc_length`` point data, and the scheme as field data
        ``scheme`` (``repr``, e.g. ``schemes.make('C', k=2)``) and ``levels``.
    """
    P, closed = inputs.polygon_input(mesh, closed)
    Q = scheme.subdivide(P, levels, closed=closed)
    out = to_polydata(Q, closed)
    out.field_data["scheme"] = [repr(scheme)]
    out.field_data["levels"] = [int(levels)]
    return out
