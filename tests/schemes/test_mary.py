"""Schemes of arity m (schemes.mary): the m-adic step, the ternary B-splines and the ternary 4-point
scheme, checked against independent computations."""

from fractions import Fraction as F

import numpy as np
import pytest
from scipy.interpolate import BSpline
from scipy.signal import upfirdn

from subdivstudio import schemes
from subdivstudio.schemes.mary import MaryMaskScheme, four_point_weights


def _periodic_upfirdn(c, offset, m, P):
    """(T f)_i = sum_p a_(i - m p) f_p on a closed polygon, by scipy's upfirdn on a padded copy."""
    n, L = len(P), len(c)
    pad = -(-L // m) + 1
    ext = np.concatenate([P[-pad:], P, P[:pad]])
    full = np.stack([upfirdn(np.asarray(c, float), ext[:, d], up=m) for d in range(P.shape[1])], axis=1)
    # output index t of upfirdn is i - offset + m*pad for fine index i of the original
    i = np.arange(m * n)
    return full[i - offset + m * pad]


@pytest.mark.parametrize("m", [2, 3, 4, 5])
def test_m_adic_step_equals_upfirdn(m):
    rng = np.random.default_rng(m)
    c = rng.uniform(0.1, 1, 3 * m + 1)
    offset = -m - 1
    p = offset + np.arange(c.size)
    for e in range(m):  # make each phase sum to 1
        c[(p - e) % m == 0] /= c[(p - e) % m == 0].sum()
    s = MaryMaskScheme(c.tolist(), offset, m)
    P = rng.normal(size=(7, 2))
    Q = s.step(P)
    assert Q.shape == (7 * m, 2)
    assert np.allclose(Q, _periodic_upfirdn(c, offset, m, P), atol=1e-13)


@pytest.mark.parametrize("d", [1, 2, 3, 4])
def test_ternary_bspline_limit_is_the_cardinal_bspline(d):
    s = schemes.make("ternary-bspline", degree=d)
    assert s.exact_coeffs[d + 1] == max(s.exact_coeffs) and s.offset == -(d + 1)
    n, levels = 12, 5
    delta = np.zeros((n, 1))
    delta[0] = 1
    phi = s.subdivide(delta, levels=levels)[:, 0]
    # level-L values of a B-spline converge to the function at u = i / 3^L with error O(3^-2L)
    u = np.arange(len(phi)) / 3**levels
    u = (u + n / 2) % n - n / 2
    B = BSpline.basis_element(np.arange(d + 2) - (d + 1) / 2, extrapolate=False)
    exact = np.nan_to_num(B(u))
    assert np.abs(phi - exact).max() < 3.0 ** (-levels)
    assert abs(phi.sum() / 3**levels - 1) < 1e-12  # partition of unity


def test_ternary_bspline_reproduces_lines_and_mask_is_exact():
    s = schemes.make("ternary-bspline", degree=3)
    assert s.exact_coeffs == [F(x, 27) for x in (1, 4, 10, 16, 19, 16, 10, 4, 1)]
    t = np.arange(10.0)
    P = np.c_[t, 2 * t + 1]
    Q = s.step(P, closed=True)[6:-6]  # away from the wrap-around
    assert np.allclose(Q[:, 1], 2 * Q[:, 0] + 1, atol=1e-12)
    assert np.allclose(np.diff(Q[:, 0]), 1 / 3, atol=1e-12)


def test_ternary_four_point_interpolates_and_reproduces_cubics_at_mu_1_27():
    a = four_point_weights(F(1, 27))
    assert a == (F(-5, 81), F(60, 81), F(30, 81), F(-4, 81))  # Lagrange weights at 1/3
    s = schemes.make("ternary-4point", mu="1/27")
    t = np.linspace(0, 1, 9)
    P = np.c_[t, t**3 - 2 * t**2 + t]
    Q = s.step(P)
    assert np.allclose(Q[0::3], P, atol=0)  # interpolatory
    inner = Q[3:-9]
    assert np.allclose(inner[:, 1], inner[:, 0] ** 3 - 2 * inner[:, 0] ** 2 + inner[:, 0], atol=1e-14)
    s2 = schemes.make("ternary-4point", mu="1/11")
    Q2 = s2.step(P)
    inner = Q2[3:-9]
    quad = np.c_[t, t**2]
    Q3 = s2.step(quad)[3:-9]
    assert np.allclose(Q2[0::3], P) and np.allclose(Q3[:, 1], Q3[:, 0] ** 2, atol=1e-14)  # quadratics
    assert not np.allclose(inner[:, 1], inner[:, 0] ** 3 - 2 * inner[:, 0] ** 2 + inner[:, 0], atol=1e-6)


def test_bad_input_is_a_clear_error():
    with pytest.raises(ValueError, match=r"no factor \(1\+z\+\.\.\.\+z\^2\)"):
        MaryMaskScheme([1, 1, 1, 1], 0, 3)
    with pytest.raises(ValueError, match="arity"):
        MaryMaskScheme([1, 1], 0, 1)
    with pytest.raises(ValueError, match="degree"):
        schemes.make("ternary-bspline", degree=-1)
    with pytest.raises(ValueError, match="boundary rules"):
        schemes.make("ternary-bspline", degree=2).subdivide(np.eye(3), 1, closed=False)
    s = schemes.make("ternary-4point", mu="1/11")
    assert schemes.make(s.name, **s.params) == s
    # the mask round trip keeps the arity and the exact coefficients
    t = schemes.from_mask(s.mask())
    assert t.arity == 3 and t.exact_coeffs == s.exact_coeffs
    u = schemes.from_mask("1, 2, 3, 2, 1", offset=-2, arity=3)
    assert u.arity == 3 and u.exact_coeffs == [F(1, 3), F(2, 3), 1, F(2, 3), F(1, 3)]
    assert schemes.make(u.name, **u.params).exact_coeffs == u.exact_coeffs
