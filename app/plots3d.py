"""Plots of space curves: |kappa|(s) and tau(s) against arc length (analysis.curves.torsion), the values
drawn where the torsion is ill-conditioned marked as such (docs/space-curves.md)."""

from __future__ import annotations

import numpy as np

ILL_COLOR = "#b0b0b0"


def curvature_torsion(ax_k, ax_t, curve, color="#1f4fd6", tau_color="#c23b22"):
    """|kappa| above tau against arc length s.  Where the torsion is ill-conditioned (straight pieces,
    inflections: ``curve.tau_bad``) the interpolated values are drawn grey and the span is shaded."""
    if curve is None or curve.tau is None:
        ax_k.text(0.5, 0.5, "no space curve", ha="center", va="center", transform=ax_k.transAxes)
        ax_t.set_axis_off()
        return
    s = np.asarray(curve.arc)
    ax_k.plot(s, np.abs(curve.kappa), color=color, lw=1.0)
    ax_k.set_ylabel("|κ|")
    ax_k.set_ylim(bottom=0)
    tau = np.asarray(curve.tau)
    bad = np.zeros(len(tau), bool) if curve.tau_bad is None else np.asarray(curve.tau_bad)
    good = np.where(bad, np.nan, tau)
    ax_t.plot(s, good, color=tau_color, lw=1.0, label="τ")
    if bad.any():
        ax_t.plot(
            s,
            np.where(bad, tau, np.nan),
            color=ILL_COLOR,
            lw=1.0,
            ls="--",
            label="τ ill-conditioned (κ ≈ 0): interpolated",
        )
        edges = np.flatnonzero(np.diff(np.r_[0, bad.astype(int), 0]))
        for a, b in zip(edges[::2], edges[1::2]):
            ax_t.axvspan(s[a], s[min(b, len(s) - 1)], color="#eeeeee", zorder=0)
        ax_t.legend(loc="best", fontsize="small", frameon=False)
    ax_t.axhline(0, color="#999999", lw=0.5)
    ax_t.set_ylabel("τ")
    ax_t.set_xlabel("arc length s")
    finite = tau[np.isfinite(tau)]
    if finite.size:
        lo, hi = np.percentile(finite, [0.5, 99.5])
        pad = 0.1 * (hi - lo) + 1e-3 * max(abs(lo), abs(hi), 1e-12)
        ax_t.set_ylim(lo - pad, hi + pad)
