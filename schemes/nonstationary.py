"""Non-stationary linear binary schemes: a mask a^(k)(z) that depends on the level k.

One step from level k to k+1 is ``(T_k f)_i = sum_p a^(k)_(i - 2p) f_p`` (the binary convention of
:mod:`schemes.mask`), so ``subdivide(P, levels)`` applies T_0, T_1, ..., T_(levels-1).

Built-in members, both with the shape parameter ``v0`` (v0 = cos(theta) for data sampled at spacing
theta on a circle or ellipse, v0 = cosh(theta) > 1 for a hyperbola; v0 = 1 gives the stationary scheme):
with v_(k+1) = sqrt((1 + v_k)/2), i.e. v_(k+1) = cos(theta / 2^(k+1)) (cosh for v0 > 1), computed from
theta directly so that no error accumulates over the levels,

- ``exp-bspline``: the cubic exponential B-spline (Morin, Warren, Weimer 2001; Jena, Shunmugaraj, Das
  2003), a^(k)(z) = z^-2 (1 + z)^2 (1 + 2 v_(k+1) z + z^2) / (4 (1 + v_(k+1))), the cubic B-spline when
  v = 1.  It generates 1, t, cos(t), sin(t): from uniform samples of a circle every level lies on a
  concentric circle, of radius R prod_k v_(k+1) -> R sin(theta)/theta (Viète), and the limit is the
  circle itself after the samples are scaled by theta/sin(theta) (:meth:`ExpBSpline.prescale`).
- ``exp-4point``: the interpolatory four-point scheme reproducing conics (Beccari, Casciola, Romani
  2007), p_(2i+1) = -w_k (p_(i-1) + p_(i+2)) + (1/2 + w_k)(p_i + p_(i+1)) with
  w_k = 1 / (8 v_(k+1) (1 + v_(k+1))), the DD four-point scheme (w = 1/16) when v = 1.  Uniform
  samples of a circle stay on it at every level (it reproduces 1, t, cos t, sin t).

Their analysis (:mod:`analysis.asymptotic`) is by asymptotic equivalence with the stationary limit
(v -> 1).
"""

from __future__ import annotations

import math

import numpy as np

from .base import Scheme
from .glr import periodic_convolve
from .laurent import Laurent
from .mask import Mask


class NonStationaryScheme(Scheme):
    """A linear binary scheme with the level-dependent mask ``mask_at(k)`` -> (coeffs, offset) and the
    stationary limit mask ``limit`` = (coeffs, offset) (closed polygons)."""

    dims = (1, 2, 3)
    stationary = False

    def __init__(self, name: str, params: dict, mask_at, limit):
        super().__init__(name, params)
        self._mask_at = mask_at
        self.limit = (np.asarray(limit[0], dtype=float), int(limit[1]))

    def mask_at(self, level: int) -> Mask:
        """The mask of the step from ``level`` to ``level + 1``."""
        if isinstance(level, bool) or int(level) != level or level < 0:
            raise ValueError(f"level must be a non-negative integer, got {level!r}")
        c, offset = self._mask_at(int(level))
        return Mask(np.asarray(c, dtype=float), int(offset))

    def limit_mask(self) -> Mask:
        return Mask(self.limit[0].copy(), self.limit[1])

    def mask(self):
        raise ValueError(
            f"{self.label()} is non-stationary: its mask depends on the level (use "
            "mask_at(level), or limit_mask() for the stationary limit)"
        )

    def symbol(self):
        raise ValueError(f"{self.label()} is non-stationary: it has one symbol per level (use symbol_at(level))")

    def symbol_at(self, level: int) -> Laurent:
        c, offset = self.mask_at(level)
        return Laurent(c, offset)

    def min_points(self, closed: bool) -> int:
        return 3

    def output_count(self, n, levels, closed):
        return n * 2**levels if closed else (n - 1) * 2**levels + 1

    def _step_at(self, F, level):
        c, offset = self.mask_at(level)
        p = offset + np.arange(len(c))
        out = np.empty((2 * len(F),) + F.shape[1:])
        for e in (0, 1):
            sel = (p - e) % 2 == 0
            j = (p[sel] - e) // 2
            out[e::2] = periodic_convolve(F, c[sel], int(j[0]))
        return out

    def _subdivide_closed(self, F, levels, tick=None):
        for k in range(levels):
            F = self._step_at(F, k)
            if tick is not None:
                tick(k + 1)
        return F

    def _step_closed(self, F):
        return self._step_at(F, 0)

    def _step_open(self, F, state):
        raise ValueError(f"{self.label()} has no boundary rules: refine a closed polygon")


def _check_v0(v0) -> float:
    if isinstance(v0, bool):
        raise TypeError("v0 must be a number")
    try:
        v = float(v0)
    except (TypeError, ValueError):
        raise TypeError(f"v0 must be a number, got {type(v0).__name__}") from None
    if not (math.isfinite(v) and v > -1):
        raise ValueError(
            f"v0 must be a finite number > -1 (cos of the sampling angle, or cosh for a hyperbola), got {v0!r}"
        )
    return v


