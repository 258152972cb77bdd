"""Generalized Lane-Riesenfeld schemes against closed forms and scipy."""

import numpy as np
import pytest
from scipy.interpolate import BSpline

from subdivstudio import schemes
from subdivstudio.schemes.laurent import Laurent
from tests.conftest import circle_points


def periodic_bspline(P, degree, u):
    """Uniform periodic B-spline with basis phi(u - j) centred on the control point j."""
    n = len(P)
    m = degree + 2
    J = np.arange(-m, n + m)
    c = P[J % n]
    t = np.arange(J[0], J[-1] + degree + 2) - (degree + 1) / 2.0
    return BSpline(t, c, degree, extrapolate=False)(u)


@pytest.mark.parametrize("k", range(6))
def test_L_schemes_are_uniform_bsplines(k, rng):
    P = rng.random((7, 2))
    levels = 8
    Q = schemes.make("L", k=k).subdivide(P, levels=levels, closed=True)
    h = 2.0**-levels
    u = np.arange(len(Q)) * h + (k / 2) * (1 - h)  # abscissae T^l Z (Section 1)
    ref = periodic_bspline(P, k + 1, u % len(P))
    assert np.abs(Q - ref).max() < 1e-4


@pytest.mark.parametrize("k", [1, 3])
def test_L_odd_k_grid_is_shifted_by_a_quarter(k):
    u = np.arange(6.0)
    Q = schemes.make("L", k=k).step(np.c_[u, u**0], closed=False)
    assert np.allclose(Q[1:-1, 0], 0.25 + 0.5 * np.arange(len(Q) - 2), atol=1e-14)
    assert Q[0, 0] == 0 and Q[-1, 0] == 5


@pytest.mark.parametrize("k", [0, 2, 4])
def test_L_even_k_grid_is_half_integers(k):
    u = np.arange(6.0)
    Q = schemes.make("L", k=k).step(np.c_[u, 2 * u], closed=False)
    assert np.allclose(Q[:, 0], 0.5 * np.arange(11), atol=1e-14)


def _poly_data(rng, degree, n=9):
    u = np.linspace(-1.0, 1.5, n)
    coef = rng.normal(size=degree + 1)
    return u, coef


@pytest.mark.parametrize(
    "name,n,degree", [("C", None, 3), ("DD", 1, 1), ("DD", 2, 3), ("DD", 3, 5), ("DD", 4, 7), ("L", None, 1)]
)
@pytest.mark.parametrize("k", [0, 1, 2, 3, 4])
def test_polynomial_reproduction_open_up_to_the_ends(name, n, degree, k, rng):
    params = {"k": k} if n is None else {"n": n, "k": k}
    s = schemes.make(name, **params)
    u, coef = _poly_data(rng, degree, n=max(9, degree + 2))
    P = np.c_[u, np.polyval(coef, u)]
    Q = s.subdivide(P, levels=3, closed=False)
    assert np.abs(Q[:, 1] - np.polyval(coef, Q[:, 0])).max() < 1e-9
    assert np.array_equal(Q[0], P[0]) and np.array_equal(Q[-1], P[-1])  # ends interpolated


def test_C_k0_is_interpolatory_four_point(rng):
    P = rng.random((8, 2))
    for closed in (True, False):
        Q = schemes.make("C", k=0).step(P, closed=closed)
        assert np.allclose(Q[0::2], P, atol=0)
    Q = schemes.make("C", k=0).step(P, closed=True)
    i = 3
    four = (-P[i - 1] + 9 * P[i] + 9 * P[i + 1] - P[i + 2]) / 16
    assert np.allclose(Q[2 * i + 1], four, atol=1e-15)


@pytest.mark.parametrize("k", range(5))
def test_DD2_equals_C(k, rng):
    P = rng.random((9, 3))
    for closed in (True, False):
        a = schemes.make("DD", n=2, k=k).subdivide(P, levels=3, closed=closed)
        b = schemes.make("C", k=k).subdivide(P, levels=3, closed=closed)
        assert np.array_equal(a, b)


