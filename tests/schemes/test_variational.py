"""Kobbelt's variational, implicit and local schemes."""

import numpy as np
import pytest

from subdivstudio import schemes
from subdivstudio.schemes import kobbelt
from subdivstudio.schemes.laurent import Laurent

FOUR_POINT_BETA = [1, 0, -9, 16, -9, 0, 1]


def dense_least_squares(P, k):
    """Minimize E_k over the odd points of the closed refined polygon by a dense solve (test oracle)."""
    N = 2 * len(P)
    D = np.zeros((N, N))
    for i in range(N):
        for j, a in enumerate(kobbelt.difference_alpha(k)):
            D[i, (i + j) % N] += a
    X = np.linalg.lstsq(D[:, 1::2], -D[:, 0::2] @ P, rcond=None)[0]
    Q = np.empty((N, P.shape[1]))
    Q[0::2], Q[1::2] = P, X
    return Q


@pytest.mark.parametrize("k", [1, 2, 3, 4, 5])
@pytest.mark.parametrize("n", [5, 8, 13])
def test_closed_fft_equals_dense_least_squares(k, n, rng):
    P = rng.normal(size=(n, 3))
    Q = schemes.make("variational", order=k).step(P, closed=True)
    assert np.abs(Q - dense_least_squares(P, k)).max() < 1e-9


def test_two_closed_levels_equal_two_dense_solves(rng):
    P = rng.normal(size=(6, 2))
    Q = schemes.make("variational", order=3).subdivide(P, levels=2)
    assert np.abs(Q - dense_least_squares(dense_least_squares(P, 3), 3)).max() < 1e-9


@pytest.mark.parametrize("k", [1, 2, 3, 4, 5])
def test_open_reproduces_polynomials_and_interpolates(k, rng):
    u = np.linspace(0, 1, 10)
    coef = rng.normal(size=k)
    P = np.c_[u, np.polyval(coef, u)]
    s = schemes.make("variational", order=k)
    Q = s.subdivide(P, levels=3, closed=False)
    assert len(Q) == 9 * 8 + 1
    assert np.array_equal(Q[::8], P)
    assert np.abs(Q[:, 1] - np.polyval(coef, Q[:, 0])).max() < 1e-9


def test_open_is_energy_minimal(rng):
    P = rng.normal(size=(7, 2))
    Q = schemes.make("variational", order=3).step(P, closed=False)
    D = np.diff(Q, n=3, axis=0)
    E0 = (D**2).sum()
    for _ in range(20):  # no perturbation of the new points lowers the energy
        R = Q.copy()
        R[1::2] += 1e-4 * rng.normal(size=R[1::2].shape)
        assert (np.diff(R, n=3, axis=0) ** 2).sum() > E0


@pytest.mark.parametrize("closed", [True, False])
def test_four_point_three_ways(closed, rng):
    P = rng.random((9, 2))
    c = schemes.make("C", k=0).subdivide(P, levels=3, closed=closed)
    loc = schemes.make("variational", order=4, window=1).subdivide(P, levels=3, closed=closed)
    assert np.abs(c - loc).max() < 1e-12
    if closed:
        imp = schemes.make("implicit", beta=FOUR_POINT_BETA).subdivide(P, levels=3, closed=True)
        assert np.abs(c - imp).max() < 1e-12


@pytest.mark.parametrize("r", [0, 1, 2])
def test_local_schemes_are_dubuc_deslauriers_for_high_order(r, rng):
    P = rng.random((12, 2))
    dd = schemes.make("DD", n=r + 1, k=0)
    for order in range(2 * r + 2, 4 * r + 3):
        loc = schemes.make("variational", order=order, window=r)
        for closed in (True, False):
            assert np.abs(loc.subdivide(P, 2, closed=closed) - dd.subdivide(P, 2, closed=closed)).max() < 1e-12
        assert np.allclose(loc.weights, schemes.make("DD", n=r + 1, k=0).smoothing_mask()[0], atol=1e-13)


def test_local_low_order_window_is_a_different_stationary_scheme(rng):
    s = schemes.make("variational", order=2, window=1)
    w = s.weights
    assert abs(w.sum() - 1) < 1e-14 and np.allclose(w, w[::-1])
    u = np.linspace(0, 1, 8)
    P = np.c_[u, 3 * u - 1]  # order 2 reproduces lines up to the ends
    Q = s.subdivide(P, levels=3, closed=False)
    assert np.abs(Q[:, 1] - (3 * Q[:, 0] - 1)).max() < 1e-12
    assert s.symbol().factor_half_one_plus_z()[0] >= 2


