"""Masks as numbers, not floats (schemes.rational, schemes.sum_rules, schemes.from_mask): exact parsing,
exact normalisation, the nearest mask meeting the sum rules, and the Hölder exponents that follow,
checked against closed forms and independent numpy computations."""

from decimal import Decimal
from fractions import Fraction
from math import comb, log2, sqrt

import numpy as np
import pytest

from subdivstudio import schemes
from subdivstudio.analysis import regularity
from subdivstudio.schemes.mask import exact_mask
from subdivstudio.schemes.rational import parse_coefficients
from subdivstudio.schemes.sum_rules import exact_factor


def test_coefficients_are_read_exactly():
    c, floats = parse_coefficients("-1/16, 0.1, 1e-3, 123456789012345678901234567890, 0.5/3")
    assert (
        c == [Fraction(-1, 16), Fraction(1, 10), Fraction(1, 1000), 123456789012345678901234567890, Fraction(1, 6)]
        and not floats
    )
    c, floats = parse_coefficients([0.1, np.float32(0.1), Decimal("0.1"), Fraction(1, 3), 2**80, np.int64(7)])
    assert c[0] == Fraction(0.1) != Fraction(1, 10) and c[1] == Fraction(float(np.float32(0.1)))
    assert c[2:] == [Fraction(1, 10), Fraction(1, 3), 2**80, 7] and floats
    for bad, err in (
        ("1e100000", ValueError),
        ("1/0", ValueError),
        ("2**3", ValueError),
        ([True, 1], TypeError),
        ([1, 1j], TypeError),
        ([float("nan"), 1], ValueError),
    ):
        with pytest.raises(err):
            parse_coefficients(bad)


def test_normalisation_is_exact_and_non_dyadic_masks_keep_their_factors():
    s = schemes.from_mask("1,3,4,3,1", -2)  # (1+z)^2 (1+z+z^2), divided by 6
    assert s.exact.coeffs == tuple(Fraction(x, 6) for x in (1, 3, 4, 3, 1)) and not s.exact.projected
    h = regularity.holder(s)
    # r = (2/3)(1+z+z^2); the product T0 T1 attains the JSR: rho(T0 T1) = (12 + sqrt 80) / 18
    assert h.m == 2 and h.lower == pytest.approx(2 - log2((1 + sqrt(5)) / 3), abs=1e-9) and h.continuity == 1
    f = schemes.from_mask(np.array([1, 3, 4, 3, 1]) / 6, -2)  # floats: 1/6 is not a float
    assert f.exact.projected and f.exact.rules == 2 and 0 < f.exact.distance < 1e-16
    assert "nearest mask with 2 sum rules, distance" in f.exact.note
    hf = regularity.holder(f)
    assert hf.lower == pytest.approx(h.lower, abs=1e-12) and f.exact.note in hf.notes


def test_integers_beyond_2_53():
    s = schemes.from_mask([comb(59, i) for i in range(60)], -29)  # the degree-58 B-spline
    assert max(comb(59, i) for i in range(60)) > 2**53 and not s.exact.projected
    h = regularity.holder(s)
    assert h.m == 59 and h.lower == h.upper == 58.0


def _deflate(c, m):
    """numpy's own division by ((1+z)/2)^m (highest power first for polydiv); remainder ~ rounding."""
    q = np.asarray(c, float)[::-1]
    for _ in range(m):
        q, rem = np.polydiv(q, [0.5, 0.5])
        assert np.abs(rem).max() < 1e-12
    return q[::-1]


def _rho(r, word):
    N = len(r) - 1
    T = [
        np.array([[r[2 * i - j + e] if 0 <= 2 * i - j + e < len(r) else 0.0 for j in range(N)] for i in range(N)])
        for e in (0, 1)
    ]
    P = np.eye(N)
    for e in word:
        P = T[e] @ P
    return np.abs(np.linalg.eigvals(P)).max() ** (1 / len(word)), T


def _best_product(T, length=8):
    from itertools import product

    best = 0.0
    for L in range(1, length + 1):
        for w in product((0, 1), repeat=L):
            P = np.eye(len(T[0]))
            for e in w:
                P = T[e] @ P
            best = max(best, np.abs(np.linalg.eigvals(P)).max() ** (1 / L))
    return best