def angle(v0: float, theta=None) -> tuple:
    """(theta, hyperbolic) with v0 = cos(theta) (v0 <= 1) or cosh(theta) (v0 > 1); a given ``theta``
    (the sampling angle, e.g. 2 pi / n) is taken as it is, which is more accurate than acos(cos(theta))."""
    if theta is not None:
        t = float(theta)
        if not (math.isfinite(t) and 0 <= t < math.pi):
            raise ValueError(f"theta must be an angle in [0, pi), got {theta!r}")
        return t, False
    return (math.acos(v0), False) if v0 <= 1 else (math.acosh(v0), True)


def level_cosines(v0: float, theta=None):
    """k -> v_(k+1) = cos(theta / 2^(k+1)) for v0 = cos(theta) <= 1, cosh(theta / 2^(k+1)) for v0 > 1:
    the closed form of v_(k+1) = sqrt((1 + v_k) / 2)."""
    t, hyperbolic = angle(v0, theta)
    f = math.cosh if hyperbolic else math.cos
    return lambda k: f(t / 2 ** (k + 1))


def v0_for_polygon(n: int) -> float:
    """v0 = cos(2 pi / n): the parameter for n uniform samples of a closed circle or ellipse."""
    if isinstance(n, bool) or int(n) != n or n < 3:
        raise ValueError(f"n must be an integer >= 3, got {n!r}")
    return math.cos(2 * math.pi / int(n))


class ExpBSpline(NonStationaryScheme):
    """The cubic exponential B-spline (see the module docstring)."""

    def __init__(self, v0=1.0, theta=None):
        v0 = _check_v0(v0) if theta is None else math.cos(float(theta))
        v = level_cosines(v0, theta)
        self.v0 = v0
        self.theta, self.hyperbolic = angle(v0, theta)

        def mask_at(k):
            vk = v(k)
            return np.array([1, 2 + 2 * vk, 2 + 4 * vk, 2 + 2 * vk, 1]) / (4 * (1 + vk)), -2

        super().__init__("exp-bspline", _params(v0, theta), mask_at, (np.array([1, 4, 6, 4, 1]) / 8, -2))
        self._v = v

    def radius_factor(self, levels: int | None = None) -> float:
        """prod_(k < levels) v_(k+1): the radius of level ``levels`` over that of uniform circle samples
        (levels None: the limit sin(theta)/theta, sinh for v0 > 1)."""
        if levels is None:
            if self.theta == 0:
                return 1.0
            return (math.sinh if self.hyperbolic else math.sin)(self.theta) / self.theta
        return float(np.prod([self._v(k) for k in range(levels)]))

    def prescale(self, P, center=(0.0, 0.0)) -> np.ndarray:
        """Samples scaled about ``center`` by 1 / radius_factor(): uniform samples of a circle then
        refine towards that very circle."""
        P = np.asarray(P, dtype=float)
        c = np.asarray(center, dtype=float)
        return c + (P - c) / self.radius_factor()


class ExpFourPoint(NonStationaryScheme):
    """The interpolatory four-point scheme reproducing conics (see the module docstring)."""

    def __init__(self, v0=1.0, theta=None):
        v0 = _check_v0(v0) if theta is None else math.cos(float(theta))
        v = level_cosines(v0, theta)
        self.v0 = v0
        self.theta, self.hyperbolic = angle(v0, theta)

        def mask_at(k):
            return four_point_mask(tension(v(k)))

        super().__init__("exp-4point", _params(v0, theta), mask_at, four_point_mask(1 / 16))
        self._v = v

    def tension_at(self, level: int) -> float:
        """w_k = 1 / (8 v_(k+1) (1 + v_(k+1)))."""
        return tension(self._v(level))


def _params(v0, theta) -> dict:
    return {"v0": v0} if theta is None else {"theta": float(theta)}


def tension(v: float) -> float:
    return 1.0 / (8.0 * v * (1.0 + v))


def four_point_mask(w: float):
    """(coeffs, offset) of the binary four-point scheme with tension w."""
    return np.array([-w, 0.0, 0.5 + w, 1.0, 0.5 + w, 0.0, -w]), -3


def make_nonstationary(name: str, v0=1.0, theta=None, n=None) -> NonStationaryScheme:
    """``exp-bspline`` or ``exp-4point`` with ``v0``, or the sampling angle ``theta``, or ``n``
    (theta = 2 pi / n, for n uniform samples of a closed circle or ellipse)."""
    if n is not None:
        v0_for_polygon(n)
        theta = 2 * math.pi / int(n)
    cls = ExpBSpline if name == "exp-bspline" else ExpFourPoint
    return cls(v0, theta)
