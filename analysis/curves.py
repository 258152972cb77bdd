"""Measurements of polygons: discrete curvature (circumcircle rule), arc length, kappa'(s), normals,
curvature combs (generalized LR paper, Figure 9), edge lengths (Figure 8) and c/sqrt(a) (Figure 10); torsion of
space curves (analysis.space_curves)."""

from __future__ import annotations

import numpy as np

from subdivstudio.schemes.validate import normalise

from .keyword_only import keyword_only

from .progress import check, report
from .space_curves import cross3, norms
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
    """Signed curvature 1/R of the circle through ``a``, ``b``, ``c``.

    Parameters
    ----------
    a, b, c : ndarray, shape (..., 2) or (..., 3)
        Three points (or arrays of them, broadcast together).

    Returns
    -------
    ndarray, shape (...)
        ``2 (b - a) x (c - b) / (|b - a| |c - b| |c - a|)``: positive when a -> b -> c turns
        counter-clockwise, unsigned for 3-D points; 0 for collinear or coincident points.
    """
    u, v, w = b - a, c - b, c - a
    if a.shape[-1] == 2:
        cr = u[..., 0] * v[..., 1] - u[..., 1] * v[..., 0]
    elif u.ndim == 2:
        cr = norms(cross3(u, v))
    else:
        cr = np.linalg.norm(np.cross(u, v), axis=-1)
    den = np.linalg.norm(u, axis=-1) * np.linalg.norm(v, axis=-1) * np.linalg.norm(w, axis=-1)
    return np.divide(2.0 * cr, den, out=np.zeros_like(cr), where=den > 0)


@keyword_only
def curvature(Q, *, closed: bool = True) -> np.ndarray:
    """Discrete curvature at every vertex (the circumcircle rule).

    Planar (n, 2) polygons: signed, positive where the polygon turns counter-clockwise.  Space (n, 3)
    polygons: unsigned, ``|kappa| = 1/R`` (a space curve has no turning sense; its principal normal,
    :func:`principal_normals`, points to the circle's centre), also for 3-D points in a plane.

    The curvature at a vertex is that of the circle through the vertex and its two neighbours, positive for
    counter-clockwise turning (docs/conventions.md). It is the κ of the generalized LR paper's Figure 9.

    Parameters
    ----------
    Q : array_like, shape (n, 2) or (n, 3)
        The polygon, n >= 2, finite coordinates.
    closed : bool, default True
        Whether the indices wrap. Open polygons: each end vertex takes the curvature of the circle through
        the first (last) three points, a one-sided version of the same rule.

    Returns
    -------
    ndarray, shape (n,)
        Curvature at each vertex (unsigned for 3-D polygons).

    Raises
    ------
    ValueError
        For a shape other than (n, 2) or (n, 3) with n >= 2, or non-finite coordinates.

    Examples
    --------
    >>> import numpy as np
    >>> t = np.linspace(0, 2 * np.pi, 64, endpoint=False)
    >>> k = curvature(np.c_[2 * np.cos(t), 2 * np.sin(t)])
    >>> bool(np.allclose(k, 0.5))
    True
    """
    Q, e = normalise(_as_points(Q))  # power-of-two scaling: exact, no overflow at 1e300
    with np.errstate(over="ignore", under="ignore"):
        k = np.ldexp(circumcurvature(*_triples(Q, closed)), -e)
    if closed:
        return k
    if len(Q) < 3:
        return np.zeros(len(Q))
    return np.concatenate([k[:1], k, k[-1:]])


@keyword_only
def edge_lengths(Q, *, closed: bool = True) -> np.ndarray:
    """Lengths of the polygon's edges (the data of the generalized LR paper's Figure 8).

    Parameters
    ----------
    Q : array_like, shape (n, 2) or (n, 3)
        The polygon.
    closed : bool, default True
        Whether the closing edge from the last point to the first is included.

    Returns
    -------
    ndarray, shape (n,) if closed, else (n - 1,)
        ``|Q[i+1] - Q[i]|``, computed without overflow for coordinates up to 1e300.

    Raises
    ------
    ValueError
        For a bad shape or non-finite coordinates.
    """
    Q, e = normalise(_as_points(Q))  # no overflow of the squares at 1e300
    E = np.diff(np.vstack([Q, Q[:1]]) if closed else Q, axis=0)
    with np.errstate(over="ignore", under="ignore"):
        return np.ldexp(np.sqrt((E * E).sum(axis=1)), e)


