"""Measurements of space curves: discrete torsion from four consecutive points (the discrete Frenet frame),
principal normals and Frenet frames of a polygon in R^3.

The discrete Frenet frame of a polygon (docs/space-curves.md): at vertex i the osculating plane is the
plane of p_{i-1}, p_i, p_{i+1}, with binormal b_i = e_{i-1} x e_i / |e_{i-1} x e_i| (e_i = p_{i+1} - p_i),
and the principal normal points from p_i to the centre of the circle through the three points.  The
torsion of the edge e_i is the angle between the osculating planes at its two ends, turned about e_i,
divided by the edge's length; the continuous formula tau = det(p', p'', p''') / |p' x p''|^2 (the
triple product over the curvature squared) is its limit.  The angle is taken between *unoriented*
planes, in (-pi/2, pi/2]:

    tan(phi_i) = |e_i| det(e_{i-1}, e_i, e_{i+1}) / ((e_{i-1} x e_i) . (e_i x e_{i+1}))

so a planar curve, inflections included, has phi = 0 exactly (its triple products vanish), and the value
is bounded (|tau| <= pi / (2 |e_i|)) where the curvature is small.  There the binormal is fixed by the
rounding errors of a nearly zero cross product and the angle means nothing: those points are reported
by :func:`torsion_ill_conditioned` and :func:`torsion` draws its value there from its well-conditioned
neighbours."""

from __future__ import annotations

import numpy as np

from subdivstudio.schemes.validate import normalise

from .keyword_only import keyword_only

#: a vertex's turning is ill-conditioned for torsion when sin(turning angle) is below this: the binormal's
#: direction then carries a rounding error above eps / 1e-6 ~ 2e-10 radians per unit of data error
SIN_TOL = 1e-6


def cross3(A, B) -> np.ndarray:
    """Row-wise cross products of two (n, 3) arrays (np.cross's arithmetic, component by component: it
    is several times faster than np.cross on large arrays)."""
    a0, a1, a2 = A[:, 0], A[:, 1], A[:, 2]
    b0, b1, b2 = B[:, 0], B[:, 1], B[:, 2]
    out = np.empty((len(A), 3))
    out[:, 0] = a1 * b2 - a2 * b1
    out[:, 1] = a2 * b0 - a0 * b2
    out[:, 2] = a0 * b1 - a1 * b0
    return out


def norms(A) -> np.ndarray:
    """Row-wise Euclidean norms of an (n, d) array."""
    return np.sqrt(np.einsum("ij,ij->i", A, A))


def _as_space_points(Q) -> np.ndarray:
    Q = np.asarray(Q, dtype=float)
    if Q.ndim != 2 or Q.shape[1] not in (2, 3) or len(Q) < 2:
        raise ValueError(f"expected an (n, 2) or (n, 3) polygon with n >= 2, got shape {Q.shape}")
    if not np.all(np.isfinite(Q)):
        raise ValueError("the polygon has non-finite coordinates")
    if Q.shape[1] == 2:
        Q = np.c_[Q, np.zeros(len(Q))]
    return Q


def _edges(Q, closed):
    return np.diff(np.vstack([Q, Q[:1]]) if closed else Q, axis=0)


def _turning_sines(E, closed):
    """|e_{i-1} x e_i| / (|e_{i-1}| |e_i|) at every vertex that has two edges, and the cross products."""
    A, B = (np.roll(E, 1, axis=0), E) if closed else (E[:-1], E[1:])
    X = cross3(A, B)
    den = norms(A) * norms(B)
    sin = np.divide(norms(X), den, out=np.zeros(len(X)), where=den > 0)
    return sin, X


@keyword_only
def edge_torsion(Q, *, closed: bool = True):
    """(tau, ok) on the edges whose both ends have two neighbours: the angle between the osculating planes
    at the ends of e_i over |e_i| (module docstring), and whether both turnings are well-conditioned.

    Closed polygons: n edges, edge i from p_i to p_{i+1}.  Open: edges 1 .. n-3 (n - 3 values)."""
    Q, e = normalise(_as_space_points(Q))
    E = _edges(Q, closed)
    sin, X = _turning_sines(E, closed)  # closed: at vertex i (edges i-1, i); open: vertices 1..n-2
    if closed:
        X0, X1, Em, s0, s1 = X, np.roll(X, -1, axis=0), E, sin, np.roll(sin, -1)
        Ep, Eq = np.roll(E, 1, axis=0), np.roll(E, -1, axis=0)
    else:
        X0, X1, Em, s0, s1 = X[:-1], X[1:], E[1:-1], sin[:-1], sin[1:]
        Ep, Eq = E[:-2], E[2:]
    L = norms(Em)
    y = L * np.einsum("ij,ij->i", Ep, cross3(Em, Eq))  # |e_i| det(e_{i-1}, e_i, e_{i+1})
    x = np.einsum("ij,ij->i", X0, X1)  # (e_{i-1} x e_i) . (e_i x e_{i+1})
    phi = np.arctan2(y * np.where(x < 0, -1.0, 1.0), np.abs(x))  # unoriented planes: (-pi/2, pi/2]
    phi[phi == -np.pi / 2] = np.pi / 2
    with np.errstate(over="ignore", under="ignore"):
        tau = np.ldexp(np.divide(phi, L, out=np.zeros_like(phi), where=L > 0), -e)
    ok = (s0 >= SIN_TOL) & (s1 >= SIN_TOL) & (L > 0)
    return tau, ok


