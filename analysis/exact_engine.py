"""The exact-arithmetic engine behind the certificates: python-flint (``fmpq_mat``, ``arb``; the optional
``exact`` extra) when it is installed, ``fractions.Fraction`` otherwise.  Both engines compute the same
exact rationals; every float they hand to floating-point code (the LPs) is the correctly rounded value
of such a rational, so both give identical certificates (tests/analysis/test_exact_engine.py).

Vectors are Python lists of the engine's scalars; matrices are the engine's matrix type.
:func:`log2_enclosure` bounds log2 of a positive rational by two rationals without libm: arb balls
with python-flint, the series ln m = 2 atanh((m - 1)/(m + 1)) with its geometric tail bound otherwise.
"""

from __future__ import annotations

import math
from fractions import Fraction

try:  # the optional `exact` extra
    import flint
except ImportError:  # pragma: no cover - exercised where python-flint is absent
    flint = None  # type: ignore[assignment]


def available() -> list[str]:
    """The engines this installation has, fastest first."""
    return (["flint"] if flint is not None else []) + ["fractions"]


def _dyadic_int(p: int, q: int, bits: int) -> int:
    """floor(p / q * 2^bits + 1/2) for integers p, q > 0."""
    return (2 * p * (1 << bits) + q) // (2 * q)


class FractionEngine:
    """Pure Python: Fractions in lists of lists."""

    name = "fractions"

    @staticmethod
    def scalar(x):
        return x if isinstance(x, Fraction) else Fraction(x)

    def matrix(self, rows):
        return [[self.scalar(x) for x in row] for row in rows]

    def identity(self, n: int):
        return [[Fraction(int(i == j)) for j in range(n)] for i in range(n)]

    @staticmethod
    def columns(vectors):
        """The matrix whose columns are the given vectors."""
        return [list(r) for r in zip(*vectors)]

    @staticmethod
    def matmul(A, B):
        Bt = list(zip(*B))
        return [[sum(x * y for x, y in zip(row, col)) for col in Bt] for row in A]

    @staticmethod
    def matvec(A, x):
        return [sum(a * b for a, b in zip(row, x)) for row in A]

    @staticmethod
    def shifted(A, mu):
        """A - mu I."""
        return [[x - (mu if i == j else 0) for j, x in enumerate(row)] for i, row in enumerate(A)]

    @staticmethod
    def solve(A, b):
        """The solution of the square system A x = b (Gauss-Jordan), None if A is singular."""
        n = len(A)
        M = [list(A[i]) + [b[i]] for i in range(n)]
        for c in range(n):
            p = next((i for i in range(c, n) if M[i][c] != 0), None)
            if p is None:
                return None
            M[c], M[p] = M[p], M[c]
            for i in range(n):
                if i != c and M[i][c] != 0:
                    f = M[i][c] / M[c][c]
                    M[i] = [x - f * y for x, y in zip(M[i], M[c])]
        return [M[i][n] / M[i][i] for i in range(n)]

    @staticmethod
    def entries(A):
        return [list(row) for row in A]

    @staticmethod
    def charpoly(A) -> list:
        from .exact import charpoly

        return charpoly(A)

    @staticmethod
    def fraction(x) -> Fraction:
        return x

    @staticmethod
    def dyadic(x, bits: int):
        n = _dyadic_int(abs(x.numerator), x.denominator, bits)
        return Fraction(n if x >= 0 else -n, 1 << bits)


class FlintEngine(FractionEngine):
    """python-flint: ``fmpq`` scalars and ``fmpq_mat`` matrices (FLINT's exact linear algebra)."""

    name = "flint"

    @staticmethod
    def scalar(x):
        if isinstance(x, flint.fmpq):
            return x
        if isinstance(x, float):
            return flint.fmpq(*x.as_integer_ratio())
        f = Fraction(x)
        return flint.fmpq(f.numerator, f.denominator)

    def matrix(self, rows):
        rows = [list(r) for r in rows]
        return flint.fmpq_mat(len(rows), len(rows[0]), [self.scalar(x) for r in rows for x in r])

    def identity(self, n: int):
        return flint.fmpq_mat(n, n, [int(i == j) for i in range(n) for j in range(n)])

    def columns(self, vectors):
        N, M = len(vectors[0]), len(vectors)
        return flint.fmpq_mat(N, M, [vectors[j][i] for i in range(N) for j in range(M)])

    @staticmethod
    def matmul(A, B):
        return A * B

    def matvec(self, A, x):
        return (A * flint.fmpq_mat(len(x), 1, [self.scalar(t) for t in x])).entries()

    def shifted(self, A, mu):
        return A - self.identity(A.nrows()) * self.scalar(mu)

    def solve(self, A, b):
        try:
            return A.solve(flint.fmpq_mat(len(b), 1, [self.scalar(t) for t in b])).entries()
        except ZeroDivisionError:
            return None

    @staticmethod
    def entries(A):
        return A.tolist()

    @staticmethod
    def charpoly(A) -> list:
        return [Fraction(int(c.p), int(c.q)) for c in A.charpoly().coeffs()]

    @staticmethod
    def fraction(x) -> Fraction:
        return Fraction(int(x.p), int(x.q))

    @staticmethod
    def dyadic(x, bits: int):
        p, q = int(x.p), int(x.q)
        n = _dyadic_int(abs(p), q, bits)
        return flint.fmpq(n if p >= 0 else -n, 1 << bits)


