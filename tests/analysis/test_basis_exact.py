"""Exact small things of analysis.basis: the reproduction degree in rational arithmetic and the effective
support measured from the basis function's own support."""

from math import sqrt

import pytest

from subdivstudio import schemes
from subdivstudio.analysis import basis


@pytest.mark.parametrize("n", [2, 3, 5, 7, 8])
def test_dd_reproduces_degree_2n_minus_1(n):
    """The 2n-point rule interpolates with degree 2n - 1 (Section 6); every stage keeps it."""
    for k in (0, 1):
        assert basis.reproduction_degree(schemes.make("DD", n=n, k=k)) == 2 * n - 1
    m = schemes.make("DD", n=n, k=0).mask()
    assert basis.reproduction_degree(schemes.from_mask(m)) == 2 * n - 1


def test_reproduction_of_b_splines_and_masks():
    assert [basis.reproduction_degree(schemes.make("L", k=k)) for k in range(4)] == [1, 1, 1, 1]
    assert basis.reproduction_degree(schemes.from_mask("-1,0,9,16,9,0,-1", -3)) == 3


@pytest.mark.parametrize("offset", [-5, -1, 0, 3, 7])
def test_effective_support_does_not_depend_on_the_offset(offset):
    """Chaikin's mask 1,3,3,1 at any offset: the quadratic B-spline, |phi| = 0.01 where
    (3/2 - u)^2 / 2 = 0.01, so sigma(0.01) = 3 - 2 sqrt(0.02), as the built-in L k = 1."""
    want = 3 - 2 * sqrt(0.02)
    assert basis.effective_support(schemes.from_mask("1,3,3,1", offset), 0.01) == pytest.approx(want, abs=1e-6)
    assert basis.effective_support(schemes.make("L", k=1), 0.01) == pytest.approx(want, abs=1e-6)
