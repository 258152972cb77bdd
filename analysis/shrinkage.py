"""Shrinkage (generalized LR paper, Sections 3.4 and 4.4; Figure 6): the eigenvalues of the circulant
smoothing matrix on a closed n-gon."""

from __future__ import annotations

import numpy as np

from .linear import require_linear

#: largest n-gon of the shrinkage analysis (its spectrum is an n x len(mask) complex product)
MAX_POLYGON = 1_000_000


def _smoothing_mask(s):
    require_linear(s, "shrinkage")
    if not hasattr(s, "smoothing_mask"):
        raise ValueError(
            f"{s!r} has no smoothing stage: shrinkage is defined for the generalized Lane-Riesenfeld schemes (L, C, DD)"
        )
    return s.smoothing_mask()


def eigenvalues(s, n: int) -> np.ndarray:
    """The spectrum of one smoothing stage S on a closed n-gon (generalized LR paper, Sections 3.4 and 4.4).

    S is circulant, so its eigenvalues are ``lambda_j = sum_i m_i exp(2 pi i j i' / n)``, j = 0 .. n-1,
    for the smoothing mask m (for S_L: ``(1 + exp(2 pi i j / n)) / 2``).

    Parameters
    ----------
    s : Scheme
        A linear scheme with a smoothing stage (L, C, DD).
    n : int
        Number of points of the closed polygon, 3 <= n <= :data:`MAX_POLYGON`.

    Returns
    -------
    ndarray, shape (n,), complex

    Raises
    ------
    ValueError
        For n not a whole number, n < 3 or over the cap, or a scheme without a smoothing stage.
    """
    if isinstance(n, bool) or not float(n).is_integer():
        raise ValueError(f"shrinkage needs a whole number of points, got n = {n!r}")
    n = int(n)
    if n < 3:
        raise ValueError(f"shrinkage needs a closed polygon of at least 3 points, got n = {n}")
    if n > MAX_POLYGON:
        raise ValueError(f"shrinkage: n = {n:,} is over the cap of {MAX_POLYGON:,} points (see docs/limits.md)")
    mask, off = _smoothing_mask(s)
    idx = off + np.arange(len(mask))
    j = np.arange(n)
    return np.exp(2j * np.pi * np.outer(j, idx) / n) @ mask


def subdominant(s, n: int = 8) -> float:
    """``|lambda_1|`` of one smoothing stage on a closed n-gon: the shrinkage per stage (Figure 6).

    Parameters
    ----------
    s : Scheme
        A linear scheme with a smoothing stage (L, C, DD).
    n : int, default 8
        Number of points of the closed polygon.

    Returns
    -------
    float
        For example 0.99153 for the C-scheme, k = 0, on an 8-gon.
    """
    return float(abs(eigenvalues(s, n)[1]))


def stage_shrinkage(s, n: int = 8) -> float:
    """``|lambda_1|^k``: the shrinkage of the k smoothing stages of one step.

    Parameters
    ----------
    s : Scheme
        A linear scheme with a smoothing stage and k stages.
    n : int, default 8
        Number of points of the closed polygon.

    Returns
    -------
    float
    """
    return subdominant(s, n) ** s.k
