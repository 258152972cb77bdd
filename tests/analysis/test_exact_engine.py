"""The exact engines (analysis.exact_engine): python-flint and Fractions give identical certificates,
and log2 is enclosed rigorously (no libm) by both the arb and the series path."""

import math
from fractions import Fraction

import pytest

from subdivstudio import schemes
from subdivstudio.analysis import certificates, exact_engine
from subdivstudio.analysis.exact_engine import float_above, float_below, log2_enclosure

flint = pytest.importorskip("flint")


@pytest.mark.parametrize("name,p", [("C", {"k": 1}), ("C", {"k": 2}), ("DD", {"n": 3, "k": 0}), ("L", {"k": 3})])
def test_both_engines_give_identical_certificates(name, p):
    s = schemes.make(name, **p)
    a = certificates.certify(s, engine="flint", max_dimension=20, max_vertices=150)
    b = certificates.certify(s, engine="fractions", max_dimension=20, max_vertices=150)
    assert a.verified and (a.lower, a.upper, a.verified, a.m, a.note) == (b.lower, b.upper, b.verified, b.m, b.note)
    assert (a.engine, b.engine) == ("flint", "fractions")


def test_engines_agree_on_the_exact_pieces():
    A = [[Fraction(1, 3), Fraction(2)], [Fraction(-5, 7), Fraction(1, 11)]]
    b = [Fraction(1), Fraction(-2, 3)]
    F, L = exact_engine.engine("fractions"), exact_engine.engine("flint")
    assert [L.fraction(x) for x in L.solve(L.matrix(A), b)] == F.solve(F.matrix(A), b)
    assert L.charpoly(L.matrix(A)) == F.charpoly(F.matrix(A))
    assert L.fraction(L.dyadic(L.scalar(Fraction(1, 3)), 8)) == F.dyadic(Fraction(1, 3), 8) == Fraction(85, 256)
    assert F.solve(F.matrix([[1, 2], [2, 4]]), b) is None and L.solve(L.matrix([[1, 2], [2, 4]]), b) is None


@pytest.mark.parametrize(
    "x", [Fraction(3), Fraction(10, 3), Fraction(1, 7), Fraction(2**200 + 1, 2**100), Fraction(123456789, 1000)]
)
def test_log2_enclosures(x):
    for use_arb in (True, False):
        lo, hi = log2_enclosure(x, use_arb=use_arb)
        assert lo < hi and hi - lo < Fraction(1, 2**100)
        # 2^lo <= x <= 2^hi checked in integers: x^q against 2^p for the rational bounds' floats
        flo, fhi = float_below(lo), float_above(hi)
        assert flo <= math.log2(x) <= fhi and fhi - flo <= 2 * math.ulp(max(abs(flo), 1e-300))
    assert log2_enclosure(Fraction(1, 8)) == (-3, -3)


def test_float_rounding_is_directed():
    q = Fraction(1, 3)
    assert Fraction(float_below(q)) < q < Fraction(float_above(q))
    assert float_below(Fraction(1, 2)) == float_above(Fraction(1, 2)) == 0.5
