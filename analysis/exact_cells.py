"""Hölder intervals of masks of any arity m verified in exact arithmetic, for the cells of the regularity
atlas (app.atlas): the invariant-polytope certificate of :mod:`analysis.certificates` for any
spectrum-maximizing product, not only T_0, and for m matrices.

With a(z) = ((1 + ... + z^(m-1))/m)^n r(z) factored exactly (:func:`analysis.mary.factor`) and the m
difference matrices T_e[i, j] = r_(m i - j + e) in exact rationals:

- lower bound on the JSR: the product P = T_(w_p) ... T_(w_1) of the best word w (found in floating
  point) has a real eigenvalue in [l, h] (the characteristic polynomial of P, exact, changes sign there,
  or on [-h, -l]), so JSR >= rho(P)^(1/p) >= l^(1/p);
- upper bound: the polytope of :func:`analysis.polytope_exact.exact_polytope` (exact vertices) with
  T_e x_j / u inside it for every vertex and every e, checked by exact solves, so JSR <= u.

The exponent n - log_m JSR then lies in [n - log_m u, n - log_m(l)/p], the logarithms enclosed by
rationals (:func:`analysis.exact_engine.log2_enclosure`, arb with python-flint) and each end rounded
outward to a float.  A cell is labelled ``verified in exact arithmetic`` only when both checks pass
within the limits (dimension, vertices, seconds); otherwise None is returned and the cell keeps its
numerical label.
"""

from __future__ import annotations

import time
from dataclasses import dataclass
from fractions import Fraction

import numpy as np

from . import exact, exact_engine, mary
from .exact_engine import float_above, float_below, log2_enclosure
from .polytope_exact import exact_polytope, polytope_upper_bound
from .products import product_bounds

#: largest difference matrices and most polytope vertices tried (python-flint; Fractions take a tenth)
MAX_DIMENSION = 24
MAX_VERTICES = 200
#: relative margins above the spectral radius tried for the rational upper bound u
DELTAS = (1e-10, 1e-9, 1e-8, 1e-6)


@dataclass
class ExactInterval:
    lower: float
    upper: float
    factors: int
    arity: int
    word: tuple
    vertices: int
    engine: str
    seconds: float

    @property
    def method(self) -> str:
        return (
            f"verified in exact arithmetic ({self.engine}): the product {''.join(map(str, self.word))} has a real "
            f"eigenvalue bounding the JSR below; an invariant polytope of {self.vertices} exact vertices bounds "
            f"it above"
        )


def exact_difference_matrices(r: list, m: int) -> list:
    """The m matrices T_e[i][j] = r_(m i - j + e) in Fractions, of the size of
    :func:`analysis.mary.difference_matrices`."""
    N = max(-(-(len(r) - 1) // (m - 1)), 1)
    return [
        [[r[m * i - j + e] if 0 <= m * i - j + e < len(r) else Fraction(0) for j in range(N)] for i in range(N)]
        for e in range(m)
    ]


def _product(E, Te, word, N):
    P = E.identity(N)
    for e in word:
        P = E.matmul(Te[e], P)
    return P


def _eigenvalue_below(E, P, rho_p: float) -> Fraction | None:
    """A rational l > 0 with a real eigenvalue of P in [l, h] or [-h, -l], h just above ``rho_p``."""
    poly = E.charpoly(P)
    for rel in (1e-12, 1e-10, 1e-8):
        lo, hi = exact.fr(rho_p * (1 - rel)), exact.fr(rho_p * (1 + rel))
        if exact.root_below(poly, lo, hi) or exact.root_below(poly, -hi, -lo):
            return lo
    return None


def _log_m(x: Fraction, m: int) -> tuple:
    """Rationals enclosing log_m(x) (x > 0)."""
    a, b = log2_enclosure(x)
    if m == 2:
        return a, b
    c, d = log2_enclosure(Fraction(m))  # 0 < c <= log2 m <= d
    quotients = [a / c, a / d, b / c, b / d]
    return min(quotients), max(quotients)


def verify(coeffs, offset: int, arity: int, seconds: float = 5.0, engine: str | None = None):
    """The exact Hölder interval of the mask (coeffs, offset, arity), or None when the certificate does
    not close within the limits (see the module docstring).  ``seconds`` bounds the polytope's growth
    (checked between its steps)."""
    t0 = time.perf_counter()
    c, _, m = mary.exact_mask(([Fraction(x) for x in coeffs], offset, arity))
    n, r = mary.factor(c, m)
    if n == 0 or len(r) == 1:
        return None  # no sum rule, or r constant (mary.holder verifies that case itself)
    Tq = exact_difference_matrices(r, m)
    N = len(Tq[0])
    if N > MAX_DIMENSION:
        return None
    Tf = [np.array([[float(x) for x in row] for row in T]) for T in Tq]
    pb = product_bounds(Tf, max_len=max(2, int(np.log(600) / np.log(m))))
    word, rho = pb.word, pb.rho_low
    if not np.isfinite(rho) or rho <= 0:
        return None
    E = exact_engine.engine(engine)
    Te = [E.matrix(T) for T in Tq]
    lq = _eigenvalue_below(E, _product(E, Te, word, N), rho ** len(word))
    if lq is None:
        return None
    verts = exact_polytope(E, Te, pb.ties[:8] or [word], exact.fr(rho), max_vertices=MAX_VERTICES)
    if verts is None or time.perf_counter() - t0 > seconds:
        return None
    u = None
    for d in DELTAS:
        q = exact.fr(rho * (1 + d))
        if polytope_upper_bound(E, Te, verts, q)[0]:
            u = q
            break
        if time.perf_counter() - t0 > seconds:
            return None
    if u is None:
        return None
    lo_u = _log_m(u, m)
    lo_l = _log_m(lq, m)
    p = len(word)
    lower, upper = n - lo_u[1], n - lo_l[0] / p
    return ExactInterval(
        float_below(lower), float_above(upper), n, m, tuple(word), len(verts), E.name, time.perf_counter() - t0
    )
