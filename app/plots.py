"""Matplotlib drawing shared by the studio's panels and the headless figures: each function draws one
kind of plot into the Axes it is given (no figure management, no Qt)."""

from __future__ import annotations

import numpy as np

STAGE_COLORS = ["#000000", "#d62728", "#1f4fd6", "#8c4a1a", "#2ca02c", "#9467bd"]
POLYGON_COLOR, POINT_COLOR, COMB_COLOR = "#7a7a7a", "#e07b00", "#3a8f3a"  # as the viewport draws them


def _message(ax, text, width=48):
    """Say in the plot why it is empty (wrapped to the axes, not to the figure)."""
    import textwrap

    try:  # no wider than the axes (8.5 pt text: ~4.7 pt a character)
        inches = ax.get_position().width * ax.figure.get_size_inches()[0]
        width = min(width, max(16, int(0.85 * inches * 72 / 4.7)))
    except (AttributeError, TypeError):
        pass
    ax.text(
        0.5,
        0.5,
        "\n".join(textwrap.wrap(text, width)),
        ha="center",
        va="center",
        transform=ax.transAxes,
        fontsize=8.5,
        color="#555555",
    )
    ax.set_xticks([])
    ax.set_yticks([])


def line_points(line) -> np.ndarray:
    """The display coordinates of a drawn line: its vertices and, where it has segments, a point every
    pixel along them (the figure must have been laid out)."""
    xy = np.c_[np.asarray(line.get_xdata(), float), np.asarray(line.get_ydata(), float)]
    d = line.get_transform().transform(xy)
    if line.get_linestyle() not in ("None", "none", "", " ") and len(d) > 1:
        a, b = d[:-1], d[1:]
        length = np.hypot(*(b - a).T)
        n = np.clip(np.ceil(np.where(np.isfinite(length), length, 1.0)), 1, 10000).astype(int)
        t = np.concatenate([np.arange(m) / m for m in n])
        i = np.repeat(np.arange(len(a)), n)
        d = np.vstack([a[i] + (b[i] - a[i]) * t[:, None], d[-1:]])
    return d[np.isfinite(d).all(axis=1)]


def points_in(box, d) -> int:
    return int(((d[:, 0] >= box.x0) & (d[:, 0] <= box.x1) & (d[:, 1] >= box.y0) & (d[:, 1] <= box.y1)).sum())


def hidden_points(ax, legend, pad: float = 1.5) -> int:
    """How many points of ``ax``'s lines (:func:`line_points`: a line that crosses the legend between two
    vertices is hidden too) lie under ``legend`` or within ``pad`` pixels of its box."""
    box = legend.get_window_extent().padded(pad)
    return sum(points_in(box, line_points(line)) for line in ax.lines)


def legend_clear_of_data(ax, loc="best", **kw):
    """A legend that hides no data: at ``loc`` inside the axes (matplotlib's "best" by default) when no
    plotted point is under it there, else outside the axes, on the right or below (:func:`_outside`; the
    layout makes room)."""
    legend = ax.legend(loc=loc, **kw)
    try:
        ax.figure.draw_without_rendering()  # lays out the figure and places the legend
    except (AttributeError, ValueError, RuntimeError):
        return legend
    if hidden_points(ax, legend):
        _outside(ax, legend)
    return legend


RIGHT_ROOM = 0.35  # the widest legend (share of the figure's width) that goes beside its axes
BELOW_ROOM = 0.3  # the tallest legend (share of the figure's height) that goes below them


