"""Min-max decimation of big curves for drawing (app.decimate): the extremes and ends survive exactly."""

import numpy as np

from subdivstudio.app.decimate import minmax_indices, pixel_budget


def test_small_curves_are_drawn_whole():
    assert np.array_equal(minmax_indices(500, [np.zeros(500)], 2048), np.arange(500))


def test_extremes_and_ends_are_kept_within_budget(rng):
    n = 1_000_003
    k = np.cumsum(rng.normal(size=n))
    k[123457] = 1e6  # an isolated spike must survive
    kp = np.gradient(k)
    idx = minmax_indices(n, [k, kp], 4000)
    assert idx[0] == 0 and idx[-1] == n - 1 and np.all(np.diff(idx) > 0)
    assert len(idx) <= 4000 + 2
    assert {int(np.argmax(k)), int(np.argmin(k)), int(np.argmax(kp)), int(np.argmin(kp))} <= set(idx)
    bins = 4000 // 5  # every bin's extremes, not only the global ones
    width = -(-n // bins)
    for b in (0, 17, bins - 1):
        sl = slice(b * width, min(n, (b + 1) * width))
        assert b * width + int(np.argmax(k[sl])) in set(idx)


def test_nan_samples_are_ignored():
    k = np.arange(10000.0)
    k[5000:5100] = np.nan
    idx = minmax_indices(len(k), [k], 100)
    assert not np.isnan(k[idx]).any() and idx[-1] == 9999


def test_pixel_budget_is_a_few_points_per_pixel():
    assert pixel_budget(1000) == 4096  # 3 per pixel, rounded up to a power of two
    assert pixel_budget(10) == 2048 and pixel_budget(1e9) == 60000
