"""A numerical regularity estimate for any scheme, non-linear ones included: it needs no symbol, only the
scheme's own output on a test polygon.

- parametric: for a C^alpha limit the m-th differences of level j behave like 2^(-j min(m, alpha)), so the
  decay rate of ||Delta^m P_j|| per level, fitted over the finest levels that rounding leaves meaningful,
  tends to alpha for every m > alpha; the estimate is the largest fitted rate over m = 1..max_order;
- geometric: the discrete curvature (circumcircle rule) of level j + 1 interpolated at the parameters
  of level j minus that of level j; its decay rate per level is the convergence rate of the curvature.

The spread is max - min of the level-to-level rates inside each fit window: it says how settled the
rate is, and is not an error bar (C k = 3: 3.8505, spread 0.007, exact 3.8440; the rates of DD n = 3
creep towards 2.8301 from 2.836).  An exponent above the highest difference order that rounding leaves
meaningful is reported as a lower bound (``at_least``), never as a number.  Validated against the exact
exponents of the linear schemes in tests/analysis/test_estimate.py.
"""

from __future__ import annotations

from dataclasses import dataclass, field

import numpy as np

from . import curves
from .linear import limit_shift

NOISE = 1e-12  # differences below NOISE * 2^m * diameter are rounding, not signal


def test_polygon(n: int = 9, seed: int = 7) -> np.ndarray:
    """A fixed, generic, convex-ish closed planar polygon (uneven spacing, no symmetry)."""
    rng = np.random.default_rng(seed)
    t = np.sort(2 * np.pi * (np.arange(n) + 0.35 * rng.uniform(-1, 1, n)) / n)
    r = 1 + 0.25 * rng.uniform(-1, 1, n)
    return np.c_[r * np.cos(t), 0.7 * r * np.sin(t)]


def _fit(levels, values):
    """(rate, spread, rates): least-squares decay rate of log2(values) per level."""
    y = np.log2(values)
    x = np.asarray(levels, dtype=float)
    slope = np.polyfit(x, y, 1)[0]
    steps = -np.diff(y)
    return float(-slope), float(steps.max() - steps.min()) if steps.size > 1 else np.inf, steps.tolist()


@dataclass
class Estimate:
    """A numerical regularity estimate (:func:`estimate`).

    Attributes
    ----------
    parametric : float
        The largest fitted decay rate of the m-th differences per level, over m = 1..max_order: an estimate
        of the Hölder exponent.
    parametric_spread : float
        How settled that rate is: max - min of the level-to-level rates in its fit window.
    order : int
        The difference order m that gave it.
    curvature_rate, curvature_spread : float
        The decay rate of the curvature's change from level to level, and its spread.
    levels : tuple
        The levels used.
    rates : dict
        m -> (rate, spread) for every order.
    curvature_errors : list
        The curvature differences per level.
    """

    parametric: float
    parametric_spread: float
    order: int  # the difference order m that gave it
    curvature_rate: float
    curvature_spread: float
    levels: tuple
    rates: dict = field(default_factory=dict)  # m -> (rate, spread)
    curvature_errors: list = field(default_factory=list)
    at_least: bool = False  # the rate is its difference order's ceiling: the exponent is >= it

    @property
    def text(self) -> str:
        """'3.239 (spread 0.001)' or, at a ceiling, '>= 6.0 (the highest difference order rounding leaves)'."""
        if self.at_least:
            return (
                f">= {self.parametric:.1f} (differences of order {self.order} decay at their full rate; "
                f"higher orders drown in rounding before {self.levels[1]} levels)"
            )
        return f"{self.parametric:.3f} (spread {self.parametric_spread:.3f}, not an error bar)"

    def as_dict(self) -> dict:
        return {
            "parametric": self.parametric,
            "parametric_spread": self.parametric_spread,
            "order": self.order,
            "curvature_rate": self.curvature_rate,
            "curvature_spread": self.curvature_spread,
            "levels": list(self.levels),
            "rates": {str(m): list(v) for m, v in self.rates.items()},
            "curvature_errors": list(self.curvature_errors),
            "at_least": self.at_least,
            "text": self.text,
        }


def _params_of(s, j: int, n: int) -> np.ndarray:
    h = 2.0**-j
    return (np.arange(n * 2**j) * h + limit_shift(s) * (1 - h)) % n