def _outside(ax, legend):
    """Move ``legend`` out of its axes: to the right, or, when it would take more than ``RIGHT_ROOM`` of
    the figure's width (a studio panel is 260-300 px wide: a legend beside the axes left them 40 px, the
    ticks overlapping), below the axes' x label, centred; when it would take more than ``BELOW_ROOM`` of
    the height there too, it stays where it is (over some data, but the plot keeps its size)."""
    from matplotlib.transforms import offset_copy

    fig = ax.figure
    legend.borderaxespad = 0.0
    if legend.get_window_extent().width <= RIGHT_ROOM * fig.bbox.width:
        legend.set_loc("upper left")
        legend.set_bbox_to_anchor((1.02, 1.0), transform=ax.transAxes)
        return
    if legend.get_window_extent().height > BELOW_ROOM * fig.bbox.height:
        return  # a plot 150 px tall: below, it left the axes 20 px; it stays inside
    below = ax.xaxis.get_tightbbox()  # tick labels and x label (fixed sizes in points); the
    #                                                   figure's own renderer (a bare Figure's canvas has none)
    drop = (ax.bbox.y0 - below.y0 if below is not None else 0.0) + 3.0
    legend.set_loc("upper center")
    legend.set_bbox_to_anchor(
        (0.5, 0.0), transform=offset_copy(ax.transAxes, fig, y=-drop * 72 / fig.dpi, units="points")
    )


def settle_legends(fig, passes: int = 3) -> None:
    """Once a figure is complete: every legend that now hides data (a "best" place is chosen at each draw,
    and the axes may have changed since the legend was made) goes outside its axes (:func:`_outside`)."""
    for _ in range(passes):
        fig.draw_without_rendering()
        late = [
            (ax, ax.get_legend())
            for ax in fig.axes
            if ax.get_legend() is not None and hidden_points(ax, ax.get_legend())
        ]
        if not late:
            return
        for ax, legend in late:
            _outside(ax, legend)


def curvature(ax_k, ax_kp, curve, color="#1f4fd6", label=None):
    """kappa and kappa' against arc length (generalized LR paper, Figure 9, bottom rows)."""
    if curve is None:
        _message(ax_k, "no curve")
        if ax_kp is not None:
            ax_kp.set_axis_off()  # not an empty κ' frame with 0..1 ticks
        return
    s = curve.arc
    ax_k.plot(s, curve.kappa, color=color, lw=1.0, label=label)
    ax_k.axhline(0, color="#999999", lw=0.5)
    ax_k.set_ylabel("κ")
    if ax_kp is not None:
        kp = curve.kappa_prime
        ax_kp.plot(s, kp, color=color, lw=0.8, label=label)
        ax_kp.axhline(0, color="#999999", lw=0.5)
        ax_kp.set_ylabel("κ′")
        ax_kp.set_xlabel("arc length s")
        limits = getattr(curve, "kp_limits", None)
        finite = kp[np.isfinite(kp)]
        if limits is None and finite.size:
            lo, hi = np.percentile(finite, [0.5, 99.5])
            pad = 0.1 * (hi - lo + 1e-12)
            limits = (lo - pad, hi + pad)
        if limits is not None:
            ax_kp.set_ylim(*limits)
    else:
        ax_k.set_xlabel("arc length s")


def _loop(X, closed) -> np.ndarray:
    """The planar points of ``X``, the first repeated at the end when closed (a path that closes)."""
    X = np.asarray(X, dtype=float)[:, :2]
    return np.vstack([X, X[:1]]) if closed else X


def _control_polygon(ax, P, closed, lw, zorder, points_zorder, color=POLYGON_COLOR, points=POINT_COLOR):
    """A control polygon as the viewport draws it: its edges, then its points."""
    Pc = _loop(P, closed)
    ax.plot(Pc[:, 0], Pc[:, 1], color=color, lw=lw, zorder=zorder)
    ax.plot(Pc[: len(P), 0], Pc[: len(P), 1], "o", color=points, ms=2.5, zorder=points_zorder)


