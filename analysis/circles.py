"""Circles from samples: how far a scheme's refinement of points on a circle leaves it, in radius and in
curvature (the comparison of the circle-reproducing non-stationary schemes with the κ-scheme)."""

from __future__ import annotations

import numpy as np

from . import curves


def circle_samples(n: int, uneven: float = 0.0, radius: float = 1.0, seed: int = 3) -> tuple:
    """(P, t): n samples of the circle of ``radius`` about the origin at angles t, uniformly spaced
    (``uneven`` = 0) or each moved by up to ``uneven`` times the spacing (a fixed random draw)."""
    h = 2 * np.pi / n
    t = h * np.arange(n)
    if uneven:
        t = t + uneven * h * np.random.default_rng(seed).uniform(-1, 1, n)
    return np.c_[radius * np.cos(t), radius * np.sin(t)], t


def circle_errors(s, P, radius: float = 1.0, levels: int = 6) -> dict:
    """The refined polygon of closed ``P`` (points of the circle of ``radius`` about the origin) and its
    errors: ``radius`` = max | |Q| - radius | / radius, ``curvature`` = max |kappa - 1/radius| * radius
    (circumcircle rule on the refined polygon), and the per-point arrays for plotting."""
    Q = s.subdivide(P, levels=levels, closed=True)
    rad = np.linalg.norm(Q, axis=1) / radius - 1
    kap = curves.curvature(Q, closed=True) * radius - 1
    return {
        "Q": Q,
        "radius_error": rad,
        "curvature_error": kap,
        "radius": float(np.abs(rad).max()),
        "curvature": float(np.abs(kap).max()),
    }