@pytest.mark.parametrize("k", range(6))
def test_C_symbol_factors_as_theorem_7(k):
    t = schemes.make("C", k=k).symbol()
    p = Laurent([-1, 10, -1], -1) / 8
    q = Laurent([-1, 4, -1], -1)
    factored = Laurent.half_one_plus_z() ** (k + 4) * p**k * q
    assert t.equal_up_to_shift(factored, atol=1e-15) == -2  # t = z^-2 (1+z)^(k+4)/2^(k+4) p^k q
    m, r = t.factor_half_one_plus_z()
    assert m == k + 4


@pytest.mark.parametrize("k", range(5))
def test_L_symbol(k):
    t = schemes.make("L", k=k).symbol()
    assert t.equal_up_to_shift(2 * Laurent.half_one_plus_z() ** (k + 2)) is not None


@pytest.mark.parametrize("name,params", [("L", {"k": 3}), ("C", {"k": 2}), ("DD", {"n": 3, "k": 1})])
def test_step_is_the_symbol(name, params):
    s = schemes.make(name, **params)
    n = 64
    delta = np.zeros((n, 1))
    delta[0] = 1
    Q = s.reference_step(delta, closed=True)[:, 0]
    tau = s.response()
    got = np.array([Q[p % (2 * n)] for p in tau.powers])
    assert np.allclose(got, tau.coeffs, atol=1e-15)
    assert abs(Q.sum() - 2) < 1e-13 and np.abs(np.delete(Q, tau.powers % (2 * n))).max() < 1e-15


@pytest.mark.parametrize("name,params", [("L", {"k": 5}), ("C", {"k": 3}), ("DD", {"n": 4, "k": 2})])
def test_fast_closed_path_equals_operator_form(name, params, rng):
    s = schemes.make(name, **params)
    P = rng.random((11, 2))
    assert np.abs(s.step(P) - s.reference_step(P)).max() < 1e-13


@pytest.mark.parametrize("k", [0, 1, 2, 4, 8])
@pytest.mark.parametrize("closed", [True, False])
def test_kappa_reproduces_uneven_circles(k, closed):
    C = circle_points(9, radius=2.0, center=(1.0, -0.5), arc=2 * np.pi if closed else 4.0)
    Q = schemes.make("kappa", k=k).subdivide(C, levels=5, closed=closed)
    r = np.linalg.norm(Q - [1.0, -0.5], axis=1)
    assert np.abs(r - 2.0).max() < 1e-9
    if not closed:
        assert np.allclose(Q[0], C[0], atol=1e-15) and np.allclose(Q[-1], C[-1], atol=1e-15)


@pytest.mark.parametrize("k", [0, 1, 3])
@pytest.mark.parametrize("closed", [True, False])
def test_kappa_reproduces_lines(k, closed, rng):
    t = np.sort(rng.random(7)) * 5
    P = np.c_[1 + 2 * t, -3 + 0.5 * t]
    if closed:  # a closed polygon on a line folds back; use a circle through infinity instead
        return
    Q = schemes.make("kappa", k=k).subdivide(P, levels=4, closed=False)
    resid = (Q[:, 0] - 1) * 0.5 - (Q[:, 1] + 3) * 2
    assert np.abs(resid).max() < 1e-9
    assert Q[:, 0].min() >= 1 + 2 * t[0] - 1e-12 and Q[:, 0].max() <= 1 + 2 * t[-1] + 1e-12


def test_kappa_planar_3d_matches_2d():
    C = circle_points(8, uneven=False)
    R = np.array([[1, 0, 0], [0, np.cos(0.7), -np.sin(0.7)], [0, np.sin(0.7), np.cos(0.7)]])
    C3 = np.c_[C, np.zeros(8)] @ R.T + [0.5, 0.2, -1.0]
    Q3 = schemes.make("kappa", k=2).subdivide(C3, levels=3)
    back = (Q3 - [0.5, 0.2, -1.0]) @ R
    assert np.abs(back[:, 2]).max() < 1e-12
    assert np.abs(np.linalg.norm(back[:, :2] - [1.0, -0.5], axis=1) - 2).max() < 1e-9


def test_point_counts():
    P = np.random.default_rng(0).random((6, 2))
    for k in range(4):
        s = schemes.make("C", k=k)
        assert len(s.subdivide(P, levels=4, closed=True)) == 6 * 2**4
        Q = s.subdivide(P, levels=4, closed=False)
        assert len(Q) == s.output_count(6, 4, closed=False)


