"""Analysis of schemes of any arity (analysis.mary) and of non-stationary schemes (analysis.asymptotic)."""

import math
from fractions import Fraction as F

import numpy as np
import pytest

from subdivstudio import schemes
from subdivstudio.analysis import asymptotic, jsr, mary, polytope_hull, products, regularity

FOUR = schemes.family("-w, 0, 1/2+w, 1, 1/2+w, 0, -w", offset=-3)


@pytest.mark.parametrize("d", range(0, 7))
def test_ternary_bsplines_have_their_known_exponents(d):
    s = schemes.make("ternary-bspline", degree=d)
    h = mary.holder(s)
    assert h.factors == d + 1 and h.label == regularity.VERIFIED
    assert h.lower == h.upper == pytest.approx(d, abs=1e-12)  # C^(d-1), Hölder exponent d
    assert h.continuity == d - 1
    assert mary.support(s) == (F(-(d + 1), 2), F(d + 1, 2))
    assert mary.reproduction_degree(s) == (1 if d >= 1 else 0)
    if d >= 1:
        from scipy.interpolate import BSpline

        u, phi = mary.basis_function(s, levels=5)
        B = BSpline.basis_element(np.arange(d + 2) - (d + 1) / 2, extrapolate=False)
        assert np.abs(phi - np.nan_to_num(B(u))).max() < 3.0**-5


def test_binary_masks_agree_with_the_binary_analysis():
    for s in (
        schemes.make("DD", n=3, k=0),
        schemes.make("C", k=1),
        schemes.make("L", k=3),
        FOUR(w=F(1, 16)),
        FOUR(w=F(3, 32)),
    ):
        a, b = mary.holder(s), regularity.holder(s)
        assert a.factors == b.m
        assert a.lower == pytest.approx(b.lower, abs=1e-9) and a.upper == pytest.approx(b.upper, abs=1e-9)


def test_ternary_four_point_is_c2_exactly_between_1_15_and_1_9():
    """Hassan, Ivrissimtzis, Dodgson, Sabin (2002): C^2 for 1/15 < mu < 1/9."""
    ex = {}
    for mu in ("1/20", "1/15", "1/14", "1/11", "1/10", "1/9", "1/8"):
        h = mary.holder(schemes.make("ternary-4point", mu=mu))
        assert h.certified and h.lower == h.upper
        ex[mu] = h.lower
    assert ex["1/15"] == pytest.approx(2, abs=1e-12) and ex["1/9"] == pytest.approx(2, abs=1e-12)
    assert ex["1/20"] < 2 and ex["1/8"] < 2
    assert all(ex[m] > 2 for m in ("1/14", "1/11", "1/10"))
    # mu = 1/27: the ternary Lagrange rule, 4 factors and r = -4, 11, -4: exponent 4 - log3 11
    h = mary.holder(schemes.make("ternary-4point", mu="1/27"))
    assert h.factors == 4 and h.lower == pytest.approx(4 - math.log(11, 3), abs=1e-12)
    assert mary.reproduction_degree(schemes.make("ternary-4point", mu="1/27")) == 3
    assert mary.reproduction_degree(schemes.make("ternary-4point", mu="1/11")) == 2


def test_reproduction_degree_matches_refinement_of_samples():
    """The exact degree (Conti-Hormann conditions) against refining samples of t^d numerically."""
    for s in (
        schemes.make("ternary-4point", mu="1/11"),
        schemes.make("ternary-bspline", degree=2),
        schemes.make("ternary-4point", mu="1/27"),
    ):
        deg = mary.reproduction_degree(s)
        tau = float(mary.parametrization(s))
        t = np.arange(-12.0, 13.0)
        for d in range(0, 5):
            P = np.c_[t, t**d]
            Q = s.step(P, closed=True)
            i = np.arange(len(Q))
            x = (i - tau) / 3 - 12  # fine point i sits at (i - tau)/m in coarse units
            keep = (x > -8) & (x < 8)
            ok = np.allclose(Q[keep, 1], x[keep] ** d, atol=1e-9)
            assert ok == (d <= deg), (s, d)


def test_fast_products_and_hull_polytope_agree_with_the_lp_version():
    for w in ("1/10", "3/16", "-1/20", "0.123"):
        c, o, m = mary.exact_mask(FOUR.exact_member(w=w))
        n, r = mary.factor(c, m)
        T = mary.difference_matrices(r, m)
        a, b = jsr.product_bounds(T, 8), products.product_bounds(T, 8)
        assert (a.rho_low, a.word, a.rho_high, a.ties) == (b.rho_low, b.word, b.rho_high, b.ties)
        fast = polytope_hull.certify(T, b.ties)
        slow = jsr.invariant_polytope(T, b.ties)
        assert fast[0] and slow.certified and fast[1] == pytest.approx(slow.rho, rel=1e-12)


def test_four_point_c1_threshold_of_hechler_moessner_reif():
    """The four-point scheme is C^1 up to w* = 0.19273 (Hechler, Mößner, Reif 2009), beyond the classical
    sufficient bound (sqrt 5 - 1)/8 = 0.1545 of Dyn, Gregory and Levin."""
    below, above = mary.holder(FOUR.exact_member(w="0.1925")), mary.holder(FOUR.exact_member(w="0.1930"))
    assert below.certified and above.certified
    assert below.lower > 1 > above.upper


def test_mary_errors():
    with pytest.raises(ValueError, match="sum rules"):
        mary.holder(([1, 2, 3], 0, 3))
    from subdivstudio.analysis import basis

    t = schemes.make("ternary-bspline", degree=2)
    for binary_only in (regularity.holder, basis.basis_function, basis.reproduction_degree):
        with pytest.raises(ValueError, match="arity 3.*analysis.mary"):
            binary_only(t)


@pytest.mark.parametrize("name,smooth,limit", [("exp-bspline", 2, 3.0), ("exp-4point", 1, 2.0)])
def test_asymptotic_equivalence_of_the_exponential_schemes(name, smooth, limit):
    s = schemes.make(name, n=5)
    eq = asymptotic.asymptotic_equivalence(s, levels=30)
    assert eq.ratio == pytest.approx(0.25, abs=0.01) and eq.summable
    assert eq.factors == 2
    assert eq.limit.lower == pytest.approx(limit, abs=1e-9)
    assert eq.smoothness == smooth
    with pytest.raises(ValueError, match="not a non-stationary"):
        asymptotic.asymptotic_equivalence(schemes.make("L", k=1))
