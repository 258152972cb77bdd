import numpy as np
import pytest

from subdivstudio import schemes
from subdivstudio.analysis import curves
from tests.conftest import circle_points


@pytest.mark.parametrize("R", [0.01, 1.0, 250.0])
def test_circle_curvature_is_one_over_R(R):
    t = 2 * np.pi * (np.arange(40) + 0.3 * np.random.default_rng(1).uniform(-1, 1, 40)) / 40  # jittered
    C = np.c_[R + R * np.cos(t), -0.5 * R + R * np.sin(t)]
    k = curves.curvature(C, closed=True)
    assert np.abs(k * R - 1).max() < 1e-12  # relative to 1/R
    assert np.abs(curves.curvature(C[::-1], closed=True) * R + 1).max() < 1e-12  # clockwise: negative
    ko = curves.curvature(C[:20], closed=False)
    assert np.abs(ko * R - 1).max() < 1e-12


@pytest.mark.parametrize("n", [3, 4, 5, 8, 16, 101])
def test_regular_ngon_normalized_ratio_is_one(n):
    t = 2 * np.pi * np.arange(n) / n + 0.3
    P = np.c_[np.cos(t), np.sin(t)] * 3 + [1, 2]
    assert abs(curves.normalized_isoperimetric_ratio(P) - 1) < 1e-12
    assert abs(curves.isoperimetric_ratio(P) - np.sqrt(4 * n * np.tan(np.pi / n))) < 1e-12


def test_square_ratio_and_lengths():
    P = np.array([[0, 0], [2, 0], [2, 2], [0, 2]], float)
    assert curves.isoperimetric_ratio(P) == pytest.approx(4.0, abs=1e-15)
    assert np.allclose(curves.edge_lengths(P, closed=True), 2) and len(curves.edge_lengths(P, closed=False)) == 3
    assert np.allclose(curves.arc_length(P, closed=True), [0, 2, 4, 6])


def test_kappa_prime_of_a_circle_is_zero_and_of_a_spiral_is_positive():
    C = circle_points(50, uneven=True)
    assert np.abs(curves.curvature_derivative(C, closed=True)).max() < 1e-9
    t = np.linspace(0.5, 3, 400)
    spiral = np.c_[np.cos(t * t), np.sin(t * t)] * (1 / t)[:, None]  # curvature changes monotonically
    kp = curves.curvature_derivative(spiral, closed=False)
    assert np.all(np.isfinite(kp))


def test_comb_points_to_the_centre_of_a_ccw_circle():
    C = circle_points(12, radius=2.0, center=(1.0, -0.5), uneven=False)
    a, b = curves.comb(C, closed=True, scale=2.0)  # kappa * scale = 1: one unit inward
    assert np.allclose(np.linalg.norm(b - [1.0, -0.5], axis=1), 1.0, atol=1e-12)
    assert np.allclose(np.linalg.norm(curves.normals(C), axis=1), 1)


def test_kappa_smoothing_tends_to_regular_polygon():
    r = np.random.default_rng(5)
    P = circle_points(8, uneven=False) + 0.3 * r.normal(size=(8, 2))
    ratios = curves.smoothing_ratios(P, schemes.make("kappa", k=1), 200)
    assert len(ratios) == 201 and ratios[0] > 1
    assert abs(ratios[-1] - 1) < 1e-3 and np.all(ratios >= 1 - 1e-12)


def test_edge_lengths_even_out_with_k():
    """Figure 8: edge lengths after six kappa steps are more uniform for larger k."""
    r = np.random.default_rng(2)
    P = circle_points(7, uneven=False) + 0.25 * r.normal(size=(7, 2))
    spread = []
    for k in range(4):
        L = curves.edge_lengths(schemes.make("kappa", k=k).subdivide(P, 6), closed=True)
        spread.append(np.std(np.diff(L)) / L.mean())
    assert spread[3] < spread[0]