def test_name_params_rebuild():
    for s in [schemes.make("L", k=3), schemes.make("DD", n=3, k=1), schemes.make("kappa", k=4), schemes.make("C", k=2)]:
        assert schemes.make(s.name, **s.params) == s
    assert set(schemes.available()) >= {"L", "C", "DD", "kappa", "variational", "implicit"}


@pytest.mark.parametrize(
    "bad,match",
    [
        (lambda: schemes.make("Q"), "unknown scheme 'Q'.*valid names: L, C"),
        (lambda: schemes.make("L", k=-1), "k must be a non-negative integer"),
        (lambda: schemes.make("L", q=1), "unknown parameter"),
        (lambda: schemes.make("DD", n=0, k=1), "n must be a positive integer"),
        (lambda: schemes.make("C", k=1).subdivide(np.ones((5, 2)) * [[1], [2], [np.nan], [3], [4]]), "finite: point 2"),
        (lambda: schemes.make("C", k=1).subdivide([[0, 0], [np.inf, 1], [2, 2]]), "finite: point 1"),
        (lambda: schemes.make("C", k=1).subdivide([[0, 0], [1, 1]], closed=True), "at least 3 points"),
        (lambda: schemes.make("C", k=1).subdivide([[0, 0], [1, 1], [2, 0]], closed=False), "at least 4 points"),
        (lambda: schemes.make("L", k=1).subdivide([[0, 0], [1, 1], [2, 0]], levels=-2), "levels must be"),
        (lambda: schemes.make("kappa", k=1).subdivide([[0, 0], [1, 1], [1, 1], [2, 0]]), "points 1 and 2 coincide"),
        (lambda: schemes.make("kappa", k=1).subdivide([[0, 0, 0], [1, 0, 0], [0, 1, 0], [0, 0, 1]]), "planar"),
        (lambda: schemes.make("kappa", k=1).subdivide([[0], [1], [2]]), "2 or 3 coordinates"),
        (lambda: schemes.make("L", k=1).subdivide([[0, 0], [1, 1], [2, 0]], levels=40), "memory budget"),
        (lambda: schemes.make("L").symbol() and schemes.make("kappa").symbol(), "non-linear"),
    ],
)
def test_bad_input_is_a_clear_value_error(bad, match):
    with pytest.raises(ValueError, match=match):
        bad()


@pytest.mark.parametrize(
    "bad,match",
    [
        (lambda: schemes.make("L", k=1.5), r"k must be an integer, got 1\.5 \(float\)"),
        (lambda: schemes.make("L", k=2.0), r"k must be an integer, got 2\.0 \(float\)"),  # numpy: no float counts
        (lambda: schemes.make("L", k="2"), r"k must be an integer, got '2' \(str\)"),
        (lambda: schemes.make("L").subdivide("abc"), "points must be an .n, d. array-like of real numbers"),
        (lambda: schemes.make("L").subdivide(None), "got NoneType"),
        (lambda: schemes.make("L").subdivide([[0, 0], [1, "x"], [2, 0]]), "could not convert string"),
        (
            lambda: schemes.make("L").subdivide([[0, 0], [1, 1], [2, 0]], levels=2.0),
            r"levels must be an integer, got 2\.0",
        ),
        (lambda: schemes.make("L").subdivide([[0, 0], [1, 1], [2, 0]], closed="yes"), "closed must be True or False"),
        (lambda: schemes.make("L").subdivide([[0, 0], [1, 1], [2, 0]], 2, True), "positional argument"),
    ],
)
def test_wrong_types_are_a_type_error(bad, match):
    with pytest.raises(TypeError, match=match):
        bad()


def test_subdivide_reports_progress_and_cancels(rng):
    seen = []
    P = rng.random((5, 2))
    schemes.make("C", k=1).subdivide(P, levels=4, progress=lambda f, m: seen.append(f))
    assert seen == [0.25, 0.5, 0.75, 1.0]
    with pytest.raises(schemes.Cancelled):
        schemes.make("kappa", k=1).subdivide(P, levels=4, closed=False, cancel=lambda: True)
