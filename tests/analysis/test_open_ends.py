"""Open vs closed smoothness at the ends (analysis.open_ends): cases with known answers and the two
routes (section eigenvalues, decay of differences through the scheme's own open step) against each other."""

import math

import numpy as np
import pytest

from subdivstudio import schemes
from subdivstudio.analysis import open_ends as oe


@pytest.mark.parametrize("n", [2, 3, 4])
def test_dubuc_deslauriers_ends_are_the_one_sided_interpolant(n):
    """DD k = 0 with the one-sided degree 2n-1 rule: near the end the limit is the interpolating
    polynomial, so the section's spectrum is exactly 1, 1/2, ..., 2^-(2n-1) (polynomial germs) and 0."""
    sp = oe.end_spectrum(schemes.make("DD", n=n, k=0))
    assert sp.leak == 0.0
    lead = np.abs(sp.eigenvalues[: 2 * n])
    np.testing.assert_allclose(lead, 2.0 ** -np.arange(2 * n), rtol=0, atol=1e-12)
    assert all(sp.polynomial[: 2 * n])
    assert np.all(np.abs(sp.eigenvalues[2 * n :]) < 1e-10)
    assert math.isinf(sp.end_exponent)


def test_polynomial_sequences_of_the_rule_s_degree_are_invariant_at_the_end():
    """The mirror ghosts sample degree 3 for S_C: cubic data stay cubic up to the end."""
    for k in range(3):
        s = schemes.make("C", k=k)
        n = 3 * 40 + 24
        S = oe.open_step_matrix(s, n)[:40, :40]
        degree, germ = oe.polynomial_germs(S, oe.end_abscissae(s, 48), 1e-9)
        assert degree >= 3
        np.testing.assert_allclose(np.sort(np.abs(germ))[::-1][:4], [1, 0.5, 0.25, 0.125], atol=1e-12)


def test_chaikin_end_is_as_smooth_as_its_interior():
    """L k = 1 (quadratic B-spline): the end exponent is 2, the interior's, so the open limit is C^1."""
    r = oe.open_vs_closed(schemes.make("L", k=1))
    assert r["end_exponent"] == pytest.approx(2.0, abs=1e-9)
    assert r["end_exponent_decay"] == pytest.approx(2.0, abs=1e-6)
    assert r["interior_lower"] == pytest.approx(2.0, abs=1e-9)
    assert r["verdict"] == oe.AGREES


@pytest.mark.parametrize("k", [3, 4])
def test_lane_riesenfeld_ends_with_linear_ghosts_are_c2_only(k):
    """Measured finding (docs/open-ends.md): the mirror ghosts of S_L sample lines, and from k = 3 on the
    end exponent stays at 3 (an eigenvalue 1/8 without a polynomial eigenvector) below the interior k+1."""
    r = oe.open_vs_closed(schemes.make("L", k=k))
    assert r["end_exponent"] == pytest.approx(3.0, abs=1e-9)
    assert r["end_exponent_decay"] == pytest.approx(3.0, abs=1e-4)  # power iteration: error (1/2)^levels
    assert r["interior_lower"] == pytest.approx(k + 1, abs=1e-9)
    assert r["verdict"] == oe.ROUGHER_CLASS and r["end_class"] == 2


@pytest.mark.parametrize(
    "name, kw",
    [
        ("C", {"k": 1}),
        ("C", {"k": 2}),
        ("DD", {"n": 3, "k": 1}),
        ("variational", {"order": 3}),
        ("variational", {"order": 4}),
    ],
)
def test_the_two_routes_agree_on_the_end_exponent(name, kw):
    s = schemes.make(name, **kw)
    sp = oe.end_spectrum(s)
    degree = max(round(a) for a, p in zip(sp.exponents, sp.polynomial) if p)
    dec = oe.end_decay(s, degree=degree)
    assert math.isfinite(sp.end_exponent)
    assert dec.estimate == pytest.approx(sp.end_exponent, abs=5e-3)
    assert sp.drift < 1e-5


def test_section_of_a_global_scheme_is_widened_until_its_leak_is_negligible():
    sp = oe.end_spectrum(schemes.make("variational", order=5))
    assert sp.leak < 1e-12 and sp.size > 40


@pytest.mark.parametrize("k", [2, 3, 4])
def test_kobbelt_open_and_closed_agree(k):
    """Kobbelt's conjecture after Theorem 6 for E_k: the end exponent exceeds the (proved) interior one."""
    r = oe.open_vs_closed(schemes.make("variational", order=k))
    assert r["verdict"] == oe.AGREES
    assert r["end_exponent"] > r["interior_upper"] + 0.4
    assert r["end_class"] == r["interior_class"]


def test_non_linear_schemes_are_refused_with_a_message():
    with pytest.raises(ValueError, match="linear"):
        oe.end_spectrum(schemes.make("kappa", k=1))
