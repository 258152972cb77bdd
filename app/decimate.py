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


#: control-point markers drawn at most (an 11-pixel marker each: more overlap into a band on any screen,
#: and software OpenGL spends about 25 us a marker, 2.5 s a frame at 100,000)
MARKER_BUDGET = 4096
#: control-polygon vertices drawn at most (min-max decimated in x and y, as the curve is in curvature)
POLYGON_BUDGET = 60000


def polygon_indices(P, budget: int = POLYGON_BUDGET, keep=None) -> np.ndarray:
    """Sorted indices of the control polygon's vertices worth drawing: all when ``len(P) <= budget``, else
    :func:`minmax_indices` over the x and y coordinates (the polygon's extent in every bin survives), and
    always ``keep`` (the selected point) with its two neighbours, so that its edges are drawn exactly."""
    P = np.asarray(P, dtype=float)
    n = len(P)
    if n <= budget:
        return np.arange(n)
    idx = minmax_indices(n, [P[:, 0], P[:, 1]], budget)
    return _with_kept(idx, n, keep, (-1, 0, 1))


def marker_indices(n: int, budget: int = MARKER_BUDGET, keep=None) -> np.ndarray:
    """Sorted indices of the control points given a marker: all when ``n <= budget``, else every
    ``ceil(n / budget)``-th point and ``keep`` (the selected point: the one being dragged is seen)."""
    if n <= budget:
        return np.arange(n)
    return _with_kept(np.arange(0, n, -(-n // budget)), n, keep, (0,))


def _with_kept(idx, n, keep, around):
    if keep is None or not 0 <= int(keep) < n:
        return idx
    extra = (int(keep) + np.asarray(around)) % n
    return np.union1d(idx, extra)


class PolygonDecimation:
    """:func:`polygon_indices` of the polygon drawn last, kept bin by bin: when a few points moved (a drag,
    a typed coordinate), only their bins' extremes are found again, not those of a million points."""

    CHANGED_MAX = 64  # more changed points than this: all bins anew

    def __init__(self, budget: int = POLYGON_BUDGET):
        self.budget = int(budget)
        self._P = None
        self._bins = None  # (bins, 5) indices: each bin's first sample, argmin/argmax of x, of y
        self._width = 0

    def indices(self, P, keep=None) -> np.ndarray:
        """The same indices as ``polygon_indices(P, self.budget, keep)``."""
        P = np.asarray(P, dtype=float)
        n = len(P)
        if n <= self.budget:
            self._P = None
            return np.arange(n)
        if self._P is None or self._P.shape != P.shape:
            self._all(P)
        else:
            changed = np.flatnonzero((P != self._P).any(axis=1))
            if len(changed) > self.CHANGED_MAX:
                self._all(P)
            else:
                for b in np.unique(changed // self._width):
                    self._bin(P, int(b))
        self._P = P
        idx = np.unique(np.r_[self._bins.ravel(), n - 1])
        return _with_kept(idx, n, keep, (-1, 0, 1))

    def _all(self, P):
        n = len(P)
        bins = max(1, self.budget // 5)
        self._width = w = -(-n // bins)
        bins = -(-n // w)
        self._bins = np.empty((bins, 5), dtype=np.intp)
        full = (n // w) * w
        starts = np.arange(bins) * w
        self._bins[:, 0] = starts
        for j, col in enumerate((0, 1)):
            block = P[:full, col].reshape(-1, w)
            self._bins[: len(block), 1 + 2 * j] = starts[: len(block)] + block.argmin(axis=1)
            self._bins[: len(block), 2 + 2 * j] = starts[: len(block)] + block.argmax(axis=1)
        if full < n:
            self._bin(P, bins - 1)

    def _bin(self, P, b):
        lo = b * self._width
        seg = P[lo : lo + self._width]
        self._bins[b] = (
            lo,
            lo + seg[:, 0].argmin(),
            lo + seg[:, 0].argmax(),
            lo + seg[:, 1].argmin(),
            lo + seg[:, 1].argmax(),
        )