@pytest.mark.parametrize("name", ["D4", "D6", "four-point w=0.1"])
def test_irrational_masks_from_floats(name):
    r3, r10 = sqrt(3), sqrt(10)
    a = sqrt(5 + 2 * r10)
    masks = {
        "D4": ([1 + r3, 3 + r3, 3 - r3, 1 - r3], 4, 0, 2),  # Daubechies' orthogonal filters,
        "D6": (
            [
                1 + r10 + a,
                5 + r10 + 3 * a,
                10 - 2 * r10 + 2 * a,
                10 - 2 * r10 - 2 * a,  # closed form
                5 + r10 - 3 * a,
                1 + r10 - a,
            ],
            16,
            0,
            3,
        ),
        "four-point w=0.1": ([-0.1, 0, 0.6, 1, 0.6, 0, -0.1], 1, -3, 2),
    }
    c, den, offset, m = masks[name]
    c = np.array(c) / den
    s = schemes.from_mask(c, offset)
    h = regularity.holder(s)
    assert h.m == m and s.exact.rules == m and s.exact.distance < 1e-15 and h.exact
    r = _deflate(c, m)
    rho, T = _rho(r, h.smp)
    assert h.lower == pytest.approx(m - log2(rho), abs=1e-9)
    assert _best_product(T) <= rho * (1 + 1e-12)  # no product up to length 8 beats it
    if name == "D4":
        assert h.lower == pytest.approx(2 - log2(1 + r3), abs=1e-12)


def test_the_exponent_moves_continuously_with_the_mask():
    b = np.array([0, 1, 4, 6, 4, 1, 0]) / 8.0  # cubic B-spline, C^2, exponent 3
    v = np.convolve([1, 4, 6, 4, 1], [1, -2, 1]) / 8.0  # keeps all four sum rules
    for eps in (1e-8, 1e-6, 1e-4):
        s = schemes.from_mask(b + eps * v, -3)
        h = regularity.holder(s)
        exact_input = [Fraction(x) + Fraction(eps) * Fraction(y) for x, y in zip(b, v)]
        he = regularity.holder(schemes.from_mask(exact_input, -3, tol=0))
        assert h.m == he.m == 4 and abs(h.lower - he.lower) < 1e-9
        # r(z) = 2 + 2 eps (z^-1 - 2 + z) up to a shift: T_0 and T_1 have the eigenvalue 2 - 4 eps
        assert h.lower == pytest.approx(3 - log2(1 - 2 * eps), abs=1e-9) and h.lower > 3


BUILTIN = [
    ("L", {"k": 0}),
    ("L", {"k": 3}),
    ("L", {"k": 60}),
    ("C", {"k": 0}),
    ("C", {"k": 2}),
    ("C", {"k": 4}),
    ("DD", {"n": 1, "k": 2}),
    ("DD", {"n": 3, "k": 0}),
    ("DD", {"n": 4, "k": 4}),
    ("DD", {"n": 5, "k": 1}),
    ("DD", {"n": 8, "k": 0}),
    ("variational", {"order": 3, "window": 1}),
    ("variational", {"order": 5, "window": 2}),
]


@pytest.mark.parametrize("name,p", BUILTIN)
def test_round_trip_of_builtin_masks(name, p):
    s = schemes.make(name, **p)
    h = regularity.holder(s)
    m = s.mask()
    for t in (schemes.from_mask(m), schemes.from_mask(m.coeffs, m.offset)):
        ht = regularity.holder(t)
        assert ht.m >= h.m - (name == "variational") and ht.lower == pytest.approx(h.lower, abs=1e-6)
        assert ht.upper == pytest.approx(h.upper, abs=1e-6)
    if m.exact is not None:
        assert not schemes.from_mask(m).exact.projected
        assert np.array_equal(m.coeffs, [float(x) for x in m.exact])


def test_refusals_print_exact_sums():
    with pytest.raises(ValueError, match="even coefficients sum to 2 and its odd ones to 4"):
        schemes.from_mask("1,2,3", -1)
    with pytest.raises(ValueError, match="sum to 1/3 and its odd ones to 2/3"):
        schemes.from_mask("1/3, 1/3, 1/3", -1)


def test_arity_is_part_of_the_exact_representation():
    e = exact_mask("1, 3, 6, 7, 6, 3, 1", -3, arity=3)  # ((1+z+z^2)/3)^3 times 3: the ternary spline
    assert e.arity == 3 and e.coeffs[0] == Fraction(1, 9) and e.rules == 3 and e.factored() == (3, [3])
    assert exact_factor([1, 2, 1], 2) == (2, [4])
    with pytest.raises(ValueError, match="phases .* sum to"):
        exact_mask("1, 1, 2", 0, arity=3)
    t = schemes.from_mask("1, 3, 6, 7, 6, 3, 1", -3, arity=3)  # built on the same representation
    assert t.mask().exact == e.coeffs
