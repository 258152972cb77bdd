"""Atlas cells verified in exact arithmetic (issue 29: "certified intervals for the dyadic values"):
the four-point family at dyadic w, against an independent computation (the second-difference scheme
built here by numpy polynomial division, the joint spectral radius from all its products up to length
10 by brute force) and against the known exponent 2 of the DD four-point scheme (w = 1/16)."""

import itertools
from fractions import Fraction as F

import numpy as np
import pytest

from subdivstudio import schemes
from subdivstudio.analysis import exact_cells, regularity
from subdivstudio.app import atlas

FOUR = "-w, 0, 1/2+w, 1, 1/2+w, 0, -w"


def brute_force_exponent(w: float, max_len: int = 10) -> float:
    """2 - log2 max_P rho(P)^(1/|P|) over every product of the two second-difference matrices."""
    a = np.array([-w, 0, 0.5 + w, 1, 0.5 + w, 0, -w])
    r, rem = np.polydiv(a * 4, np.polymul([1, 1], [1, 1]))  # 2^2 a(z) / (1+z)^2
    assert np.allclose(rem, 0, atol=1e-15)
    N = len(r) - 1
    T = [
        np.array([[r[2 * i - j + e] if 0 <= 2 * i - j + e < len(r) else 0.0 for j in range(N)] for i in range(N)])
        for e in (0, 1)
    ]
    best = 0.0
    for p in range(1, max_len + 1):
        for word in itertools.product((0, 1), repeat=p):
            P = np.eye(N)
            for e in word:
                P = T[e] @ P
            best = max(best, float(np.abs(np.linalg.eigvals(P)).max()) ** (1 / p))
    return 2 - np.log2(best)


@pytest.mark.parametrize("w", [F(1, 16), F(1, 32), F(1, 64), F(3, 32), F(1, 8), F(3, 16), F(-1, 32)])
def test_dyadic_four_point_cells_are_verified_and_hold_the_independent_exponent(w):
    fam = schemes.family(FOUR, offset=-3)
    c, offset, arity = fam.exact_member(w=w)
    cell = atlas.compute_cell(([str(x) for x in c], offset, arity, atlas.DEFAULT_OPTIONS))
    assert cell["label"] == regularity.VERIFIED
    assert 0 < cell["upper"] - cell["lower"] < 1e-9
    if w == F(1, 16):
        # the DD four-point scheme: Hölder exponent 2 (T_0 has the double eigenvalue 1, a Jordan block,
        # whose products' float eigenvalues are off by 1e-8: the brute force below is no reference there)
        assert cell["lower"] < 2 < cell["upper"]
        return
    ref = brute_force_exponent(float(w))
    # the true exponent lies in the verified interval, and the brute force attains it (the best product
    # is short): it is inside too, to rounding
    assert cell["lower"] - 1e-12 <= ref <= cell["upper"] + 1e-12


def test_only_dyadic_masks_are_verified_by_default_and_all_on_request():
    fam = schemes.family(FOUR, offset=-3)
    c, offset, arity = fam.exact_member(w=F(1, 10))
    item = ([str(x) for x in c], offset, arity)
    default = atlas.compute_cell((*item, atlas.DEFAULT_OPTIONS))
    assert default["label"] == regularity.CERTIFIED
    every = atlas.compute_cell((*item, {**atlas.DEFAULT_OPTIONS, "verify": "all"}))
    assert every["label"] == regularity.VERIFIED
    assert every["lower"] <= default["lower"] <= every["upper"]
    with pytest.raises(ValueError, match="verify must be one of"):
        atlas.compute_cell((*item, {**atlas.DEFAULT_OPTIONS, "verify": "maybe"}))


def test_ternary_cells_are_verified_with_log_base_3():
    fam = schemes.family(
        "-1/18 + mu/6, -1/18 - mu/6, 0, 7/18 - mu/2, 13/18 + mu/2, 1, 13/18 + mu/2, 7/18 - mu/2, 0, "
        "-1/18 - mu/6, -1/18 + mu/6",
        offset=-5,
        arity=3,
    )
    for mu in (F(1, 8), F(0)):
        c, offset, arity = fam.exact_member(mu=mu)
        v = exact_cells.verify(c, offset, arity)
        from subdivstudio.analysis import mary

        h = mary.holder(schemes.make("ternary-4point", mu=mu))
        assert v is not None and v.lower <= h.lower <= v.upper and v.upper - v.lower < 1e-9


def test_the_atlas_of_dyadic_values_is_verified_cell_by_cell(tmp_path):
    fam = schemes.family(FOUR, offset=-3)
    result = atlas.run(fam, [atlas.parse_param("w=0:1/4:9")], workers=1, cache_dir=tmp_path)
    labels = [c["label"] for c in result.cells]
    assert labels == [regularity.VERIFIED] * 9  # w = 0 (r constant) and the eight others by polytope
    again = atlas.run(fam, [atlas.parse_param("w=0:1/4:9")], workers=1, cache_dir=tmp_path)
    assert again.stats["cache_hits"] == 9 and [c["lower"] for c in again.cells] == [c["lower"] for c in result.cells]
