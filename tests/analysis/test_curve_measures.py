"""analysis.curves.curve_measures: κ, κ', arc length and edge lengths computed once each are the four
functions' own results, bit for bit (the studio's pipeline measures a 131k-point curve per drag frame
with it)."""

import numpy as np
import pytest

from subdivstudio import schemes
from subdivstudio.analysis import curves


@pytest.mark.parametrize("closed", [True, False])
@pytest.mark.parametrize("dim", [2, 3])
def test_the_same_numbers_as_the_four_functions(closed, dim):
    rng = np.random.default_rng(3)
    P = rng.normal(size=(9, dim)) * [1.0, 3.0, 0.5][:dim]
    Q = schemes.make("C", k=2).subdivide(P, levels=5, closed=closed)
    k, kp, s, L = curves.curve_measures(Q, closed=closed)
    assert np.array_equal(k, curves.curvature(Q, closed=closed))
    assert np.array_equal(kp, curves.curvature_derivative(Q, closed=closed))
    assert np.array_equal(s, curves.arc_length(Q, closed=closed))
    assert np.array_equal(L, curves.edge_lengths(Q, closed=closed))
    # and the numbers themselves: s is the running sum of |ΔQ|, κ' the central difference in s
    assert s[-1] == pytest.approx(np.sqrt((np.diff(Q, axis=0) ** 2).sum(axis=1)).sum(), rel=1e-12)
    if closed:
        i = 17
        assert kp[i] == pytest.approx((k[i + 1] - k[i - 1]) / (L[i] + L[i - 1]), rel=1e-12)


def test_no_kappa_prime_where_curvature_derivative_refuses():
    Q = np.array([[0.0, 0.0], [1.0, 0.0], [1.0, 0.0], [2.0, 1.0]])  # coincident consecutive points, open
    with pytest.raises(ValueError):
        curves.curvature_derivative(Q, closed=False)
    k, kp, s, L = curves.curve_measures(Q, closed=False)
    assert kp is None and np.array_equal(k, curves.curvature(Q, closed=False))
    assert np.array_equal(s, [0, 1, 1, 1 + 2**0.5])
    tiny = np.array([[0.0, 0.0], [1.0, 0.0], [1.3, 1.1], [0.0, 0.6]]) * 1e-170  # κ' beyond float64
    with pytest.raises(ValueError, match="beyond the float64 range"):
        curves.curvature_derivative(tiny, closed=True)
    assert curves.curve_measures(tiny, closed=True)[1] is None