def limit_curves(ax, P, curves_by_k, colors, closed=True, polygon=POLYGON_COLOR, points=POINT_COLOR):
    """A control polygon and its limit curves for several k, in the paper's colours (generalized LR
    paper, Figures 2, 5, 7): vector paths, equal aspect, no axes."""
    _control_polygon(ax, P, closed, 0.8, 1, 4, polygon, points)
    for k, Q in sorted(curves_by_k.items()):
        Qc = _loop(Q, closed)
        ax.plot(Qc[:, 0], Qc[:, 1], color=colors[k], lw=1.1, zorder=2 + k / 8, label=f"k = {k}")
    ax.set_aspect("equal")
    ax.set_axis_off()


def auto_comb_scale(Q, kappa, fraction: float = 0.12) -> float:
    """A comb scale whose typical tooth (95th percentile of |kappa|) is ``fraction`` of the curve's size."""
    size = float(np.ptp(np.asarray(Q)[:, :2], axis=0).max()) or 1.0
    kappa = np.asarray(kappa)
    k = np.percentile(np.abs(kappa[np.isfinite(kappa)]), 95) if np.isfinite(kappa).any() else 1.0
    return fraction * size / max(k, 1e-12)


def curvature_comb(ax, P, Q, kappa, scale, closed=True, every=1, color=COMB_COLOR):
    """A curvature comb (generalized LR paper, Figure 9, top row): a tooth from every ``every``-th point of
    the curve ``Q`` along its normal, of length scale * kappa (analysis.curves.comb's convention: a
    counter-clockwise circle's comb points to its centre), the envelope through all the tips, the curve
    and the control polygon ``P`` with its points: vector paths, equal aspect, no axes."""
    from matplotlib.collections import LineCollection
    from subdivstudio.analysis import curves

    Q = np.asarray(Q, dtype=float)[:, :2]
    tips = Q + (scale * np.asarray(kappa, dtype=float))[:, None] * curves.normals(Q, closed=closed)
    ok = np.isfinite(tips).all(axis=1)
    idx = np.flatnonzero(ok)[::every]
    ax.add_collection(LineCollection(np.stack([Q[idx], tips[idx]], axis=1), colors=color, linewidths=0.35, zorder=1))
    E, C = _loop(np.where(ok[:, None], tips, np.nan), closed), _loop(Q, closed)
    ax.plot(E[:, 0], E[:, 1], color=color, lw=0.7, zorder=2, label="comb")
    ax.plot(C[:, 0], C[:, 1], color="#000000", lw=1.0, zorder=4, label="curve")
    _control_polygon(ax, P, closed, 0.6, 3, 5)
    ax.set_aspect("equal")
    ax.set_axis_off()


def edge_lengths(ax, curve, color="#1f4fd6", title=None):
    """Edge length against edge index (Figure 8)."""
    if curve is None:
        _message(ax, "no curve")
        return
    L = curve.edges
    x = curve.edge_index if getattr(curve, "edge_index", None) is not None else np.arange(len(L))
    ax.plot(x, L, color=color, lw=0.8)
    ax.set_xlabel("edge")
    ax.set_ylabel("edge length")
    ax.set_ylim(0, L.max() * 1.1 if L.size else 1)
    if title:
        ax.set_title(title, fontsize=10)


def edge_statistics(L) -> dict:
    """Summary of an edge-length distribution: min/max ratio and coefficient of variation (std/mean)."""
    L = np.asarray(L, dtype=float)
    mean = float(L.mean())
    return {
        "min": float(L.min()),
        "max": float(L.max()),
        "ratio": float(L.min() / L.max()) if L.max() else 1.0,
        "cv": float(L.std() / mean) if mean else 0.0,
        "n": int(L.size),
    }


def edge_summary(ax, st):
    """min/max ratio and coefficient of variation written in the corner of ``ax``."""
    ax.text(
        0.97,
        0.95,
        f"min/max {st['ratio']:.3f}\nCV {st['cv']:.3f}",
        transform=ax.transAxes,
        ha="right",
        va="top",
        fontsize=7.5,
        bbox=dict(fc="white", ec="none", alpha=0.8, pad=1),
    )