def level_data(s, P, levels):
    """The closed polygon ``P`` refined by ``s`` to each of ``levels``: ``{j: s.subdivide(P, levels=j)}``."""
    return {j: s.subdivide(P, levels=j, closed=True) for j in levels}


def estimate(s, P=None, levels: int | None = None, max_order: int = 14, window: int = 3) -> Estimate:
    """Parametric Hölder estimate and curvature convergence rate of any scheme, non-linear ones included.

    It needs no symbol, only the scheme's output on the closed test polygon ``P`` at levels 2 ..
    ``levels`` (see the module docstring).  Differences of every order up to ``max_order`` whose values
    rounding leaves meaningful on at least ``window`` levels are fitted.  When the best rate equals its
    own order m (to 0.05) and no higher order has enough levels, m-th differences decay at their full
    rate 2^-m: the exponent is only known to be >= m, and ``at_least`` says so (L k = 8 is C^8,
    exponent 9: ``>= 6`` here).

    Parameters
    ----------
    s : Scheme
        Any scheme.
    P : array_like, shape (n, 2), optional
        The closed test polygon (default: :func:`test_polygon`).
    levels : int, optional
        The finest level, 5..14 (default 11).
    max_order : int, default 14
        Highest difference order fitted.
    window : int, default 3
        Number of the finest meaningful levels in each fit.

    Returns
    -------
    Estimate

    Raises
    ------
    ValueError
        For a finest level outside 5..14, or a polygon the scheme refuses.
    """
    P = test_polygon() if P is None else np.asarray(P, dtype=float)
    J = 11 if levels is None else int(levels)
    if not 5 <= J <= 14:
        raise ValueError(f"the estimate needs a finest level between 5 and 14, got {J}")
    data = level_data(s, P, range(2, J + 1))
    diam = float(np.ptp(P, axis=0).max())
    rates = {}
    best = (-np.inf, np.inf, 0)
    for m in range(1, max_order + 1):
        js, vals = [], []
        for j, Q in data.items():
            d = float(np.abs(np.diff(np.vstack([Q, Q[:m]]), m, axis=0)).max())
            if d > NOISE * 2**m * diam:
                js.append(j)
                vals.append(d)
        if len(js) < window:
            continue
        rate, spread, _ = _fit(js[-window:], vals[-window:])
        rates[m] = (rate, spread)
        if rate > best[0]:
            best = (rate, spread, m)
    higher = [m for m in rates if m > best[2]]
    at_least = best[2] > 0 and best[0] >= best[2] - 0.05 and not higher
    n = len(P)
    errs, ejs = [], []
    for j in range(2, J):
        k0 = curves.curvature(data[j], closed=True)
        k1 = curves.curvature(data[j + 1], closed=True)
        u1 = _params_of(s, j + 1, n)
        order = np.argsort(u1)
        at = np.interp(_params_of(s, j, n), u1[order], k1[order], period=n)
        e = float(np.abs(at - k0).max())
        if e > 1e-10:
            errs.append(e)
            ejs.append(j)
    if len(errs) >= window:
        crate, cspread, _ = _fit(ejs[-window:], errs[-window:])
    else:
        crate, cspread = np.inf, np.inf
    return Estimate(best[0], best[1], best[2], crate, cspread, (2, J), rates, errs, at_least)


#: the documented test polygons of :func:`estimate_range`: test_polygon(9, seed) for these seeds
RANGE_SEEDS = tuple(range(8))


def estimate_range(s, seeds=RANGE_SEEDS, levels: int | None = None) -> dict:
    """The parametric estimate and the curvature rate of ``s`` over the test polygons
    ``test_polygon(9, seed)``, ``seed`` in ``seeds``: their minimum and maximum (a non-linear scheme's
    estimate depends on the polygon; one polygon's number is not the scheme's)."""
    rows = [estimate(s, test_polygon(9, seed), levels) for seed in seeds]
    par = [e.parametric for e in rows]
    cur = [e.curvature_rate for e in rows]
    return {
        "seeds": list(seeds),
        "parametric_min": min(par),
        "parametric_max": max(par),
        "curvature_rate_min": min(cur),
        "curvature_rate_max": max(cur),
        "at_least": any(e.at_least for e in rows),
        "parametric": par,
        "curvature_rate": cur,
    }
