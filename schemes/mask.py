"""Any linear binary scheme from its mask: ``schemes.from_mask(coeffs, offset)``, and the one-step mask
of every stationary linear scheme: ``scheme.mask()``.

Convention (generalized LR paper, Section 3.3): the mask a_i, i = offset .. offset + len - 1, is the
scheme applied to the Kronecker delta, ``(T f)_i = sum_p a_(i - 2p) f_p``, with symbol
a(z) = sum_i a_i z^i.  That is exactly ``scipy.signal.upfirdn(a, f, up=2)`` (whose output index n is
i - offset) and, divided by sqrt 2, the reconstruction low-pass filter ``rec_lo`` of a PyWavelets filter
bank (``pywt.upcoef("a", f, wavelet)``).

Masks are numbers, not floats (:mod:`schemes.rational`, :mod:`schemes.sum_rules`): the coefficients are
read as exact rationals, normalised exactly, and a mask that meets its sum rules only to rounding is
analysed as the nearest mask that meets them exactly (``scheme.exact``, with a note saying so).
"""

from __future__ import annotations

from fractions import Fraction
from functools import lru_cache
from math import lcm
from typing import NamedTuple

import numpy as np

from .base import Scheme
from .glr import PolyphaseClosed
from .laurent import Laurent
from .rational import parse_coefficients, split_text
from .sum_rules import SUM_RULE_TOL, ExactMask, analysed_mask


class _MaskFields(NamedTuple):
    coeffs: np.ndarray
    offset: int


class Mask(_MaskFields):
    """The one-step mask: ``coeffs[j]`` is a_(offset + j).  ``upfirdn(coeffs, f, up=2)[n]`` is
    (T f)_(n + offset); ``rec_lo`` = coeffs / sqrt 2 is PyWavelets' reconstruction low-pass filter.

    ``exact`` is the same mask as a tuple of :class:`fractions.Fraction` when the scheme knows it
    exactly (L, C, DD, any mask given to :func:`from_mask`), else None; ``arity`` is the scheme's
    refinement factor (2: binary).  ``from_mask(s.mask())`` uses ``exact`` when it is there."""

    exact: tuple[Fraction, ...] | None
    arity: int

    def __new__(cls, coeffs, offset, exact=None, arity: int = 2):
        self = super().__new__(cls, coeffs, offset)
        self.exact = None if exact is None else tuple(Fraction(x) for x in exact)
        self.arity = int(arity)
        return self

    @property
    def rec_lo(self) -> np.ndarray:
        return self.coeffs / np.sqrt(2.0)


#: the longest mask (docs/limits.md): from_mask's convergence check costs O(len^3) (about 1 s here at the
#: cap; 4097 coefficients took hours); the longest mask of a studio family, DD n = 8, k = 16, has 271
MAX_COEFFS = 289


def _check_offset(offset) -> int:
    if (
        isinstance(offset, (bool, np.bool_))
        or not isinstance(offset, (int, np.integer, float, Fraction))
        or int(offset) != offset
    ):
        raise ValueError(f"the mask offset must be an integer, got {offset!r}")
    return int(offset)


def exact_mask(coeffs, offset=None, arity: int = 2, tol: float = SUM_RULE_TOL) -> ExactMask:
    """The :class:`schemes.sum_rules.ExactMask` of a mask given as text, numbers or a :class:`Mask`
    (whose ``exact`` coefficients, ``offset`` and ``arity`` are used when it has them): the
    arity-generic representation (each of the ``arity`` phases sums to 1, m-adic sum rules)."""
    if isinstance(coeffs, Mask):
        offset = coeffs.offset if offset is None else offset
        arity = coeffs.arity if arity == 2 else arity
        coeffs = coeffs.exact if coeffs.exact is not None else coeffs.coeffs
    offset = _check_offset(0 if offset is None else offset)
    if isinstance(coeffs, str):
        size = len(split_text(coeffs))
    else:
        size = np.size(coeffs) if isinstance(coeffs, np.ndarray) else (len(coeffs) if hasattr(coeffs, "__len__") else 0)
    if size > MAX_COEFFS:
        raise ValueError(f"a mask of {size} coefficients is too long (at most {MAX_COEFFS})")
    c, _ = parse_coefficients(coeffs)
    if len(c) < 2:
        raise ValueError(f"a mask needs at least 2 coefficients in a flat list, got {len(c)}")
    return analysed_mask(c, offset, arity, tol)


