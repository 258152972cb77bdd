"""The exact mask of a linear scheme of arity m (m = 2: binary): exact rational coefficients, normalised
so that each of the m phases sums to 1, and the sum rules it meets.

Sum rules (generalized LR paper, Section 3.3, for m = 2): the symbol a(z) has the factor
((1 + z + ... + z^(m-1)) / m)^k exactly when, for every j < k, the moments sum_(i = p mod m) a_i i^j are
the same for each phase p.  For m = 2 that is a^(j)(-1) = 0, j < k: the factor ((1+z)/2)^k.

A mask read from floats meets its sum rules only to rounding.  :func:`analysed_mask` counts the rules the
mask meets to a relative tolerance and, when they do not hold exactly, replaces the mask by the nearest
mask meeting them exactly.  Distances are relative to each coefficient, ``sum_i ((c'_i - c_i) / c_i)^2``
(zeros stay zero; :func:`count_sum_rules` says why): that is how floats are rounded, and it makes the
count independent of the mask's length and of the tolerance.  The constraints are integer rows
(-1)^i P_j(x_i), P_j the discrete orthogonal (Gram) polynomials of the coefficient positions; the
weighted least-squares problem is solved in exact rational arithmetic (python-flint's ``fmpq`` when it
is installed, else :class:`fractions.Fraction`: the same numbers).
"""

from __future__ import annotations

from dataclasses import dataclass
from fractions import Fraction
from math import gcd, lcm

from .rational import exact_text

#: default relative tolerance to which a float mask's sum rules count as met: the root mean square of
#: (c'_i - c_i) / c_i over the non-zero coefficients (rounding of a float coefficient and of the arithmetic
#: that produced it is 1e-16 .. 1e-13 of itself)
SUM_RULE_TOL = 1e-10


