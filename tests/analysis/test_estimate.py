"""The numerical regularity estimate (analysis.estimate) against the exact exponents of linear schemes,
and what it says about kappa (parametrically the L-scheme, geometrically close to the C-scheme)."""

import pytest

from subdivstudio import schemes
from subdivstudio.analysis import estimate, regularity


@pytest.mark.parametrize(
    "name,p",
    [
        ("L", {"k": 1}),
        ("L", {"k": 3}),
        ("C", {"k": 0}),
        ("C", {"k": 1}),
        ("C", {"k": 2}),
        ("C", {"k": 3}),
        ("DD", {"n": 3, "k": 0}),
    ],
)
def test_parametric_estimate_matches_exact_exponents(name, p):
    s = schemes.make(name, **p)
    e = estimate.estimate(s)
    exact = regularity.holder(s).upper
    assert abs(e.parametric - exact) < 0.01  # the stated error
    assert e.parametric_spread < 0.01


@pytest.mark.parametrize("k", [1, 2, 3])
def test_kappa_is_L_parametrically_not_C(k):
    e = estimate.estimate(schemes.make("kappa", k=k))
    L = regularity.holder(schemes.make("L", k=k)).upper  # k + 1
    C = regularity.holder(schemes.make("C", k=k)).upper
    assert abs(e.parametric - L) < 0.01 and abs(C - e.parametric) > 0.1


def test_kappa_curvature_rate_near_C():
    """kappa's curvature settles at about the C-scheme's rate (k = 2: 1.24 vs 1.22), far faster than
    its parametric class alone would allow for k = 2 (third differences of the L-like parametrization)."""
    ek = estimate.estimate(schemes.make("kappa", k=2))
    ec = estimate.estimate(schemes.make("C", k=2))
    assert abs(ek.curvature_rate - ec.curvature_rate) < 0.1


def test_bad_levels():
    with pytest.raises(ValueError, match="finest level"):
        estimate.estimate(schemes.make("C", k=1), levels=30)


def test_no_silent_ceiling():
    """L k = 8 is the degree-9 B-spline (exponent 9): the differences that rounding leaves meaningful
    saturate at their own order, so the estimate is a lower bound, said as one."""
    e = estimate.estimate(schemes.make("L", k=8))
    assert e.at_least and e.parametric <= 9 and e.text.startswith(">= ")
    e = estimate.estimate(schemes.make("C", k=2))
    assert not e.at_least and abs(e.parametric - 3.2391) < 0.01 and "not an error bar" in e.text


def test_range_over_the_documented_polygons():
    r = estimate.estimate_range(schemes.make("C", k=1), seeds=(0, 1, 2))
    assert r["parametric_min"] <= r["parametric_max"] and len(r["parametric"]) == 3
    assert abs(r["parametric_min"] - 2.6251) < 0.02 and abs(r["parametric_max"] - 2.6251) < 0.02
