"""Hostile input to the engine (docs/limits.md): scale equivariance from 1e-300 to 1e300, caps checked
before any work, no NaN into LAPACK, complex input refused, and a memory budget that bounds the peak."""

from __future__ import annotations

import time
import tracemalloc

import numpy as np
import pytest

from subdivstudio import schemes
from subdivstudio.schemes import kernels, validate

SCHEMES = [
    ("L", {"k": 3}),
    ("C", {"k": 2}),
    ("DD", {"n": 3, "k": 1}),
    ("kappa", {"k": 2}),
    ("kappa", {"k": 5}),
    ("variational", {"order": 3}),
    ("variational", {"order": 4, "window": 1}),
    ("implicit", {"beta": [-1, 6, -15, 20, -15, 6, -1]}),
]  # E_3 as beta: open polygons too
SCALES = [1e-300, 3e-200, 1e-155, 1e-100, 7e-8, 1.0, 3e7, 1e100, 2e155, 1e200, 1e300]


def uneven_circle(n=9, closed=True, radius=1.0):
    t = np.linspace(0, 2 * np.pi if closed else 4.0, n, endpoint=not closed)
    t = t + 0.2 * np.sin(3 * t)
    return radius * np.c_[np.cos(t), np.sin(t)]


@pytest.fixture(params=["numpy", "compiled"])
def path(request, monkeypatch):
    """Both the numpy forms and the compiled kernels (when numba is installed) through the public API."""
    if request.param == "numpy":
        for kern in (kernels.LINEAR, kernels.KAPPA):
            monkeypatch.setattr(kern, "get", lambda: None)
    elif not kernels.AVAILABLE:
        pytest.skip("numba is not installed: no compiled path to test")
    return request.param


@pytest.mark.parametrize("name,params", SCHEMES)
@pytest.mark.parametrize("closed", [True, False])
def test_scale_equivariance(name, params, closed, path):
    """Case 1: subdivide(s P) = s subdivide(P) to rounding for every scheme and s in 1e-300..1e300 (the
    kappa rule gave radii 0.86-0.94 of the true circle at 1e100, and 3.8x from the kernel at 1e155)."""
    s = schemes.make(name, **params)
    P = uneven_circle(9 if closed else 10, closed)
    Q = s.subdivide(P, levels=4, closed=closed)
    for scale in SCALES:
        Qs = s.subdivide(P * scale, levels=4, closed=closed)
        err = np.abs(Qs / scale - Q).max()
        assert err <= 1e-13 * np.abs(Q).max(), (scale, err)


@pytest.mark.parametrize("scale", [1e-300, 1e-100, 1e100, 1e155, 1e300])
def test_kappa_reproduces_circles_at_every_scale(scale, path):
    """The circle-preserving rule keeps points of a circle of radius 1e-300..1e300 on that circle."""
    P = uneven_circle(8, True, radius=scale)
    for closed in (True, False):
        Q = schemes.make("kappa", k=2).subdivide(P if closed else P[:6], levels=4, closed=closed)
        r = np.hypot(Q[:, 0] / scale, Q[:, 1] / scale)
        assert np.abs(r - 1).max() < 1e-13


def test_results_beyond_float_range_are_refused():
    """Interpolatory rules overshoot the control points: near the largest float the curve would leave
    float64, which is an error (never inf, never a silently different curve)."""
    P = np.array([[0, 0], [1, 1.7e308], [2, 1.7e308], [3, 0]])  # the four-point rule: 9/8 of 1.7e308
    with pytest.raises(ValueError, match="float64 range"):
        schemes.make("C", k=0).subdivide(P, levels=3)
    Q = schemes.make("L", k=1).subdivide(P, levels=3)  # averaging stays inside: fine
    assert np.isfinite(Q).all() and np.abs(Q).max() <= np.abs(P).max()


def test_kappa_3d_with_overflowing_sums_never_reaches_the_svd():
    """3-D kappa points whose sums overflow never hand NaN to np.linalg.svd (which would never return):
    the points are normalised first; planar ones refine, and the result stays planar."""
    a = 1.5e308
    P = np.array([[a, 0, a], [0, a, a], [-a, 0, a], [0, -a, a], [a / 2, -a / 2, a]])
    t0 = time.monotonic()
    Q = schemes.make("kappa", k=2).subdivide(P, levels=3)
    assert time.monotonic() - t0 < 10
    assert np.isfinite(Q).all() and np.all(Q[:, 2] == a)
    bad = np.array([[a, 0, a], [0, a, -a], [-a, 0, a], [0, -a, -a]])
    with pytest.raises(ValueError, match="planar"):
        schemes.make("kappa", k=2).subdivide(bad, levels=3)