@keyword_only
def arc_length(Q, *, closed: bool = True) -> np.ndarray:
    """Cumulative arc length at each vertex, starting at 0.

    Parameters
    ----------
    Q : array_like, shape (n, 2) or (n, 3)
        The polygon.
    closed : bool, default True
        Whether the indices wrap (the closing edge is not part of any vertex's arc length).

    Returns
    -------
    ndarray, shape (n,)
        ``s[0] = 0``, ``s[i] = s[i-1] + |Q[i] - Q[i-1]|``: the abscissa of Figure 9's κ(s).
    """
    L = edge_lengths(Q, closed=closed)
    return _cumulative(L, len(Q))


@keyword_only
def curvature_derivative(Q, *, closed: bool = True) -> np.ndarray:
    """κ'(s): the derivative of the curvature in arc length (generalized LR paper, Figure 9).

    Parameters
    ----------
    Q : array_like, shape (n, 2) or (n, 3)
        The polygon.
    closed : bool, default True
        Central differences in arc length wrap around; open polygons use one-sided differences at the ends.

    Returns
    -------
    ndarray, shape (n,)

    Raises
    ------
    ValueError
        If consecutive points of an open polygon coincide, or κ' is beyond the float64 range (it scales like
        1/length²: curves of size about 1e-160 and below).
    """
    with np.errstate(over="ignore", invalid="ignore"):
        kp = _curvature_derivative(Q, closed)
    if not np.all(np.isfinite(kp)):
        raise ValueError("kappa' of this curve is beyond the float64 range (the curve is too small)")
    return kp


def _curvature_derivative(Q, closed):
    L = edge_lengths(Q, closed=closed)
    return _kappa_prime(curvature(Q, closed=closed), L, _cumulative(L, len(Q)), closed)


def _cumulative(L, n) -> np.ndarray:
    """The arc length at each of ``n`` vertices from the edge lengths ``L`` (as :func:`arc_length`)."""
    return np.concatenate([[0.0], np.cumsum(L[: n - 1])])


def _kappa_prime(k, L, s, closed):
    """κ' from the vertices' κ, the edge lengths ``L`` and the arc length ``s``: central differences
    (closed), ``np.gradient`` in s (open)."""
    if closed:
        ds = L + np.roll(L, 1)
        return np.divide(np.roll(k, -1) - np.roll(k, 1), ds, out=np.zeros_like(k), where=ds > 0)
    if len(s) < 2 or np.any(np.diff(s) <= 0):
        raise ValueError("kappa' needs distinct consecutive points")
    return np.gradient(k, s)


@keyword_only
def curve_measures(Q, *, closed: bool = True) -> tuple:
    """κ, κ', arc length and edge lengths of a polygon at once, each computed once: the results of
    :func:`curvature`, :func:`curvature_derivative`, :func:`arc_length` and :func:`edge_lengths`, bit for
    bit (κ' from the same κ and edge lengths, instead of computing them again).

    Parameters
    ----------
    Q : array_like, shape (n, 2) or (n, 3)
        The polygon.
    closed : bool, default True
        Whether the indices wrap.

    Returns
    -------
    (kappa, kappa_prime, arc, edges) : tuple of ndarray
        ``kappa_prime`` is None where :func:`curvature_derivative` raises ValueError (coincident
        consecutive points of an open polygon, κ' beyond the float64 range).
    """
    k = curvature(Q, closed=closed)
    L = edge_lengths(Q, closed=closed)
    s = _cumulative(L, len(np.asarray(Q)))
    try:
        with np.errstate(over="ignore", invalid="ignore"):
            kp = _kappa_prime(k, L, s, closed)
        if not np.all(np.isfinite(kp)):
            kp = None
    except ValueError:
        kp = None
    return k, kp, s, L


@keyword_only
def tangents(Q, *, closed: bool = True) -> np.ndarray:
    """Unit tangents at the vertices: the direction of the chord between each vertex's two neighbours.

    Parameters
    ----------
    Q : array_like, shape (n, 2) or (n, 3)
        The polygon.
    closed : bool, default True
        Whether the indices wrap; open polygons use one-sided chords at the ends.

    Returns
    -------
    ndarray, shape (n, d)
        Unit vectors (zero where the chord has zero length).
    """
    Q = _as_points(Q)
    if closed:
        T = np.roll(Q, -1, axis=0) - np.roll(Q, 1, axis=0)
    else:
        T = np.gradient(Q, axis=0)
    n = np.linalg.norm(T, axis=1, keepdims=True)
    return np.divide(T, n, out=np.zeros_like(T), where=n > 0)


