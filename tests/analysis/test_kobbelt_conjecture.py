"""Kobbelt's Table 1 from the true symbol (transition operator + exact Collatz-Wielandt proof), the cycle
bound, and the verdicts on his C^(2k-2) conjecture, each against numbers computed another way."""

import math
from fractions import Fraction

import numpy as np
import pytest

from subdivstudio import schemes
from subdivstudio.analysis import cycles, exact, kobbelt_conjecture as kc, transfer


@pytest.fixture(scope="module")
def table():
    return kc.conjecture_table(11)


def test_ten_rows_all_verified_in_exact_arithmetic(table):
    assert [r["k"] for r in table] == list(range(2, 12))
    for r in table:
        assert r["verified"] and r["certificate"] == "verified in exact arithmetic"
        assert 0 < r["width"] < 1e-9 and r["lower"] <= r["exponent"] <= r["upper"]


def test_e1_is_linear_interpolation_and_bspline_normalization():
    h = transfer.holder_ek(1)  # a = 2 c^2: the hat function, exponent exactly 1
    assert h.lower <= 1.0 <= h.upper and h.width < 1e-9


# k = 5, 6 agree too (subdiv analyze kobbelt-table1 --crosscheck 6), a slower run
@pytest.mark.parametrize("k", range(2, 5))
def test_against_the_invariant_polytope_of_the_truncated_mask(table, k):
    """Two independent routes: exact-arithmetic transfer operator vs polytope on the truncated mask."""
    poly = kc.truncated_mask_exponent(k)
    r = table[k - 2]
    assert poly["polytope_certified"]
    assert abs(poly["polytope_lower"] - r["exponent"]) < 1e-8


@pytest.mark.parametrize("k", [2, 3])
def test_against_direct_growth_of_2k_th_differences(k):
    """The closed refinement of the delta on a large polygon (Kobbelt Section 8, FFT): the growth of
    2^(2k j) ||Delta^2k P_j|| per level tends to 2^(2k - alpha) (rounding limits this to small k)."""
    s = schemes.make("variational", order=k)
    d = np.zeros((64, 1))
    d[32] = 1
    norms = []
    for j in range(6, 10):
        f = s.subdivide(d, levels=j, closed=True)[:, 0]
        norms.append(np.abs(np.diff(f, 2 * k)).max() * 2.0 ** (2 * k * j))
    rate = np.log2(norms[-1] / norms[-2])
    h = transfer.holder_ek(k, verify=False)
    assert abs((2 * k - rate) - h.estimate) < 0.02


def test_cycle_bound_is_the_triangle_and_above_every_exponent(table):
    for r in table:
        k = r["k"]
        assert r["cycle_bound"] == pytest.approx(math.log2(1 + 3**k), rel=1e-13)
        assert sorted(r["cycle_omegas_over_pi"]) == pytest.approx([2 / 3, 4 / 3])
        assert r["upper"] < r["cycle_bound"]


def test_cycle_bound_for_other_schemes_is_an_upper_bound():
    from subdivstudio.analysis import regularity

    for name, p in [("L", {"k": 2}), ("C", {"k": 1}), ("C", {"k": 3}), ("DD", {"n": 3, "k": 1})]:
        s = schemes.make(name, **p)
        assert regularity.holder(s).upper <= cycles.cycle_bound(s).bound + 1e-12
    # the cubic B-spline: |a/2| = cos^4(omega/2) = 1/16 on the triangle cycle: bound 4 (exponent 3)
    assert cycles.cycle_bound(schemes.make("L", k=2)).bound == pytest.approx(4.0, abs=1e-12)


def test_triangle_eigenvector_of_the_closed_scheme():
    """The issue's argument on the scheme's own output: on the closed 3-gon refined j times (n = 3 2^j
    points) the DFT coefficient at 4 pi/3, 2 pi/3, 4 pi/3, ... (index 2n/3, n/3, ...) shrinks by
    exactly 1/(1 + 3^k) per level."""
    t = 2 * np.pi * np.arange(3) / 3
    P = np.c_[np.cos(t), np.sin(t)]
    for k in (2, 5):
        s = schemes.make("variational", order=k)
        prev = 1.0  # the triangle's own coefficient, normalized
        for j in (1, 2, 3, 4):
            Q = s.subdivide(P, levels=j, closed=True)
            n = len(Q)
            X = np.fft.fft(Q[:, 0] + 1j * Q[:, 1]) / n
            c = abs(X[2 * n // 3 if j % 2 else n // 3])
            assert abs(c - prev / (1 + 3**k)) < 1e-15  # to rounding (the points are O(1))
            prev = c
        vals = cycles.half_symbol_modulus(s, [2 * np.pi / 3, 4 * np.pi / 3])
        assert vals == pytest.approx([1 / (1 + 3**k)] * 2, rel=1e-12)


def test_verdicts_and_sharpness(table):
    v = {r["k"]: r["verdict"] for r in table}
    assert v[2] == v[3] == kc.HOLDS
    assert v[4] == kc.PROVED_BELOW  # 5.6875 < 6 < log2(82) = 6.36, verified interval
    assert kc.verdict(4, 5.68, 5.69, 6.36) == kc.CONTRADICTED  # the same numbers, not verified
    assert all(v[k] == kc.DISPROVED for k in range(5, 12))
    assert [r["class"] for r in table] == [2, 4, 5, 7, 8, 10, 12, 13, 15, 16]
    assert [r["paper_class"] for r in table] == [2, 4, 5, 7, 8, 10, 11, 13, 14, 16]
    assert [r["k"] for r in table if not r["paper_sharp"]] == [8, 10]
    assert any("not sharp" in line and "k = 8" in line for line in kc.summary(table))


def test_certificate_fails_for_wrong_bounds():
    k = 4
    rho, c = transfer.leading_eigen(k)
    lo, hi = transfer.float_bounds(k, c)
    assert not transfer.exact_certificate(k, c, exact.fr(hi * (1 + 1e-9)), exact.fr(hi * 2))[0]
    assert not transfer.exact_certificate(k, c, exact.fr(lo / 2), exact.fr(lo * (1 - 1e-9)))[0]
    assert transfer.exact_certificate(k, c, exact.fr(lo * (1 - 1e-12)), exact.fr(hi * (1 + 1e-12)))[0]


def test_exact_positivity_and_charpoly():
    F = Fraction
    assert not exact.positive_on([F(1, 100), F(-1, 5), 1])[0]  # (x - 0.1)^2 touches zero
    assert exact.positive_on([F(1, 100) + F(1, 10**9), F(-1, 5), 1])[0]
    A = np.random.default_rng(0).integers(-3, 4, (6, 6))
    assert np.allclose([float(x) for x in exact.charpoly(A.tolist())][::-1], np.poly(A))
    assert exact.positive_definite([[2, 1], [1, 2]]) and not exact.positive_definite([[1, 2], [2, 1]])


def test_beyond_eleven_and_bad_range():
    rows = kc.conjecture_table(13, k_min=12, verify=False)
    assert [r["verdict"] for r in rows] == [kc.DISPROVED] * 2
    assert rows[0]["lower"] > 2 * 12 - 2 - 4 and rows[1]["upper"] < rows[1]["cycle_bound"]
    with pytest.raises(ValueError, match="k_max"):
        kc.conjecture_table(99)
