"""Any linear binary scheme from its mask: ``schemes.from_mask(coeffs, offset)``, and the one-step mask
of every stationary linear scheme: ``scheme.mask()``.

Convention (generalized LR paper, Section 3.3): the mask a_i, i = offset .. offset + len - 1, is the
scheme applied to the Kronecker delta, ``(T f)_i = sum_p a_(i - 2p) f_p``, with symbol
a(z) = sum_i a_i z^i.  That is exactly ``scipy.signal.upfirdn(a, f, up=2)`` (whose output index n is
i - offset) and, divided by sqrt 2, the reconstruction low-pass filter ``rec_lo`` of a PyWavelets filter
bank (``pywt.upcoef("a", f, wavelet)``).
"""
from __future__ import annotations

from fractions import Fraction
from functools import lru_cache
from typing import NamedTuple

import numpy as np

from .base import Scheme
from .glr import PolyphaseClosed
from .laurent import Laurent, exact_factor_one_plus_z


class Mask(NamedTuple):
    """The one-step mask: ``coeffs[j]`` is a_(offset + j).  ``upfirdn(coeffs, f, up=2)[n]`` is
    (T f)_(n + offset); ``rec_lo`` = coeffs / sqrt 2 is PyWavelets' reconstruction low-pass filter."""
    coeffs: np.ndarray
    offset: int

    @property
    def rec_lo(self) -> np.ndarray:
        return self.coeffs / np.sqrt(2.0)


#: the longest mask (docs/limits.md): from_mask's convergence check costs O(len^3) (about 1 s here at the
#: cap; 4097 coefficients took hours); the longest mask of a studio family, DD n = 8, k = 16, has 271
MAX_COEFFS = 289


def _parse(coeffs) -> np.ndarray:
    if isinstance(coeffs, str):
        parts = [p for p in coeffs.replace(";", ",").replace(" ", ",").split(",") if p]
        try:
            coeffs = [float(Fraction(p)) for p in parts]
        except (ValueError, ZeroDivisionError):
            raise ValueError(f"a mask is a list of numbers such as '1,4,6,4,1' or '-1/16,0,9/16,1,9/16,0,"
                             f"-1/16'; cannot read {coeffs!r}") from None
    try:
        c = np.array(coeffs, dtype=float)
    except (TypeError, ValueError):
        raise ValueError(f"a mask is a list of numbers, got {coeffs!r}") from None
    if c.ndim != 1 or c.size < 2:
        raise ValueError(f"a mask needs at least 2 coefficients in a flat list, got {c.size}")
    if c.size > MAX_COEFFS:
        raise ValueError(f"a mask of {c.size} coefficients is too long (at most {MAX_COEFFS})")
    if not np.all(np.isfinite(c)):
        raise ValueError("the mask must be finite numbers (it contains inf or nan)")
    return c