CAPPED = [
    ("DD", {"n": 10**4, "k": 1}, "n = 10000"),
    ("DD", {"n": 3, "k": 10**6}, "k = 1000000"),
    ("C", {"k": 10**18}, "k = 1000000000000000000"),
    ("variational", {"order": 10**6}, "order"),
    ("variational", {"order": 3000}, "order"),
    ("variational", {"order": 3, "window": 10**4}, "window"),
    ("variational", {"order": 3, "window": 100000}, "window"),
    ("L", {"k": 2**70}, "k"),
    ("implicit", {"beta": [1.0] + [0.0] * 9999 + [-2.0] + [0.0] * 9999 + [1.0]}, "beta"),
]


@pytest.mark.parametrize("name,params,what", CAPPED)
def test_parameter_caps_are_checked_before_any_work(name, params, what):
    """Case 2: each of these hung or passed 8 GB; now each is a ValueError naming the cap, at once."""
    t0 = time.monotonic()
    with pytest.raises(ValueError, match=f"{what}.*over the cap"):
        schemes.make(name, **params)
    assert time.monotonic() - t0 < 1.0


@pytest.mark.parametrize(
    "name,params",
    [
        ("kappa", {"k": True}),
        ("L", {"k": False}),
        ("DD", {"n": True, "k": 1}),
        ("variational", {"order": True}),
        ("C", {"k": np.bool_(True)}),
    ],
)
def test_booleans_are_not_integer_parameters(name, params):
    """``make("kappa", k=True)`` built the k = 1 scheme: a slip taken as a value.  A wrong type: TypeError."""
    with pytest.raises(TypeError, match=r"must be an integer, got (np\.)?(True|False)_? \(a bool\)"):
        schemes.make(name, **params)
    with pytest.raises(TypeError, match=r"levels must be an integer, got True \(a bool\)"):
        schemes.make("L", k=1).subdivide(uneven_circle(8, True), levels=True)


def test_caps_admit_their_largest_value():
    """At the caps the schemes still work (the caps are limits, not broken values)."""
    caps = validate.CAPS
    P = uneven_circle(2 * caps["n"] + 2, True)
    for name, params in [
        ("DD", {"n": caps["n"], "k": 2}),
        ("C", {"k": caps["k"]}),
        ("variational", {"order": caps["order"]}),
        ("variational", {"order": 8, "window": caps["window"]}),
    ]:
        Q = schemes.make(name, **params).subdivide(P, levels=2)
        assert Q.shape == (len(P) * 4, 2) and np.isfinite(Q).all()
    with pytest.raises(ValueError, match="levels = 41 is over the cap of 40"):
        schemes.make("L", k=1).subdivide(P, levels=41)
    with pytest.raises(ValueError, match="memory budget"):
        schemes.make("L", k=1).subdivide(P, levels=40)


def test_huge_and_complex_inputs_are_refused():
    """Case 6/7: a 400-digit integer coordinate is an error (was OverflowError, a ValueError: a value too
    large); complex arrays are refused (they were accepted with the imaginary part dropped and a warning),
    a TypeError as numpy's own for a wrong type."""
    s = schemes.make("L", k=1)
    with pytest.raises(ValueError, match="too large for a float64"):
        s.subdivide([[10**400, 0], [1, 0], [0, 1]], levels=1)
    with pytest.raises(TypeError, match="real numbers"):
        s.subdivide(np.array([[1 + 2j, 0], [1, 0], [0, 1]]), levels=1)
    with pytest.raises(TypeError, match="real numbers"):
        s.subdivide([[1 + 2j, 0], [1, 0], [0, 1]], levels=1)
    with pytest.raises(ValueError, match="real numbers"):
        schemes.make("implicit", beta=np.array([1, -2, 1], dtype=complex))


# memory ----------------------------------------------------------------------------------------------

PEAK_CASES = [(n, p, c, d) for n, p in SCHEMES for c in (True, False) for d in ((2, 3) if n != "kappa" else (2, 3))]


def _polygon(name, closed, d, n=64):
    P = uneven_circle(n, closed)
    if d == 3:
        P = np.c_[P, np.zeros(len(P))] @ np.array([[1, 0, 0], [0, 0.6, 0.8], [0, -0.8, 0.6]])
        if name != "kappa":
            P[:, 2] += 0.1 * np.cos(np.arange(len(P)))
    return P