def edge_histogram(ax, hist, color="#1f4fd6"):
    """The distribution of the refined polygon's edge lengths: ``hist`` = (counts, bin edges, stats)."""
    if hist is None:
        _message(ax, "no curve")
        return
    counts, edges, st = hist
    ax.stairs(counts, edges, fill=True, color=color, alpha=0.6)
    from matplotlib.ticker import MaxNLocator

    ax.set_xlabel("edge length")
    ax.set_ylabel("count")
    edge_summary(ax, st)
    ax.tick_params(labelsize=7)
    ax.xaxis.set_major_locator(MaxNLocator(2))
    ax.yaxis.set_major_locator(MaxNLocator(3, integer=True))


def ratios(ax, values, reason="", color="#1f4fd6", label=None, excess=False):
    """Normalized c/sqrt(a) against the number of smoothing stages (Figure 10); ``excess``: its excess
    over the limit 1, c/√a − 1, on a log axis (the decay's rate is the slope; values not above 1 to
    rounding are left out)."""
    if values is None:
        _message(ax, reason or "not available")
        return
    if excess:
        v = np.asarray(values, float) - 1.0
        v = np.where(v > 0, v, np.nan)
        ax.plot(np.arange(len(values)), v, color=color, lw=1.2, label=label)
        if np.isfinite(v).any():
            ax.set_yscale("log")
        ax.set_ylabel("c/√a − 1 (normalized)")
    else:
        ax.plot(np.arange(len(values)), values, color=color, lw=1.2, label=label)
        ax.axhline(1.0, color="#999999", lw=0.6, ls="--")
        ax.set_ylabel("c/√a (normalized)")
    ax.set_xlabel("smoothing stages")


def basis(ax, u, phi, sigma=None, color="#1f4fd6", label=None, corner=False):
    """A basis function with its effective support sigma(tau) marked (Figures 1, 3, 4).  ``corner``: the
    sigma values written in the upper right corner, inside the axes (beside the band they run past a
    narrow panel's edge)."""
    ax.plot(u, phi, color=color, lw=1.2, label=label)
    ax.axhline(0, color="#999999", lw=0.5)
    for i, (tau, width) in enumerate(sorted((sigma or {}).items())):
        ax.axvspan(-width / 2, width / 2, color=color, alpha=0.08 + 0.07 * i, lw=0)
        if corner:
            ax.text(
                0.97,
                0.96 - 0.1 * i,
                f"σ({tau:g}) = {width:.3f}",
                fontsize=7,
                ha="right",
                va="top",
                transform=ax.transAxes,
            )
        else:
            ax.text(width / 2, tau, f" σ({tau:g}) = {width:.3f}", fontsize=7, va="bottom")
    ax.set_xlabel("u")
    ax.set_ylabel("φ(u)")


def scheme_basis(ax, scheme_result):
    if getattr(scheme_result, "pending", False):
        _message(ax, "basis function: computing…")
        return
    note = getattr(scheme_result, "basis_note", "")
    if scheme_result.basis is None or not (scheme_result.linear or note):
        _message(ax, scheme_result.reason or "no basis function")
        return
    u, phi = scheme_result.basis
    basis(ax, u, phi, scheme_result.sigma, corner=True)  # beside the band they sat on the curve
    titles = [note] if note else []
    if scheme_result.support is not None and np.isfinite(scheme_result.support):
        titles.append(f"support width {scheme_result.support:g}")
    if titles:
        ax.set_title("; ".join(titles), fontsize=9)


def shrinkage(ax, curves_by_n, title=None, pending=False):
    """|lambda_1|^k against k for several n (Figure 6)."""
    if pending:
        _message(ax, "shrinkage: computing…")
        return
    if not curves_by_n:
        _message(ax, "shrinkage needs a linear scheme with a smoothing stage (L, C, DD)")
        return
    for (n, vals), c in zip(sorted(curves_by_n.items()), STAGE_COLORS[1:]):
        ax.plot(np.arange(len(vals)), vals, "o-", ms=2.5, lw=1, color=c, label=f"n = {n}")
    ax.set_xlabel("smoothing stages k")
    ax.set_ylabel("|λ₁|^k")
    ax.set_ylim(0, 1.05)
    legend_clear_of_data(ax, fontsize=8)
    if title:
        ax.set_title(title, fontsize=10)


