import numpy as np
import pytest

from subdivstudio import schemes
from subdivstudio.analysis import basis, regularity, shrinkage, tables
from subdivstudio.analysis.linear import factored_symbol
from subdivstudio.analysis.progress import Cancelled


@pytest.mark.parametrize("k", range(5))
def test_support_widths(k):
    assert basis.support_width(schemes.make("L", k=k)) == k + 2
    assert basis.support_width(schemes.make("C", k=k)) == 3 * k + 6
    for name in ("L", "C"):
        s = schemes.make(name, k=k)
        assert basis.effective_support(s, 0) == basis.support_width(s)


@pytest.mark.parametrize("k", range(4))
def test_basis_function_partition_of_unity_and_centre(k):
    for name in ("L", "C"):
        s = schemes.make(name, k=k)
        u, phi = basis.basis_function(s, levels=9)
        h = 2.0**-9
        assert abs(phi.sum() * h - 1) < 1e-12  # integral of phi = 1
        assert abs((u * phi).sum() * h) < 1e-12  # centred on its control point
        assert np.abs(phi[np.abs(u) > basis.support_width(s) / 2 + h]).max(initial=0) == 0


def test_L_basis_is_the_cardinal_bspline():
    from scipy.interpolate import BSpline

    for k in range(4):
        u, phi = basis.basis_function(schemes.make("L", k=k), levels=10)
        d = k + 1
        ref = BSpline.basis_element(np.arange(d + 2) - (d + 1) / 2, extrapolate=False)(u)
        ref = np.nan_to_num(ref)
        assert np.abs(phi - ref).max() < 2e-3 * (1 + (k == 0))


def test_effective_support_C_more_compact_than_L_at_tau_01():
    """Section 4.2: sigma_C(0.1) < sigma_L(0.1) for all k."""
    for k in range(6):
        assert basis.effective_support(schemes.make("C", k=k), 0.1) < basis.effective_support(
            schemes.make("L", k=k), 0.1
        )


def test_reproduction_degrees():
    for k in range(4):
        assert basis.reproduction_degree(schemes.make("L", k=k)) == 1
        assert basis.reproduction_degree(schemes.make("C", k=k)) == 3
        for n in range(1, 5):
            assert basis.reproduction_degree(schemes.make("DD", n=n, k=k)) == 2 * n - 1
    assert basis.reproduction_degree(schemes.make("variational", order=4, window=1)) == 3


def test_circle_reproduction_kappa_only():
    assert basis.circle_reproduction_error(schemes.make("kappa", k=3)) < 1e-12
    assert basis.circle_reproduction_error(schemes.make("C", k=3)) > 1e-4


def test_shrinkage():
    assert 1 - shrinkage.subdominant(schemes.make("C", k=0), n=8) < 0.01
    for n in (4, 8, 16):
        lam = shrinkage.eigenvalues(schemes.make("L", k=1), n)
        j = np.arange(n)
        assert np.allclose(lam, 0.5 * (1 + np.exp(2j * np.pi * j / n)))
        lc = shrinkage.eigenvalues(schemes.make("C", k=1), n)
        w = np.exp(2j * np.pi * j / n)
        assert np.allclose(lc, (-1 / w + 9 + 9 * w - w**2) / 16)
        assert shrinkage.subdominant(schemes.make("C", k=2), n) > shrinkage.subdominant(schemes.make("L", k=2), n)
    assert shrinkage.stage_shrinkage(schemes.make("L", k=3), 8) == pytest.approx(np.cos(np.pi / 8) ** 3)
    with pytest.raises(ValueError, match="non-linear"):
        shrinkage.subdominant(schemes.make("kappa", k=1))


@pytest.mark.parametrize("k", range(5))
def test_table1_reproduced_and_certified(k):
    support, t7, lo, up, cls = tables.GLR_TABLE1[k]
    h = regularity.holder(schemes.make("C", k=k))
    assert round(h.upper, 3) == up  # the paper's upper bounds, to its digits
    assert h.lower >= lo  # at least as high as the paper's lower bounds
    assert h.exact and h.lower == h.upper  # certified by an invariant polytope
    assert h.theorem7 == pytest.approx(k + 4 - np.log2(3 * 1.5**k + 1)) and round(h.theorem7, 3) == t7
    assert h.one_step == pytest.approx(h.theorem7)  # Theorem 7 is the one-step bound
    assert h.m == k + 4 and h.continuity == cls


@pytest.mark.parametrize("k", range(6))
def test_L_regularity_is_k_plus_1(k):
    h = regularity.holder(schemes.make("L", k=k))
    assert h.lower == h.upper == k + 1 and h.exact


def test_dd_and_local_variational_regularity():
    h = regularity.holder(schemes.make("DD", n=3, k=0))  # the 6-point DD scheme: known 2.830
    assert h.exact and round(h.lower, 3) == 2.830
    h4 = regularity.holder(schemes.make("variational", order=4, window=1))
    assert h4.exact and abs(h4.lower - 2.0) < 1e-12  # = the four-point scheme
    for n in range(1, 6):  # certified exact for every DD n <= 5, k <= 4
        for k in range(5):
            h = regularity.holder(schemes.make("DD", n=n, k=k))
            assert h.exact and h.lower == h.upper, (n, k, h.notes)
    known = {3: 2.830, 4: 3.551, 5: 4.194}  # Daubechies-Lagarias values of the 2n-point DD
    for n, val in known.items():
        assert round(regularity.holder(schemes.make("DD", n=n, k=0)).lower, 3) == val
    for n in range(3, 6):  # smoothness rises with k (paper's conclusion)
        up = [regularity.holder(schemes.make("DD", n=n, k=k), certify=False).upper for k in range(3)]
        assert up[0] < up[1] < up[2]


def test_rioul_bound_rises_with_L():
    s = schemes.make("C", k=2)
    m, r = factored_symbol(s)
    vals = [m - np.log2(regularity.iterated_norm(r, L)) / L for L in (1, 4, 8, 12)]
    assert vals[0] == pytest.approx(regularity.theorem7_bound(2))
    assert all(a <= b + 1e-12 for a, b in zip(vals, vals[1:]))
    assert vals[-1] < 3.2391 < vals[-1] + 0.05


def test_progress_and_cancel():
    seen = []
    regularity.holder(schemes.make("C", k=2), progress=lambda f, msg: seen.append(f))
    assert seen and 0 <= min(seen) and max(seen) <= 1
    with pytest.raises(Cancelled):
        regularity.holder(schemes.make("C", k=2), cancel=lambda: True)


def test_nonlinear_has_no_regularity():
    with pytest.raises(ValueError, match="non-linear"):
        regularity.holder(schemes.make("kappa", k=2))


def test_fft_convolve_is_scipy_signal_fftconvolve_to_the_bit():
    """regularity.fft_convolve (the Rioul bound's long products, without importing scipy.signal) computes
    what scipy.signal.fftconvolve does, bit for bit, and the convolution to rounding."""
    from scipy.signal import fftconvolve

    rng = np.random.default_rng(7)
    for n, m in [(1, 1), (5, 3), (1000, 4097), (12345, 777), (2, 100001)]:
        a, b = rng.standard_normal(n), rng.standard_normal(m)
        got = regularity.fft_convolve(a, b)
        assert np.array_equal(got, fftconvolve(a, b))
        if n * m < 1e7:
            assert np.allclose(got, np.convolve(a, b), rtol=0, atol=1e-12 * np.abs(a).sum() * np.abs(b).sum())
