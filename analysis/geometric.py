"""Geometric smoothness: the exponent of a limit curve in its arc-length parametrisation.

The generalized Lane–Riesenfeld paper (Section 5, Figure 9) says of the κ-schemes that k = 0 "probably has
the same Hölder continuity as the C-scheme" and that k = 1 "seems to have continuous curvature vectors".
Those are statements about the curve as a geometric object, not about its parametrisation: S_κ is S_L on
collinear data, so the κ-schemes' *parametric* exponent is the L-scheme's (k + 1), whatever the shape.

A regular planar curve is G^n (its arc-length parametrisation is C^n) exactly when its tangent angle
θ(s) is C^(n-1).  :func:`geometric_rates` measures θ(s) on the refined polygons of one control polygon:
at level j, θ on each edge, s at the edge midpoints (cumulative edge length), and the d-th divided
differences of θ with respect to s scaled by h^d (h the mean edge length).  For θ of Hölder exponent β < d
that quantity decays like h^β, so the rate between levels tends to β and the curve's geometric exponent is
β + 1 (position is the integral of the unit tangent).  Divided differences with respect to the polygon's
own arc length remove the parametrisation: for a linear scheme with a regular limit the result equals the
parametric exponent (tested on the C- and L-schemes), for S_κ it is the quantity the paper asks about.

This is a measurement, not a proof.  Proximity analysis (Wallner & Dyn, "Convergence and C¹ analysis of
subdivision schemes on manifolds by proximity", CAGD 22, 2005; Grohs, "A general proximity analysis of
nonlinear subdivision schemes", SIAM J. Math. Anal. 42, 2010) transfers C^m smoothness from a linear scheme
to a non-linear one that satisfies proximity conditions of order m; for S_κ against S_C those conditions
would have to hold in the arc-length parametrisation, and the project proves neither them nor their
consequence.  Which polygons: :data:`TEST_POLYGONS` (documented in docs/kappa-geometric.md); the result is
reported as the range over them.
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field

import numpy as np


def _near_circle(rng):
    t = np.linspace(0, 2 * np.pi, 9)[:-1]
    return np.c_[np.cos(t), np.sin(t)] * (1 + 0.05 * rng.standard_normal(8))[:, None]


def _uneven_ellipse(rng):
    t = np.sort(rng.random(10)) * 2 * np.pi
    return np.c_[1.5 * np.cos(t), np.sin(t)]


def _peanut(rng):
    t = np.linspace(0, 2 * np.pi, 13)[:-1]
    return np.c_[np.cos(t), np.sin(t)] * (1 + 0.35 * np.cos(2 * t))[:, None]


def _star(rng):
    t = np.linspace(0, 2 * np.pi, 11)[:-1]
    return np.c_[np.cos(t), np.sin(t)] * (1 + 0.25 * (-1) ** np.arange(10))[:, None]


#: the closed test polygons (name -> builder from a seeded generator): a radially perturbed octagon
#: (near-circle), ten uneven samples of an ellipse, a peanut with four inflections, a ten-point star with
#: alternating radii 1.25/0.75 (turning back and forth at every vertex)
TEST_POLYGONS = {
    "near-circle": _near_circle,
    "uneven ellipse": _uneven_ellipse,
    "peanut (inflections)": _peanut,
    "star": _star,
}


def test_polygon(name: str, seed: int = 7) -> np.ndarray:
    """One of :data:`TEST_POLYGONS`, from ``numpy.random.default_rng(seed)``."""
    if name not in TEST_POLYGONS:
        raise ValueError(f"unknown test polygon {name!r}; choose from {', '.join(TEST_POLYGONS)}")
    return TEST_POLYGONS[name](np.random.default_rng(seed))


def tangent_angle(Q: np.ndarray, closed: bool = True) -> tuple[np.ndarray, np.ndarray]:
    """``(s, theta)``: the continuous tangent angle of each edge of the planar polygon Q and the arc
    length at the edge's midpoint."""
    Q = np.asarray(Q, dtype=float)
    E = (np.roll(Q, -1, axis=0) - Q) if closed else np.diff(Q, axis=0)
    lengths = np.hypot(E[:, 0], E[:, 1])
    if np.any(lengths == 0):
        raise ValueError("the polygon has coincident consecutive points: its tangent angle is undefined")
    theta = np.unwrap(np.arctan2(E[:, 1], E[:, 0]))
    return np.cumsum(lengths) - lengths / 2, theta