class MaskScheme(PolyphaseClosed, Scheme):
    """A linear binary scheme given by its mask (closed polygons; see the module docstring).  The mask
    is kept exact (``exact``, a :class:`schemes.sum_rules.ExactMask`); refinement uses its floats."""

    dims = (1, 2, 3)

    def __init__(self, coeffs, offset=None, arity: int = 2, tol: float = SUM_RULE_TOL):
        em = coeffs if isinstance(coeffs, ExactMask) else exact_mask(coeffs, offset, arity, tol)
        if em.arity != 2:
            raise ValueError(
                f"masks of arity {em.arity} are read and checked, but refinement and "
                "analysis are implemented for binary masks (arity 2) only"
            )
        self.exact = em
        t = Laurent(np.array(em.floats()), em.offset)
        super().__init__("mask", {"coeffs": [float(x) for x in t.coeffs], "offset": t.offset})
        self._t = t
        p = t.powers
        self._even = (t.coeffs[p % 2 == 0], int(p[p % 2 == 0][0]) // 2)
        self._odd = (t.coeffs[p % 2 != 0], (int(p[p % 2 != 0][0]) - 1) // 2)
        self._factors = None

    @property
    def analysis_notes(self) -> list:
        """Notes every analysis of this scheme repeats (the sum-rule projection, if one was made)."""
        return [self.exact.note] if self.exact.note else []

    def min_points(self, closed: bool) -> int:
        return 3

    def output_count(self, n, levels, closed):
        return n * 2**levels if closed else (n - 1) * 2**levels + 1

    def symbol(self) -> Laurent:
        return Laurent(self._t.coeffs.copy(), self._t.offset)

    def mask(self) -> Mask:
        return Mask(self._t.coeffs.copy(), self._t.offset, self.exact.coeffs, self.exact.arity)

    def exact_factored_symbol(self):
        """(m, r): a = ((1+z)/2)^m r, m maximal, factored in exact rational arithmetic (of the exact
        mask), r as a float Laurent."""
        m, q, offset = self.exact_factored_coefficients()
        return m, Laurent([float(x) for x in q], offset)

    def exact_factored_coefficients(self):
        """(m, q, offset): a = ((1+z)/2)^m z^offset sum_i q_i z^i, q exact Fractions."""
        if self._factors is None:
            m, q = self.exact.factored()
            self._factors = (m, tuple(q))
        m, q = self._factors
        return m, list(q), self.exact.offset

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


def first_difference_growth(t: Laurent | None, max_len: int = 6, r: np.ndarray | None = None) -> float:
    """max over products P of length <= max_len of rho(P)^(1/|P|) for the two matrices of the scheme on
    first divided differences, r(z) = t(z) / ((1+z)/2): the limit is continuous only if this is < 2
    (Hölder exponent 1 - log2 JSR > 0; Daubechies-Lagarias, Rioul).  Only the Lyndon words are formed
    (23 of the 126 products for max_len 6): rotations and powers of a product add nothing."""
    if r is None:
        if t is None:
            raise TypeError("first_difference_growth needs the symbol t or the coefficients r")
        r = t.divide_half_one_plus_z(1e-12).coeffs.real
    N = max(r.size - 1, 1)
    i, j = np.meshgrid(np.arange(N), np.arange(N), indexing="ij")
    T = []
    for e in (0, 1):
        idx = 2 * i - j + e
        T.append(np.where((idx >= 0) & (idx < r.size), r[np.clip(idx, 0, r.size - 1)], 0.0))
    products = {(): np.eye(N)}  # A_(w_n) ... A_(w_1) of each word w and of its prefixes

    def product(w):
        if w not in products:
            products[w] = T[w[-1]] @ product(w[:-1])
        return products[w]

    return float(max(np.abs(np.linalg.eigvals(product(w))).max() ** (1.0 / len(w)) for w in lyndon_words(max_len)))


def from_mask(
    coeffs, offset=None, check_convergence: bool = True, *, arity: int = 2, tol: float = SUM_RULE_TOL
) -> Scheme:
    """The linear scheme ``(T f)_i = sum_p a_(i - arity p) f_p`` with the mask a given by its coefficients.

    Parameters
    ----------
    coeffs : str, sequence of numbers, or Mask
        ``a_offset, a_offset+1, ...``: text (``"-1/16, 0, 9/16, 1, 9/16, 0, -1/16"``), numbers (integers
        of any size, Fractions, Decimals, floats at their exact dyadic value) or a :class:`Mask`
        (``s.mask()``; its exact coefficients and offset are used).  The mask is scaled exactly so that
        each of its ``arity`` phases sums to 1.
    offset : int, optional
        The power of z of the first coefficient (default 0, or the Mask's own).
    check_convergence : bool, default True
        Refuse a scheme whose first differences do not contract (the spectral radius of a product of at
        most 6 difference matrices shows its Hölder exponent is <= 0).
    arity : int, default 2
        The number of phases m of the refinement.
    tol : float
        When the mask meets k sum rules only to this relative tolerance (floats), the scheme is the
        nearest mask meeting them exactly (``s.exact.note`` says so); ``tol=0`` takes the mask as given.

    Returns
    -------
    Scheme
        A scheme named ``"mask"`` (closed polygons): ``from_mask([1, 4, 6, 4, 1], -2)`` is the cubic
        B-spline, ``make("L", k=2)``.  With ``arity`` m != 2 a :class:`schemes.mary.MaryMaskScheme`
        (one step splits every edge into m; its analysis is :mod:`analysis.mary`).

    Raises
    ------
    ValueError
        For non-finite coefficients, a non-integer offset, a mask without the factor (1+z) (no sum rule),
        or, with ``check_convergence``, a scheme that does not converge to a continuous limit.
    """
    if arity != 2 or (isinstance(coeffs, Mask) and coeffs.arity != 2):
        em = exact_mask(coeffs, offset, arity, tol)
        if em.arity != 2:
            from .mary import from_exact_mask

            return from_exact_mask(em)
    s = MaskScheme(coeffs, offset, arity, tol)
    if check_convergence:
        m, q, off = s.exact_factored_coefficients()
        r = [float(x) for x in (q if m == 1 else _times_half_one_plus_z(q, m - 1))]
        g = _growth_of_r(tuple(r))
        if g >= 2 * (1 - 1e-12):
            raise ValueError(
                f"the scheme of this mask does not converge to a continuous limit: a product of "
                f"its first-difference matrices grows like {g:.4g}^n >= 2^n (Hölder exponent "
                f"<= {1 - np.log2(g):.3g})"
            )
    return s


def _times_half_one_plus_z(q: list, times: int) -> list:
    """q(z) ((1+z)/2)^times, exact (integer numerators over one common denominator)."""
    D = 1
    for x in q:
        D = lcm(D, Fraction(x).denominator)
    N = [int(Fraction(x) * D) for x in q]
    for _ in range(times):
        N = [(N[i] if i < len(N) else 0) + (N[i - 1] if i else 0) for i in range(len(N) + 1)]
    return [Fraction(x, D << times) for x in N]


@lru_cache(maxsize=64)
def _growth_of_r(r: tuple) -> float:
    """first_difference_growth from r(z) = t(z) / ((1+z)/2) (exact division, then floats), remembered:
    the window builds the scheme of its session on every update."""
    return first_difference_growth(None, r=np.array(r))
