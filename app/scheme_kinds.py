"""The studio's analyses of the schemes beyond binary stationary ones: schemes of arity m != 2
(:mod:`analysis.mary`) and non-stationary schemes (:mod:`analysis.asymptotic`).  The basis and regularity
panels show for them what they show for a binary scheme, in the same words:

- arity m: the basis function phi = T^inf delta sampled on the m-adic grid (``mary.basis_function``),
  its support ``[offset/(m-1), (offset+len-1)/(m-1)]`` and the effective support sigma(tau) of the
  samples; the Hölder interval ``n - log_m JSR{T_0..T_(m-1)}`` with its label (VERIFIED, CERTIFIED,
  BOUNDS of :mod:`analysis.regularity`);
- non-stationary: the basis function of level 0 (the scheme's own level-dependent masks applied to the
  delta from level 0), and the smoothness that the Dyn-Levin theorem proves by asymptotic equivalence
  with the stationary limit (its Hölder interval shown, the C^m conclusion in the title and notes).
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field

import numpy as np

from subdivstudio.analysis import asymptotic, mary
from subdivstudio.analysis.mary_report import levels_for, sampled_effective_support
from subdivstudio.analysis.regularity import VERIFIED


def arity(s) -> int:
    return int(getattr(s, "arity", 2) or 2)


def nonstationary(s) -> bool:
    return getattr(s, "stationary", True) is False


def beyond_binary(s) -> bool:
    """Whether the studio analyses ``s`` here (arity != 2 or non-stationary) instead of with the binary
    analyses of :mod:`analysis.basis` and :mod:`analysis.regularity`."""
    return getattr(s, "linear", False) and (arity(s) != 2 or nonstationary(s))


def _levels(m: int) -> int:
    return levels_for(m)


def _limit_support(s) -> tuple:
    c, offset = s.limit_mask()
    nz = np.flatnonzero(np.asarray(c) != 0)
    return float(offset + nz[0]), float(offset + nz[-1])  # binary: the powers / (2 - 1)


def basis_of(out, s):
    """Fill the SchemeResult ``out`` (app.pipeline) with the basis function, support and sigma of an
    m-ary or non-stationary scheme ``s``."""
    try:
        if nonstationary(s):
            lo, hi = _limit_support(s)
            n = int(math.ceil(hi - lo)) + 6
            centre = n // 2
            delta = np.zeros((n, 1))
            delta[centre] = 1.0
            L = _levels(2)
            phi = s.subdivide(delta, levels=L, closed=True)[:, 0]
            u = np.arange(len(phi)) / 2**L - centre
            u = (u + n / 2) % n - n / 2
            order = np.argsort(u)
            u, phi = u[order], phi[order]
            out.basis_note = "non-stationary: the basis function of level 0 (each level has its own)"
        else:
            u, phi = mary.basis_function(s, levels=_levels(arity(s)))
            lo, hi = (float(x) for x in mary.support(s))
            out.basis_note = f"arity {arity(s)}: φ(x) = Σ a_k φ({arity(s)}x − k)"
        out.basis = (u, phi)
        out.support = hi - lo
        mid = 0.5 * (lo + hi)
        out.sigma = {t: sampled_effective_support(u, phi, mid, t) for t in (0.1, 0.01)}
    except ValueError as exc:
        out.reason = str(exc)
    return out


@dataclass
class HolderView:
    """What the regularity panel draws of an m-ary Hölder interval or a non-stationary scheme's
    asymptotic-equivalence result (the attributes app.plots.regularity reads)."""

    lower: float
    upper: float
    m: int  # the number of factors (1 + z + ... + z^(arity-1))
    continuity: int
    method: str
    label: str
    certified: bool
    verified: bool
    marks: dict = field(default_factory=dict)  # name -> value marked on the bar
    title: str = ""  # the panel's title instead of the binary one
    notes: list = field(default_factory=list)


def mary_view(h) -> HolderView:
    """The panel's view of an :class:`analysis.mary.MaryHolder`."""
    value = f"{h.lower:.4f} ({h.label})" if h.certified else f"∈ [{h.lower:.4f}, {h.upper:.4f}] ({h.label})"
    return HolderView(
        h.lower,
        h.upper,
        h.factors,
        h.continuity,
        h.method,
        h.label,
        h.certified,
        h.label == VERIFIED,
        {"lower": h.lower, "upper": h.upper} if not h.certified else {},
        f"Hölder {value} · arity {h.arity} · {h.factors} factors · C^{h.continuity}",
        list(h.notes),
    )


def equivalence_view(eq) -> HolderView:
    """The panel's view of an :class:`analysis.asymptotic.Equivalence`: the limit's interval, and the
    smoothness the Dyn-Levin theorem proves."""
    lim = eq.limit
    proved = f"C^{eq.smoothness}" if eq.smoothness >= 0 else "nothing"
    summable = "summable" if eq.summable else "not summable"
    method = (
        f"non-stationary: asymptotically equivalent to its stationary limit (Dyn & Levin 1995): the "
        f"deviations ||a^(k) - a|| decay by {eq.ratio:.3g} per level ({summable}), "
        f"every level keeps {eq.factors} factors (1+z); the limit's Hölder interval is "
        f"[{lim.lower:.4f}, {lim.upper:.4f}] ({lim.label}), so the scheme is {proved}"
    )
    return HolderView(
        lim.lower,
        lim.upper,
        lim.factors,
        eq.smoothness,
        method,
        lim.label,
        lim.certified,
        lim.label == VERIFIED,
        {},
        f"stationary limit: Hölder {lim.lower:.4f} · Dyn–Levin proves {proved}",
        list(eq.notes),
    )


def regularity_job(s):
    """A job ``(progress, cancel) -> HolderView`` for the studio's regularity worker."""
    if nonstationary(s):
        return lambda progress, cancel: equivalence_view(asymptotic.asymptotic_equivalence(s))
    return lambda progress, cancel: mary_view(mary.holder(s, cancel=cancel))
