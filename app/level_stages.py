"""The smoothing stages within a step (the teaching view's finer grain): for the Lane–Riesenfeld
families one step is ``T F = S^k Z(F, S F)`` (generalized LR paper, eq. 4), so between level j-1 and
level j there are k + 1 polygons: the refined ``Z(F, S F)`` and each of the k smoothing stages, the last
being level j.  They are made by the scheme's own smoothing operator ``S`` through schemes.driver's
refine and smooth operators (closed: indices wrap; open: the end points kept, as the scheme does).
No Qt: the level player (app/qt/levels.py) and scripts share it."""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from subdivstudio.schemes import driver
from subdivstudio.schemes.glr import LRScheme


@dataclass(frozen=True)
class Frame:
    """One picture of the level player: ``Q`` at ``level``, after ``stage`` of its ``stages`` operators
    (None: the whole step, a level as ``scheme.step`` gives it; 0: the refinement Z(F, S F); i >= 1:
    after i smoothing stages)."""

    level: int
    stage: int | None
    stages: int
    Q: np.ndarray

    def label(self) -> str:
        """ "level 2", "level 2, refine Z(F, S F)" or "level 2, smoothing 1 of 3"."""
        if self.stage is None or self.level == 0:
            return f"level {self.level}"
        if self.stage == 0:
            return f"level {self.level}, refine Z(F, SF)"
        return f"level {self.level}, smoothing {self.stage} of {self.stages}"


def has_stages(scheme, dim: int = 2) -> bool:
    """Whether ``scheme`` is a Lane–Riesenfeld scheme with smoothing stages to show (k >= 1; the
    κ-schemes in the plane only, where their operator is defined without a projection)."""
    if not isinstance(scheme, LRScheme) or scheme.k < 1:
        return False
    return bool(scheme.linear) or dim == 2


def level_frames(polys) -> list:
    """One frame per level (no stages)."""
    return [Frame(j, None, 0, np.asarray(Q)) for j, Q in enumerate(polys)]


def stage_frames(scheme, polys, closed: bool) -> list:
    """The control polygon, then for each level j >= 1 of ``polys`` (level j-1 refined by one step each)
    the refined polygon Z(F, S F) and the k smoothing stages after it, from F = ``polys[j-1]``."""
    S, k = scheme.S, scheme.k
    out = [Frame(0, None, k, np.asarray(polys[0]))]
    for j in range(1, len(polys)):
        F = np.asarray(polys[j - 1], dtype=float)
        if closed:
            G = driver.refine_closed(S, F)
            out.append(Frame(j, 0, k, G))
            for i in range(1, k + 1):
                G = S.periodic(G)
                out.append(Frame(j, i, k, G))
        else:
            G, half = driver.refine_open(S, F, False)
            out.append(Frame(j, 0, k, G))
            for i in range(1, k + 1):
                G, half = driver.smooth_open(S, G, half)
                out.append(Frame(j, i, k, G))
    return out
