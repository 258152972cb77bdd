"""schemes.from_mask / scheme.mask(): any linear binary scheme, checked against scipy.signal.upfirdn,
PyWavelets and the built-in schemes."""

import numpy as np
import pytest
from scipy.signal import upfirdn

from subdivstudio import schemes
from subdivstudio.analysis import basis, mask_analysis, regularity


def test_from_mask_rebuilds_the_builtin_schemes():
    f = np.random.default_rng(3).random((11, 2))
    for s in (schemes.make("C", k=2), schemes.make("DD", n=3, k=1), schemes.make("L", k=3)):
        m = s.mask()
        t = schemes.from_mask(m.coeffs, m.offset)
        assert np.abs(t.subdivide(f, levels=3) - s.subdivide(f, levels=3)).max() < 1e-13
        assert regularity.holder(t).upper == pytest.approx(regularity.holder(s).upper, abs=1e-10)
        assert basis.reproduction_degree(t) == basis.reproduction_degree(s)
        assert schemes.make(t.name, **t.params) == t


@pytest.mark.parametrize("name,p", [("C", {"k": 1}), ("DD", {"n": 2, "k": 0}), ("L", {"k": 2})])
def test_mask_is_upfirdn(name, p):
    s = schemes.make(name, **p)
    m = s.mask()
    f = np.random.default_rng(1).random(40)
    y = upfirdn(m.coeffs, f, up=2)  # y[n] = (T f)_(n + offset) for a bi-infinite f
    Q = s.step(f[:, None], closed=True)[:, 0]
    n = np.arange(len(y))
    i = n + m.offset
    inner = (n >= len(m.coeffs)) & (i < 80 - len(m.coeffs)) & (i >= 0)
    assert inner.sum() > 40 and np.abs(y[inner] - Q[i[inner]]).max() < 1e-14


def test_linear_scheme_is_pywavelets_bior22():
    pywt = pytest.importorskip("pywt")
    w = pywt.Wavelet("bior2.2")
    m = schemes.make("L", k=0).mask()
    rec = np.trim_zeros(np.array(w.rec_lo))
    assert np.allclose(m.rec_lo, rec, atol=1e-15)  # the filter bank's reconstruction low-pass
    phi_d, psi_d, phi_r, psi_r, x = w.wavefun(level=8)
    u, phi = basis.basis_function(schemes.make("L", k=0), levels=8)
    xr = x - x[np.argmax(phi_r)]
    assert np.abs(np.interp(u, xr, phi_r) - phi).max() < 1e-12
    f = np.random.default_rng(2).random(30)
    bank = [list(w.dec_lo), list(w.dec_hi), [0.0, *m.rec_lo, 0.0, 0.0], list(w.rec_hi)]
    y = pywt.upcoef("a", f, pywt.Wavelet("L0", filter_bank=bank), level=1)  # PyWavelets' synthesis
    z = upfirdn(m.coeffs, f, up=2) / np.sqrt(2)
    err = min(np.abs(y[2:-2] - z[j : j + len(y) - 4]).max() for j in range(len(z) - len(y) + 5))
    assert err < 1e-14


def test_cubic_bspline_mask_report():
    s = schemes.from_mask("1,4,6,4,1", -2)
    r = mask_analysis.report(s)
    assert r["mask"]["coeffs"] == [0.125, 0.5, 0.75, 0.5, 0.125]
    assert r["one_plus_z_factors"] == 4 and r["reproduction_degree"] == 1
    assert r["holder"]["lower"] == r["holder"]["upper"] == 3.0 and r["convergent"] is True
    assert r["support"] == {"lo": -2, "hi": 2, "width": 4.0}
    from scipy.interpolate import BSpline

    u = np.array(r["basis_function"]["u"])
    ref = np.nan_to_num(BSpline.basis_element(np.arange(5) - 2.0, extrapolate=False)(u))
    assert np.abs(np.array(r["basis_function"]["phi"]) - ref).max() < 1e-3
    assert r["cycle_bound"]["bound"] == pytest.approx(4.0)


@pytest.mark.parametrize(
    "coeffs,match",
    [
        ([1, 2, 3], "no factor \\(1\\+z\\)"),
        ([1, float("inf"), 1], "finite"),
        ([float("nan"), 1, 1], "finite"),
        ("a,b", "cannot read"),
        ([1], "at least 2"),
        ([-0.5, 0, 1, 1, 1, 0, -0.5], "does not converge"),
    ],
)
def test_bad_masks(coeffs, match):
    with pytest.raises(ValueError, match=match):
        schemes.from_mask(coeffs, -3)


def test_global_scheme_has_no_finite_mask_and_open_polygons_refused():
    with pytest.raises(ValueError, match="infinite"):
        schemes.make("variational", order=3).mask()
    with pytest.raises(ValueError, match="closed polygon"):
        schemes.from_mask([1, 2, 1], -1).subdivide(np.random.default_rng(0).random((5, 2)), levels=1, closed=False)


def test_convergence_check_forms_only_lyndon_words_and_equals_every_product():
    from itertools import product
    from subdivstudio.schemes.mask import MaskScheme, first_difference_growth, lyndon_words

    words = lyndon_words(6)
    assert len(words) == 23 and words[:3] == [(0,), (1,), (0, 1)]
    rng = np.random.default_rng(5)
    for size in (2, 4, 7, 11):
        t = MaskScheme(np.convolve(rng.normal(size=size), [1, 1]), -2).symbol()
        r = t.divide_half_one_plus_z(1e-12).coeffs.real
        N = r.size - 1
        T = [
            np.array([[r[2 * i - j + e] if 0 <= 2 * i - j + e < r.size else 0.0 for j in range(N)] for i in range(N)])
            for e in (0, 1)
        ]
        every = 0.0
        for length in range(1, 7):
            for w in product((0, 1), repeat=length):
                P = np.eye(N)
                for a in w:
                    P = T[a] @ P
                every = max(every, np.abs(np.linalg.eigvals(P)).max() ** (1 / length))
        assert first_difference_growth(t) == pytest.approx(every, rel=1e-9)


def test_mask_length_cap_bounds_the_convergence_check():
    from subdivstudio.schemes.mask import MAX_COEFFS

    dd = schemes.make("DD", n=8, k=16).mask()  # the longest mask of a studio family
    assert len(dd.coeffs) <= MAX_COEFFS < 4097
    assert schemes.from_mask(dd.coeffs, dd.offset).params["offset"] == dd.offset
    with pytest.raises(ValueError, match=f"{MAX_COEFFS + 1} coefficients is too long \\(at most {MAX_COEFFS}\\)"):
        schemes.from_mask([1.0] * (MAX_COEFFS + 1), -3)
