"""Implicit refinement schemes (Kobbelt Section 4): the new points satisfy sum_i beta_i p_{2l+1+i} = 0
(eq. 6) for a symmetric beta with zero sum."""

from __future__ import annotations

from math import comb

import numpy as np

from . import kobbelt
from .variational import GlobalScheme


def is_pure_difference(alpha) -> bool:
    """Whether the roughness measure alpha is a multiple of (z - 1)^K: Kobbelt's E_K (eq. 7)."""
    a = np.asarray(alpha)
    if a is None or np.iscomplexobj(a) or a.size < 2 or a[-1] == 0:
        return False
    K = a.size - 1
    d = np.array([(-1) ** (K - j) * comb(K, j) for j in range(K + 1)], dtype=float)
    return bool(np.allclose(a / a[-1], d, rtol=0, atol=1e-9 * np.abs(d).max()))


def make_implicit(beta=None) -> GlobalScheme:
    if beta is None:
        raise ValueError("implicit schemes need beta, e.g. make('implicit', beta=[1, 0, -9, 16, -9, 0, 1])")
    b = kobbelt.check_beta(beta)
    try:
        alpha, _ = kobbelt.factor_beta(b)
    except ValueError:
        alpha = None
    s = GlobalScheme("implicit", {"beta": [float(x) for x in b]}, b, alpha)
    if alpha is not None and not is_pure_difference(alpha):
        # Kobbelt's open energy (Section 6) over the windows inside the polygon is only known to be stable
        # for the differences (z - 1)^K; for other alpha (e.g. the four-point beta's, Theorem 4) its
        # solution grows geometrically at the ends with the levels.  The safe rule: closed polygons only.
        s.open_reason = (
            "open polygons are refined only when beta's roughness measure alpha (Theorem 4) is "
            "a difference operator (z - 1)^K, i.e. the scheme is Kobbelt's E_K; for this beta the "
            "open energy is unstable at the ends. Refine the polygon closed, or use "
            "make('variational', order=K)"
        )
    return s
