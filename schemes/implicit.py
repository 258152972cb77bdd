"""Implicit refinement schemes (Kobbelt Section 4): the new points satisfy sum_i beta_i p_{2l+1+i} = 0
(eq. 6) for a symmetric beta with zero sum."""
from __future__ import annotations

from . import kobbelt
from .variational import GlobalScheme


def make_implicit(beta=None) -> GlobalScheme:
    if beta is None:
        raise ValueError("implicit schemes need beta, e.g. make('implicit', beta=[1, 0, -9, 16, -9, 0, 1])")
    b = kobbelt.check_beta(beta)
    try:
        alpha, _ = kobbelt.factor_beta(b)
    except ValueError:
        alpha = None
    return GlobalScheme("implicit", {"beta": [float(x) for x in b]}, b, alpha)