def regularity(ax, holder=None, message=""):
    """The Hölder exponent of the current scheme: its interval (or exact value) as a bar, with the
    one-step, Rioul and Theorem 7 lower bounds marked and labelled."""
    ax.set_yticks([])
    if holder is None:
        _message(ax, message or "regularity: not computed")
        return
    lo, hi = holder.lower, holder.upper
    marks = getattr(holder, "marks", None)  # m-ary and non-stationary schemes: app.scheme_kinds.HolderView
    if marks is None:
        marks = {"one step": holder.one_step, f"Rioul L={holder.rioul_L}": holder.rioul}
        if holder.theorem7 is not None and abs(holder.theorem7 - holder.one_step) > 1e-9:
            marks["Theorem 7"] = holder.theorem7
    left = min([lo, *marks.values()])
    span = max(hi - left, 0.05)
    ax.set_xlim(left - 0.15 * span, hi + 0.15 * span)
    ax.set_ylim(-1.7, 1.1)
    ax.barh([0.3], [max(hi - lo, span * 0.004)], left=[lo], height=0.5, color="#1f4fd6")
    ordered = sorted(marks.items(), key=lambda kv: kv[1])
    for i, (name, v) in enumerate(ordered):
        ax.plot([v, v], [-0.35, 0.55], color=STAGE_COLORS[1 + i], lw=1.5)
        # the outermost labels grow inward, so that they are never cut off at the plot's edges
        ha = "left" if i == 0 and len(ordered) > 1 else "right" if i == len(ordered) - 1 else "center"
        ax.text(v, -0.45 - 0.3 * i, f"{name} {v:.4f}", fontsize=7, ha=ha, va="top", color=STAGE_COLORS[1 + i])
    truncated = any("truncated" in n for n in getattr(holder, "notes", []) or [])
    word = "verified exactly" if getattr(holder, "verified", False) else "certified numerically"
    word += " for the truncated mask" if truncated else ""
    certified = getattr(holder, "certified", getattr(holder, "exact", False))
    value = f"{lo:.4f} ({word})" if certified else f"∈ [{lo:.4f}, {hi:.4f}]"
    title = getattr(holder, "title", "") or f"Hölder {value} · m = {holder.m} · C^{holder.continuity}"
    ax.set_title(title, fontsize=9)
    ax.tick_params(labelsize=7)


VERDICT_COLORS = {
    "holds": "#2ca02c",
    "contradicted numerically": "#ff7f0e",
    "disproved by the verified interval": "#9467bd",
    "disproved by the cycle bound": "#d62728",
    "undecided": "#777777",
}


