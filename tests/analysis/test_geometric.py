"""Geometric smoothness (analysis.geometric): the tangent angle against arc length.  For a linear scheme
with a regular limit the geometric exponent is the parametric one (held to the proved exponents of the
C-schemes and the L-schemes); the κ-schemes' is measured against them."""

import numpy as np
import pytest

from subdivstudio import schemes
from subdivstudio.analysis import geometric as g
from subdivstudio.analysis import regularity


# the first levels converge at a rate that depends on the polygon: a rate still moving by `trend` at the
# last level is not better than that; these tolerances are a few times the measured trends
@pytest.mark.parametrize(
    "name, kw, tol", [("C", {"k": 0}, 2e-3), ("C", {"k": 1}, 2e-2), ("C", {"k": 2}, 5e-3), ("L", {"k": 2}, 2e-3)]
)
def test_geometric_exponent_of_a_linear_scheme_is_its_parametric_exponent(name, kw, tol):
    s = schemes.make(name, **kw)
    h = regularity.holder(s)
    e = g.geometric_exponent(s)
    assert e.low == pytest.approx(h.lower, abs=tol) and e.high == pytest.approx(h.upper, abs=tol)


def test_kappa_k0_is_c_two_minus_like_the_four_point_scheme():
    """GLR paper §5: k = 0 'probably has the same Hölder continuity as the C-scheme' (2, i.e. C^(2-eps))."""
    e = g.geometric_exponent(schemes.make("kappa", k=0))
    assert 1.999 < e.low <= e.high < 2.001


def test_kappa_k1_has_continuous_curvature_vectors():
    """GLR paper §5: k = 1 'seems to have continuous curvature vectors': the geometric exponent is above 2
    (G^2) on every test polygon, near the C-scheme's 2.6251."""
    e = g.geometric_exponent(schemes.make("kappa", k=1))
    assert e.low > 2.6 and e.high < 2.63


def test_kappa_shape_is_the_c_scheme_s_while_its_parametrisation_is_the_l_scheme_s():
    """On collinear data S_kappa is S_L (its parametric exponent is the L-scheme's k + 1 = 3 for k = 2),
    while its geometric exponent is the C-scheme's 3.2391 (docs/kappa-geometric.md)."""
    line = np.c_[np.arange(8.0), np.zeros(8)]
    np.testing.assert_allclose(
        schemes.make("kappa", k=2).subdivide(line, levels=3, closed=False),
        schemes.make("L", k=2).subdivide(line, levels=3, closed=False),
        atol=1e-12,
    )
    e = g.geometric_exponent(schemes.make("kappa", k=2))
    c = regularity.holder(schemes.make("C", k=2))
    assert e.low == pytest.approx(c.lower, abs=3e-3) and e.high == pytest.approx(c.upper, abs=3e-3)


def test_tangent_angle_refuses_coincident_points():
    with pytest.raises(ValueError, match="coincident"):
        g.tangent_angle(np.array([[0, 0], [0, 0], [1, 0.0]]))
