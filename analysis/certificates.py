"""Proof-grade Hölder intervals for the generalized LR paper's Table 1 (C-schemes) and the DD schemes:
the invariant polytope of :mod:`analysis.jsr`, found in floating point, re-checked in exact rational
arithmetic.

With r(z) the factored symbol in exact Fractions and T_0, T_1 its difference matrices (exact):

- lower bound: the characteristic polynomial of T_0 (exact) changes sign on [l, h] around the float
  spectral radius, so T_0 has a real eigenvalue >= l and JSR >= rho(T_0) >= l;
- upper bound: the polytope's vertices x_j in exact Fractions (the leading eigenvector improved by exact
  inverse iteration, then its images T_e x / mu, mu a rational near rho), and a rational u slightly above rho;
  for every vertex and every T_e, ``T_e x_j / u = sum_i lambda_i x_i`` with ``sum |lambda_i| <= 1``, where
  lambda solves a square rational system on the LP's basis (exact).  Then the Minkowski norm of
  absconv{x_j} (a norm when the x_j span R^N) has ||T_e|| <= u, so JSR <= u.

The Hölder interval is [m - log2 u, m - log2 l]: the logarithms enclosed by rationals (arb balls with
python-flint, an exact series otherwise; no libm), each end rounded outward to a float.  The exact
arithmetic runs on python-flint when it is installed (the ``exact`` extra), else on Fractions
(:mod:`analysis.exact_engine`); both give the same certificate.  It is labelled "verified in
exact arithmetic" only when both checks pass (otherwise the interval is the floating-point one).  The
polytopes are very thin in some directions (singular values down to 1e-15 of the largest, along
e_0 -+ e_N, where the tiny end coefficients of r act), so the LPs run in whitened coordinates computed in
exact arithmetic; only their choice of basis matters, the exact solve decides.  A J-symmetric quadratic
form (ellipsoid, T_1 = J T_0 J) does not close here: alternating projections stall 0.1-1 % above rho(T_0).
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from fractions import Fraction

import numpy as np

from . import exact, exact_engine
from .exact_engine import float_above, float_below, log2_enclosure
from .jsr import product_bounds
from .polytope_exact import exact_polytope, polytope_upper_bound


def exact_factored(s):
    """(m, r) with r as exact Fractions (lowest power first)."""
    if hasattr(s, "exact_factored_coefficients"):
        m, q, _ = s.exact_factored_coefficients()
        return m, [Fraction(x) for x in q]
    raise ValueError(f"{s!r}: exact certificates need a scheme with a rational mask (L, C, DD, mask)")


def exact_difference_matrices(r) -> list:
    """T_e[i][j] = r_(2i - j + e) in Fractions (analysis.regularity.difference_matrices, exact)."""
    N = max(len(r) - 1, 1)
    out = []
    for e in (0, 1):
        out.append(
            [[r[2 * i - j + e] if 0 <= 2 * i - j + e < len(r) else Fraction(0) for j in range(N)] for i in range(N)]
        )
    return out


def spectral_lower_bound(E, T0, rho: float, rel: float = 1e-12) -> Fraction | None:
    """A rational l <= rho(T0): a sign change of det(x I - T0) on [l, h] around the float value."""
    p = E.charpoly(T0)
    for r in (rel, rel * 100, rel * 1e4):
        lo, hi = exact.fr(rho * (1 - r)), exact.fr(rho * (1 + r))
        if exact.root_below(p, lo, hi):
            return lo
    return None


VERIFIED = "verified in exact arithmetic"
NOT_VERIFIED = "floating point (not verified)"


@dataclass
class Certificate:
    """A Hölder interval of a linear scheme, verified in exact arithmetic or not (:func:`certify`).

    Attributes
    ----------
    lower, upper : float
        The interval ``[m - log2 u, m - log2 l]``, log2 rounded outward.
    verified : bool
        Both the lower and the upper bound on the joint spectral radius were checked in exact rational
        arithmetic; otherwise the interval is the floating-point one.
    m : int
        Number of factors (1+z)/2 of the symbol.
    note : str
        Why the interval is not verified, or how it was.
    engine : str
        The exact arithmetic that verified it ('flint' or 'fractions').
    """

    lower: float
    upper: float
    verified: bool
    m: int
    note: str
    engine: str = ""

    @property
    def width(self) -> float:
        return self.upper - self.lower

    @property
    def label(self) -> str:
        return VERIFIED if self.verified else NOT_VERIFIED

    def as_dict(self) -> dict:
        return {
            "lower": self.lower,
            "upper": self.upper,
            "width": self.width,
            "verified": self.verified,
            "certificate": self.label,
            "m": self.m,
            "note": self.note,
            "engine": self.engine,
        }


def holder_bounds(m: int, rho_lo, rho_hi, use_arb: bool) -> tuple[float, float]:
    """Floats lower <= m - log2(rho_hi) and upper >= m - log2(rho_lo) for rationals rho_lo <= rho_hi:
    the logarithms enclosed by rationals (:func:`analysis.exact_engine.log2_enclosure`), the
    subtraction exact, each end rounded outward to a float."""
    lo_enc = log2_enclosure(rho_hi, use_arb=use_arb)
    hi_enc = log2_enclosure(rho_lo, use_arb=use_arb)
    return float_below(m - lo_enc[1]), float_above(m - hi_enc[0])


#: (largest dimension, most vertices) tried per engine: Fractions are about 10x slower
LIMITS = {"flint": (40, 400), "fractions": (20, 150)}


def certify(
    s,
    deltas=(1e-10, 3e-10, 6e-10, 1e-8, 1e-6),
    max_dimension: int | None = None,
    engine: str | None = None,
    max_vertices: int | None = None,
) -> Certificate:
    """Exact-arithmetic Hölder interval of a linear scheme with a rational mask (generalized LR paper, Table 1).

    The invariant polytope of :func:`subdivstudio.analysis.jsr.invariant_polytope`, found in floating point, is
    re-checked with exact solves, and a sign change of the characteristic polynomial of T_0 bounds its
    spectral radius from below (see the module docstring).

    Parameters
    ----------
    s : Scheme
        A linear scheme whose mask is rational (L, C, DD, a mask).
    deltas : tuple of float
        Relative margins above the spectral radius tried for the polytope's rational bound u.
    max_dimension : int, optional
        Largest difference matrices attempted (default the engine's :data:`LIMITS`).
    engine : {'flint', 'fractions'}, optional
        The exact arithmetic: python-flint (the ``exact`` extra) or :mod:`fractions`; default the fastest
        installed. Both give the same certificate for the same ``max_dimension`` and ``max_vertices``.
    max_vertices : int, optional
        Most polytope vertices tried (default the engine's :data:`LIMITS`).

    Returns
    -------
    Certificate
        For the C-schemes k = 0..4 intervals of width about 1.5e-10 around Table 1's upper bounds.

    Raises
    ------
    ValueError
        For a non-linear scheme or a global variational one (its mask is not finite).
    """
    E = exact_engine.engine(engine)
    max_dimension = LIMITS[E.name][0] if max_dimension is None else max_dimension
    max_vertices = LIMITS[E.name][1] if max_vertices is None else max_vertices
    m, r = exact_factored(s)
    note0 = "; ".join(getattr(s, "analysis_notes", []))

    def cert(lo, hi, ok, note):
        return Certificate(lo, hi, ok, m, "; ".join(x for x in (note, note0) if x), E.name)

    if len(r) == 1:
        lo, hi = holder_bounds(m, abs(r[0]), abs(r[0]), E.name == "flint")
        return cert(lo, hi, True, "r is a constant")
    Tq = exact_difference_matrices(r)
    Tf = [np.array([[float(x) for x in row] for row in T]) for T in Tq]
    pb = product_bounds(Tf, max_len=6)
    if pb.word != (0,):
        return cert(
            m - math.log2(pb.rho_high),
            m - math.log2(pb.rho_low),
            False,
            f"the best product is {pb.word}, not T_0: no exact certificate here",
        )
    rho = pb.rho_low
    if len(Tf[0]) > max_dimension:
        return cert(
            m - math.log2(pb.rho_high),
            m - math.log2(rho),
            False,
            f"dimension {len(Tf[0])} is above {max_dimension}: no exact check attempted",
        )
    Te = [E.matrix(T) for T in Tq]
    rho_q = spectral_lower_bound(E, Te[0], rho)
    words = pb.ties or [pb.word]
    ok, note, u = False, "", None
    verts = exact_polytope(E, Te, words, exact.fr(rho), max_vertices=max_vertices)
    if verts is None:
        note = f"no invariant polytope with exact vertices within {max_vertices} vertices"
    else:
        for d in deltas:
            u = exact.fr(rho * (1 + d))
            ok, note = polytope_upper_bound(E, Te, verts, u)
            if ok:
                break
    if ok and rho_q is not None:
        low, high = holder_bounds(m, rho_q, u, E.name == "flint")
        return cert(low, high, True, note)
    high = m - math.log2(rho) if rho_q is None else holder_bounds(m, rho_q, rho_q, E.name == "flint")[1]
    low = m - math.log2(rho) if not ok else holder_bounds(m, u, u, E.name == "flint")[0]
    return cert(low, high, False, note)
