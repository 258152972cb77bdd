"""Smoothing operators S for the generalized Lane-Riesenfeld driver ``T F = S^k Z(F, S F)`` (eq. 4).

Every smoother computes, for a polygon F, the points ``(S F)_i`` that lie "between" ``F_i`` and ``F_{i+1}``
from the stencil ``F_{i+1-w} .. F_{i+w}`` (half-width ``w``).  It offers three forms:

- ``periodic(F)``: closed polygons, indices wrap (n points in, n out);
- ``valid(E)``: every output whose whole stencil lies inside E (``len(E) - 2w + 1`` outputs);
- ``ghosts(F, half, g)``: ``g`` points beyond the start ``F[0]`` of an open polygon, sampled one-sidedly
  from the class of curves the operator reproduces (polynomials for the linear rules, circles for S_kappa),
  at the mirror images of the positions of ``F[1..g]``.  ``docs/boundary-rules.md`` explains the rule.
"""

from __future__ import annotations

from fractions import Fraction
from functools import lru_cache

import numpy as np

from .laurent import Laurent


class Smoother:
    """Base class; subclasses set ``w`` (stencil half-width) and implement ``valid`` and ``ghosts``."""

    w = 1
    linear = False

    def valid(self, F: np.ndarray) -> np.ndarray:
        """The smoothed points whose whole stencil lies in ``F`` (len(F) - 2w + 1 of them)."""
        raise NotImplementedError

    def periodic(self, F: np.ndarray) -> np.ndarray:
        n = len(F)
        idx = np.arange(-(self.w - 1), n + self.w) % n
        return self.valid(F[idx])

    def min_points(self, closed: bool) -> int:
        return 3 if closed else 2 * self.w


def open_positions(M: int, half: bool) -> np.ndarray:
    """Parameter values of an open polygon of M points (spacing 1, first point at 0).

    With ``half`` the uniform points start half a spacing after the end point (the state after an odd
    number of smoothing stages); the two end points are then anchors at distance 1/2.
    """
    if not half:
        return np.arange(M, dtype=float)
    pos = np.arange(M, dtype=float) - 0.5
    pos[0], pos[-1] = 0.0, M - 2.0
    return pos


@lru_cache(maxsize=256)
def _lagrange_weights(nodes: tuple, targets: tuple) -> np.ndarray:
    x = np.asarray(nodes)
    W = np.ones((len(targets), len(nodes)))
    for a, t in enumerate(targets):
        for j in range(len(nodes)):
            others = np.delete(x, j)
            W[a, j] = np.prod((t - others) / (x[j] - others))
    return W


@lru_cache(maxsize=64)
def dubuc_deslauriers_mask(n: int) -> tuple:
    """Weights of the 2n-point Dubuc-Deslauriers rule: the degree 2n-1 interpolant of
    ``f_{i-n+1} .. f_{i+n}`` evaluated at ``i + 1/2`` (n = 1: eq. 3; n = 2: eq. 5)."""
    nodes = [Fraction(j) for j in range(1 - n, n + 1)]
    half = Fraction(1, 2)
    weights = []
    for j, xj in enumerate(nodes):
        wj = Fraction(1)
        for m, xm in enumerate(nodes):
            if m != j:
                wj *= (half - xm) / (xj - xm)
        weights.append(wj)
    return tuple(weights)


class LinearSmoother(Smoother):
    """A symmetric linear rule ``(S f)_i = sum_j m_j f_{i+j}``, j = 1-w .. w, reproducing degree ``degree``."""

    linear = True

    def __init__(self, mask, degree: int, label: str):
        self.exact_mask = tuple(Fraction(x) for x in mask)
        m = np.asarray([float(x) for x in mask], dtype=float)
        if m.size % 2 or not np.allclose(m, m[::-1], atol=0) or abs(m.sum() - 1) > 1e-14:
            raise ValueError("a smoothing mask must be symmetric, of even length, and sum to one")
        self.mask = m
        self.w = m.size // 2
        self.degree = int(degree)
        self.label = label

    @property
    def offset(self) -> int:
        """Index j of the first mask entry."""
        return 1 - self.w

    def symbol(self) -> Laurent:
        """s(z) = sum_j m_j z^j (the paper's convention: s_i = s_{1-i}, s(z) = (1+z)/2 p(z))."""
        return Laurent(self.mask, self.offset)

    def valid(self, E: np.ndarray) -> np.ndarray:
        L = len(E) - self.mask.size + 1
        out = self.mask[0] * E[:L]
        for j in range(1, self.mask.size):
            out = out + self.mask[j] * E[j : j + L]
        return out

    def min_points(self, closed: bool) -> int:
        return 3 if closed else self.degree + 1

    def ghosts(self, F: np.ndarray, half: bool, g: int) -> np.ndarray:
        pos = open_positions(len(F), half)
        nodes = tuple(pos[: self.degree + 1])
        first = 0.5 if half else 1.0
        targets = tuple(-(first + np.arange(g)))
        W = _lagrange_weights(nodes, targets)
        return W @ F[: self.degree + 1]


