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
from .mask import Mask

#: the largest arity and the longest mask accepted (the analysis builds m matrices of about len/(m-1))
MAX_ARITY = 64
MAX_COEFFS = 289


def exact_coefficients(coeffs) -> list:
    """A mask as a list of exact Fractions (floats at their exact binary value, text as decimals or
    fractions); ValueError for non-finite or unreadable input."""
    if isinstance(coeffs, str):
        from .expressions import split_list
        coeffs = split_list(coeffs.replace(" ", ",") if "," not in coeffs else coeffs)
    try:
        items = list(coeffs)
    except TypeError:
        raise TypeError(f"a mask is a list of numbers, got {type(coeffs).__name__}") from None
    out = []
    for i, c in enumerate(items):
        if isinstance(c, np.generic):
            c = c.item()
        v = exact_number(c, f"mask coefficient {i}")
        out.append(v if isinstance(v, Fraction) else Fraction(v))
    if len(out) < 2:
        raise ValueError(f"a mask needs at least 2 coefficients, got {len(out)}")
    if len(out) > MAX_COEFFS:
        raise ValueError(f"a mask of {len(out)} coefficients is too long (at most {MAX_COEFFS})")
    return out


def check_arity(arity) -> int:
    if isinstance(arity, bool) or int(arity) != arity:
        raise ValueError(f"the arity must be an integer >= 2, got {arity!r}")
    arity = int(arity)
    if not 2 <= arity <= MAX_ARITY:
        raise ValueError(f"the arity must be between 2 and {MAX_ARITY}, got {arity}")
    return arity


def _has_floats(coeffs) -> bool:
    if isinstance(coeffs, str):
        return False
    try:
        return any(isinstance(x, (float, np.floating)) for x in coeffs)
    except TypeError:
        return False


def _project(c: list, offset: int, arity: int, sums: list) -> tuple:
    """The nearest mask (least squares) whose phases all sum to the mean of ``sums``, and the largest
    change of a coefficient: float masks meet the sum rule only to rounding."""
    target = sum(sums) / arity
    count = [0] * arity
    for i in range(len(c)):
        count[(offset + i) % arity] += 1
    shift = [(target - sums[e]) / count[e] if count[e] else Fraction(0) for e in range(arity)]
    out = [x + shift[(offset + i) % arity] for i, x in enumerate(c)]
    return out, max(abs(x) for x in shift)


def phase_sums(c: list, offset: int, arity: int) -> list:
    """sum_j a_(m j + e) for e = 0 .. m-1 (exact)."""
    out = [Fraction(0)] * arity
    for i, x in enumerate(c):
        out[(offset + i) % arity] += x
    return out


class MaryMaskScheme(Scheme):
    """A linear scheme of arity m given by its mask (closed polygons; see the module docstring)."""

    dims = (1, 2, 3)

    def __init__(self, coeffs, offset: int = 0, arity: int = 3, name: str = "mask", params: dict | None = None):
        arity = check_arity(arity)
        floats = _has_floats(coeffs)
        c = exact_coefficients(coeffs)
        if int(offset) != offset:
            raise ValueError(f"the mask offset must be an integer, got {offset!r}")
        offset = int(offset)
        sums = phase_sums(c, offset, arity)
        self.projected = Fraction(0)
        if floats and sums[0] != 0 and all(abs(x - sums[0]) <= 1e-12 * abs(sums[0]) for x in sums):
            c, self.projected = _project(c, offset, arity, sums)
            sums = phase_sums(c, offset, arity)
        if sums[0] == 0 or any(x != sums[0] for x in sums):
            shown = ", ".join(str(x) for x in sums)
            raise ValueError(f"the mask does not meet the {arity}-adic sum rule: its {arity} phases "
                             f"(coefficients of the powers = e mod {arity}) sum to {shown}; a convergent "
                             f"scheme needs equal, non-zero sums (it must reproduce constants)")
        c = [x / sums[0] for x in c]
        while c and c[0] == 0:
            c, offset = c[1:], offset + 1
        while c and c[-1] == 0:
            c = c[:-1]
        self.arity = arity
        self.exact_coeffs = c
        self.offset = offset
        if params is None:
            params = {"coeffs": [str(x) for x in c], "offset": offset, "arity": arity}
        super().__init__(name, params)
        a = np.array([float(x) for x in c])
        p = offset + np.arange(a.size)
        self._phases = []
        for e in range(arity):
            sel = (p - e) % arity == 0
            if not sel.any():
                self._phases.append((np.zeros(1), 0))
                continue
            j = (p[sel] - e) // arity
            w = np.zeros(j[-1] - j[0] + 1)
            w[j - j[0]] = a[sel]
            self._phases.append((w, int(j[0])))

    def min_points(self, closed: bool) -> int:
        return 3

    def output_count(self, n, levels, closed):
        return n * self.arity ** levels if closed else (n - 1) * self.arity ** levels + 1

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
        """The one-step mask (``upfirdn(coeffs, f, up=self.arity)``)."""
        return Mask(np.array([float(x) for x in self.exact_coeffs]), self.offset)

    def parametrization(self) -> Fraction:
        """tau = a'(1)/m: the fine point i sits at (i - tau)/m in coarse units when the scheme reproduces
        linear functions (Conti & Hormann 2011, polynomial reproduction for schemes of any arity)."""
        return sum((self.offset + i) * x for i, x in enumerate(self.exact_coeffs)) / self.arity


def from_mask(coeffs, offset: int = 0, arity: int = 3) -> MaryMaskScheme:
    """The linear scheme of arity ``arity`` with mask ``coeffs`` starting at power ``offset`` (scaled so
    that each of its ``arity`` phases sums to 1)."""
    return MaryMaskScheme(coeffs, offset, arity)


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
    c = [x / 3 ** d for x in _power([Fraction(1)] * 3, d + 1)]
    return MaryMaskScheme(c, -(d + 1), 3, "ternary-bspline", {"degree": d})


def four_point_weights(mu) -> tuple:
    """(a0, a1, a2, a3) of the Hassan-Ivrissimtzis-Dodgson-Sabin ternary 4-point rule (exact)."""
    mu = exact_number(mu, "mu")
    mu = mu if isinstance(mu, Fraction) else Fraction(mu)
    return (Fraction(-1, 18) - mu / 6, Fraction(13, 18) + mu / 2, Fraction(7, 18) - mu / 2,
            Fraction(-1, 18) + mu / 6)


def ternary_four_point(mu=Fraction(1, 11)) -> MaryMaskScheme:
    """The interpolatory ternary 4-point scheme with tension ``mu`` (see the module docstring); the mask
    runs over the powers -5 .. 5: a3, a0, 0, a2, a1, 1, a1, a2, 0, a0, a3."""
    a0, a1, a2, a3 = four_point_weights(mu)
    c = [a3, a0, Fraction(0), a2, a1, Fraction(1), a1, a2, Fraction(0), a0, a3]
    shown = mu if isinstance(mu, (int, float)) else str(mu)
    return MaryMaskScheme(c, -5, 3, "ternary-4point", {"mu": shown})
