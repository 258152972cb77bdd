"""The compiled kernels (several levels fused block by block) give the numpy forms' points to 1e-12: every
linear family and kappa, 1-, 2- and 3-D points, tiny polygons, sizes that cross block boundaries, the
chunked path used with progress callbacks; and bench/'s plain references agree with the engine."""

import sys

import numpy as np
import pytest

from subdivstudio import schemes
from bench import reference
from subdivstudio.schemes import driver, kernels

needs_numba = pytest.mark.skipif(not kernels.AVAILABLE, reason="numba not installed or SUBDIV_NO_NUMBA set")

LINEAR = [
    ("L", {"k": 0}),
    ("L", {"k": 1}),
    ("L", {"k": 8}),
    ("C", {"k": 0}),
    ("C", {"k": 3}),
    ("C", {"k": 8}),
    ("DD", {"n": 3, "k": 2}),
    ("DD", {"n": 3, "k": 8}),
    ("DD", {"n": 4, "k": 1}),
]


def numpy_levels(s, F, levels):
    """The numpy forms, one level at a time (LinearLRScheme.numpy_step_closed, driver.step_closed)."""
    for _ in range(levels):
        F = s.numpy_step_closed(F) if s.linear else driver.step_closed(s.S, s.k, F)
    return F


def closed_curve(rng, n, d=2, noise=0.05):
    t = np.sort(rng.random(n)) * 2 * np.pi
    P = np.c_[np.cos(t), np.sin(t), np.sin(2 * t)][:, :d] if d > 1 else np.cos(t)[:, None]
    return P + noise * rng.normal(size=P.shape)


@needs_numba
@pytest.mark.parametrize("name,params", LINEAR)
@pytest.mark.parametrize("d", [1, 2, 3])
def test_linear_kernel_equals_numpy(name, params, d, rng):
    s = schemes.make(name, **params)
    for n in (3, 4, 7, 64):
        P = closed_curve(rng, n, d)
        for levels in (1, 2, 5):
            Q = kernels.linear_subdivide_closed(P, s._even, s._odd, levels)
            assert np.abs(Q - numpy_levels(s, P, levels)).max() < 1e-12
            assert np.abs(s.subdivide(P, levels) - Q).max() == 0


@needs_numba
@pytest.mark.parametrize("n,levels", [(2 * kernels.BLOCK + 3, 1), (kernels.BLOCK + 1, 2), (1000, 4), (3, 13)])
def test_linear_kernel_across_blocks(n, levels, rng):
    """Outputs of several blocks (each with its own halos at every level), and many levels of a triangle
    (every level's range wraps the polygon several times)."""
    assert n * 2**levels > 2 * kernels.BLOCK
    for name, params in (("C", {"k": 8}), ("DD", {"n": 3, "k": 3})):
        s = schemes.make(name, **params)
        P = closed_curve(rng, n, 3)
        assert np.abs(s.subdivide(P, levels) - numpy_levels(s, P, levels)).max() < 1e-12


@needs_numba
@pytest.mark.parametrize("k", [0, 1, 2, 4, 8])
def test_kappa_kernel_equals_numpy(k, rng):
    s = schemes.make("kappa", k=k)
    for n in (3, 4, 5, 40):
        P = closed_curve(rng, n, 2, noise=0.1 / n)
        for levels in (1, 2, 5):
            Q = kernels.kappa_subdivide_closed(P, k, levels)
            assert np.abs(Q - numpy_levels(s, P, levels)).max() < 1e-12
            assert np.abs(s.subdivide(P, levels) - Q).max() == 0


@needs_numba
@pytest.mark.parametrize("n,levels,k", [(2 * kernels.BLOCK + 1, 1, 1), (3001, 3, 4), (12000, 1, 8), (3, 12, 2)])
def test_kappa_kernel_across_blocks(n, levels, k, rng):
    P = closed_curve(rng, n, 2, noise=0.01 / n)
    s = schemes.make("kappa", k=k)
    assert np.abs(s.subdivide(P, levels) - numpy_levels(s, P, levels)).max() < 1e-12


@needs_numba
@pytest.mark.parametrize("scale", [1e-60, 1e-12, 1e12, 1e60])
def test_kappa_kernel_at_extreme_scales(scale, rng):
    """The kernel's one-division formula squares products of four edge lengths; the polygon is scaled by
    a power of two first (exact), so it agrees with the numpy form far beyond that formula's range."""
    P = closed_curve(rng, 11, 2) * scale + 3 * scale
    s = schemes.make("kappa", k=3)
    assert np.abs(s.subdivide(P, 3) - numpy_levels(s, P, 3)).max() < 1e-12 * scale


