"""Every analysis of a linear scheme of arity m in one report (``subdiv analyze mask --arity M``), in
the words of :func:`analysis.mask_analysis.report` for binary masks: the exact mask, the m-adic sum rules
(factors 1 + z + ... + z^(m-1)), the polynomial reproduction degree, the support and effective support of
the basis function phi(x) = sum_k a_k phi(m x - k), and the Hölder interval of :func:`analysis.mary.holder`.
"""

from __future__ import annotations

import math

import numpy as np

from . import mary

#: the sampled basis function has about this many points per unit (m^levels)
GRID_POINTS = 256


def levels_for(m: int) -> int:
    """Levels of an m-ary basis function with about GRID_POINTS samples per unit."""
    return max(2, round(math.log(GRID_POINTS, m)))


def sampled_effective_support(u, phi, centre: float, tau: float) -> float:
    """sigma(tau) of samples ``(u, phi)`` as :func:`analysis.basis.effective_support` defines it
    (generalized LR paper, Section 3.2): the least width with |phi(u)| <= tau for |u - centre| > sigma/2,
    the crossing interpolated linearly between samples."""
    a = np.abs(np.asarray(phi, dtype=float))
    u = np.asarray(u, dtype=float)
    above = np.flatnonzero(a > tau)
    if above.size == 0:
        return 0.0
    reach = 0.0
    for i, step in ((above[-1], 1), (above[0], -1)):
        j = i + step
        x = u[i] + (a[i] - tau) / (a[i] - a[j]) * (u[j] - u[i]) if 0 <= j < len(u) else u[i]
        reach = max(reach, abs(x - centre))
    return 2.0 * reach


def report(s, levels: int | None = None) -> dict:
    """The report of a scheme of any arity (see the module docstring); ``levels`` of the sampled basis
    function (default: about GRID_POINTS samples per unit)."""
    c, offset, m = mary.exact_mask(s)
    levels = levels_for(m) if levels is None else int(levels)
    h = mary.holder(s)
    u, phi = mary.basis_function(s, levels=levels)
    lo, hi = mary.support(s)
    centre = float(lo + hi) / 2
    return {
        "scheme": s.name,
        "params": s.params,
        "arity": m,
        "mask": {"coeffs": [float(x) for x in c], "offset": offset, "exact": [str(x) for x in c]},
        "notes": list(getattr(s, "analysis_notes", [])),
        "sum_rules": h.factors,
        "reproduction_degree": mary.reproduction_degree(s),
        "parametrization": str(mary.parametrization(s)),
        "support": {"lo": str(lo), "hi": str(hi), "width": float(hi - lo)},
        "effective_support": {str(t): sampled_effective_support(u, phi, centre, t) for t in (0.001, 0.01, 0.1)},
        "holder": {
            "lower": h.lower,
            "upper": h.upper,
            "certified": h.certified,
            "certificate": h.label,
            "method": h.method,
            "continuity": h.continuity,
        },
        "convergent": True if h.lower > 0 else (None if h.upper > 0 else False),
        "basis_function": {"levels": levels, "u": u.tolist(), "phi": phi.tolist(), "max": float(np.max(phi))},
    }