@keyword_only
def normals(Q, *, closed: bool = True) -> np.ndarray:
    """Unit normals of a planar polygon: the tangent turned counter-clockwise by 90 degrees.

    Parameters
    ----------
    Q : array_like, shape (n, 2)
        A planar polygon.
    closed : bool, default True
        Whether the indices wrap.

    Returns
    -------
    ndarray, shape (n, 2)
        ``(-t_y, t_x)``, left of the direction of travel (docs/conventions.md).

    Raises
    ------
    ValueError
        For a polygon that is not planar (n, 2).
    """
    T = tangents(Q, closed=closed)
    if T.shape[1] != 2:
        raise ValueError("normals are defined for planar (n, 2) polygons")
    return np.c_[-T[:, 1], T[:, 0]]


@keyword_only
def comb(Q, *, closed: bool = True, scale: float = 1.0):
    """Curvature comb (generalized LR paper, Figure 9): a segment from each vertex along its normal.

    Parameters
    ----------
    Q : array_like, shape (n, 2) or (n, 3)
        A planar or space polygon.
    closed : bool, default True
        Whether the indices wrap.
    scale : float, default 1.0
        Length of a tooth per unit of curvature.

    Returns
    -------
    start, end : ndarray, shape (n, d)
        The teeth go from ``start[i] = Q[i]`` to ``end[i] = Q[i] + scale * κ_i * n_i``.  Planar: along the
        normal, with the sign of κ, so a counter-clockwise circle's comb points to its centre.  Space
        curves: along the principal normal (towards the centre of curvature) with the unsigned ``|κ|``.
    """
    Q = _as_points(Q)
    k = curvature(Q, closed=closed)
    N = normals(Q, closed=closed) if Q.shape[1] == 2 else principal_normals(Q, closed=closed)
    return Q.copy(), Q + (scale * k)[:, None] * N


def signed_area(Q) -> float:
    """Signed area of a closed polygon (the shoelace formula; positive when counter-clockwise).

    Parameters
    ----------
    Q : array_like, shape (n, 2)
        A closed planar polygon.

    Returns
    -------
    float
    """
    Q = _as_points(Q)
    x, y = Q[:, 0], Q[:, 1]
    return 0.5 * float(np.dot(x, np.roll(y, -1)) - np.dot(np.roll(x, -1), y))


def isoperimetric_ratio(Q) -> float:
    """c/√a of a closed polygon: its circumference over the square root of its area (Figure 10).

    Parameters
    ----------
    Q : array_like, shape (n, 2)
        A closed planar polygon.

    Returns
    -------
    float
        Scale-invariant; computed at unit scale.

    Raises
    ------
    ValueError
        If the polygon encloses no area.
    """
    Q = normalise(_as_points(Q))[0]  # scale-invariant: computed at unit scale
    a = abs(signed_area(Q))
    if a == 0:
        raise ValueError("the polygon encloses no area")
    return float(edge_lengths(Q, closed=True).sum() / np.sqrt(a))


def regular_ngon_ratio(n: int) -> float:
    """c/√a of the regular n-gon, ``sqrt(4 n tan(pi / n))``: the normalisation of Figure 10.

    Parameters
    ----------
    n : int
        Number of vertices, n >= 3.

    Returns
    -------
    float
    """
    return float(np.sqrt(4 * n * np.tan(np.pi / n)))


def normalized_isoperimetric_ratio(Q) -> float:
    """c/√a divided by its value for the regular n-gon (Figure 10): 1 for regular polygons.

    Parameters
    ----------
    Q : array_like, shape (n, 2)
        A closed planar polygon.

    Returns
    -------
    float
    """
    return isoperimetric_ratio(Q) / regular_ngon_ratio(len(Q))


def smoothing_ratios(P, smoother, stages: int, progress=None, cancel=None) -> np.ndarray:
    """Normalized c/√a after 0 .. ``stages`` smoothing stages S without refinement (Figure 10).

    Parameters
    ----------
    P : array_like, shape (n, 2)
        A closed planar polygon.
    smoother : Scheme or Smoother
        A scheme of the generalized LR family (its smoothing operator ``S`` is used) or the operator itself.
    stages : int
        Number of smoothing stages.
    progress : callable, optional
        ``progress(fraction, message)``, called every 16 stages.
    cancel : callable, optional
        ``cancel()`` returning True stops the sweep with :class:`subdivstudio.analysis.progress.Cancelled`.

    Returns
    -------
    ndarray, shape (stages + 1,)
        :func:`normalized_isoperimetric_ratio` of the polygon after each number of stages.

    Raises
    ------
    ValueError
        For a polygon that is not planar (n, 2).
    """
    S = getattr(smoother, "S", smoother)
    F, _ = normalise(_as_points(P))  # c/sqrt(a) is scale-free; the smoothing squares overflow at 1e155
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
