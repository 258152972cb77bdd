"""A long float mask meets exactly the sum rules of its exact mask (schemes.sum_rules: distances relative
to each coefficient), whatever the tolerance, and its analysis is the built-in scheme's: the count against
exact synthetic division, the distance and the nearest mask against a direct normal-equations solve on a
monomial basis (python-flint), the exponents against the built-in schemes' exact factoring."""

from fractions import Fraction
from math import log2

import numpy as np
import pytest

from subdivstudio import schemes
from subdivstudio.analysis import regularity
from subdivstudio.schemes.mask import MaskScheme, exact_mask
from subdivstudio.schemes.sum_rules import exact_factor

LONG = [
    ("DD", {"n": 8, "k": 16}),  # 271 coefficients down to 1e-88: within 1e-10 (2-norm) of 68 rules, has 32
    ("DD", {"n": 3, "k": 16}),
    ("DD", {"n": 5, "k": 4}),
    ("DD", {"n": 8, "k": 1}),
    ("L", {"k": 60}),  # binomials beyond 2^53: the floats are rounded
    ("C", {"k": 10}),
]


@pytest.mark.parametrize("name,p", LONG)
def test_the_float_count_is_the_exact_count_for_any_tolerance(name, p):
    m = schemes.make(name, **p).mask()
    k, _ = exact_factor(list(m.exact))  # synthetic division of the exact mask
    counts = {tol: exact_mask(m.coeffs, m.offset, tol=tol).rules for tol in (1e-14, 1e-10, 1e-3)}
    assert set(counts.values()) == {k}, counts
    e = exact_mask(m.coeffs, m.offset)
    assert exact_factor(list(e.coeffs))[0] == k  # the nearest mask meets them exactly
    change = [abs((a - b) / b) for a, b in zip(e.coeffs, e.given) if b]
    assert max(change) < 2**-52 and all(a == 0 for a, b in zip(e.coeffs, e.given) if b == 0)
    assert e.distance < 1e-16