@needs_numba
def test_kappa_kernel_in_3d_plane(rng):
    """Planar 3-D input: refined in its plane by the kernel, as by the numpy form."""
    s = schemes.make("kappa", k=3)
    P2 = closed_curve(rng, 9, 2)
    R = np.linalg.qr(rng.normal(size=(3, 3)))[0]
    P3 = np.c_[P2, np.zeros(9)] @ R.T + [1.0, -2.0, 0.5]
    Q3 = s.subdivide(P3, 4)
    X, ctx = s._begin(s.check(P3), True)
    assert np.abs(Q3 - s._end(numpy_levels(s, X, 4), ctx)).max() < 1e-12


@needs_numba
@pytest.mark.parametrize("name,params", [("C", {"k": 2}), ("kappa", {"k": 2})])
def test_progress_path_gives_the_same_points(name, params, rng):
    """With progress/cancel the kernel runs in `levels` pieces of the output, ticking after each."""
    s = schemes.make(name, **params)
    P = closed_curve(rng, 50, 2)
    seen = []
    Q = s.subdivide(P, 9, progress=lambda f, msg: seen.append(f))
    assert np.abs(Q - s.subdivide(P, 9)).max() == 0
    assert seen == sorted(seen) and seen[-1] == 1.0 and len(seen) == 9
    with pytest.raises(schemes.Cancelled):
        s.subdivide(P, 9, cancel=lambda: True)


@needs_numba
def test_kernels_are_ready_and_frozen_kernels_fall_back(monkeypatch, rng):
    st = kernels.warm_up()
    assert st["linear"].startswith("ready") and st["kappa"].startswith("ready")
    monkeypatch.setattr(kernels.LINEAR, "state", "cold")  # as if never compiled, then frozen
    monkeypatch.setattr(kernels.jit, "_frozen", True)
    assert kernels.linear_subdivide_closed(rng.random((5, 2)), *[(np.ones(1), 0)] * 2, 1) is None
    s = schemes.make("L", k=2)
    P = rng.random((5, 2))
    assert np.abs(s.subdivide(P, 3) - numpy_levels(s, P, 3)).max() < 1e-12


def test_bench_references_agree(rng):
    P = rng.random((9, 2))
    for name, params in (("L", {"k": 3}), ("C", {"k": 3}), ("DD", {"n": 3, "k": 2})):
        s = schemes.make(name, **params)
        mask, off = s.smoothing_mask()
        Q = s.subdivide(P, 3)
        assert np.abs(reference.linear_subdivide(P, mask, off, s.k, 3) - Q).max() < 1e-12
        assert np.abs(reference.upfirdn_subdivide(P, s.response(), 3) - Q).max() < 1e-12
    C = closed_curve(rng, 9, 2)
    assert np.abs(reference.kappa_subdivide(C, 2, 3) - schemes.make("kappa", k=2).subdivide(C, 3)).max() < 1e-12
    F = reference.output_floor(P, 3)
    assert F.shape == (72, 2) and np.all(F == np.repeat(P, 8, axis=0))


@needs_numba
def test_no_compiling_off_the_main_thread_beside_a_gui(monkeypatch):
    """Once a GUI/OpenGL toolkit is loaded, a worker thread never compiles (it would run beside the
    renders): it gets None (the numpy form) and the kernel stays cold."""
    import threading
    import types

    monkeypatch.setitem(sys.modules, "vtkmodules", types.ModuleType("vtkmodules"))
    kern = kernels.jit.Kernel(kernels.fused.kappa_levels, kernels.KAPPA.signature, **kernels.KAPPA.flags)
    got = []
    t = threading.Thread(target=lambda: got.append(kern.get()))
    t.start()
    t.join()
    assert got == [None] and kern.state == "cold"


@pytest.mark.parametrize("n0,k,levels,block", [(8, 2, 3, 16), (5, 8, 4, 32), (512, 8, 2, 1024)])
def test_bench_counts_the_kappa_kernels_point_evaluations(monkeypatch, n0, k, levels, block):
    """bench/kernels.py times the kappa stage over as many point evaluations as the kernel makes: its
    count is the one the kernel (run here as plain Python, its stage counted) really makes."""
    from bench import kernels as bench_kernels
    from subdivstudio.schemes import fused

    stage = getattr(fused._kappa_stage, "py_func", fused._kappa_stage)
    made = []

    def counted(x, y, off, u, v, count, w):
        made.append(count)
        stage(x, y, off, u, v, count, w)

    monkeypatch.setattr(fused, "_kappa_stage", counted)
    t = np.linspace(0, 2 * np.pi, n0, endpoint=False)
    F = np.c_[np.cos(t), np.sin(t)] * 0.5
    out = np.empty((n0 << levels, 2))
    fused.kappa_levels(F, k, levels, 0, len(out), out, block, 1.0)
    assert sum(made) == bench_kernels.kappa_evaluations(n0, k, levels, block)
