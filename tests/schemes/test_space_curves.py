"""Schemes on space curves: every family refines (n, 3) polygons, open and closed; a planar polygon in a
tilted plane stays in that plane to rounding; the kappa-scheme reproduces a circle in space from uneven
samples (docs/space-curves.md says what kappa accepts in 3-D)."""

import numpy as np
import pytest

from subdivstudio import schemes

FAMILIES = [
    ("L", {"k": 1}),
    ("L", {"k": 4}),
    ("C", {"k": 2}),
    ("DD", {"n": 3, "k": 1}),
    ("kappa", {"k": 2}),
    ("kappa", {"k": 0}),
    ("variational", {"order": 3}),
    ("variational", {"order": 4, "window": 1}),
    ("implicit", {"beta": [1, 0, -9, 16, -9, 0, 1]}),
    ("implicit", {"beta": [-1, 6, -15, 20, -15, 6, -1]}),
    ("mask", {"coeffs": [1, 4, 6, 4, 1], "offset": -2}),
]

#: families with boundary rules (a mask-only scheme and an implicit beta that is not Kobbelt's E_K refuse
#: open polygons, in 2-D as in 3-D)
OPEN = [f for f in FAMILIES if f[0] != "mask" and f[1].get("beta", [-1])[0] == -1]
CASES = [(n, p, True) for n, p in FAMILIES] + [(n, p, False) for n, p in OPEN]


def tilted_frame(seed):
    R = np.linalg.qr(np.random.default_rng(seed).normal(size=(3, 3)))[0]
    return R[:, :2], R[:, 2], np.array([2.5, -1.0, 7.0])  # plane basis, its normal, a point on it


def build(name, params):
    if name == "mask":
        return schemes.from_mask([c / 8 for c in params["coeffs"]], offset=params["offset"])
    return schemes.make(name, **params)


@pytest.mark.parametrize("name, params, closed", CASES)
def test_a_planar_polygon_in_a_tilted_plane_stays_in_it(name, params, closed):
    rng = np.random.default_rng(11)
    t = np.sort(rng.random(9)) * 2 * np.pi
    P2 = np.c_[np.cos(t) * (1 + 0.4 * rng.random(9)), np.sin(t)] * 3
    for seed in (1, 2, 3):
        B, normal, c = tilted_frame(seed)
        X = P2 @ B.T + c
        Q = build(name, params).subdivide(X, levels=4, closed=closed)
        assert Q.shape[1] == 3 and len(Q) > 8 * len(X)
        off = np.abs((Q - c) @ normal)  # distance from the plane
        assert off.max() < 64 * np.finfo(float).eps * np.abs(X).max()
        # and the same curve as the planar refinement, carried into the plane
        Q2 = build(name, params).subdivide(P2, levels=4, closed=closed)
        assert np.abs(Q - (Q2 @ B.T + c)).max() < 1e-12 * np.abs(X).max()


@pytest.mark.parametrize("closed", [True, False])
@pytest.mark.parametrize("k", [0, 1, 2, 4])
def test_kappa_reproduces_a_circle_in_space_from_uneven_samples(k, closed):
    rng = np.random.default_rng(5 + k)
    arc = 2 * np.pi if closed else 4.0
    t = np.sort(rng.random(11)) * arc
    R = 1.7
    for seed in (4, 5, 6):
        B, normal, c = tilted_frame(seed)
        X = R * (np.c_[np.cos(t), np.sin(t)] @ B.T) + c
        Q = schemes.make("kappa", k=k).subdivide(X, levels=5, closed=closed)
        assert np.abs(np.linalg.norm(Q - c, axis=1) - R).max() < 1e-12 * R
        assert np.abs((Q - c) @ normal).max() < 1e-12 * R


def test_kappa_refuses_a_space_curve_that_is_not_planar_and_says_how_far_off_it_is():
    t = np.linspace(0, 4 * np.pi, 20)
    H = np.c_[np.cos(t), np.sin(t), 0.2 * t]
    with pytest.raises(ValueError, match="needs planar points; these are .* out of their best-fit plane"):
        schemes.make("kappa", k=2).subdivide(H, levels=2, closed=False)


@pytest.mark.parametrize("name, params", [f for f in OPEN if f[0] != "kappa"])
def test_linear_families_refine_each_coordinate_of_a_space_curve_independently(name, params):
    t = np.linspace(0, 4 * np.pi, 17)
    H = np.c_[np.cos(t), np.sin(t), 0.2 * t]
    s = build(name, params)
    Q = s.subdivide(H, levels=3, closed=False)
    for j in range(3):
        col = s.subdivide(np.c_[H[:, j], np.zeros(17)], levels=3, closed=False)[:, 0]
        assert np.abs(Q[:, j] - col).max() < 1e-13
