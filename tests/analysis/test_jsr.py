"""analysis.jsr takes any number of matrices, not only two."""

import numpy as np
import pytest

from subdivstudio.analysis import jsr


def test_three_matrices_including_2I():
    A = np.array([[1.0, 1], [0, 1]]) / 2
    B = np.array([[1.0, 0], [1, 1]]) / 2
    pb = jsr.product_bounds([A, B, 2 * np.eye(2)], max_len=5)
    assert pb.rho_low == pytest.approx(2.0) and pb.rho_high == pytest.approx(2.0) and pb.word == (2,)
    two = jsr.product_bounds([A, B], max_len=8)
    assert two.rho_low == pytest.approx((1 + 5**0.5) / 4)  # rho(AB)^(1/2): the golden ratio / 2


def test_single_and_many_matrices_and_bad_input():
    rng = np.random.default_rng(0)
    M = rng.standard_normal((4, 4))
    pb = jsr.product_bounds([M], max_len=4)
    assert pb.rho_low == pytest.approx(jsr.spectral_radius(M))
    Ts = [rng.standard_normal((3, 3)) for _ in range(4)]
    pb = jsr.product_bounds(Ts, max_len=3)
    assert pb.rho_low >= max(jsr.spectral_radius(t) for t in Ts) - 1e-12
    assert pb.rho_low <= pb.rho_high
    assert max(pb.word) <= 3
    with pytest.raises(ValueError, match="square"):
        jsr.product_bounds([np.eye(2), np.eye(3)])
    with pytest.raises(ValueError, match="at least one"):
        jsr.product_bounds([])
