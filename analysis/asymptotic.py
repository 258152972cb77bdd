"""Smoothness of non-stationary binary schemes by asymptotic equivalence with their stationary limit.

Theorem (Dyn & Levin, "Analysis of asymptotically equivalent binary subdivision schemes", J. Math. Anal.
Appl. 193, 1995).  Let the masks a^(k) of a non-stationary scheme and the mask a of a stationary scheme
have supports in one fixed finite set, and let sum_k ||a^(k) - a||_inf < infinity (asymptotic
equivalence).  If the stationary scheme S_a is convergent, so is the non-stationary one.  Applied to the
schemes of m-th divided differences: if every a^(k) (from some level on) and a have the factor (1+z)^m,
and the difference scheme b = 2^m a / (1+z)^m is convergent (S_a is C^m, i.e. its Hölder exponent is
> m), then, since ||b^(k) - b|| <= C ||a^(k) - a|| on masks of bounded support, the non-stationary scheme
is C^m.  (Conti, Dyn, Manni & Mazure 2015 weaken the factor condition to approximate sum rules,
asymptotic similarity; not needed for the built-in schemes, whose masks keep their factors exactly.)

:func:`asymptotic_equivalence` checks the conditions numerically on the first levels: the deviations
||a^(k) - a||_inf and their decay ratio (summable when the ratio stays below 1; 1/4 for the exponential
schemes, whose masks depend on 1 - cos(theta / 2^(k+1)) = O(4^-k)), the (1+z) factors every level keeps
(to a relative tolerance 1e-9 on floating-point masks), and the limit's Hölder interval
(:func:`analysis.mary.holder`).  The conclusion is C^m for the largest m <= those factors with the
limit's lower exponent > m.
"""

from __future__ import annotations

from dataclasses import dataclass, field
from fractions import Fraction
from typing import Any

import numpy as np

from subdivstudio.schemes.laurent import Laurent

from . import mary


@dataclass
class Equivalence:
    deviations: list  # ||a^(k) - a||_inf, k = 0 .. levels-1
    ratio: float  # fitted decay ratio of the deviations per level
    summable: bool
    factors: int  # (1+z) factors every a^(k) and a keep
    limit: Any  # the limit's MaryHolder
    smoothness: int  # C^m proved by the theorem (-1: nothing)
    notes: list = field(default_factory=list)

    def as_dict(self) -> dict:
        return {
            "deviations": list(self.deviations),
            "ratio": self.ratio,
            "summable": self.summable,
            "factors": self.factors,
            "limit_holder": self.limit.as_dict(),
            "smoothness": self.smoothness,
            "notes": list(self.notes),
        }


def _aligned(c, offset, lo, hi):
    out = np.zeros(hi - lo + 1)
    out[offset - lo : offset - lo + len(c)] = c
    return out


def asymptotic_equivalence(s, levels: int = 40) -> Equivalence:
    """The Dyn-Levin conditions for a non-stationary scheme ``s`` (with ``mask_at(k)`` and
    ``limit_mask()``) and what they prove (see the module docstring)."""
    if not hasattr(s, "mask_at") or not hasattr(s, "limit_mask"):
        raise ValueError(f"{s!r} is not a non-stationary scheme (it needs mask_at(level) and limit_mask())")
    a, a0 = s.limit_mask()
    masks = [s.mask_at(k) for k in range(levels)]
    lo = min([a0] + [m.offset for m in masks])
    hi = max([a0 + len(a) - 1] + [m.offset + len(m.coeffs) - 1 for m in masks])
    A = _aligned(a, a0, lo, hi)
    dev = [float(np.abs(_aligned(m.coeffs, m.offset, lo, hi) - A).max()) for m in masks]
    notes = []
    big = [(k, d) for k, d in enumerate(dev) if d > 1e-13]
    if len(big) >= 3:
        k, d = np.array(big).T
        ratio = float(2 ** np.polyfit(k, np.log2(d), 1)[0])
    elif all(d <= 1e-13 for d in dev[levels // 2 :]):
        ratio = 0.0
        notes.append("the masks equal the limit (to 1e-13) from some level on")
    else:
        ratio = float("nan")
    summable = bool(ratio < 1)
    factors = min(Laurent(m.coeffs, m.offset).factor_half_one_plus_z(1e-9)[0] for m in masks)
    n_lim, _ = mary.factor([Fraction(float(x)) for x in a], 2)
    factors = min(factors, n_lim)
    lim = mary.holder(([Fraction(float(x)) for x in a], a0, 2))
    smooth = -1
    if summable:
        for m in range(factors, -1, -1):
            if lim.lower > m:
                smooth = m
                break
    else:
        notes.append("the deviations do not decay geometrically over the levels checked: the theorem does not apply")
    return Equivalence(dev, ratio, summable, factors, lim, smooth, notes)
