"""The generic refine-and-smooth driver of the generalized Lane-Riesenfeld algorithm.

One subdivision step is ``T F = S^k Z(F, S F)`` (generalized LR paper, eq. 4) for any smoothing operator
S from :mod:`schemes.smoothers`.  Closed polygons wrap around.  Open polygons keep their two end points as
*anchors*; before every application of S the polygon is extended beyond each anchor by ``w`` ghost points
that the smoother samples one-sidedly from its invariant class (``Smoother.ghosts``), outputs that fall
on an anchor are replaced by the anchor, and outputs beyond it are dropped.  An open polygon therefore
carries one bit of state, ``half``: whether its uniform points start at the anchor (``False``) or half a
spacing after it (``True``, after an odd number of smoothing stages).  See ``docs/boundary-rules.md``.
"""

from __future__ import annotations

import numpy as np


def zipper(f: np.ndarray, g: np.ndarray) -> np.ndarray:
    """Z(f, g): interleave, ``Z_{2i} = f_i`` and ``Z_{2i+1} = g_i`` (Section 2).

    ``len(g)`` is ``len(f)`` (closed) or ``len(f) - 1`` (open)."""
    out = np.empty((len(f) + len(g),) + f.shape[1:], dtype=np.result_type(f, g))
    out[0::2] = f
    out[1::2] = g
    return out


# closed polygons --------------------------------------------------------------------------------------


def refine_closed(S, F):
    """R F = Z(F, S F) on a closed polygon."""
    return zipper(F, S.periodic(F))


def step_closed(S, k: int, F):
    """T F = S^k Z(F, S F) on a closed polygon, one operator at a time (eq. 4)."""
    G = refine_closed(S, F)
    for _ in range(k):
        G = S.periodic(G)
    return G


# open polygons ----------------------------------------------------------------------------------------


def open_midpoints(S, F: np.ndarray, half: bool) -> np.ndarray:
    """S applied to the open polygon F at every midpoint of its uniform grid inside [start, end].

    ``half=False``: F is uniform; returns the ``len(F) - 1`` midpoints.  ``half=True``: the uniform points
    are ``F[1:-1]``; returns ``len(F) - 1`` points of which the first and last fall on the anchors and are
    the anchors themselves.
    """
    g = S.w
    U = F[1:-1] if half else F
    left = S.ghosts(F, half, g)[::-1]
    right = S.ghosts(F[::-1], half, g)
    G = S.valid(np.concatenate([left, U, right]))
    if half:
        G[0], G[-1] = F[0], F[-1]
        return G
    return G[1 : len(U)]


def smooth_open(S, F, half: bool):
    """One smoothing stage on an open polygon: returns (G, half') with the anchors kept."""
    mids = open_midpoints(S, F, half)
    if half:
        return mids, False
    return np.concatenate([F[:1], mids, F[-1:]]), True


def refine_open(S, F, half: bool):
    """Z(F, S F) on an open polygon: the result is uniform at half the spacing (half' = False)."""
    mids = open_midpoints(S, F, half)
    if not half:
        return zipper(F, mids), False
    inner = zipper(F[1:-1], mids[1:-1])
    return np.concatenate([F[:1], inner, F[-1:]]), False


def step_open(S, k: int, F, half: bool = False):
    """T F = S^k Z(F, S F) on an open polygon; returns (T F, half')."""
    G, half = refine_open(S, F, half)
    for _ in range(k):
        G, half = smooth_open(S, G, half)
    return G, half


def open_count(n: int, k: int, levels: int) -> int:
    """Number of points after ``levels`` open steps from n points."""
    half = False
    for _ in range(levels):
        m = n - 2 if half else n  # uniform points
        n = (2 * m + 1) if half else (2 * n - 1)
        half = False
        for _ in range(k):
            n = n + 1 if not half else n - 1
            half = not half
    return n