def _perp(v: np.ndarray) -> np.ndarray:
    return np.stack([-v[..., 1], v[..., 0]], axis=-1)


def _cross(a: np.ndarray, b: np.ndarray) -> np.ndarray:
    return a[..., 0] * b[..., 1] - a[..., 1] * b[..., 0]


def _sin_angle(x: np.ndarray, y: np.ndarray) -> np.ndarray:
    """sin of the signed angle from x to y (0 where either vector vanishes)."""
    den = np.sqrt((x * x).sum(-1) * (y * y).sum(-1))
    num = _cross(x, y)
    return np.divide(num, den, out=np.zeros_like(num), where=den > 0)


class KappaSmoother(Smoother):
    """The circle-preserving operator S_kappa (Section 5): the midpoint of the circular arc between
    ``F_i`` and ``F_{i+1}`` whose curvature is the mean of the neighbouring circumcircles' (eq. 14):

        (S F)_i = (F_i + F_{i+1})/2 + s/(1 + sqrt(1 - s^2)) ((F_{i+1} - F_i)/2)^perp,
        s = (sin alpha + sin beta)/2.
    """

    w = 2
    label = "S_kappa"
    #: outputs computed per block, so the temporaries stay small (the memory budget bounds the peak)
    BLOCK = 1 << 15

    def valid(self, E: np.ndarray) -> np.ndarray:
        L = len(E) - 3
        out = np.empty((max(L, 0),) + E.shape[1:])
        for i in range(0, L, self.BLOCK):
            j = min(i + self.BLOCK, L)
            out[i:j] = self._valid_block(E[i : j + 3])
        return out

    @staticmethod
    def _valid_block(E: np.ndarray) -> np.ndarray:
        """The arithmetic works on points scaled into [-1, 1] (``Scheme.subdivide`` normalises by a
        power of two), so the squared lengths in the sines neither overflow nor underflow."""
        a, b, c, e = E[:-3], E[1:-2], E[2:-1], E[3:]
        s = 0.5 * (_sin_angle(c - a, b - a) + _sin_angle(c - e, b - e))
        np.clip(s, -1.0, 1.0, out=s)
        t = s / (1.0 + np.sqrt(1.0 - s * s))
        return 0.5 * (b + c) + (0.5 * t)[:, None] * _perp(c - b)

    def min_points(self, closed: bool) -> int:
        return 3

    def ghosts(self, F: np.ndarray, half: bool, g: int) -> np.ndarray:
        """Mirror F[1..g] in the normal line at F[0] of the circle through F[0], F[1], F[2]: points on
        that circle stay on it (and on a line, when the three are collinear)."""
        A, B, C = F[0], F[1], F[2]
        b, c = B - A, C - A
        bb, cc = b @ b, c @ c
        if bb == 0:
            raise ValueError("S_kappa: the end points of the open polygon coincide with their neighbours")
        # inversion about A maps the circle through A, B, C to a line parallel to t (C = A: use the edge)
        t = c / cc - b / bb if cc > 0 else b
        nt = np.sqrt(t @ t)
        t = t / nt if nt > 0 else b / np.sqrt(bb)
        X = F[1 : g + 1] - A
        return A + X - 2.0 * np.outer(X @ t, t)


def make_linear_smoother(family: str, n: int = 2) -> LinearSmoother:
    """S_L (eq. 3), S_C (eq. 5) or the 2n-point Dubuc-Deslauriers rule."""
    if family == "L":
        return LinearSmoother(dubuc_deslauriers_mask(1), 1, "S_L")
    if family == "C":
        return LinearSmoother(dubuc_deslauriers_mask(2), 3, "S_C")
    return LinearSmoother(dubuc_deslauriers_mask(n), 2 * n - 1, f"S_DD{n}")