def _content_free(v: list) -> list:
    g = 0
    for x in v:
        g = gcd(g, x)
        if g == 1:
            return v
    return [x // g for x in v] if g > 1 else v


def _dot(a, b) -> int:
    return sum(x * y for x, y in zip(a, b))


class ConstraintRows:
    """Orthogonal integer vectors spanning the sum-rule constraints of order < k on n coefficients at
    powers offset .. offset + n - 1, generated order by order (:meth:`order`)."""

    def __init__(self, n: int, offset: int, arity: int):
        self.n, self.arity = n, arity
        self.x = [2 * i - (n - 1) for i in range(n)]  # centred positions, doubled
        self.phase = [(offset + i) % arity for i in range(n)]
        self.rows: list[tuple[list, int]] = []  # (q, |q|^2)
        self._last: list = []  # rows of the previous order

    def order(self, j: int) -> list[tuple[list, int]]:
        """The (arity - 1) new orthogonal rows for the j-th sum rule (j = 0, 1, ... in turn)."""
        new = []
        if self.arity == 2:
            if j == 0:
                v = [1 if self.phase[i] else -1 for i in range(self.n)]
            else:  # x q_(j-1), orthogonal to q_(j-1) by symmetry
                q1, _ = self._last[0]
                v = [x * q for x, q in zip(self.x, q1)]
                if len(self.rows) >= 2:
                    q2, n2 = self.rows[-2]
                    t = _dot(v, q2)
                    v = [n2 * a - t * b for a, b in zip(v, q2)]
            v = _content_free(v)
            new.append((v, _dot(v, v)))
        else:
            for p in range(1, self.arity):
                v = [(x**j) * ((ph == p) - (ph == 0)) for x, ph in zip(self.x, self.phase)]
                for q, nq in self.rows + new:
                    t = _dot(v, q)
                    if t:
                        v = [nq * a - t * b for a, b in zip(v, q)]
                v = _content_free(v)
                new.append((v, _dot(v, v)))
        self.rows += new
        self._last = new
        return new


def _common(c: list) -> tuple[list, int]:
    """(integers C, denominator D) with c = C / D."""
    D = 1
    for x in c:
        D = lcm(D, x.denominator)
    return [x.numerator * (D // x.denominator) for x in c], D


def _field():
    """The exact rationals the counting runs on: python-flint's ``fmpq`` when it is installed (the
    ``exact`` extra; FLINT's gcds), else :class:`fractions.Fraction`.  Both give the same numbers."""
    try:
        from flint import fmpq
    except ImportError:  # pragma: no cover - exercised where python-flint is absent
        return Fraction
    return fmpq


def _fraction(x) -> Fraction:
    return x if isinstance(x, Fraction) else Fraction(int(x.p), int(x.q))


class WeightedRules:
    """The sum-rule constraints of a normalised mask c in the relative metric ``sum_i (delta_i / c_i)^2``,
    added one order at a time (:meth:`add`), with their squared relative distance.

    The constraint rows G (the sum ``1 . c' = arity`` first, then :class:`ConstraintRows`) are kept with
    the Cholesky-type factorisation ``L D L^T`` of ``M = G W G^T``, ``W = diag(C_i^2)`` (c = C / den), and
    ``L z = rho``, ``rho = den b - G C`` the residuals: the weighted distance is
    ``d^2 = rho^T M^-1 rho = sum_j z_j^2 / D_j``, one new term per row, exact."""

    def __init__(self, c: list, offset: int, arity: int, Q=None):
        self.Q = Q or _field()
        self.C, self.den = _common(c)
        self.w = [x * x for x in self.C]
        self.n = sum(1 for x in self.C if x)
        self.cr = ConstraintRows(len(c), offset, arity)
        self.G: list = [[1] * len(c)]
        self.gw: list = [self.w]  # the rows times W (integers)
        self.L: list = [[]]  # strictly lower part of L, row by row
        self.D: list = [self.Q(sum(self.w))]
        self.z: list = [self.Q(0)]  # 1 . C = arity den exactly: the first residual is 0
        self.d2 = self.Q(0)

    def trial(self, g: list):
        """(l, pivot, z) of a new row g, or None when g is dependent on the rows already kept."""
        Q, gw = self.Q, [a * b for a, b in zip(g, self.w)]
        l: list = []
        for a, ga in enumerate(self.G):
            s = Q(_dot(ga, gw))
            for b, lab in enumerate(self.L[a]):
                s -= lab * l[b] * self.D[b]
            l.append(s / self.D[a])
        pivot = Q(_dot(g, gw))
        for lb, Db in zip(l, self.D):
            pivot -= lb * lb * Db
        zn = Q(-_dot(g, self.C))
        for lb, zb in zip(l, self.z):
            zn -= lb * zb
        return l, pivot, zn, gw

    def add(self, j: int) -> bool:
        """Add the rows of the j-th sum rule; False (and nothing added) when the mask cannot meet it by
        changing its non-zero coefficients (a zero pivot with a non-zero residual)."""
        saved = (len(self.G), self.d2)
        for g, _ in self.cr.order(j):
            l, pivot, zn, gw = self.trial(g)
            if pivot == 0:
                if zn != 0:
                    del self.G[saved[0] :], self.gw[saved[0] :], self.L[saved[0] :]
                    del self.D[saved[0] :], self.z[saved[0] :]
                    self.d2 = saved[1]
                    return False
                continue  # implied by the rows kept: met exactly once they are
            self.G.append(g)
            self.gw.append(gw)
            self.L.append(l)
            self.D.append(pivot)
            self.z.append(zn)
            self.d2 += zn * zn / pivot
        return True

    def relative_distance2(self) -> Fraction:
        """The mean over the non-zero coefficients of (delta_i / c_i)^2 to the nearest mask meeting the
        rules added."""
        return _fraction(self.d2) / self.n

    def projection(self) -> list:
        """The nearest mask (relative metric) meeting the rules added: ``C' = C + W G^T M^-1 rho``."""
        Q, m = self.Q, len(self.G)
        y = [Q(0)] * m
        for a in reversed(range(m)):
            s = self.z[a] / self.D[a]
            for b in range(a + 1, m):
                s -= self.L[b][a] * y[b]
            y[a] = s
        ys = [_fraction(v) for v in y]
        Lden = 1
        for v in ys:
            Lden = lcm(Lden, v.denominator)
        Y = [v.numerator * (Lden // v.denominator) for v in ys]
        out = []
        for i, (Ci, wi) in enumerate(zip(self.C, self.w)):
            t = sum(Ya * self.G[a][i] for a, Ya in enumerate(Y) if Ya) * wi if wi else 0
            out.append(Fraction(Ci * Lden + t, self.den * Lden))
        return out


def count_sum_rules(c: list, offset: int, arity: int, tol: float, Q=None) -> tuple[int, WeightedRules]:
    """``(k, rules)``: the most sum rules k that the normalised mask c meets to the relative tolerance
    ``tol`` (a mask meeting them exactly differs from c by at most ``tol`` times each coefficient, root
    mean square over the non-zero coefficients), and the :class:`WeightedRules` of those k rules.

    Why relative: a float is its value to half an ulp, relative to itself, and so is every coefficient
    computed in floating point: the long masks' tails (1e-88 .. 1e-3 for DD n = 8, k = 16) are accurate
    to 1e-16 of themselves.  In the 2-norm relative to the whole mask those tails weigh nothing, and that
    exact mask is within 1e-10 of 68 sum rules (it has 32): the count was a matter of the tolerance, and
    the nearest mask moved the tails by 1e-18, which dividing by ((1+z)/2)^32 amplified into a different
    r(z).  Relative to each coefficient the same mask is within 2e-17 of its 32 rules and 0.88 from the
    33rd: the gap is 16 orders of magnitude whatever the mask's length, so the count does not depend on
    ``tol`` anywhere between rounding and 1e-2, and the nearest mask keeps every coefficient (zeros stay
    zero) to its rounding, so its r(z) is the exact r(z) to rounding."""
    wr = WeightedRules(c, offset, arity, Q)
    t = Fraction(tol) ** 2 * wr.n
    bound = wr.Q(t.numerator) / t.denominator
    k = 0
    while len(wr.cr.rows) + arity - 1 <= len(c) - 1:
        before = (len(wr.G), wr.d2)
        if not wr.add(k):
            break
        if wr.d2 > bound:
            n = before[0]
            del wr.G[n:], wr.gw[n:], wr.L[n:], wr.D[n:], wr.z[n:]
            wr.d2 = before[1]
            break
        k += 1
    return k, wr


def exact_factor(c: list, arity: int = 2) -> tuple[int, list]:
    """(k, q) with c(z) = ((1 + z + ... + z^(arity-1)) / arity)^k q(z), k maximal, in exact arithmetic
    (lowest power first): synthetic division of the integer numerators over one common denominator."""
    N, D = _common([Fraction(x) for x in c])
    k, a = 0, arity
    while len(N) > a - 1:
        lq = len(N) - (a - 1)
        q: list = []
        for i in range(lq):
            v = N[i]
            for l in range(1, min(a, i + 1)):
                v -= q[i - l]
            q.append(v)
        if any(N[i] != sum(q[i - l] for l in range(a) if 0 <= i - l < lq) for i in range(lq, len(N))):
            break
        N, k = q, k + 1
    scale = a**k
    return k, [Fraction(x * scale, D) for x in N]


@dataclass(frozen=True)
class ExactMask:
    """A mask in exact rational arithmetic: ``coeffs[i]`` is a_(offset + i), each of the ``arity``
    phases sums to 1.  ``given`` is the mask as given (normalised, exact); ``coeffs`` is the mask the
    analysis uses: ``given`` itself, or the nearest mask meeting ``rules`` sum rules exactly, when
    ``given`` meets them only to ``tol``; ``distance`` > 0 is then the root mean square of the relative
    changes (c'_i - c_i) / c_i (:func:`count_sum_rules`)."""

    coeffs: tuple
    offset: int
    arity: int
    given: tuple
    rules: int
    distance: float
    tol: float

    @property
    def projected(self) -> bool:
        return self.coeffs != self.given

    @property
    def note(self) -> str:
        """What the analysis used, in words ('' when the mask is analysed as given)."""
        if not self.projected:
            return ""
        return (
            f"analysed as the nearest mask with {self.rules} sum rule{'s' if self.rules != 1 else ''}"
            f", distance {self.distance:.2g} (the coefficients' relative change, root mean square; the "
            f"mask meets them to the relative tolerance {self.tol:g}, not exactly)"
        )

    def factored(self) -> tuple[int, list]:
        """(k, q): a = ((1 + ... + z^(arity-1)) / arity)^k q, k maximal, q exact."""
        return exact_factor(list(self.coeffs), self.arity)

    def floats(self) -> list[float]:
        return [float(x) for x in self.coeffs]


def phase_sums(c: list, offset: int, arity: int) -> list:
    s = [Fraction(0)] * arity
    for i, x in enumerate(c):
        s[(offset + i) % arity] += x
    return s


def _sums_text(sums: list) -> str:
    if len(sums) == 2:
        return f"its even coefficients sum to {exact_text(sums[0])} and its odd ones to {exact_text(sums[1])}"
    return "its phases (powers p mod {}) sum to {}".format(len(sums), ", ".join(exact_text(s) for s in sums))


def analysed_mask(c: list, offset: int, arity: int = 2, tol: float = SUM_RULE_TOL) -> ExactMask:
    """The :class:`ExactMask` of the exact coefficients ``c`` (trimmed of zeros at both ends) at powers
    ``offset``.. (see the module docstring).  ValueError when the phases do not sum to one value (to
    ``tol``): then the scheme does not reproduce constants."""
    if int(arity) != arity or arity < 2:
        raise ValueError(f"the arity of a mask is an integer >= 2, got {arity!r}")
    arity = int(arity)
    tol = float(tol)
    if not 0 <= tol < 1:
        raise ValueError(f"the sum-rule tolerance must be in [0, 1), got {tol!r}")
    nz = [i for i, x in enumerate(c) if x]
    sums = phase_sums(c, offset, arity)
    if not nz or sum(c) == 0:
        raise ValueError(
            f"the mask has no factor {_factor_text(arity)}: {_sums_text(sums)}; a convergent "
            "scheme needs equal non-zero sums (it must reproduce constants)"
        )
    offset += nz[0]
    c = c[nz[0] : nz[-1] + 1]
    total = sum(c)
    c = [x * arity / total for x in c]
    if len(c) > 1:
        k, wr = count_sum_rules(c, offset, arity, tol)
        d2 = wr.relative_distance2()
    else:
        k, d2 = 0, Fraction(0)
    if k == 0:
        raise ValueError(
            f"the mask has no factor {_factor_text(arity)}: {_sums_text(sums)}; a convergent "
            "scheme needs equal sums (it must reproduce constants)"
        )
    used = c if d2 == 0 else wr.projection()
    dist = float(d2**0.5) if d2 else 0.0
    return ExactMask(tuple(used), int(offset), arity, tuple(c), k, dist, tol)


def _factor_text(arity: int) -> str:
    return "(1+z)" if arity == 2 else "(1+z+...+z^%d)" % (arity - 1)