@keyword_only
def torsion_ill_conditioned(Q, *, closed: bool = True) -> np.ndarray:
    """Boolean mask of the vertices where the discrete torsion is ill-conditioned: a turning of the vertex
    or of a neighbour it takes its torsion from has sin(angle) < ``SIN_TOL`` (straight pieces,
    inflections, coincident points), and, for open polygons, the two end vertices on either side when the
    polygon has fewer than four points."""
    _, ok = edge_torsion(Q, closed=closed)
    return ~_vertex_ok(ok, len(Q), closed)


def _vertex_ok(ok, n, closed):
    if closed:
        return ok & np.roll(ok, 1)
    if n < 4:
        return np.zeros(n, bool)
    out = np.empty(n, bool)
    out[2:-2] = ok[:-1] & ok[1:]
    out[:2], out[-2:] = ok[0], ok[-1]
    return out


@keyword_only
def torsion(Q, *, closed: bool = True) -> np.ndarray:
    """Discrete torsion at every vertex: :func:`torsion_with_mask` without the mask."""
    return torsion_with_mask(Q, closed=closed)[0]


@keyword_only
def torsion_with_mask(Q, *, closed: bool = True):
    """(tau, ill): the discrete torsion at every vertex (docs/space-curves.md): the mean of the torsions of its two
    edges
    (module docstring; open polygons: the first and last two vertices take the first and last value).

    Zero on planar data, 2-D input included, to rounding: the triple products vanish.  Finite everywhere,
    never NaN.  Where the torsion is ill-conditioned (:func:`torsion_ill_conditioned`: straight pieces,
    inflections, where the osculating plane is not determined by the data) the value is interpolated
    linearly in arc length from the nearest well-conditioned vertices (periodically for closed polygons),
    and is 0 when no vertex is well-conditioned (a straight line).  Units: 1 / length, positive for a
    right-handed helix."""
    P = _as_space_points(Q)
    n = len(P)
    if n < (3 if closed else 4):
        return np.zeros(n), np.ones(n, bool)
    tau_e, ok_e = edge_torsion(P, closed=closed)
    if closed:
        tau = 0.5 * (tau_e + np.roll(tau_e, 1))
    else:
        tau = np.empty(n)
        tau[2:-2] = 0.5 * (tau_e[:-1] + tau_e[1:])
        tau[:2], tau[-2:] = tau_e[0], tau_e[-1]
    good = _vertex_ok(ok_e, n, closed)
    if good.all():
        return tau, ~good
    if not good.any():
        return np.zeros(n), ~good
    E = _edges(P, closed)
    Ls = np.linalg.norm(E, axis=1)
    s = np.concatenate([[0.0], np.cumsum(Ls[: n - 1])])
    if closed:
        period = float(Ls.sum())
        tau[~good] = np.interp(s[~good], s[good], tau[good], period=period)
    else:
        tau[~good] = np.interp(s[~good], s[good], tau[good])
    return tau, ~good


@keyword_only
def principal_normals(Q, *, closed: bool = True) -> np.ndarray:
    """Unit principal normals of a polygon in R^2 or R^3 (returned with its own number of coordinates):
    from each vertex towards the centre of the circle through it and its two neighbours (the first and
    last three points at the ends of an open polygon); the zero vector where the three are collinear."""
    Q0 = np.asarray(Q, dtype=float)
    P = normalise(_as_space_points(Q0))[0]
    n = len(P)
    if n < 3:
        return np.zeros_like(Q0)
    if closed:
        a, b, c = np.roll(P, 1, axis=0), P, np.roll(P, -1, axis=0)
    else:
        a, b, c = P[:-2], P[1:-1], P[2:]
    u, v = a - b, c - b
    w = np.cross(u, v)
    ww = np.einsum("ij,ij->i", w, w)
    # circumcentre - b = ((|u|^2 v - |v|^2 u) x w) / (2 |w|^2)
    uu, vv = np.einsum("ij,ij->i", u, u), np.einsum("ij,ij->i", v, v)
    D = np.cross(uu[:, None] * v - vv[:, None] * u, w)
    nrm = np.linalg.norm(D, axis=1, keepdims=True)
    N = np.divide(D, nrm, out=np.zeros_like(D), where=(nrm > 0) & (ww[:, None] > 0))
    if not closed:
        N = np.vstack([N[:1], N, N[-1:]])
        # the end vertices: the direction to the centre of the first (last) circle from the end point itself
        for end, (p, q, r) in ((0, (P[0], P[1], P[2])), (n - 1, (P[-1], P[-2], P[-3]))):
            N[end] = _towards_centre(p, q, r)
    return N[:, : Q0.shape[1]]


def _towards_centre(p, q, r):
    u, v = q - p, r - p
    w = np.cross(u, v)
    if not np.dot(w, w) > 0:
        return np.zeros(3)
    d = np.cross(np.dot(u, u) * v - np.dot(v, v) * u, w)
    return d / np.linalg.norm(d)


@keyword_only
def binormals(Q, *, closed: bool = True) -> np.ndarray:
    """Unit binormals T x N / |T x N| of a space polygon (n, 3): zero where the principal normal is
    undefined."""
    from .curves import tangents

    P = _as_space_points(Q)
    B = np.cross(tangents(P, closed=closed), principal_normals(P, closed=closed))
    n = np.linalg.norm(B, axis=1, keepdims=True)
    return np.divide(B, n, out=np.zeros_like(B), where=n > 0)


@keyword_only
def frenet_frame(Q, *, closed: bool = True, i: int = 0):
    """(point, T, N, B) at vertex ``i`` of a space polygon (the discrete Frenet frame)."""
    from .curves import tangents

    P = _as_space_points(Q)
    if not -len(P) <= i < len(P):
        raise ValueError(f"there is no vertex {i}; the polygon has {len(P)} points")
    T = tangents(P, closed=closed)[i]
    N = principal_normals(P, closed=closed)[i]
    return P[i].copy(), T, N, binormals(P, closed=closed)[i]
