"""The point arrays a refined curve carries into a .vtp file (curvature; torsion for space curves),
computed block by block: both are local rules (the circle through a vertex and its neighbours; the
Frenet frame of four consecutive points), so a block with a few neighbours on each side gives its
values exactly, and the temporaries of one block, not of 16.7 million points, are held at a time
(levels 22: 2.7 GB peak with the whole curve at once, over the 2 GiB budget)."""

from __future__ import annotations

import numpy as np

from subdivstudio.analysis import curves

BLOCK = 2**20  # vertices a block
PAD = 4  # neighbours taken on each side of a block (the rules use at most two)


def _blockwise(rule, Q, closed: bool, block: int) -> np.ndarray:
    n = len(Q)
    if n <= block + 2 * PAD:
        return rule(Q, closed=closed)
    out = np.empty(n)
    for i in range(0, n, block):
        j = min(i + block, n)
        lo, hi = i - PAD, j + PAD
        if closed:
            piece = Q[np.arange(lo, hi) % n]
            out[i:j] = rule(piece, closed=False)[PAD:-PAD]
        else:  # the polygon's own ends keep their one-sided rule
            a, b = max(lo, 0), min(hi, n)
            out[i:j] = rule(Q[a:b], closed=False)[i - a : (j - a)]
    return out


def vtp_arrays(Q, closed: bool, block: int = BLOCK) -> dict:
    """{"curvature": ...} of a planar curve, {"curvature": ..., "torsion": ...} of a space curve; equal to
    ``curves.curvature`` and ``curves.torsion`` of the whole curve."""
    Q = np.asarray(Q, dtype=float)
    out = {"curvature": _blockwise(curves.curvature, Q, closed, block)}
    if Q.shape[1] == 3:
        out["torsion"] = _blockwise(curves.torsion, Q, closed, block)
    return out
