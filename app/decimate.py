"""What the views draw of a big curve: never more points than the screen can show, while the full curve
stays the data.  Min-max decimation: the samples are cut into contiguous bins and each bin keeps its
first sample and the samples where the tracked values (curvature) are smallest and largest, so the
extremes of κ and the ends of the curve survive exactly.  Pure numpy (no Qt, no VTK)."""

from __future__ import annotations

import numpy as np


def minmax_indices(n: int, values, budget: int) -> np.ndarray:
    """Sorted indices into ``n`` samples, at most about ``budget`` of them: the first and last sample and,
    in each of ``budget // (1 + 2 * len(values))`` contiguous bins, its first sample and the argmin and
    argmax of every array in ``values`` (NaNs ignored).  All indices when ``n <= budget``."""
    if n <= budget:
        return np.arange(n)
    values = [np.asarray(v, dtype=float) for v in values]
    bins = max(1, int(budget) // (1 + 2 * len(values)))
    width = -(-n // bins)  # ceil
    bins = -(-n // width)
    starts = np.arange(bins) * width
    keep = [starts, np.array([n - 1])]
    pad = bins * width - n
    for v in values:
        lo = np.where(np.isfinite(v), v, np.inf)
        hi = np.where(np.isfinite(v), v, -np.inf)
        lo = np.r_[lo, np.full(pad, np.inf)].reshape(bins, width)
        hi = np.r_[hi, np.full(pad, -np.inf)].reshape(bins, width)
        keep += [starts + lo.argmin(axis=1), starts + hi.argmax(axis=1)]
    idx = np.unique(np.concatenate(keep))
    return idx[idx < n]


def pixel_budget(length_px: float, per_pixel: float = 3.0, floor: int = 2048, cap: int = 60000) -> int:
    """How many curve points are worth drawing for a curve ``length_px`` pixels long on screen (rounded
    up to a power of two, so that small zooms reuse the same decimation)."""
    want = min(cap, max(floor, per_pixel * max(float(length_px), 0.0)))
    return int(min(2 ** int(np.ceil(np.log2(want))), cap))
