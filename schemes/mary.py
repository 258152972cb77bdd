"""Linear stationary schemes of any arity m >= 2 from their mask, and the built-in ternary families.

Convention (the binary one of :mod:`schemes.mask` with 2 replaced by m): the mask a_i, i = offset ..
offset + len - 1, is the scheme applied to the Kronecker delta, ``(T f)_i = sum_p a_(i - m p) f_p``, so
one step splits every edge of a closed polygon into m; that is ``scipy.signal.upfirdn(a, f, up=m)``.  The
m phases e = 0 .. m-1 of the mask each sum to 1 (the m-adic sum rule of order 1: a(z) has the factor
1 + z + ... + z^(m-1), docs/architecture.md "Arity m").  Coefficients are kept as exact rationals.

Built-in ternary families:

- ``ternary_bspline(d)``: the ternary B-spline of degree d, a(z) = (1 + z + z^2)^(d+1) / 3^d, centred
  (offset -(d+1)); its basis function is the centred cardinal B-spline of degree d, C^(d-1), Hölder
  exponent d.
- ``ternary_four_point(mu)``: the interpolatory ternary 4-point scheme of Hassan, Ivrissimtzis, Dodgson
  and Sabin (CAGD 19, 2002), with tension mu:
  p_(3i) = p_i, p_(3i+1) = a0 p_(i-1) + a1 p_i + a2 p_(i+1) + a3 p_(i+2), p_(3i+2) the mirror rule, with
  a0 = -1/18 - mu/6, a1 = 13/18 + mu/2, a2 = 7/18 - mu/2, a3 = -1/18 + mu/6.  mu = 1/27 is the ternary
  Dubuc-Deslauriers (Lagrange) rule with cubic precision; the paper states C^2 for 1/15 < mu < 1/9.
"""

from __future__ import annotations

from fractions import Fraction

import numpy as np

from .base import Scheme
from .expressions import exact_number
from .glr import periodic_convolve
from .laurent import Laurent
from .mask import Mask, exact_mask
from .sum_rules import SUM_RULE_TOL, ExactMask

#: the largest arity and the longest mask accepted (the analysis builds m matrices of about len/(m-1))
MAX_ARITY = 64
MAX_COEFFS = 289


def check_arity(arity) -> int:
    if isinstance(arity, bool) or int(arity) != arity:
        raise ValueError(f"the arity must be an integer >= 2, got {arity!r}")
    arity = int(arity)
    if not 2 <= arity <= MAX_ARITY:
        raise ValueError(f"the arity must be between 2 and {MAX_ARITY}, got {arity}")
    return arity


class MaryMaskScheme(Scheme):
    """A linear scheme of arity m given by its mask (closed polygons; see the module docstring)."""

    dims = (1, 2, 3)

    def __init__(
        self,
        coeffs,
        offset=0,
        arity: int = 3,
        name: str = "mask",
        params: dict | None = None,
        tol: float = SUM_RULE_TOL,
    ):
        em = coeffs if isinstance(coeffs, ExactMask) else exact_mask(coeffs, offset, check_arity(arity), tol)
        self.exact = em
        self.arity = em.arity
        self.exact_coeffs = list(em.coeffs)
        self.offset = em.offset
        if params is None:
            params = {"coeffs": em.floats(), "offset": em.offset, "arity": em.arity}
        super().__init__(name, params)
        a = np.array(em.floats())
        p = em.offset + np.arange(a.size)
        self._phases = []
        for e in range(self.arity):
            sel = (p - e) % self.arity == 0
            if not sel.any():
                self._phases.append((np.zeros(1), 0))
                continue
            j = (p[sel] - e) // self.arity
            w = np.zeros(j[-1] - j[0] + 1)
            w[j - j[0]] = a[sel]
            self._phases.append((w, int(j[0])))

    @property
    def analysis_notes(self) -> list:
        """Notes every analysis of this scheme repeats (the sum-rule projection, if one was made)."""
        return [self.exact.note] if self.exact.note else []

    def min_points(self, closed: bool) -> int:
        return 3

    def output_count(self, n, levels, closed):
        return n * self.arity**levels if closed else (n - 1) * self.arity**levels + 1

    def _step_closed(self, F):
        m = self.arity
        out = np.empty((m * len(F),) + F.shape[1:])
        for e, (w, r0) in enumerate(self._phases):
            out[e::m] = periodic_convolve(F, w, r0)
        return out

    def _step_open(self, F, state):
        raise ValueError(f"{self.label()} has no boundary rules: refine a closed polygon")

    def symbol(self) -> Laurent:
        return Laurent([float(x) for x in self.exact_coeffs], self.offset)

    def mask(self) -> Mask:
        """The one-step mask (``upfirdn(coeffs, f, up=self.arity)``), with its exact coefficients and
        arity: ``from_mask(s.mask())`` rebuilds the scheme."""
        return Mask(np.array(self.exact.floats()), self.offset, self.exact.coeffs, self.arity)

    def parametrization(self) -> Fraction:
        """tau = a'(1)/m: the fine point i sits at (i - tau)/m in coarse units when the scheme reproduces
        linear functions (Conti & Hormann 2011, polynomial reproduction for schemes of any arity)."""
        return sum((self.offset + i) * x for i, x in enumerate(self.exact_coeffs)) / self.arity


def from_exact_mask(em: ExactMask) -> MaryMaskScheme:
    """The scheme of arity ``em.arity`` of an exact mask (:func:`schemes.from_mask` with arity != 2)."""
    return MaryMaskScheme(em)


def _power(base: list, k: int) -> list:
    out = [Fraction(1)]
    for _ in range(k):
        nxt = [Fraction(0)] * (len(out) + len(base) - 1)
        for i, x in enumerate(out):
            for j, y in enumerate(base):
                nxt[i + j] += x * y
        out = nxt
    return out


def ternary_bspline(degree: int = 3) -> MaryMaskScheme:
    """The ternary B-spline of degree d: a(z) = (1 + z + z^2)^(d+1) / 3^d, centred."""
    if isinstance(degree, bool) or int(degree) != degree or not 0 <= int(degree) <= 40:
        raise ValueError(f"the ternary B-spline degree must be an integer 0..40, got {degree!r}")
    d = int(degree)
    c = [x / 3**d for x in _power([Fraction(1)] * 3, d + 1)]
    return MaryMaskScheme(c, -(d + 1), 3, "ternary-bspline", {"degree": d})


def four_point_weights(mu) -> tuple:
    """(a0, a1, a2, a3) of the Hassan-Ivrissimtzis-Dodgson-Sabin ternary 4-point rule (exact)."""
    mu = exact_number(mu, "mu")
    mu = mu if isinstance(mu, Fraction) else Fraction(mu)
    return (Fraction(-1, 18) - mu / 6, Fraction(13, 18) + mu / 2, Fraction(7, 18) - mu / 2, Fraction(-1, 18) + mu / 6)


def ternary_four_point(mu=Fraction(1, 11)) -> MaryMaskScheme:
    """The interpolatory ternary 4-point scheme with tension ``mu`` (see the module docstring); the mask
    runs over the powers -5 .. 5: a3, a0, 0, a2, a1, 1, a1, a2, 0, a0, a3."""
    a0, a1, a2, a3 = four_point_weights(mu)
    c = [a3, a0, Fraction(0), a2, a1, Fraction(1), a1, a2, Fraction(0), a0, a3]
    shown = mu if isinstance(mu, (int, float)) else str(mu)
    return MaryMaskScheme(c, -5, 3, "ternary-4point", {"mu": shown})