def test_theorem_4_four_point_example():
    alpha, c = kobbelt.factor_beta(FOUR_POINT_BETA)
    paper = np.array([2 + np.sqrt(3), -(3 + np.sqrt(12)), np.sqrt(3), 1])
    assert np.allclose(alpha, paper, atol=1e-9)
    back = c * Laurent(alpha) * Laurent(alpha).reflect()
    assert back.allclose(Laurent(FOUR_POINT_BETA, -3), atol=1e-9)


@pytest.mark.parametrize("seed", range(5))
def test_theorem_4_multiplies_back(seed):
    r = np.random.default_rng(seed)
    a = np.convolve(r.normal(size=3), [-1, 1])  # alpha(1) = 0
    beta = kobbelt.beta_from_alpha(a)
    for roots in ("outside", "inside"):
        alpha, c = kobbelt.factor_beta(beta, roots=roots)
        back = c * Laurent(alpha) * Laurent(alpha).reflect()
        assert back.allclose(Laurent(beta, -(len(beta) // 2)), atol=1e-8)


def test_theorem_3_diametric_roots_are_a_value_error(rng):
    alpha = np.convolve([-1, 1], [1, 0, 1])  # (z - 1)(z^2 + 1): roots 1, i, -i
    beta = kobbelt.beta_from_alpha(alpha)
    s = schemes.make("implicit", beta=beta)
    with pytest.raises(ValueError, match="Theorem 3"):
        s.step(rng.random((4, 2)))
    Q = s.step(rng.random((5, 2)))  # Arg(i) = pi/2 is not in pi N / 5
    assert np.all(np.isfinite(Q))
    with pytest.raises(ValueError, match="diametric"):
        s.subdivide(rng.random((5, 2)), levels=2)  # but the 10-gon is singular


@pytest.mark.parametrize("k", [2, 3, 4])
def test_bi_infinite_mask_matches_closed_delta_response(k):
    s = schemes.make("variational", order=k)
    m, r = s.factored_symbol(tol=1e-15)
    assert m == 2 * k
    a = s.symbol(tol=1e-15)
    n = 256
    delta = np.zeros((n, 1))
    delta[0] = 1
    Q = s.step(delta)[:, 0]
    got = Q[a.powers % (2 * n)]
    assert np.abs(got - a.coeffs).max() < 1e-12
    assert abs(a(1.0) - 2) < 1e-12 and abs(a(-1.0)) < 1e-12


@pytest.mark.parametrize(
    "beta,match",
    [
        ([1, -2, 2], "symmetric"),
        ([1, -1, 1], "sum to zero"),
        ([1, np.nan, 1], "finite"),
        ([1, -1], "odd length"),
        ("abc", "numbers"),
    ],
)
def test_bad_beta(beta, match):
    with pytest.raises(ValueError, match=match):
        schemes.make("implicit", beta=beta)


def test_too_few_points_and_bad_values():
    with pytest.raises(ValueError, match="at least 5 points"):
        schemes.make("variational", order=5).step(np.random.default_rng(0).random((3, 2)), closed=False)
    with pytest.raises(ValueError, match="finite"):
        schemes.make("variational", order=2).step([[0, 0], [1, np.nan], [2, 0]])
    with pytest.raises(ValueError, match="too high for window"):
        schemes.make("variational", order=7, window=1)
    with pytest.raises(ValueError, match="order must be a positive"):
        schemes.make("variational", order=0)
    s = schemes.make("variational", order=3, window=1)
    assert schemes.make(s.name, **s.params).weights.tolist() == s.weights.tolist()


def test_open_implicit_schemes_only_for_pure_differences():
    """Open polygons (Section 6): the four-point beta's alpha (Theorem 4) is not (z-1)^K and its open energy
    grows geometrically at the ends (max |q| 2.5, 12, 141 after 1, 4, 8 levels from points in [0, 2]);
    it is refused.  The E_3 beta = -(z-1)^6 / z^3 refines open polygons exactly like variational order 3."""
    P = np.random.default_rng(0).random((10, 2)) * 2
    with pytest.raises(ValueError, match="closed"):
        schemes.make("implicit", beta=FOUR_POINT_BETA).subdivide(P, levels=2, closed=False)
    closed = schemes.make("implicit", beta=FOUR_POINT_BETA).subdivide(P, levels=2, closed=True)
    assert np.all(np.isfinite(closed))
    e3 = schemes.make("implicit", beta=[-1, 6, -15, 20, -15, 6, -1]).subdivide(P, levels=4, closed=False)
    v3 = schemes.make("variational", order=3).subdivide(P, levels=4, closed=False)
    assert np.abs(e3 - v3).max() < 1e-12
    assert np.abs(e3).max() < 2.0
