"""Exact rational arithmetic for certificates (``fractions`` and Python integers only).

- polynomials with rational coefficients (lists, lowest power first) and a proof that one is positive on
  an interval: adaptive Taylor models at dyadic centres, ``P(c + t) >= P(c) - sum_j |P^(j)(c)/j!| r^j``;
- positive definiteness of a rational symmetric matrix (exact LDL^T: every pivot positive);
- the characteristic polynomial of a rational matrix (Hessenberg reduction over Q) and a sign change of it,
  a rational lower bound on a real eigenvalue;
- proved float bounds on log2 of a positive rational (no libm).
"""

from __future__ import annotations

import math
from fractions import Fraction

from subdivstudio.schemes.laurent import exact_convolve


def fr(x) -> Fraction:
    """The exact rational value of a float (or int, or Fraction)."""
    return x if isinstance(x, Fraction) else Fraction(x)


# polynomials (lowest power first) ------------------------------------------------------------------------


def padd(a, b):
    """The sum of two coefficient lists (lowest power first)."""
    n = max(len(a), len(b))
    return [(a[i] if i < len(a) else 0) + (b[i] if i < len(b) else 0) for i in range(n)]


def pscale(a, c):
    """The coefficient list ``a`` times the number ``c``."""
    return [c * x for x in a]


def pmul(a, b):
    """The product of two coefficient lists (exact for Fractions and ints)."""
    return exact_convolve(a, b)


def peval(a, x):
    """The polynomial with coefficients ``a`` (lowest power first) at ``x``, by Horner's rule."""
    acc = 0
    for c in reversed(a):
        acc = acc * x + c
    return acc


def _common_denominator(a) -> int:
    d = 1
    for c in a:
        d = d * Fraction(c).denominator // math.gcd(d, Fraction(c).denominator)
    return d


def _taylor_shift_int(b: list, s: int) -> list:
    """Coefficients of b(t + s) for an integer polynomial b and integer s (synthetic division, O(D^2))."""
    c = list(b)
    n = len(c)
    for i in range(n - 1):
        for j in range(n - 2, i - 1, -1):
            c[j] += s * c[j + 1]
    return c


def positive_on(
    poly, a: Fraction = Fraction(0), b: Fraction = Fraction(1), max_depth: int = 24, max_pieces: int = 4000
) -> tuple[bool, int]:
    """Prove poly(x) > 0 for all x in [a, b] in exact arithmetic; returns (proved, pieces used).

    [a, b] is cut into dyadic pieces; on a piece with centre c and half-width r the Taylor expansion
    at c gives ``poly >= q_0 - sum_{j >= 1} |q_j| r^j``, computed with integers after scaling."""
    poly = [fr(x) for x in poly]
    D = len(poly) - 1
    den = _common_denominator(poly)
    ints = [int(x * den) for x in poly]  # poly = ints / den
    a, b = fr(a), fr(b)
    stack = [(0, 0)]  # (depth, index): piece [a + i L, a + (i+1) L]
    pieces = 0
    while stack:
        depth, i = stack.pop()
        pieces += 1
        if pieces > max_pieces:
            return False, pieces
        L = (b - a) / 2**depth
        c = a + (2 * i + 1) * L / 2  # centre; half-width L/2
        # x = c + (L/2) t, t in [-1, 1]:  poly(x) = sum_j q_j t^j with q_j = ints-shifted / den
        cn, cd = c.numerator, c.denominator
        hn, hd = (L / 2).numerator, (L / 2).denominator
        # poly(c + h t) * cd^D * hd^D * den = sum_j ints_j (cn*hd + hn*cd*t)^j (cd*hd)^(D-j)
        g = cd * hd
        scaled = [ints[j] * g ** (D - j) for j in range(D + 1)]  # in the variable y = g x
        base = cn * hd  # y = base + hn*cd*t
        shifted = _taylor_shift_int(scaled, base)
        step = hn * cd
        q = [shifted[j] * step**j for j in range(D + 1)]
        if q[0] > sum(abs(x) for x in q[1:]):
            continue
        if q[0] <= 0:
            return False, pieces  # the centre itself is not positive
        if depth >= max_depth:
            return False, pieces
        stack += [(depth + 1, 2 * i), (depth + 1, 2 * i + 1)]
    return True, pieces


# matrices -----------------------------------------------------------------------------------------------


def positive_definite(Q) -> bool:
    """Exact test that the rational symmetric matrix Q is positive definite (LDL^T pivots > 0)."""
    A = [[fr(x) for x in row] for row in Q]
    n = len(A)
    for i in range(n):
        for j in range(i):
            if A[i][j] != A[j][i]:
                raise ValueError("positive_definite: the matrix is not symmetric")
    for k in range(n):
        p = A[k][k]
        if p <= 0:
            return False
        for i in range(k + 1, n):
            f = A[i][k] / p
            if f:
                Ai, Ak = A[i], A[k]
                for j in range(k + 1, n):
                    Ai[j] -= f * Ak[j]
    return True


def matmul(A, B):
    """The product of two matrices given as lists of rows (exact for Fractions and ints)."""
    Bt = list(zip(*B))
    return [[sum(x * y for x, y in zip(row, col)) for col in Bt] for row in A]


def charpoly(A) -> list:
    """Characteristic polynomial det(x I - A), lowest power first, of a rational matrix (Hessenberg
    reduction by exact Gaussian similarity transforms, then the Hessenberg recurrence)."""
    H = [[fr(x) for x in row] for row in A]
    n = len(H)
    for m in range(1, n - 1):  # reduce to upper Hessenberg form
        piv = next((i for i in range(m, n) if H[i][m - 1] != 0), None)
        if piv is None:
            continue
        if piv != m:
            H[m], H[piv] = H[piv], H[m]
            for row in H:
                row[m], row[piv] = row[piv], row[m]
        for i in range(m + 1, n):
            f = H[i][m - 1] / H[m][m - 1]
            if f:
                for j in range(n):
                    H[i][j] -= f * H[m][j]
                for row in H:
                    row[m] += f * row[i]
    p = [[Fraction(1)]]  # p[j]: char poly of the leading j x j block
    for j in range(1, n + 1):
        pj = padd(pmul([-H[j - 1][j - 1], Fraction(1)], p[j - 1]), [])
        prod = Fraction(1)
        for i in range(j - 1, 0, -1):
            prod *= H[i][i - 1]
            pj = padd(pj, pscale(p[i - 1], -prod * H[i - 1][j - 1]))
        p.append(pj)
    return p[n]


def root_below(poly, lo: Fraction, hi: Fraction) -> bool:
    """True when poly changes sign on [lo, hi]: it then has a real root there (intermediate values)."""
    return peval(poly, fr(lo)) * peval(poly, fr(hi)) < 0


# rounding ------------------------------------------------------------------------------------------------


def log2_bounds(x, ulps: int = 0) -> tuple[float, float]:
    """Floats lo <= log2(x) <= hi for a positive rational x, proved: the logarithm enclosed by two
    rationals (arb with python-flint, an exact series otherwise: :func:`analysis.exact_engine.log2_enclosure`,
    no libm), each rounded outward to a float.  ``ulps`` widens each end by that many more units in the
    last place."""
    from .exact_engine import float_above, float_below, log2_enclosure

    qlo, qhi = log2_enclosure(fr(x) if not isinstance(x, int) else Fraction(x))
    lo, hi = float_below(qlo), float_above(qhi)
    for _ in range(ulps):
        lo, hi = math.nextafter(lo, -math.inf), math.nextafter(hi, math.inf)
    return lo, hi
