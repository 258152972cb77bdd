"""analysis.jsr.product_bounds is the batched analysis.products.product_bounds: the same bounds, words
and ties as the product-by-product loop it replaced (kept here as the independent reference)."""

from fractions import Fraction

import numpy as np
import pytest

from subdivstudio import schemes
from subdivstudio.analysis import jsr, mary, products
from subdivstudio.analysis.progress import Cancelled
from subdivstudio.analysis.regularity import difference_matrices


def loop_bounds(T, max_len):
    """The product-by-product form: a dict of products per length, one eigenvalue call per product."""
    T = [np.asarray(t, float) for t in T]
    N, q = T[0].shape[0], len(T)
    word, best, radii, high = (0,), 0.0, {}, np.inf
    prods = {(): np.eye(N)}
    for p in range(1, max_len + 1):
        nxt = {}
        for w, M in prods.items():
            for e in range(q):
                W = w + (e,)
                P = T[e] @ M
                nxt[W] = P
                if not jsr._is_power(W):
                    rho = jsr.spectral_radius(P) ** (1.0 / p)
                    radii[W] = rho
                    if rho > best * (1 + 1e-12):
                        best, word = rho, W
        prods = nxt
        high = min(high, max(np.abs(P).sum(axis=0).max() for P in prods.values()) ** (1.0 / p))
    ties, seen = [], set()
    for W, rho in sorted(radii.items(), key=lambda kv: len(kv[0])):
        rot = min(W[i:] + W[:i] for i in range(len(W)))
        if rho >= best * (1 - 1e-10) and rot not in seen:
            seen.add(rot)
            ties.append(W)
    return best, word, high, ties


def matrix_sets():
    rng = np.random.default_rng(7)
    yield [rng.standard_normal((3, 3)) for _ in range(2)]
    yield [rng.standard_normal((4, 4)) for _ in range(3)]
    yield [np.array([[1.0, 1.0], [0.0, 1.0]]), np.array([[1.0, 0.0], [1.0, 1.0]])]
    for name, params in (("C", {"k": 2}), ("DD", {"n": 3, "k": 1}), ("L", {"k": 3})):
        s = schemes.make(name, **params)
        _, r = s.symbol().factor_half_one_plus_z(1e-12)
        yield difference_matrices(r)
    fam = schemes.family("-w, 0, 1/2+w, 1, 1/2+w, 0, -w", offset=-3)
    for w in ("1/16", "1/10", "0.123"):
        c, _, m = mary.exact_mask(fam.exact_member(w=w))
        yield mary.difference_matrices(mary.factor(c, m)[1], m)
    c, _, m = mary.exact_mask(schemes.make("ternary-4point", mu=Fraction(1, 11)))
    yield mary.difference_matrices(mary.factor(c, m)[1], m)


@pytest.mark.parametrize("T", list(matrix_sets()))
def test_jsr_product_bounds_are_the_batched_ones_and_the_loops(T):
    a, b = jsr.product_bounds(T, 7), products.product_bounds(T, 7)
    ref = loop_bounds(T, 7)
    assert (a.rho_low, a.word, a.rho_high, a.ties) == (b.rho_low, b.word, b.rho_high, b.ties)
    assert a.word == ref[1] and a.ties == ref[3]
    assert a.rho_low == pytest.approx(ref[0], rel=1e-13) and a.rho_high == pytest.approx(ref[2], rel=1e-13)


def test_batched_bounds_report_progress_and_cancel():
    T = [np.eye(2), np.array([[0.5, 1.0], [0.0, 0.5]])]
    seen = []
    products.product_bounds(T, 4, progress=lambda f, m: seen.append((f, m)))
    assert [m for _, m in seen] == [f"products of length {p}" for p in range(1, 5)]
    assert seen[-1][0] == 1.0
    with pytest.raises(Cancelled):
        jsr.product_bounds(T, 4, cancel=lambda: True)
