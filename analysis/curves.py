"""Measurements of polygons: discrete curvature (circumcircle rule), arc length, kappa'(s), normals,
curvature combs (generalized LR paper, Figure 9), edge lengths (Figure 8) and c/sqrt(a) (Figure 10); torsion of space curves (analysis.space_curves)."""
from __future__ import annotations

import numpy as np

from subdivstudio.schemes.validate import normalise

from .progress import check, report
from .space_curves import principal_normals, torsion, torsion_ill_conditioned  # noqa: F401 (public here)


def _as_points(Q) -> np.ndarray:
    Q = np.asarray(Q, dtype=float)
    if Q.ndim != 2 or Q.shape[1] not in (2, 3) or len(Q) < 2:
        raise ValueError(f"expected an (n, 2) or (n, 3) polygon with n >= 2, got shape {Q.shape}")
    if not np.all(np.isfinite(Q)):
        raise ValueError("the polygon has non-finite coordinates")
    return Q


def _triples(Q, closed):
    if closed:
        return np.roll(Q, 1, axis=0), Q, np.roll(Q, -1, axis=0)
    a, b, c = Q[:-2], Q[1:-1], Q[2:]
    return a, b, c


def circumcurvature(a, b, c) -> np.ndarray:
    """Signed curvature 1/R of the circle through a, b, c (positive when a->b->c turns counter-clockwise;
    unsigned for 3-D points); 0 for collinear or coincident points."""
    u, v, w = b - a, c - b, c - a
    if a.shape[-1] == 2:
        cr = u[..., 0] * v[..., 1] - u[..., 1] * v[..., 0]
    else:
        cr = np.linalg.norm(np.cross(u, v), axis=-1)
    den = np.linalg.norm(u, axis=-1) * np.linalg.norm(v, axis=-1) * np.linalg.norm(w, axis=-1)
    return np.divide(2.0 * cr, den, out=np.zeros_like(cr), where=den > 0)


def curvature(Q, closed: bool = True) -> np.ndarray:
    """Discrete curvature at every vertex: the circumcircle of the vertex and its two neighbours.

    Planar (n, 2) polygons: signed, positive where the polygon turns counter-clockwise.  Space (n, 3)
    polygons: unsigned, |kappa| = 1/R (a space curve has no turning sense; its principal normal,
    :func:`principal_normals`, points to the circle's centre), also for 3-D points in a plane.

    Open polygons: the end vertices take the curvature of the circle through the first (last) three
    points, a one-sided version of the same rule."""
    Q, e = normalise(_as_points(Q))          # power-of-two scaling: exact, no overflow at 1e300
    with np.errstate(over="ignore", under="ignore"):
        k = np.ldexp(circumcurvature(*_triples(Q, closed)), -e)
    if closed:
        return k
    if len(Q) < 3:
        return np.zeros(len(Q))
    return np.concatenate([k[:1], k, k[-1:]])


def edge_lengths(Q, closed: bool = True) -> np.ndarray:
    Q, e = normalise(_as_points(Q))          # no overflow of the squares at 1e300
    E = np.diff(np.vstack([Q, Q[:1]]) if closed else Q, axis=0)
    with np.errstate(over="ignore", under="ignore"):
        return np.ldexp(np.sqrt((E * E).sum(axis=1)), e)


def arc_length(Q, closed: bool = True) -> np.ndarray:
    """Cumulative arc length at each vertex, starting at 0 (length n)."""
    L = edge_lengths(Q, closed)
    return np.concatenate([[0.0], np.cumsum(L[:len(Q) - 1])])


def curvature_derivative(Q, closed: bool = True) -> np.ndarray:
    """kappa'(s) by central differences in arc length (one-sided at the ends of open polygons).

    kappa' scales like 1/length^2: for curves near the ends of the float64 range (sizes ~1e-160 and
    below) it is not representable, which is a ValueError rather than inf."""
    with np.errstate(over="ignore", invalid="ignore"):
        kp = _curvature_derivative(Q, closed)
    if not np.all(np.isfinite(kp)):
        raise ValueError("kappa' of this curve is beyond the float64 range (the curve is too small)")
    return kp


