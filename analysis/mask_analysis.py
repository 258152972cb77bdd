"""Every analysis of a linear scheme in one report (for ``subdiv analyze mask`` and custom masks):
reproduction degree, (1+z) factors, support, basis function, effective support, Hölder interval, the
cycle bound and, where it applies (schemes with a smoothing stage), shrinkage."""

from __future__ import annotations

import numpy as np

from . import basis, cycles, shrinkage
from .linear import factored_symbol, require_linear, support_width
from .regularity import holder


def report(s, levels: int = 6) -> dict:
    """Every analysis of a linear scheme in one report (``subdiv analyze mask``, the studio's custom masks).

    Parameters
    ----------
    s : Scheme
        A linear scheme, typically :func:`subdivstudio.schemes.from_mask`.
    levels : int, default 6
        Levels of the sampled basis function.

    Returns
    -------
    dict
        ``mask``, ``one_plus_z_factors``, ``reproduction_degree``, ``support``, ``effective_support`` at
        τ = 0.001, 0.01, 0.1, ``holder``, ``convergent`` (True, False, or None when undecided),
        ``cycle_bound``, ``basis_function`` and ``shrinkage`` (None with a reason for a scheme without a
        smoothing stage).

    Raises
    ------
    ValueError
        For a non-linear scheme.
    """
    require_linear(s, "a mask report")
    m, r = factored_symbol(s)
    mk = s.mask()
    h = holder(s)
    u, phi = basis.basis_function(s, levels=levels)
    out = {
        "scheme": s.name,
        "params": s.params,
        "mask": {
            "coeffs": mk.coeffs.tolist(),
            "offset": mk.offset,
            "exact": None if mk.exact is None else [str(x) for x in mk.exact],
        },
        "notes": list(getattr(s, "analysis_notes", [])),
        "one_plus_z_factors": m,
        "reproduction_degree": basis.reproduction_degree(s),
        "support": {"lo": mk.offset, "hi": mk.offset + len(mk.coeffs) - 1, "width": support_width(s)},
        "effective_support": {str(t): basis.effective_support(s, t) for t in (0.001, 0.01, 0.1)},
        "holder": {
            "lower": h.lower,
            "upper": h.upper,
            "certified": h.certified,
            "verified": h.verified,
            "certificate": h.label,
            "method": h.method,
            "continuity": h.continuity,
        },
        "convergent": True if h.lower > 0 else (None if h.upper > 0 else False),
        "cycle_bound": cycles.cycle_bound(s).as_dict(),
        "basis_function": {"levels": levels, "u": u.tolist(), "phi": phi.tolist(), "max": float(np.max(phi))},
    }
    if hasattr(s, "smoothing_mask"):
        out["shrinkage"] = {"n": 8, "lambda1": shrinkage.subdominant(s, 8)}
    else:
        out["shrinkage"] = {
            "n": 8,
            "lambda1": None,
            "reason": "shrinkage is defined for schemes with a smoothing stage (L, C, DD)",
        }
    return out
