"""The polylines the viewport draws, as PyVista meshes: a curve or polygon (z lifts it above or below the
others), and the curvature comb (Figure 9)."""

from __future__ import annotations

import numpy as np
import pyvista as pv

from subdivstudio.analysis import curves


def _xyz(P, z: float = 0.0) -> np.ndarray:
    P = np.asarray(P, dtype=float)
    return P if P.shape[1] == 3 else np.c_[P, np.full(len(P), z)]


def _lines(n, closed):
    if closed:
        return np.r_[n + 1, np.arange(n), 0]
    return np.r_[n, np.arange(n)]


def curve_polydata(Q, closed, scalars=None, z: float = 0.0) -> pv.PolyData:
    mesh = pv.PolyData(_xyz(Q, z), lines=_lines(len(Q), closed))
    for name, vals in (scalars or {}).items():
        mesh.point_data[name] = np.asarray(vals)
    return mesh


def comb_tips(Q, closed, scale, kappa) -> np.ndarray:
    """The tips of the comb's teeth: each point moved ``scale * kappa`` along its normal (the envelope)."""
    a = np.asarray(Q, dtype=float)[:, :2]
    return a + (scale * np.asarray(kappa))[:, None] * curves.normals(a, closed=closed)


def comb_polydata(Q, closed, scale, z: float = 0.0, kappa=None) -> pv.PolyData:
    """Comb teeth plus the envelope through their tips (Figure 9).  ``kappa``: the curvature at the
    points when they are a decimated copy of a finer curve (teeth of length scale * kappa)."""
    if kappa is None:
        a, b = curves.comb(Q[:, :2], closed=closed, scale=scale)
    else:
        a = Q[:, :2]
        b = a + (scale * np.asarray(kappa))[:, None] * curves.normals(a, closed=closed)
    n = len(a)
    pts = np.vstack([_xyz(a, z), _xyz(b, z)])
    teeth = np.c_[np.full(n, 2), np.arange(n), np.arange(n) + n].ravel()
    env = _lines(n, closed).copy()
    env[1:] += n
    return pv.PolyData(pts, lines=np.r_[teeth, env])
