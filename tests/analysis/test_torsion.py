"""Torsion and unsigned curvature of space curves (analysis.space_curves, docs/space-curves.md)."""

import numpy as np
import pytest

from subdivstudio import schemes
from subdivstudio.analysis import curves, space_curves


def helix(n, r=2.0, c=0.7, turns=2.0):
    t = np.linspace(0, 2 * np.pi * turns, n)
    return np.c_[r * np.cos(t), r * np.sin(t), c * t]


def tilt(P2, seed=4, shift=(1.0, -2.0, 3.5)):
    """A planar (n, 2) polygon put into a random tilted plane of R^3."""
    R = np.linalg.qr(np.random.default_rng(seed).normal(size=(3, 3)))[0]
    return np.c_[P2, np.zeros(len(P2))] @ R.T + shift, R


@pytest.mark.parametrize("r, c", [(2.0, 0.7), (1.0, -0.3), (0.5, 2.0)])
def test_dense_helix_samples_converge_to_the_analytic_values_at_second_order(r, c):
    kappa, tau = r / (r * r + c * c), c / (r * r + c * c)
    errs = []
    for n in (300, 3000):
        H = helix(n, r, c, turns=3)
        ek = np.abs(curves.curvature(H, closed=False) / kappa - 1).max()
        et = np.abs(curves.torsion(H, closed=False) / tau - 1).max()
        assert not curves.torsion_ill_conditioned(H, closed=False).any()
        errs.append((ek, et))
    assert errs[1][0] < 1e-5 and errs[1][1] < 1e-4
    # ten times finer: a hundred times closer (the discrete Frenet frame is second-order accurate)
    assert 70 < errs[0][0] / errs[1][0] < 130 and 70 < errs[0][1] / errs[1][1] < 130