def kobbelt_conjecture(ax, rows, highlight=None):
    """Kobbelt's conjecture C^(2k-2) for E_k (analysis.kobbelt_conjecture rows): the Hölder exponent
    (exact-arithmetic interval, width < 1e-9), the line 2k - 2, the cycle bound log2(1 + 3^k) and the
    printed lower bounds of Kobbelt's Table 1, each point coloured by its verdict.  ``highlight=k`` rings
    the current scheme's point and writes its verdict in the title (the studio's regularity panel for
    the variational schemes)."""
    if not rows:
        _message(ax, "no rows")
        return
    k = np.array([r["k"] for r in rows])
    ax.plot(k, 2 * k - 2, "--", color="#000000", lw=1, label="conjecture $2k - 2$")
    ax.plot(k, [r["cycle_bound"] for r in rows], "-", color="#d62728", lw=1.2, label=r"cycle bound $\log_2(1 + 3^k)$")
    paper = [(r["k"], r["paper_class"]) for r in rows if r["paper_class"] is not None]
    if paper:
        ax.plot(*zip(*paper), "s", mfc="none", mec="#1f4fd6", ms=7, label="Kobbelt's Table 1 ($C^n$, proven)")
    for r in rows:
        ax.plot(r["k"], r["lower"], "o", ms=5, color=VERDICT_COLORS.get(r["verdict"], "#777777"))
        if r["paper_sharp"] is False:
            ax.annotate(
                "not sharp",
                (r["k"], r["paper_class"]),
                textcoords="offset points",
                xytext=(0, -14),
                ha="center",
                fontsize=7,
                color="#1f4fd6",
            )
    for v, c in VERDICT_COLORS.items():
        if any(r["verdict"] == v for r in rows):
            ax.plot([], [], "o", color=c, ms=5, label=f"Hölder exponent (conjecture {v})")
    cur = next((r for r in rows if r["k"] == highlight), None)
    if cur is not None:
        ax.plot(cur["k"], cur["lower"], "o", ms=12, mfc="none", mec="#000000")
        ax.set_title(
            f"$E_{{{cur['k']}}}$: Hölder {cur['lower']:.6f} ($C^{{{cur['class']}}}$); "
            f"$C^{{{2 * cur['k'] - 2}}}$ conjecture {cur['verdict']}",
            fontsize=9,
        )
    ax.set_xlabel("order $k$ of $E_k$")
    ax.set_ylabel("Hölder exponent / smoothness")
    ax.set_xticks(k)
    legend_clear_of_data(ax, loc="upper left", fontsize=7.5)
    ax.grid(alpha=0.25)


def regularity_estimate(ax, est, exact=None, title=None, reference=None, geometric=None):
    """The numerical regularity estimate (analysis.estimate.Estimate): the fitted decay rate of the m-th
    differences against m with its spread, the estimate, the curvature convergence rate, the exact
    exponent when one is known (linear schemes), ``reference`` = (label, Estimate) of another scheme
    for comparison, and ``geometric`` = (low, high), the arc-length exponent over the test polygons
    (analysis.geometric), as a band."""
    if est is None:
        _message(ax, "regularity estimate: not computed")
        return
    ms = sorted(est.rates)
    rates = [est.rates[m][0] for m in ms]
    spread = [min(est.rates[m][1], 1.0) for m in ms]
    ax.errorbar(
        ms, rates, yerr=spread, fmt="o-", ms=3, lw=1, color="#1f4fd6", capsize=2, label="decay rate of ‖Δ^m P_j‖"
    )
    ax.axhline(
        est.parametric,
        color="#1f4fd6",
        lw=0.8,
        ls="--",
        label=f"estimate {est.parametric:.3f} ± {est.parametric_spread:.3f}",
    )
    if reference is not None:
        name, ref = reference
        ax.axhline(
            ref.parametric,
            color="#2ca02c",
            lw=0.8,
            ls="--",
            label=f"{name} {ref.parametric:.3f} ± {ref.parametric_spread:.3f}",
        )
    if exact is not None and np.isfinite(exact):
        ax.axhline(exact, color="#000000", lw=0.8, ls=":", label=f"exact {exact:.4f}")
    if geometric is not None:
        lo, hi = geometric
        ax.axhspan(
            lo - 0.01, hi + 0.01, color="#9467bd", alpha=0.35, lw=0, label=f"geometric (arc length) {lo:.3f}–{hi:.3f}"
        )
    if np.isfinite(est.curvature_rate):
        ax.axhline(
            est.curvature_rate,
            color="#d62728",
            lw=0.8,
            ls="-.",
            label=f"curvature rate {est.curvature_rate:.3f} ± {min(est.curvature_spread, 9.99):.3f}",
        )
    ax.set_xlabel("difference order m")
    ax.set_ylabel("rate per level (log₂)")
    legend_clear_of_data(ax, loc="lower right", fontsize=6.5, framealpha=0.7)
    if title:
        ax.set_title(title, fontsize=9)
