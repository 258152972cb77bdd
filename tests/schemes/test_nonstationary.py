"""Non-stationary schemes (schemes.nonstationary): the exponential B-spline and the conic-reproducing
four-point scheme on circles, ellipses, hyperbolas and polynomials."""

import math

import numpy as np
import pytest

from subdivstudio import schemes


def _circle(n, r=2.5, c=(1.0, -0.5), phase=0.3):
    t = phase + 2 * np.pi * np.arange(n) / n
    return np.c_[c[0] + r * np.cos(t), c[1] + r * np.sin(t)], np.array(c), r


@pytest.mark.parametrize("n", [3, 5, 8, 13])
def test_four_point_reproduces_circles_from_uniform_samples(n):
    P, c, r = _circle(n)
    s = schemes.make("exp-4point", n=n)
    Q = s.subdivide(P, levels=7)
    assert np.abs(np.linalg.norm(Q - c, axis=1) - r).max() < 1e-12
    # and the new points sit at the right angles: uniform in angle at every level
    ang = np.unwrap(np.arctan2(*(Q - c).T[::-1]))
    assert np.allclose(np.diff(ang), 2 * np.pi / (n * 2**7), atol=1e-12)


def test_four_point_reproduces_ellipses_and_hyperbolas():
    n, h = 10, 2 * np.pi / 10
    t = h * np.arange(n)
    E = np.c_[3 * np.cos(t), np.sin(t)]
    Q = schemes.make("exp-4point", theta=h).subdivide(E, levels=5)
    assert np.abs((Q[:, 0] / 3) ** 2 + Q[:, 1] ** 2 - 1).max() < 1e-12
    # a hyperbola branch x = cosh u, y = sinh u sampled at spacing 0.3 (v0 = cosh 0.3), open data
    # refined as a closed polygon: check the points away from the wrap-around
    u = 0.3 * np.arange(-6, 7)
    H = np.c_[np.cosh(u), np.sinh(u)]
    s = schemes.make("exp-4point", v0=math.cosh(0.3))
    G = s.step(H)[6:-8]
    assert np.abs(G[:, 0] ** 2 - G[:, 1] ** 2 - 1).max() < 1e-12


def test_four_point_reproduces_lines_but_not_cubics():
    s = schemes.make("exp-4point", n=6)
    t = np.arange(12.0)
    Q = s.step(np.c_[t, 3 * t - 1])[4:-6]
    assert np.allclose(Q[:, 1], 3 * Q[:, 0] - 1, atol=1e-12)
    Q = s.step(np.c_[t, t**3])[4:-6]
    assert np.abs(Q[:, 1] - Q[:, 0] ** 3).max() > 1e-3
    assert s.tension_at(0) > 1 / 16 and abs(s.tension_at(30) - 1 / 16) < 1e-15


@pytest.mark.parametrize("n", [4, 6, 11])
def test_exp_bspline_keeps_circles_round_and_prescaling_recovers_the_radius(n):
    P, c, r = _circle(n)
    s = schemes.make("exp-bspline", n=n)
    for levels in (1, 3, 6):
        Q = s.subdivide(P, levels=levels)
        radii = np.linalg.norm(Q - c, axis=1)
        assert np.abs(radii - r * s.radius_factor(levels)).max() < 1e-12 * r
    # Viete: prod cos(theta / 2^k) -> sin(theta)/theta, so the prescaled samples converge to the circle
    Q = s.subdivide(c + (P - c) / s.radius_factor(), levels=10)
    lim = s.radius_factor(10) / s.radius_factor()
    assert abs(lim - 1) < 1e-5
    assert np.abs(np.linalg.norm(Q - c, axis=1) - r * lim).max() < 1e-12 * r


def test_exp_bspline_tends_to_the_cubic_bspline_and_reproduces_lines():
    s = schemes.make("exp-bspline", v0=0.2)
    c0, _ = s.mask_at(0)
    ck, off = s.mask_at(25)
    assert np.allclose(ck, np.array([1, 4, 6, 4, 1]) / 8, atol=1e-14) and off == -2
    assert not np.allclose(c0, np.array([1, 4, 6, 4, 1]) / 8, atol=1e-3)
    for k in (0, 1, 5):
        c, _ = s.mask_at(k)
        assert abs(c[0::2].sum() - 1) < 1e-15 and abs(c[1::2].sum() - 1) < 1e-15
    t = np.arange(12.0)
    Q = s.subdivide(np.c_[t, 2 * t], levels=2)[12:-12]
    assert np.allclose(Q[:, 1], 2 * Q[:, 0], atol=1e-12)
    assert schemes.make("exp-bspline", v0=1.0).subdivide(np.eye(4)[:, :2], 3).shape == (32, 2)


def test_errors():
    with pytest.raises(ValueError, match="v0"):
        schemes.make("exp-4point", v0=-1.5)
    with pytest.raises(ValueError, match="non-stationary"):
        schemes.make("exp-bspline", n=5).mask()
    with pytest.raises(ValueError, match="n must be"):
        schemes.make("exp-4point", n=2)
