"""The .vtp point arrays computed block by block (app.curve_arrays) equal the whole-curve rules."""

import numpy as np
import pytest

from subdivstudio.analysis import curves
from subdivstudio.app.curve_arrays import vtp_arrays


@pytest.mark.parametrize("closed", [True, False])
@pytest.mark.parametrize("dim", [2, 3])
def test_blocks_give_the_whole_curves_values(closed, dim):
    rng = np.random.default_rng(dim + 2 * closed)
    t = np.linspace(0, 2 * np.pi, 997, endpoint=False)
    Q = np.c_[np.cos(t), np.sin(3 * t), np.sin(2 * t)][:, :dim] + 1e-3 * rng.normal(size=(997, dim))
    got = vtp_arrays(Q, closed, block=50)  # 20 blocks, the last one short
    assert np.array_equal(got["curvature"], curves.curvature(Q, closed=closed), equal_nan=True)
    if dim == 3:
        assert np.array_equal(got["torsion"], curves.torsion(Q, closed=closed), equal_nan=True)
    else:
        assert set(got) == {"curvature"}
