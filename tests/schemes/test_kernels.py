"""The compiled closed-polygon kernels give the numpy forms' points to 1e-12, and bench/'s plain
references agree with the engine."""
import numpy as np
import pytest

from subdivstudio import schemes
from bench import reference
from subdivstudio.schemes import driver, kernels

needs_numba = pytest.mark.skipif(not kernels.AVAILABLE, reason="numba not installed or SUBDIV_NO_NUMBA set")


@needs_numba
@pytest.mark.parametrize("name,params", [("L", {"k": 3}), ("C", {"k": 8}), ("DD", {"n": 3, "k": 2}),
                                         ("C", {"k": 0})])
def test_linear_kernel_equals_numpy(name, params, rng):
    s = schemes.make(name, **params)
    for n in (3, 7, 64):
        P = rng.normal(size=(n, 3))
        assert np.abs(kernels.polyphase_periodic(P, s._even, s._odd) - s.numpy_step_closed(P)).max() < 1e-12


@needs_numba
@pytest.mark.parametrize("k", [0, 1, 4, 8])
def test_kappa_kernel_equals_numpy(k, rng):
    S = schemes.make("kappa", k=k).S
    for n in (3, 5, 40):
        t = np.sort(rng.random(n)) * 2 * np.pi
        P = np.c_[np.cos(t), np.sin(t)] + 0.1 * rng.normal(size=(n, 2))
        assert np.abs(kernels.kappa_step_closed(P, k) - driver.step_closed(S, k, P)).max() < 1e-12


def test_bench_references_agree(rng):
    P = rng.random((9, 2))
    for name in ("L", "C"):
        s = schemes.make(name, k=3)
        mask, off = s.smoothing_mask()
        assert np.abs(reference.linear_subdivide(P, mask, off, 3, 3) - s.subdivide(P, 3)).max() < 1e-12
    t = np.sort(rng.random(9)) * 2 * np.pi
    C = np.c_[np.cos(t), np.sin(t)] + 0.05 * rng.random((9, 2))
    assert np.abs(reference.kappa_subdivide(C, 2, 3) - schemes.make("kappa", k=2).subdivide(C, 3)).max() < 1e-12


def test_background_warm_up_falls_back_to_numpy_until_ready(rng):
    t = kernels.start_background_warm_up()
    P = rng.random((6, 2))
    s = schemes.make("kappa", k=2)
    Q = s.subdivide(P, levels=2)                 # works whether or not the kernels are ready yet
    if t is not None:
        t.join(60)
    assert kernels.usable() == kernels.AVAILABLE
    assert np.abs(s.subdivide(P, levels=2) - Q).max() < 1e-12


@needs_numba
@pytest.mark.parametrize("n,k", [(8193, 1), (9001, 4), (12000, 8)])
def test_blocked_kappa_kernel_equals_numpy(n, k, rng):
    """Polygons of several blocks (all k stages fused per block, halo k and 2k)."""
    assert 2 * n > 4 * kernels.BLOCK
    t = np.sort(rng.random(n)) * 2 * np.pi
    P = np.c_[np.cos(t), np.sin(t)] + 0.01 * rng.normal(size=(n, 2))
    S = schemes.make("kappa", k=k).S
    assert np.abs(kernels.kappa_step_closed(P, k) - driver.step_closed(S, k, P)).max() < 1e-12