def _direct(c, k):
    """(relative distance, nearest mask) from the normal equations on monomial rows (-1)^i x_i^j, j < k,
    and the row of ones, with W = diag(c_i^2): delta = W G^T (G W G^T)^-1 (b - G c)."""
    flint = pytest.importorskip("flint")  # the independent solver
    n = len(c)
    q = [flint.fmpq(x.numerator, x.denominator) for x in c]
    rows = [[(-1) ** i * (i - n // 2) ** j for i in range(n)] for j in range(k)] + [[1] * n]
    G = flint.fmpq_mat(k + 1, n, [v for r in rows for v in r])
    GW = flint.fmpq_mat(k + 1, n, [r[i] * q[i] * q[i] for r in rows for i in range(n)])
    res = flint.fmpq_mat(k + 1, 1, [0] * k + [2]) - G * flint.fmpq_mat(n, 1, q)
    y = (GW * G.transpose()).solve(res)
    d2 = (res.transpose() * y)[0, 0]
    delta = GW.transpose() * y
    nz = sum(1 for x in c if x)
    return (float(d2) / nz) ** 0.5, [x + Fraction(int(d.p), int(d.q)) for x, d in zip(c, delta.entries())]


@pytest.mark.parametrize(
    "coeffs,offset",
    [
        (schemes.make("DD", n=5, k=4).mask().coeffs, schemes.make("DD", n=5, k=4).mask().offset),
        (np.array([1, 3, 4, 3, 1]) / 6, -2),
        ([(1 + 3**0.5) / 4, (3 + 3**0.5) / 4, (3 - 3**0.5) / 4, (1 - 3**0.5) / 4], 0),  # Daubechies D4
    ],
)
def test_the_nearest_mask_is_the_weighted_least_squares_solution(coeffs, offset):
    e = exact_mask(coeffs, offset)
    assert e.projected
    dist, nearest = _direct(list(e.given), e.rules)
    assert e.distance == pytest.approx(dist, rel=1e-9) and list(e.coeffs) == nearest


def test_the_fraction_and_flint_paths_give_the_same_nearest_mask():
    from subdivstudio.schemes.sum_rules import count_sum_rules

    flint = pytest.importorskip("flint")
    m = schemes.make("DD", n=5, k=4).mask()
    c = [Fraction(float(x)) for x in m.coeffs]
    c = [x * 2 / sum(c) for x in c]
    out = []
    for Q in (Fraction, flint.fmpq):
        k, wr = count_sum_rules(c, m.offset, 2, 1e-10, Q=Q)
        out.append((k, wr.relative_distance2(), wr.projection()))
    assert out[0] == out[1] and out[0][0] == 14


FAST = dict(max_len=2, certify=False, rioul_L=6)


@pytest.mark.parametrize(
    "name,p", [("DD", {"n": 8, "k": 16}), ("L", {"k": 60}), ("C", {"k": 10}), ("DD", {"n": 5, "k": 8})]
)
def test_the_float_round_trip_of_long_masks_gives_the_builtin_interval(name, p):
    s = schemes.make(name, **p)
    m = s.mask()
    h = regularity.holder(s, **FAST)
    f = MaskScheme(exact_mask(m.coeffs, m.offset))  # from_mask(m.coeffs, m.offset) without its check
    hf = regularity.holder(f, **FAST)
    assert hf.m == h.m and hf.lower == pytest.approx(h.lower, abs=1e-6) and hf.upper == pytest.approx(h.upper, abs=1e-6)
    assert hf.lower <= hf.upper


def _rho0(m, q):
    """rho(T_0) of the difference matrix of r, numpy."""
    r = np.array([float(x) for x in q])
    N = len(r) - 1
    T0 = np.array([[r[2 * i - j] if 0 <= 2 * i - j < len(r) else 0.0 for j in range(N)] for i in range(N)])
    return m - log2(np.abs(np.linalg.eigvals(T0)).max())


def test_the_exponent_moves_continuously_with_a_perturbation_of_the_mask():
    """Relative perturbations eps * xi_i * a_i (xi = +-1) of the float mask of DD n = 4, k = 4 break its
    sum rules by eps; below the tolerance the analysis projects them back, and the bound m - log2 rho(T_0)
    moves in proportion to eps (not by jumps), as the same perturbation made exactly and kept to its
    rules by an exact multiple of ((1+z)/2)^12 shows."""
    m = schemes.make("DD", n=4, k=4).mask()
    base = _rho0(*exact_factor(list(m.exact)))
    xi = np.where(np.arange(len(m.coeffs)) % 3 == 0, 1.0, -1.0)
    moves = []
    for eps in (1e-13, 1e-12, 1e-11):
        e = exact_mask(m.coeffs * (1 + eps * xi), m.offset)
        assert e.rules == 12 and e.projected
        k, q = exact_factor(list(e.coeffs))
        moves.append(abs(_rho0(k, q) - base) / eps)
        # the perturbation keeping the rules exactly: a + eps ((1+z)/2)^12 p(z), p fixed
        p = [Fraction(int(x)) for x in xi[: len(m.coeffs) - 12]]
        kept = list(m.exact)
        conv = [Fraction(1)]
        for _ in range(12):
            conv = [(a + b) / 2 for a, b in zip(conv + [0], [0] + conv)]
        d = [sum(conv[j] * p[i - j] for j in range(len(conv)) if 0 <= i - j < len(p)) for i in range(len(kept))]
        ke = exact_mask([a + Fraction(eps) * b for a, b in zip(kept, d)], m.offset, tol=0)
        assert ke.rules >= 12 and abs(_rho0(*exact_factor(list(ke.coeffs))) - base) < 1e3 * eps
    assert max(moves) < 1e3  # |change| / eps bounded over two decades: continuous, no jump
