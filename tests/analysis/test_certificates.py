"""Exact-arithmetic Hölder certificates (analysis.certificates) for the GLR Table 1 schemes."""

from fractions import Fraction

import numpy as np
import pytest

from subdivstudio import schemes
from subdivstudio.analysis import certificates, exact, exact_engine, regularity
from subdivstudio.analysis.polytope_exact import exact_polytope, polytope_upper_bound


@pytest.mark.parametrize(
    "name,p",
    [
        ("C", {"k": 0}),
        ("C", {"k": 1}),
        ("C", {"k": 2}),
        ("C", {"k": 3}),
        ("C", {"k": 4}),
        ("DD", {"n": 3, "k": 0}),
        ("DD", {"n": 3, "k": 1}),
        ("DD", {"n": 4, "k": 0}),
        ("DD", {"n": 5, "k": 0}),
    ],
)
def test_verified_intervals(name, p):
    s = schemes.make(name, **p)
    c = certificates.certify(s)
    assert c.verified and c.label == "verified in exact arithmetic"
    assert 0 < c.width < 1e-9
    h = regularity.holder(s)  # the float invariant polytope: inside the interval
    assert c.lower <= h.upper <= c.upper


def test_paper_digits():
    """GLR Table 1, upper column: 2, 2.625, 3.239 (k = 0, 1, 2), now proved; Daubechies-Lagarias 2.830."""
    vals = [certificates.certify(schemes.make("C", k=k)) for k in range(3)]
    assert [round(c.upper, 3) for c in vals] == [2.0, 2.625, 3.239]
    assert round(certificates.certify(schemes.make("DD", n=3, k=0)).lower, 3) == 2.830


def test_unverified_cases_say_so():
    """A polytope that cannot close within the vertex budget gives the float interval, labelled so."""
    s = schemes.make("C", k=2)
    m, r = certificates.exact_factored(s)
    for E in (exact_engine.engine(n) for n in exact_engine.available()):
        Te = [E.matrix(T) for T in certificates.exact_difference_matrices(r)]
        assert exact_polytope(E, Te, [(0,), (1,)], exact.fr(6.0), max_vertices=3) is None
    c = certificates.Certificate(1.0, 2.0, False, 4, "x")
    assert c.label.startswith("floating point") and c.width == 1.0


def test_exact_pieces_agree_with_floats():
    s = schemes.make("C", k=2)
    m, r = certificates.exact_factored(s)
    T0, T1 = certificates.exact_difference_matrices(r)
    F0, F1 = regularity.difference_matrices(regularity.factored_symbol(s)[1])
    assert np.array_equal(np.array(T0, dtype=float), F0) and np.array_equal(np.array(T1, dtype=float), F1)
    rho = max(abs(np.linalg.eigvals(F0)))
    E = exact_engine.engine("fractions")
    lo = certificates.spectral_lower_bound(E, T0, rho)
    assert lo is not None and lo <= Fraction(rho) and float(lo) == pytest.approx(rho, rel=1e-11)
    # a polytope that is too small fails the exact check
    V = [[Fraction(int(i == j)) for i in range(len(F0))] for j in range(len(F0))]
    ok, _ = polytope_upper_bound(E, [T0, T1], V, exact.fr(rho))
    assert not ok
    assert exact.log2_bounds(Fraction(8)) == (3.0, 3.0)