@pytest.mark.parametrize("name,params,closed,d", PEAK_CASES)
def test_memory_budget_bounds_the_peak(name, params, closed, d, monkeypatch):
    """Case 5: with a budget B, the largest request subdivide accepts peaks (tracemalloc, numpy forms)
    within B, and the next level is refused before any work.  (Open local variational peaked at 2.1x
    the 2 GiB budget, open kappa 1.9x, closed variational/implicit 1.5x.)"""
    for kern in (kernels.LINEAR, kernels.KAPPA):
        monkeypatch.setattr(kern, "get", lambda: None)
    budget = 24 * 2**20
    monkeypatch.setattr(validate, "_budget", budget)
    s = schemes.make(name, **params)
    P = _polygon(name, closed, d)
    levels = 0
    while True:
        try:
            validate.check_budget(s.output_count(len(P), levels + 1, closed), d, s.peak_copies_for(closed))
        except ValueError:
            break
        levels += 1
    s.subdivide(P, levels=1, closed=closed)  # caches (Lagrange weights ...) outside the count
    tracemalloc.start()
    try:
        Q = s.subdivide(P, levels=levels, closed=closed)
        peak = tracemalloc.get_traced_memory()[1]
    finally:
        tracemalloc.stop()
    assert Q.nbytes * 2 > budget / s.peak_copies_for(closed)  # the test is near the budget ...
    assert peak <= budget, (peak / budget, peak / Q.nbytes)  # ... and the peak within it
    with pytest.raises(ValueError, match="memory budget"):
        s.subdivide(P, levels=levels + 1, closed=closed)


def test_curve_measures_are_scale_covariant():
    """Found by the fuzz test: refine -o x.vtp of a curve at 1e100 wrote curvature from overflowing
    squares (numpy's 'overflow encountered').  kappa(sQ) = kappa(Q)/s, lengths scale by s."""
    from subdivstudio.analysis import curves

    Q = uneven_circle(40, True, radius=3.0)
    k, L, r = curves.curvature(Q, closed=True), curves.edge_lengths(Q, closed=True), curves.isoperimetric_ratio(Q)
    for scale in SCALES:
        Qs = Q * scale
        with np.errstate(over="raise", invalid="raise"):
            assert np.abs(curves.curvature(Qs, closed=True) * scale - k).max() < 1e-13 * np.abs(k).max()
            assert np.abs(curves.edge_lengths(Qs, closed=True) / scale - L).max() < 1e-14 * L.max()
            assert abs(curves.isoperimetric_ratio(Qs) - r) < 1e-14 * r


RSS_PROBE = r"""
import resource, sys, numpy as np
from subdivstudio import schemes
from subdivstudio.schemes import kernels, validate
budget = int(sys.argv[1])
schemes.set_memory_budget(budget)
kernels.warm_up()                                  # every kernel compiled (usable() means all of them)
out = []
for name, params in [(sys.argv[2], {"k": 3})]:
    s = schemes.make(name, **params)
    t = np.linspace(0, 2 * np.pi, 64, endpoint=False)
    P = np.c_[np.cos(t), np.sin(t)]
    s.subdivide(P, levels=3)                       # compile before the baseline
    levels = 0
    while True:
        try:
            validate.check_budget(s.output_count(64, levels + 1, True), 2, s.peak_copies_for(True))
        except ValueError:
            break
        levels += 1
    base = resource.getrusage(resource.RUSAGE_SELF).ru_maxrss * 1024
    import gc; gc.collect()
    Q = s.subdivide(P, levels=levels)
    peak = resource.getrusage(resource.RUSAGE_SELF).ru_maxrss * 1024
    out.append((name, kernels.usable(), Q.nbytes, peak - base))
    del Q
print(out)
"""


def test_compiled_kernels_stay_within_the_budget():
    """Case 5 for the compiled path (numba's allocations are not seen by tracemalloc): the growth of the
    peak RSS of a fresh process stays within the budget at the largest request it accepts."""
    import ast
    import subprocess
    import sys

    if not kernels.AVAILABLE:
        pytest.skip("numba is not installed: no compiled path")
    budget = 192 * 2**20
    for scheme in ("kappa", "L", "C"):  # one fresh process each: the peak RSS is per process
        r = subprocess.run(
            [sys.executable, "-c", RSS_PROBE, str(budget), scheme], capture_output=True, text=True, timeout=600
        )
        assert r.returncode == 0, r.stderr
        for name, compiled, nbytes, grown in ast.literal_eval(r.stdout.strip().splitlines()[-1]):
            assert compiled
            assert nbytes * 2 * 5 > budget  # near the budget (one more level is refused)
            assert grown <= budget, (name, grown / budget)