def _divided(x: np.ndarray, f: np.ndarray, d: int) -> np.ndarray:
    for r in range(1, d + 1):
        f = (f[1:] - f[:-1]) / (x[r:] - x[:-r])
    return f


@dataclass
class GeometricRates:
    """Level-to-level rates of the tangent angle's scaled divided differences (module docstring)."""

    order: int
    levels: list
    rates: list
    notes: list = field(default_factory=list)

    @property
    def beta(self) -> float:
        """The tangent angle's exponent: the last rate before rounding."""
        return self.rates[-1] if self.rates else math.nan

    @property
    def exponent(self) -> float:
        """The curve's geometric exponent, ``beta + 1``."""
        return self.beta + 1.0

    @property
    def trend(self) -> float:
        """Change of the rate over the last level (how far from converged)."""
        return abs(self.rates[-1] - self.rates[-2]) if len(self.rates) >= 2 else math.nan


def geometric_rates(s, P, order: int = 5, first: int = 3, last: int = 11) -> GeometricRates:
    """The rates of :class:`GeometricRates` for the scheme ``s`` on the closed planar polygon ``P``,
    levels ``first .. last``; stops before the differences reach rounding."""
    F = np.asarray(P, dtype=float)
    extent = float(np.ptp(F, axis=0).max())
    prev, rates, levels, notes = None, [], [], []
    for j in range(first, last + 1):
        sm, th = tangent_angle(s.subdivide(F, levels=j, closed=True), closed=True)
        h = float(np.mean(np.diff(sm)))
        q = float(np.abs(_divided(sm, th, order)).max()) * h**order
        # an edge's angle carries a rounding error of about eps * extent / h; its d-th differences 2^d that
        floor = 1e3 * 2.0**order * np.finfo(float).eps * extent / h
        if q <= floor:
            notes.append(f"level {j}: the differences reached rounding; rates up to level {j - 1}")
            break
        if prev is not None:
            rates.append(math.log2(prev / q))
            levels.append(j)
        prev = q
    return GeometricRates(order, levels, rates, notes)


@dataclass
class GeometricExponent:
    """The geometric exponent of one scheme over :data:`TEST_POLYGONS`."""

    scheme: str
    per_polygon: dict
    trend: float

    @property
    def low(self) -> float:
        return min(self.per_polygon.values())

    @property
    def high(self) -> float:
        return max(self.per_polygon.values())

    def as_dict(self) -> dict:
        return {
            "scheme": self.scheme,
            "low": self.low,
            "high": self.high,
            "largest_trend": self.trend,
            "per_polygon": dict(self.per_polygon),
            "polygons": list(self.per_polygon),
            "status": "measured (tangent angle against arc length, docs/kappa-geometric.md)",
        }


def geometric_exponent(s, polygons=None, order: int = 5, last: int = 11, seed: int = 7) -> GeometricExponent:
    """:func:`geometric_rates` on each test polygon; the exponent's range and the largest last-level
    trend (a rate still moving by that much is not converged to better than it)."""
    names = list(polygons or TEST_POLYGONS)
    per, trend = {}, 0.0
    for name in names:
        r = geometric_rates(s, test_polygon(name, seed), order=order, last=last)
        if not r.rates:
            raise ValueError(f"{s.label()} on {name!r}: no rate before rounding (the shape is reproduced)")
        per[name] = r.exponent
        if math.isfinite(r.trend):
            trend = max(trend, r.trend)
    return GeometricExponent(s.label(), per, trend)
