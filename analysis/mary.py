"""Analysis of linear stationary schemes of any arity m >= 2 (binary ones included): m-adic sum rules,
the factors (1 + z + ... + z^(m-1)), the m difference matrices, support, basis function, polynomial
reproduction and the Hölder exponent.

With a(z) = ((1 + z + ... + z^(m-1)) / m)^n r(z), n maximal (factored in exact rational arithmetic),
r is the symbol of the scheme on n-th divided differences; its m matrices
T_e[i, j] = r_(m i - j + e), e = 0 .. m-1, give the Hölder exponent n - log_m JSR{T_0, ..., T_(m-1)}
(the m-ary form of the binary analysis of :mod:`analysis.regularity`; Daubechies-Lagarias for dilation m).
For m = 2 the matrices and the bounds are exactly the binary ones.

Reported interval and its label:

- ``verified in exact arithmetic``: r(z) is an exact constant (r = m), the exponent is n - 1 (B-splines);
- ``certified numerically (LP tolerance 1e-10)``: an invariant polytope proves the best product
  spectrum-maximizing, lower = upper (:mod:`analysis.polytope_hull`, facets by Qhull, tolerance 1e-10,
  or :func:`analysis.jsr.invariant_polytope`, float LPs at tolerance 1e-10);
- ``bounds (not certified)``: lower from norms of products and the Rioul-type n - (1/L) log_m ||r^[L]||,
  upper from spectral radii of products.

These are the labels of :mod:`analysis.regularity` (VERIFIED, CERTIFIED, BOUNDS).
"""

from __future__ import annotations

import math
import time
from dataclasses import dataclass, field
from fractions import Fraction

import numpy as np

from . import polytope_hull
from .jsr import invariant_polytope
from .progress import Cancelled, check
from .regularity import BOUNDS, CERTIFIED, VERIFIED, fft_convolve
from .products import product_bounds


def exact_mask(s) -> tuple:
    """(coeffs as Fractions, offset, arity) of a linear stationary scheme (arity 2 when it has none)."""
    em = getattr(s, "exact", None)
    if em is not None and hasattr(em, "coeffs") and hasattr(em, "arity"):
        c, offset, m = list(em.coeffs), int(em.offset), int(em.arity)
    elif isinstance(s, tuple):
        c, offset, m = [Fraction(x) for x in s[0]], int(s[1]), int(s[2])
    else:
        mk = s.mask()
        exact = getattr(mk, "exact", None)
        c = list(exact) if exact is not None else [Fraction(float(x)) for x in mk.coeffs]
        offset, m = int(mk.offset), int(getattr(mk, "arity", 2))
    nz = [i for i, x in enumerate(c) if x != 0]
    if not nz:
        raise ValueError("the mask is zero")
    return c[nz[0] : nz[-1] + 1], offset + nz[0], m


def divide_block(c: list, m: int):
    """c(z) / (1 + z + ... + z^(m-1)) in exact arithmetic, or None when it is not a factor."""
    if len(c) < m:
        return None
    q = [Fraction(0)] * (len(c) - m + 1)
    rem = list(c)
    for i in range(len(c) - m, -1, -1):  # long division from the top (the divisor is monic)
        q[i] = rem[i + m - 1]
        if q[i]:
            for j in range(m):
                rem[i + j] -= q[i]
    return q if not any(rem[: m - 1]) else None


def factor(c: list, m: int) -> tuple:
    """(n, r): c(z) = ((1 + ... + z^(m-1)) / m)^n r(z), n maximal, r exact (lowest power first)."""
    n, r = 0, [Fraction(x) for x in c]
    while True:
        q = divide_block(r, m)
        if q is None:
            return n, r
        n, r = n + 1, [m * x for x in q]


def sum_rules(s) -> int:
    """The number n of m-adic sum rules: the largest n with (1 + z + ... + z^(m-1))^n dividing a(z)."""
    c, _, m = exact_mask(s)
    return factor(c, m)[0]