class MaskScheme(PolyphaseClosed, Scheme):
    """A linear binary scheme given by its mask (closed polygons; see the module docstring)."""

    dims = (1, 2, 3)

    def __init__(self, coeffs, offset: int):
        c = _parse(coeffs)
        if int(offset) != offset:
            raise ValueError(f"the mask offset must be an integer, got {offset!r}")
        offset = int(offset)
        powers = offset + np.arange(c.size)
        even, odd = c[powers % 2 == 0].sum(), c[powers % 2 != 0].sum()
        scale = np.abs(c).sum()
        if abs(even - odd) > 1e-12 * scale or even == 0:
            raise ValueError(
                f"the mask has no factor (1+z): its even coefficients sum to {even:g} and its odd ones to "
                f"{odd:g}; a convergent scheme needs equal sums (it must reproduce constants)")
        c = c / even                                       # even and odd coefficients each sum to 1
        t = Laurent(c, offset)
        super().__init__("mask", {"coeffs": [float(x) for x in t.coeffs], "offset": t.offset})
        self._t = t
        p = t.powers
        self._even = (t.coeffs[p % 2 == 0], int(p[p % 2 == 0][0]) // 2)
        self._odd = (t.coeffs[p % 2 != 0], (int(p[p % 2 != 0][0]) - 1) // 2)

    def min_points(self, closed: bool) -> int:
        return 3

    def output_count(self, n, levels, closed):
        return n * 2 ** levels if closed else (n - 1) * 2 ** levels + 1

    def symbol(self) -> Laurent:
        return Laurent(self._t.coeffs.copy(), self._t.offset)

    def exact_factored_symbol(self):
        """(m, r): a = ((1+z)/2)^m r, m maximal, factored in exact rational arithmetic (the floats' exact
        values), r as a float Laurent."""
        m, q, offset = self.exact_factored_coefficients()
        return m, Laurent([float(x) for x in q], offset)

    def exact_factored_coefficients(self):
        """(m, q, offset) with q exact Fractions (the floats' exact values)."""
        m, q = exact_factor_one_plus_z([Fraction(float(x)) for x in self._t.coeffs])
        return m, q, self._t.offset

    def _step_open(self, F, state):
        raise ValueError("a scheme given by its mask has no boundary rules: refine a closed polygon")


def lyndon_words(max_len: int) -> list[tuple[int, ...]]:
    """The binary Lyndon words of length <= max_len (Duval's algorithm), shortest first: every product
    of the two matrices is, up to a cyclic rotation (same spectrum), a power of one of them."""
    w, out = [-1], []
    while w:
        w[-1] += 1
        out.append(tuple(w))
        m = len(w)
        while len(w) < max_len:
            w.append(w[len(w) - m])
        while w and w[-1] == 1:
            w.pop()
    return sorted(out, key=len)


def first_difference_growth(t: Laurent, max_len: int = 6) -> float:
    """max over products P of length <= max_len of rho(P)^(1/|P|) for the two matrices of the scheme on
    first divided differences, r(z) = t(z) / ((1+z)/2): the limit is continuous only if this is < 2
    (Hölder exponent 1 - log2 JSR > 0; Daubechies-Lagarias, Rioul).  Only the Lyndon words are formed
    (23 of the 126 products for max_len 6): rotations and powers of a product add nothing."""
    r = t.divide_half_one_plus_z(1e-12).coeffs.real
    N = max(r.size - 1, 1)
    i, j = np.meshgrid(np.arange(N), np.arange(N), indexing="ij")
    T = []
    for e in (0, 1):
        idx = 2 * i - j + e
        T.append(np.where((idx >= 0) & (idx < r.size), r[np.clip(idx, 0, r.size - 1)], 0.0))
    products = {(): np.eye(N)}               # A_(w_n) ... A_(w_1) of each word w and of its prefixes

    def product(w):
        if w not in products:
            products[w] = T[w[-1]] @ product(w[:-1])
        return products[w]
    return float(max(np.abs(np.linalg.eigvals(product(w))).max() ** (1.0 / len(w)) for w in lyndon_words(max_len)))


@lru_cache(maxsize=64)
def _growth(coeffs: tuple, offset: int) -> float:
    """first_difference_growth of a (normalised) mask, remembered: the window builds the scheme of its
    session on every update."""
    return first_difference_growth(Laurent(np.array(coeffs), offset))


def from_mask(coeffs, offset: int = 0, check_convergence: bool = True) -> MaskScheme:
    """The linear binary scheme ``(T f)_i = sum_p a_(i-2p) f_p`` with the mask a given by its coefficients.

    Parameters
    ----------
    coeffs : sequence of numbers or str
        ``a_offset, a_offset+1, ...``; a string of comma-separated numbers (``"1, 4, 6, 4, 1"``, fractions
        like ``"1/16"``) is read exactly. The mask is scaled so that its even and its odd coefficients each
        sum to 1.
    offset : int, default 0
        The power of z of the first coefficient.
    check_convergence : bool, default True
        Refuse a scheme whose first differences do not contract (the spectral radius of a product of at
        most 6 difference matrices shows its Hölder exponent is <= 0).

    Returns
    -------
    Scheme
        A scheme named ``"mask"`` (closed polygons): ``from_mask([1, 4, 6, 4, 1], -2)`` is the cubic
        B-spline, ``make("L", k=2)``.

    Raises
    ------
    ValueError
        For non-finite coefficients, a non-integer offset, a mask without the factor (1+z) (no sum rule),
        or, with ``check_convergence``, a scheme that does not converge to a continuous limit.
    """
    s = MaskScheme(coeffs, offset)
    if check_convergence:
        g = _growth(tuple(s.params["coeffs"]), s.params["offset"])
        if g >= 2 * (1 - 1e-12):
            raise ValueError(f"the scheme of this mask does not converge to a continuous limit: a product of "
                             f"its first-difference matrices grows like {g:.4g}^n >= 2^n (Hölder exponent "
                             f"<= {1 - np.log2(g):.3g})")
    return s
