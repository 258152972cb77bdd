"""κ(s) with a common origin (issue 27, docs/conventions.md): the studio's arc length is measured from
the limit point of control point 0 for every scheme.  L, C, S_κ and DD with k ≥ 1 started near control
point 1, the interpolating schemes and the masks at point 0, so the same dip sat at s ≈ 6 and s ≈ 8."""

import numpy as np
import pytest

from subdivstudio import schemes
from subdivstudio.app.model import Session
from subdivstudio.app.origin import level_one_centre, origin_index
from subdivstudio.app.pipeline import Pipeline

P = np.array([[0.0, 0.0], [1.6, -0.35], [2.9, 0.55], [3.1, 2.1], [2.0, 3.0], [0.9, 2.1], [0.35, 3.1], [-0.9, 1.6]])
ALL = [
    ("L", {"k": 1}),
    ("L", {"k": 2}),
    ("L", {"k": 3}),
    ("C", {"k": 2}),
    ("DD", {"n": 2, "k": 0}),
    ("DD", {"n": 3, "k": 1}),
    ("kappa", {"k": 2}),
    ("variational", {"order": 3}),
    ("implicit", {"beta": [1, 0, -9, 16, -9, 0, 1]}),
    ("mask", {"coeffs": [0.125, 0.5, 0.75, 0.5, 0.125], "offset": -2}),
    ("mask", {"coeffs": [0.125, 0.5, 0.75, 0.5, 0.125], "offset": 0}),
]


def curve_of(name, params, points=P, levels=7):
    s = Session(points=points, closed=True, scheme=(name, params), levels=levels)
    return Pipeline().compute(s).curve


def point_at_zero(c):
    """The curve's point at s = 0, interpolated along its first edge."""
    t = -c.arc[0] / c.edges[0]
    assert 0 <= t < 1
    return (1 - t) * c.Q[0] + t * c.Q[1]


@pytest.mark.parametrize("name,params", ALL)
def test_the_impulse_centre_after_l_levels_is_c_times_2_to_the_l_minus_1(name, params):
    """The rule app.origin uses, checked against the centre of the refined impulse itself at 1..4
    levels (the linear schemes; S_κ is its L-scheme twin)."""
    s = schemes.make(name, **params)
    lin = s if s.linear else schemes.make("L", k=params["k"])
    c = level_one_centre(name, params)
    for levels in range(1, 5):
        d = np.zeros((64, 2))
        d[0, 0] = 1.0
        w = lin.subdivide(d, levels=levels, closed=True)[:, 0]
        N = len(w)
        centre = np.angle(np.sum(w * np.exp(2j * np.pi * np.arange(N) / N))) * N / (2 * np.pi)
        assert (centre - c * (2**levels - 1) + N / 2) % N - N / 2 == pytest.approx(0, abs=1e-9)


@pytest.mark.parametrize("name,params", ALL)
def test_on_a_regular_polygon_s_0_is_on_the_ray_through_control_point_0(name, params):
    """A regular polygon is symmetric about the line through control point 0, and so (symmetric schemes)
    is the limit point of control point 0: s = 0 lies on that ray, for every family."""
    t = 2 * np.pi * np.arange(8) / 8 + 0.3
    R = np.c_[np.cos(t), np.sin(t)]
    q = point_at_zero(curve_of(name, params, R))
    angle = np.arctan2(q[1], q[0])
    assert angle == pytest.approx(0.3, abs=1e-9)


@pytest.mark.parametrize(
    "name,params", [(n, p) for n, p in ALL if n in ("DD", "variational", "implicit") and p.get("k", 0) == 0]
)
def test_interpolating_schemes_start_at_control_point_0(name, params):
    c = curve_of(name, params)
    assert c.arc[0] == 0.0
    np.testing.assert_allclose(c.Q[0], P[0], atol=1e-12)


@pytest.mark.parametrize(
    "name,params,weights",
    [
        ("L", {"k": 1}, (1, 6, 1)),  # the quadratic B-spline at its knot midpoint
        ("L", {"k": 2}, (1, 4, 1)),  # the cubic B-spline at a knot
        ("mask", {"coeffs": [0.125, 0.5, 0.75, 0.5, 0.125], "offset": -2}, (1, 4, 1)),
        ("mask", {"coeffs": [0.125, 0.5, 0.75, 0.5, 0.125], "offset": 0}, (1, 4, 1)),  # the same, shifted
    ],
)
def test_b_splines_start_at_their_limit_point_of_control_point_0(name, params, weights):
    """The B-splines' limit point of control point 0 in closed form, (P₋₁ + 4P₀ + P₁)/6 (cubic) and
    (P₋₁ + 6P₀ + P₁)/8 (quadratic); at 9 levels the refined polygon is within 1e-5 of the limit."""
    a, b, c = weights
    want = (a * P[-1] + b * P[0] + c * P[1]) / (a + b + c)
    np.testing.assert_allclose(point_at_zero(curve_of(name, params, levels=9)), want, atol=1e-5)


def test_the_same_dip_sits_at_the_same_s_for_c_and_dd():
    """The issue's case: the default polygon's dip (its κ minimum, by control point 5) under C (k = 2) and
    under DD (k = 0, the four-point scheme) was at s ≈ 6 and s ≈ 8; measured from control point 0 both
    are at s ≈ 7.7 (the curves differ a little, and so do their dips: 1.2 % of the length)."""
    from subdivstudio.app.pipeline import measure

    a, b = curve_of("C", {"k": 2}), curve_of("DD", {"n": 2, "k": 0})
    length = a.arc[-1] + a.edges[-1]
    sa, sb = a.arc[np.argmin(a.kappa)], b.arc[np.argmin(b.kappa)]
    assert abs(sa - sb) < 0.02 * length
    raw = measure(schemes.make("C", k=2).subdivide(P, levels=7, closed=True), True)  # the scheme's start
    assert abs(raw.arc[np.argmin(raw.kappa)] - sb) > 0.1 * length


def test_origin_of_an_open_polygon_is_its_first_point():
    assert origin_index("L", {"k": 2}, 6, False, 100) == 0.0
    s = Session(points=P, closed=False, scheme=("L", {"k": 2}), levels=5)
    c = Pipeline().compute(s).curve
    assert c.arc[0] == 0.0 and np.array_equal(c.Q[0], P[0])