def difference_matrices(r: list, m: int) -> list:
    """T_e[i, j] = r_(m i - j + e), i, j = 0 .. N-1, N = ceil(deg r / (m-1)) (at least 1), e = 0..m-1."""
    rf = np.array([float(x) for x in r])
    N = max(-(-(len(rf) - 1) // (m - 1)), 1)
    i, j = np.meshgrid(np.arange(N), np.arange(N), indexing="ij")
    out = []
    for e in range(m):
        idx = m * i - j + e
        ok = (idx >= 0) & (idx < len(rf))
        out.append(np.where(ok, rf[np.clip(idx, 0, len(rf) - 1)], 0.0))
    return out


def iterated_norm(r: list, m: int, L: int) -> float:
    """||r^[L]|| = max over residues j mod m^L of sum_i |r^[L]_(j + m^L i)|, with
    r^[L](z) = r(z) r(z^m) ... r(z^(m^(L-1)))."""
    base = np.array([float(x) for x in r])
    prod = base.copy()
    for level in range(1, L):
        up = np.zeros((len(base) - 1) * m**level + 1)
        up[:: m**level] = base
        prod = fft_convolve(prod, up) if len(prod) * len(up) > 1e5 else np.convolve(prod, up)
    q = m**L
    pad = (-len(prod)) % q
    a = np.abs(np.concatenate([prod, np.zeros(pad)])).reshape(-1, q)
    return float(a.sum(axis=0).max())


@dataclass
class MaryHolder:
    lower: float
    upper: float
    factors: int
    arity: int
    label: str  # VERIFIED, CERTIFIED or BOUNDS (analysis.regularity)
    method: str
    word: tuple = ()
    notes: list = field(default_factory=list)

    @property
    def continuity(self) -> int:
        """The C^n class the lower bound guarantees (n = ceil(lower) - 1; -1: not continuous)."""
        return int(math.ceil(self.lower - 1e-9)) - 1

    @property
    def certified(self) -> bool:
        return self.label in (VERIFIED, CERTIFIED)

    def as_dict(self) -> dict:
        return {
            "lower": self.lower,
            "upper": self.upper,
            "factors": self.factors,
            "arity": self.arity,
            "label": self.label,
            "method": self.method,
            "word": list(self.word),
            "continuity": self.continuity,
            "notes": list(self.notes),
        }


def holder(
    s,
    max_products: int = 600,
    rioul_L: int | None = None,
    certify: bool = True,
    max_vertices: int = 120,
    budget: float = 5.0,
    cancel=None,
) -> MaryHolder:
    """Hölder regularity interval of a linear stationary scheme of any arity (see the module docstring).

    ``s`` is a scheme or a tuple (coeffs, offset, arity).  Products of the m matrices are formed up to
    the length whose count m^L stays within ``max_products``; the invariant polytope is seeded with at
    most 8 of the best products; the LP version (used only where the facet form does not apply) stops
    after ``budget`` seconds, leaving the bounds.  ``cancel()`` returning True stops the analysis
    (:class:`analysis.progress.Cancelled`; the studio's superseded jobs)."""
    c, _, m = exact_mask(s)
    n, r = factor(c, m)
    if n == 0:
        raise ValueError("the mask has no factor 1 + z + ... + z^(m-1): it does not meet the sum rules")
    if len(r) == 1:
        val = n - math.log(abs(float(r[0])), m)
        return MaryHolder(val, val, n, m, VERIFIED, "verified in exact arithmetic: r(z) is a constant")
    T = difference_matrices(r, m)
    max_len = max(2, int(math.log(max_products) / math.log(m)))
    if rioul_L is None:
        rioul_L = max(2, int(math.log(2**12) / math.log(m)))
    pb = product_bounds(T, max_len=max_len, cancel=cancel)
    upper = n - math.log(pb.rho_low, m)
    rioul = n - math.log(iterated_norm(r, m, rioul_L), m) / rioul_L
    lower = max(rioul, n - math.log(pb.rho_high, m))
    method = (
        f"upper: spectral radii of products up to length {max_len}; lower: norms of products and "
        f"the Rioul bound (L={rioul_L})"
    )
    label, notes = BOUNDS, []
    if len(T[0]) == 1:  # 1 x 1 matrices: the JSR is the largest |T_e|, exactly
        return MaryHolder(
            upper, upper, n, m, CERTIFIED, "certified numerically: 1 x 1 difference matrices, JSR = max |T_e|", pb.word
        )
    seeds = (pb.ties or [pb.word])[:8]
    check(cancel, "Hölder exponent")
    fast = polytope_hull.certify(T, seeds, max_vertices=4 * max_vertices) if certify else None
    if fast is not None and fast[0] and abs(fast[1] - pb.rho_low) <= 1e-9 * pb.rho_low:
        method = (
            f"certified numerically: invariant polytope ({fast[2]} vertices, facets by Qhull, "
            f"tolerance 1e-10) proves the product {''.join(map(str, pb.word))} spectrum-maximizing"
        )
        return MaryHolder(upper, upper, n, m, CERTIFIED, method, pb.word)
    if fast is not None:
        lower = max(lower, n - math.log(fast[3], m))
        method += f"; polytope norm ({fast[2]} vertices, not closed)"
    elif certify:
        deadline = time.perf_counter() + budget
        try:
            pr = invariant_polytope(
                T,
                seeds,
                max_vertices=max_vertices,
                cancel=lambda: time.perf_counter() > deadline or (cancel is not None and cancel()),
            )
        except Cancelled:
            check(cancel, "Hölder exponent")
            notes.append(f"the invariant-polytope search stopped after {budget:g} s")
            return MaryHolder(min(lower, upper), upper, n, m, label, method, pb.word, notes)
        notes += pr.notes
        if pr.certified and abs(pr.rho - pb.rho_low) <= 1e-9 * pb.rho_low:
            lower, label = upper, CERTIFIED
            method = (
                f"certified numerically: invariant polytope ({pr.vertices} vertices, LP tolerance "
                f"1e-10) proves the product {''.join(map(str, pb.word))} spectrum-maximizing"
            )
        elif np.isfinite(pr.norm_bound):
            lower = max(lower, n - math.log(pr.norm_bound, m))
            method += "; polytope norm"
    return MaryHolder(min(lower, upper), upper, n, m, label, method, pb.word, notes)


def parametrization(s) -> Fraction:
    """tau = a'(1) / m."""
    c, offset, m = exact_mask(s)
    return sum((offset + i) * x for i, x in enumerate(c)) / m


def reproduction_degree(s) -> int:
    """The largest d such that the scheme reproduces every polynomial of degree <= d (exact): a(z) has
    the factor (1 + ... + z^(m-1))^(d+1) and a^(j)(1) = m prod_(l<j) (tau - l) for j <= d, tau = a'(1)/m
    (Conti & Hormann, J. Approx. Theory 163, 2011, polynomial reproduction for schemes of any arity).
    -1 when even constants are not reproduced."""
    c, offset, m = exact_mask(s)
    n, _ = factor(c, m)
    tau = parametrization(s)
    d = -1
    for j in range(n):
        got = Fraction(0)
        for i, x in enumerate(c):
            p, fall = offset + i, Fraction(1)
            for l in range(j):
                fall *= p - l
            got += x * fall
        want = Fraction(m)
        for l in range(j):
            want *= tau - l
        if got != want:
            break
        d = j
    return d


def support(s) -> tuple:
    """(lo, hi) of the basis function: the mask's powers divided by m - 1 (phi(x) = sum a_k phi(m x - k))."""
    c, offset, m = exact_mask(s)
    return Fraction(offset, m - 1), Fraction(offset + len(c) - 1, m - 1)


def basis_function(s, levels: int = 6) -> tuple:
    """(u, phi): the scheme applied ``levels`` times to the Kronecker delta at 0 on a closed polygon
    wider than the support; sample i of level L sits at u = i / m^L (the refinable function's grid)."""
    c, offset, m = exact_mask(s)
    lo, hi = support(s)
    n = int(math.ceil(hi - lo)) + 6
    centre = n // 2
    delta = np.zeros((n, 1))
    delta[centre] = 1.0
    phi = s.subdivide(delta, levels=levels, closed=True)[:, 0]
    u = np.arange(len(phi)) / m**levels - centre
    u = (u + n / 2) % n - n / 2
    order = np.argsort(u)
    return u[order], phi[order]
