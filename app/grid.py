"""The 2-D viewport's grid and axes, and snapping to the grid (drawing from nothing).  No Qt, no VTK:
the numbers only (app.scene draws them, app.qt.viewport snaps with them).

The grid's step is the session's ``grid_step`` view option when it is positive, else automatic: the
1-2-5 step (…, 0.1, 0.2, 0.5, 1, 2, …) that puts about ``TARGET_LINES`` lines across the view's height,
so that zooming keeps the grid readable; snapping rounds to the grid on screen."""

from __future__ import annotations

import math

import numpy as np

TARGET_LINES = 10  # about this many grid lines across the view's height (automatic step)
MAX_LINES = 400  # a fixed step finer than the view allows is drawn coarser (by powers of ten)


def nice_step(height: float, lines: int = TARGET_LINES) -> float:
    """The 1-2-5 step closest above ``height / lines`` (``height``: the view's height in world units)."""
    if not math.isfinite(height) or height <= 0:
        return 1.0
    raw = height / lines
    e = math.floor(math.log10(raw))
    for m in (1.0, 2.0, 5.0, 10.0):
        if m * 10.0**e >= raw * (1 - 1e-12):
            return m * 10.0**e
    return 10.0 ** (e + 1)


def grid_step(view: dict, height: float) -> float:
    """The step drawn and snapped to: the session's ``grid_step`` if positive (coarsened by tens when it
    would need more than MAX_LINES lines), else :func:`nice_step`."""
    step = float(view.get("grid_step") or 0.0)
    if not math.isfinite(step) or step <= 0:
        return nice_step(height)
    while height / step > MAX_LINES:
        step *= 10.0
    return step


def snap(xy, step: float) -> np.ndarray:
    """``xy`` rounded to the nearest grid point (multiples of ``step`` from the origin)."""
    xy = np.asarray(xy, dtype=float)
    return np.round(xy / step) * step + 0.0  # + 0.0: no -0 (said "y = -0" in the status bar)


def lines(x0: float, x1: float, y0: float, y1: float, step: float) -> tuple:
    """(xs, ys): the grid lines' x (vertical lines) and y (horizontal lines) inside [x0, x1] x [y0, y1],
    multiples of ``step``."""
    xs = np.arange(math.ceil(x0 / step), math.floor(x1 / step) + 1) * step
    ys = np.arange(math.ceil(y0 / step), math.floor(y1 / step) + 1) * step
    return xs, ys


def segments(x0, x1, y0, y1, step) -> np.ndarray:
    """The grid as (m, 2, 2) segments across the box (vertical ones first)."""
    xs, ys = lines(x0, x1, y0, y1, step)
    v = np.stack([np.c_[xs, np.full_like(xs, y0)], np.c_[xs, np.full_like(xs, y1)]], axis=1)
    h = np.stack([np.c_[np.full_like(ys, x0), ys], np.c_[np.full_like(ys, x1), ys]], axis=1)
    return np.concatenate([v.reshape(-1, 2, 2), h.reshape(-1, 2, 2)])


def label(step: float) -> str:
    """The step as the corner label says it ("grid 0.5", "grid 2e-05")."""
    return f"grid {step:.6g}"
