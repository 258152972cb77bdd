"""Where the studio's arc length begins: at the limit point of control point 0, for every scheme
(docs/conventions.md, "The origin of arc length").

A scheme's refined polygon does not start at control point 0's point: each Lane–Riesenfeld smoothing
stage averages neighbours and moves the index of that point by half a fine step per level, so L, C, S_κ
and Dubuc–Deslauriers with k ≥ 1 started near control point 1 while the interpolating schemes (DD with
k = 0, Kobbelt's variational and implicit schemes) and the custom masks started at control point 0;
side by side their κ(s) were shifted against each other.

For a linear stationary scheme the limit point of control point j sits at the centre of the j-th basis
function.  One level applied to the impulse δ_0 gives the mask; its centre (first moment)
``c = Σ i a_i / Σ a_i`` is the fine index of control point 0 after one level (for the global schemes,
whose mask is infinite, the centre of the refined impulse on a closed polygon of PROBE_POINTS points), and
after L levels it is ``c (2^L - 1)`` (each level doubles the index and adds ``c``; checked against the
impulse's centre at L levels in
tests/app/test_arc_origin.py).  For a symmetric mask the centre is the point of symmetry, i.e. exactly the
limit point of control point 0; for an unsymmetric custom mask it is the basis function's centre of mass.
S_κ has the index shift of the L-scheme it equals on collinear data (its smoothing stages are as many);
a non-linear scheme with no such linear twin keeps the polygon's own start."""

from __future__ import annotations

import functools

import numpy as np

from subdivstudio import schemes

PROBE_POINTS = 64


@functools.lru_cache(maxsize=64)
def _level_one_centre(name: str, params_repr: str, params: tuple) -> float:
    s = schemes.make(name, **{k: list(v) if isinstance(v, tuple) else v for k, v in params})
    if not s.linear:
        if name != "kappa":
            return 0.0
        s = schemes.make("L", k=s.params["k"])
    try:
        mask = s.mask()  # a finite mask: its centre directly, (Σ i a_i) / (Σ a_i)
    except ValueError:
        mask = None  # a global scheme (Kobbelt's): the refined impulse's centre
    if mask is not None:
        a = np.asarray(mask.coeffs, dtype=float)
        c = float(np.dot(mask.offset + np.arange(len(a)), a) / a.sum())
        return 0.0 if abs(c) < 1e-9 else c
    P = np.zeros((PROBE_POINTS, 2))
    P[0, 0] = 1.0
    w = s.subdivide(P, levels=1, closed=True)[:, 0]
    N = len(w)
    z = np.sum(w * np.exp(2j * np.pi * np.arange(N) / N))
    if abs(z) < 1e-12 * np.abs(w).sum():
        return 0.0
    c = float(np.angle(z) * N / (2 * np.pi))
    return 0.0 if abs(c) < 1e-9 else c


def _hashable(params: dict) -> tuple:
    return tuple(sorted((k, tuple(v) if isinstance(v, list) else v) for k, v in params.items()))


def level_one_centre(name: str, params: dict) -> float:
    """The fine index (fractional, may be negative) of control point 0's limit point after one level of
    scheme ``name`` with ``params`` on a closed polygon (0 for the interpolating schemes)."""
    try:
        return _level_one_centre(name, repr(params), _hashable(params))
    except (ValueError, TypeError):
        return 0.0


def _arity(name: str, params: dict) -> int:
    """The scheme's arity m (2 unless it says otherwise): a level multiplies the index by m."""
    if name.startswith("ternary-"):
        return 3
    try:
        return max(2, int(params.get("arity", 2)))
    except (TypeError, ValueError):
        return 2


def origin_index(name: str, params: dict, levels: int, closed: bool, count: int) -> float:
    """Where control point 0's limit point is in a refined polygon of ``count`` points after ``levels``
    levels: a fractional index in [0, count).  An open polygon starts at its end point: 0."""
    if not closed or count == 0:
        return 0.0
    m = _arity(name, params)
    f = level_one_centre(name, params) * (m ** int(levels) - 1) / (m - 1)
    f = float(f % count)
    return 0.0 if abs(f - round(f)) < 1e-9 and round(f) % count == 0 else f