def engine(name: str | None = None):
    """The engine called ``name`` ('flint' or 'fractions'), or the fastest installed one."""
    name = name or available()[0]
    if name == "flint":
        if flint is None:
            raise ValueError("the 'flint' engine needs python-flint: pip install 'subdivision-studio[exact]'")
        return FlintEngine()
    if name == "fractions":
        return FractionEngine()
    raise ValueError(f"unknown exact engine {name!r}; valid: flint, fractions")


def to_float(x) -> float:
    """The correctly rounded float of an exact rational (Fraction, fmpq or int)."""
    if flint is not None and isinstance(x, flint.fmpq):
        return int(x.p) / int(x.q)
    return float(x)


# log2 with proof -----------------------------------------------------------------------------------------


def _ln_bounds_series(m: Fraction, terms: int) -> tuple[Fraction, Fraction]:
    """ln m for 1 <= m <= 2: partial sums of 2 sum y^(2j+1)/(2j+1), y = (m-1)/(m+1) <= 1/3, and the
    tail bound 2 y^(2J+1) / ((2J+1)(1 - y^2))."""
    y = (m - 1) / (m + 1)
    y2, p, s = y * y, y, Fraction(0)
    for j in range(terms):
        s += p / (2 * j + 1)
        p *= y2
    return 2 * s, 2 * s + 2 * p / ((2 * terms + 1) * (1 - y2))


def log2_enclosure(x, bits: int = 120, use_arb: bool | None = None) -> tuple[Fraction, Fraction]:
    """Rationals lo <= log2(x) <= hi, hi - lo about 2^-bits, for a positive rational x (Fraction, fmpq
    or int): exact for powers of two; arb balls with python-flint (``use_arb``, default: when it is
    installed), else the atanh series."""
    x = Fraction(int(x.p), int(x.q)) if flint is not None and isinstance(x, flint.fmpq) else Fraction(x)
    if x <= 0:
        raise ValueError("log2 needs a positive number")
    e = x.numerator.bit_length() - x.denominator.bit_length()
    m = x / Fraction(2) ** e
    if m < 1:
        m, e = m * 2, e - 1
    if m == 1:
        return Fraction(e), Fraction(e)
    if use_arb is None:
        use_arb = flint is not None
    if use_arb:
        with flint.ctx.workprec(bits + 20):
            ball = flint.arb(flint.fmpq(m.numerator, m.denominator)).log() / flint.arb(2).log()
            lo, hi = (_arb_exact(b) for b in (ball.lower(), ball.upper()))
        return e + lo, e + hi
    terms = bits // 3 + 2  # each term gains log2(9) > 3 bits
    ln_lo, ln_hi = _ln_bounds_series(m, terms)
    l2_lo, l2_hi = _ln_bounds_series(Fraction(2), terms)
    return e + ln_lo / l2_hi, e + ln_hi / l2_lo


def _arb_exact(a) -> Fraction:
    """The exact value of an arb with zero radius (an endpoint from arb.lower() / arb.upper())."""
    man, exp = a.mid().man_exp()
    man, exp = int(man), int(exp)
    return Fraction(man) * Fraction(2) ** exp


def float_below(q: Fraction) -> float:
    """The largest float <= q."""
    f = float(q)
    return math.nextafter(f, -math.inf) if Fraction(f) > q else f


def float_above(q: Fraction) -> float:
    """The smallest float >= q."""
    f = float(q)
    return math.nextafter(f, math.inf) if Fraction(f) < q else f
