"""Laurent polynomials: symbols of subdivision and smoothing operators.

A Laurent polynomial ``t(z) = sum_i t_i z^i`` is stored as a coefficient array and the power of its first
coefficient (``offset``).  The symbol of a subdivision operator T is the Laurent polynomial whose
coefficients are ``T(delta)`` (generalized LR paper, Section 3.3).
"""

from __future__ import annotations

import numpy as np


class Laurent:
    """A Laurent polynomial with real (or complex) coefficients ``coeffs`` starting at power ``offset``."""

    __slots__ = ("coeffs", "offset")

    def __init__(self, coeffs, offset: int = 0):
        c = np.atleast_1d(np.asarray(coeffs))
        if c.dtype.kind not in "fc":
            c = c.astype(float)
        if c.ndim != 1 or c.size == 0:
            raise ValueError("Laurent: coefficients must be a non-empty 1-D sequence")
        nz = np.flatnonzero(c != 0)
        if nz.size == 0:
            c, offset = c[:1] * 0, 0
        else:
            offset = int(offset) + int(nz[0])
            c = c[nz[0] : nz[-1] + 1]
        self.coeffs = c
        self.offset = int(offset)

    # construction ---------------------------------------------------------------------------------
    @classmethod
    def monomial(cls, power: int, coeff=1.0) -> Laurent:
        return cls([coeff], power)

    @classmethod
    def half_one_plus_z(cls) -> Laurent:
        """The factor (1+z)/2 whose powers carry the sum rules (Section 3.3)."""
        return cls([0.5, 0.5], 0)

    # properties -----------------------------------------------------------------------------------
    @property
    def degree(self) -> int:
        """Highest power."""
        return self.offset + self.coeffs.size - 1

    @property
    def powers(self) -> np.ndarray:
        return np.arange(self.offset, self.degree + 1)

    def __len__(self) -> int:
        return self.coeffs.size

    def __repr__(self) -> str:
        return f"Laurent({np.array2string(self.coeffs, precision=6)}, offset={self.offset})"

    # arithmetic -----------------------------------------------------------------------------------
    def _coerce(self, other) -> Laurent:
        return other if isinstance(other, Laurent) else Laurent([other], 0)

    def __add__(self, other):
        other = self._coerce(other)
        lo, hi = min(self.offset, other.offset), max(self.degree, other.degree)
        out = np.zeros(hi - lo + 1, dtype=np.result_type(self.coeffs, other.coeffs))
        out[self.offset - lo : self.offset - lo + len(self)] += self.coeffs
        out[other.offset - lo : other.offset - lo + len(other)] += other.coeffs
        return Laurent(out, lo)

    __radd__ = __add__

    def __neg__(self):
        return Laurent(-self.coeffs, self.offset)

    def __sub__(self, other):
        return self + (-self._coerce(other))

    def __rsub__(self, other):
        return self._coerce(other) - self

    def __mul__(self, other):
        other = self._coerce(other)
        return Laurent(np.convolve(self.coeffs, other.coeffs), self.offset + other.offset)

    __rmul__ = __mul__

    def __truediv__(self, scalar):
        return Laurent(self.coeffs / scalar, self.offset)

    def __pow__(self, k: int):
        if int(k) != k or k < 0:
            raise ValueError(f"Laurent power must be a non-negative integer, got {k!r}")
        out, base, k = Laurent([1.0]), self, int(k)
        while k:
            if k & 1:
                out = out * base
            base, k = base * base, k >> 1
        return out

    def __call__(self, z):
        """Evaluate at (array) z != 0."""
        z = np.asarray(z, dtype=complex if np.iscomplexobj(z) else float)
        return np.polyval(self.coeffs[::-1], z) * z**self.offset

    def subs_power(self, p: int) -> Laurent:
        """t(z^p)."""
        out = np.zeros((len(self) - 1) * p + 1, dtype=self.coeffs.dtype)
        out[::p] = self.coeffs
        return Laurent(out, self.offset * p)

    def reflect(self) -> Laurent:
        """t(1/z)."""
        return Laurent(self.coeffs[::-1], -self.degree)

    def allclose(self, other, atol: float = 1e-12) -> bool:
        d = self - self._coerce(other)
        return bool(np.all(np.abs(d.coeffs) <= atol))

    def equal_up_to_shift(self, other, atol: float = 1e-12):
        """Return j such that self == z^j * other (to atol), or None."""
        other = self._coerce(other)
        j = self.offset - other.offset
        return j if self.allclose(other * Laurent.monomial(j), atol) else None

    # subdivision-specific -------------------------------------------------------------------------
    def divide_half_one_plus_z(self, tol: float = 1e-12) -> Laurent:
        """Exact division by (1+z)/2; ValueError if (1+z) is not a factor (remainder above tol)."""
        c = self.coeffs.astype(complex if np.iscomplexobj(self.coeffs) else float)
        n = c.size
        if n < 2:
            raise ValueError("Laurent: a constant has no factor (1+z)")
        q = np.zeros(n - 1, dtype=c.dtype)
        acc = c[0]
        for i in range(n - 1):  # synthetic division by (1 + z), lowest power first
            q[i] = acc
            acc = c[i + 1] - q[i]
        scale = max(1.0, float(np.max(np.abs(c))))
        if abs(acc) > tol * scale:
            raise ValueError(f"Laurent: (1+z) does not divide this polynomial (remainder {abs(acc):.3g})")
        return Laurent(2.0 * q, self.offset)

    def factor_half_one_plus_z(self, tol: float = 1e-12):
        """(m, r) with self = ((1+z)/2)^m r(z) and m maximal (Section 3.3)."""
        m, r = 0, self
        while len(r) > 1:
            try:
                r_next = r.divide_half_one_plus_z(tol)
            except ValueError:
                break
            m, r = m + 1, r_next
        return m, r

    def subsymbols(self):
        """(even, odd) coefficient sequences: t_{2i} and t_{2i+1} (for the norm and difference matrices)."""
        p = self.powers
        return self.coeffs[p % 2 == 0], self.coeffs[p % 2 != 0]

    def rioul_norm(self) -> float:
        """``||r|| = max(sum |r_2i|, sum |r_2i+1|)``, the norm of Section 3.3."""
        e, o = self.subsymbols()
        return float(max(np.abs(e).sum(), np.abs(o).sum() if o.size else 0.0))

    def even_odd_sums(self):
        """(p^*, p_*) of Definition 5: sums of even and odd coefficients."""
        e, o = self.subsymbols()
        return float(e.sum()), float(o.sum())


# exact arithmetic for masks with rational coefficients (the L, C and DD masks are dyadic) -------------


def exact_convolve(a: list, b: list) -> list:
    out = [0] * (len(a) + len(b) - 1)
    for i, x in enumerate(a):
        if x:
            for j, y in enumerate(b):
                out[i + j] += x * y
    return out


def exact_power(a: list, k: int) -> list:
    out = [1]
    for _ in range(k):
        out = exact_convolve(out, a)
    return out


def exact_factor_one_plus_z(c: list):
    """(m, q) with c(z) = ((1+z)/2)^m q(z), m maximal, in exact (Fraction) arithmetic."""
    from fractions import Fraction

    c = [Fraction(x) for x in c]
    m = 0
    while len(c) > 1:
        q, acc = [], c[0]
        for i in range(len(c) - 1):
            q.append(acc)
            acc = c[i + 1] - acc
        if acc != 0:
            break
        c, m = [2 * x for x in q], m + 1
    return m, c