def _curvature_derivative(Q, closed):
    k = curvature(Q, closed)
    if closed:
        L = edge_lengths(Q, True)
        ds = L + np.roll(L, 1)
        return np.divide(np.roll(k, -1) - np.roll(k, 1), ds, out=np.zeros_like(k), where=ds > 0)
    s = arc_length(Q, False)
    if len(s) < 2 or np.any(np.diff(s) <= 0):
        raise ValueError("kappa' needs distinct consecutive points")
    return np.gradient(k, s)


def tangents(Q, closed: bool = True) -> np.ndarray:
    """Unit tangents at the vertices (direction of the chord between the two neighbours)."""
    Q = _as_points(Q)
    if closed:
        T = np.roll(Q, -1, axis=0) - np.roll(Q, 1, axis=0)
    else:
        T = np.gradient(Q, axis=0)
    n = np.linalg.norm(T, axis=1, keepdims=True)
    return np.divide(T, n, out=np.zeros_like(T), where=n > 0)


def normals(Q, closed: bool = True) -> np.ndarray:
    """Unit normals of a planar polygon: the tangent turned counter-clockwise by 90 degrees."""
    T = tangents(Q, closed)
    if T.shape[1] != 2:
        raise ValueError("normals are defined for planar (n, 2) polygons")
    return np.c_[-T[:, 1], T[:, 0]]


def comb(Q, closed: bool = True, scale: float = 1.0):
    """Curvature comb (Figure 9): segments from each vertex along the normal, of length kappa * scale.

    Returns (start, end), both (n, d).  Planar: along the normal, with the sign of kappa, so a
    counter-clockwise circle's comb points to its centre.  Space curves: along the principal normal
    (towards the centre of curvature) with the unsigned |kappa|."""
    Q = _as_points(Q)
    k = curvature(Q, closed)
    N = normals(Q, closed) if Q.shape[1] == 2 else principal_normals(Q, closed)
    return Q.copy(), Q + (scale * k)[:, None] * N


def signed_area(Q) -> float:
    Q = _as_points(Q)
    x, y = Q[:, 0], Q[:, 1]
    return 0.5 * float(np.dot(x, np.roll(y, -1)) - np.dot(np.roll(x, -1), y))


def isoperimetric_ratio(Q) -> float:
    """c / sqrt(a) of a closed polygon (circumference over the square root of the area)."""
    Q = normalise(_as_points(Q))[0]          # scale-invariant: computed at unit scale
    a = abs(signed_area(Q))
    if a == 0:
        raise ValueError("the polygon encloses no area")
    return float(edge_lengths(Q, True).sum() / np.sqrt(a))


def regular_ngon_ratio(n: int) -> float:
    """c/sqrt(a) of the regular n-gon: sqrt(4 n tan(pi/n))."""
    return float(np.sqrt(4 * n * np.tan(np.pi / n)))


def normalized_isoperimetric_ratio(Q) -> float:
    """c/sqrt(a) divided by its value for the regular n-gon (Figure 10): 1 for regular polygons."""
    return isoperimetric_ratio(Q) / regular_ngon_ratio(len(Q))


def smoothing_ratios(P, smoother, stages: int, progress=None, cancel=None) -> np.ndarray:
    """Normalized c/sqrt(a) after 0..stages smoothing stages S without refinement (Figure 10).

    ``smoother`` is a scheme of the generalized LR family or its smoothing operator."""
    S = getattr(smoother, "S", smoother)
    F, _ = normalise(_as_points(P))          # c/sqrt(a) is scale-free; the smoothing squares overflow at 1e155
    if F.shape[1] != 2:
        raise ValueError("c/sqrt(a) needs a planar (n, 2) polygon")
    out = np.empty(stages + 1)
    out[0] = normalized_isoperimetric_ratio(F)
    for i in range(1, stages + 1):
        F = S.periodic(F)
        out[i] = normalized_isoperimetric_ratio(F)
        if i % 16 == 0:
            report(progress, i / stages, f"smoothing stage {i}/{stages}")
            check(cancel, "c/sqrt(a) sweep")
    return out