def test_a_finely_refined_helix_has_the_analytic_curvature_and_torsion():
    r, c = 2.0, 0.7
    Q = schemes.make("variational", order=4).subdivide(helix(65, r, c), levels=5, closed=False)
    mid = slice(len(Q) // 4, 3 * len(Q) // 4)  # away from the ends' one-sided rules
    k, t = curves.curvature(Q, closed=False)[mid], curves.torsion(Q, closed=False)[mid]
    assert np.abs(k / (r / (r * r + c * c)) - 1).max() < 2e-6
    assert np.abs(t / (c / (r * r + c * c)) - 1).max() < 2e-5


def test_a_left_handed_helix_has_negative_torsion_and_the_same_curvature():
    H = helix(400)
    M = H * [1, -1, 1]  # mirror image
    assert np.allclose(curves.curvature(M, closed=False), curves.curvature(H, closed=False), rtol=1e-13)
    assert np.allclose(curves.torsion(M, closed=False), -curves.torsion(H, closed=False), rtol=1e-12)


def test_torsion_is_invariant_under_rigid_motions_and_scales_like_one_over_length():
    H = helix(200)
    R = np.linalg.qr(np.random.default_rng(9).normal(size=(3, 3)))[0]
    R *= np.sign(np.linalg.det(R))  # a rotation
    assert np.allclose(curves.torsion(H @ R.T + [5, -1, 2], closed=False), curves.torsion(H, closed=False), rtol=1e-10)
    assert np.allclose(curves.torsion(H * 1e-3, closed=False), 1e3 * curves.torsion(H, closed=False), rtol=1e-12)


@pytest.mark.parametrize("closed", [True, False])
def test_planar_curves_have_zero_torsion_also_in_tilted_planes_and_through_inflections(closed):
    t = np.linspace(0, 2 * np.pi, 90, endpoint=not closed)
    S = np.c_[t, np.sin(2 * t)] if not closed else np.c_[np.cos(t), np.sin(2 * t)]  # inflections
    assert np.all(curves.torsion(S, closed=closed) == 0)  # 2-D: exactly
    for P in (S, np.random.default_rng(2).normal(size=(40, 2))):
        X, _ = tilt(P)
        tau = curves.torsion(X, closed=closed)
        assert np.all(np.isfinite(tau))
        # rounding: the coordinates' error eps |X| over an edge h gives the planes' angle an error of about
        # eps |X| / (h sin(turning)) (the binormal of a flat turning is set by the rounding), tau = angle / h
        h = curves.edge_lengths(X, closed=closed).min()
        sin = np.abs(curves.curvature(X, closed=closed)) * h / 2  # sin(turning) >= kappa h / 2
        window = np.minimum.reduce([np.roll(sin, j) for j in (-2, -1, 0, 1, 2)])
        bound = 8 * np.finfo(float).eps * np.abs(X).max() / (h * h * np.maximum(window, 1e-3))
        assert np.all(np.abs(tau) <= bound) and np.abs(tau).max() < 1e-10


def test_curvature_is_signed_in_2d_and_unsigned_in_3d():
    t = np.linspace(0, 2 * np.pi, 50, endpoint=False)
    cw = np.c_[np.cos(-t), np.sin(-t)] * 3
    assert np.allclose(curves.curvature(cw, closed=True), -1 / 3, rtol=1e-13)
    assert np.allclose(curves.curvature(np.c_[cw, np.zeros(50)], closed=True), 1 / 3, rtol=1e-13)
    X, _ = tilt(cw)
    assert np.allclose(curves.curvature(X, closed=True), 1 / 3, rtol=1e-12)


def test_straight_pieces_are_flagged_and_filled_from_their_neighbours():
    """A helix arc, a straight segment, a helix arc: the straight vertices are ill-conditioned, and their
    torsion is interpolated from the well-conditioned neighbours (finite, within their range)."""
    H = helix(120, turns=1)
    a, b = H[:60], H[60:]
    seg = np.linspace(a[-1], a[-1] + [0, 0, 5], 12)[1:-1]
    P = np.vstack([a, seg, b + [0, 0, 5]])
    tau = curves.torsion(P, closed=False)
    bad = curves.torsion_ill_conditioned(P, closed=False)
    inner = np.arange(61, 69)  # vertices strictly inside the segment
    assert bad[inner].all() and not bad[5:55].any()
    good = tau[~bad]
    assert np.all(np.isfinite(tau)) and good.min() - 1e-12 <= tau[bad].min() and tau[bad].max() <= good.max() + 1e-12
    line = np.c_[np.linspace(0, 1, 10), np.zeros(10), np.zeros(10)]
    assert np.all(curves.torsion(line, closed=False) == 0) and curves.torsion_ill_conditioned(line, closed=False).all()


def test_torsion_is_bounded_at_near_collinear_points():
    """Where the curvature is tiny the dihedral angle stays in (-pi/2, pi/2]: |tau| <= pi / (2 edge)."""
    rng = np.random.default_rng(7)
    P = np.c_[np.linspace(0, 1, 50), 1e-12 * rng.normal(size=(50, 2))]
    tau = curves.torsion(P, closed=False)
    assert np.all(np.isfinite(tau)) and np.abs(tau).max() <= np.pi / 2 / (1 / 49) * 1.01


def test_principal_normals_point_to_the_centre_and_the_comb_follows_them():
    X, R = tilt(np.c_[np.cos(np.linspace(0, 6, 40)), np.sin(np.linspace(0, 6, 40))] * 2)
    centre = np.array([1.0, -2.0, 3.5])
    N = curves.principal_normals(X, closed=False)
    assert np.allclose(N, (centre - X) / 2, atol=1e-12)
    a, b = curves.comb(X, closed=False, scale=4.0)  # |kappa| * scale = 2 = R: to the centre
    assert np.allclose(b, centre, atol=1e-12)
    H = helix(100)
    B = space_curves.binormals(H, closed=False)
    assert np.allclose(np.linalg.norm(B, axis=1), 1, atol=1e-12)


def test_bad_input_is_refused():
    with pytest.raises(ValueError, match="non-finite"):
        curves.torsion(np.array([[0, 0, 0], [1, np.nan, 0], [2, 1, 0], [3, 0, 1.0]]), closed=False)
    with pytest.raises(ValueError, match="shape"):
        curves.torsion(np.zeros((5, 4)))
    assert np.all(curves.torsion(np.eye(3), closed=False) == 0)  # too short for four points
