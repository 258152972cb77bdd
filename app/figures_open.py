"""``subdiv figures --only open-ends kappa-geometric dd-hypothesis``: the papers' other open questions
(docs/open-ends.md, docs/kappa-geometric.md, docs/dd-hypothesis.md), in the print style of app.figures."""

from __future__ import annotations

import math

import numpy as np
from matplotlib.figure import Figure

from subdivstudio import schemes

CLOSED, END, OPEN = "#000000", "#1f4fd6", "#d62728"


def _finite(x: float, cap: float) -> float:
    return cap if math.isinf(x) else x


def open_ends_data():
    """open_vs_closed rows of the three panels: E_2..E_6, L k = 1..6, C k = 0..6."""
    from subdivstudio.analysis.open_ends import open_vs_closed

    groups = {
        "$E_k$: open energy": [("variational", {"order": k}) for k in range(2, 7)],
        "L-schemes: ghosts on lines": [("L", {"k": k}) for k in range(1, 7)],
        "C-schemes: ghosts on cubics": [("C", {"k": k}) for k in range(0, 7)],
    }
    return {title: [open_vs_closed(schemes.make(n, **kw)) for n, kw in members] for title, members in groups.items()}


def open_ends_figure(data) -> Figure:
    from .figures import WIDTH

    fig = Figure(figsize=(WIDTH, 2.9), layout="constrained")
    axs = fig.subplots(1, 3)
    for ax, (title, rows) in zip(axs, data.items()):
        key = "order" if "order" in rows[0]["params"] else "k"
        k = np.array([r["params"][key] for r in rows])
        interior = np.array([r["interior_lower"] for r in rows])
        cap = float(np.max(interior)) + 2.5
        end = np.array([r["end_exponent"] for r in rows])
        fin = np.isfinite(end)
        ax.plot(k, interior, "o-", color=CLOSED, ms=3.5, lw=1, label="closed polygons (proved)")
        ax.plot(k[fin], end[fin], "s--", color=END, ms=3.5, lw=1, mfc="none", label="at the end point (measured)")
        ax.plot(
            k, np.minimum(interior, end), "-", color=OPEN, lw=2.2, alpha=0.35, label="open polygons: min of the two"
        )
        for kk in k[~fin]:
            ax.plot(kk, cap, "^", color=END, ms=5, mfc="none")
            ax.annotate(
                "∞: polynomial\nnear the end",
                (kk, cap),
                textcoords="offset points",
                xytext=(4, -4),
                ha="left",
                va="top",
                fontsize=6,
                color=END,
            )
        ax.set_title(title)
        ax.set_xlabel("order $k$" if key == "order" else "smoothing stages $k$")
        ax.set_xticks(k)
        ax.grid(alpha=0.25)
    axs[0].set_ylabel("Hölder exponent")
    handles, labels = axs[0].get_legend_handles_labels()
    fig.legend(handles, labels, loc="outside lower center", ncol=3, fontsize=6.5, frameon=False)
    return fig


def open_ends(out):
    from .figures import _save_mpl

    return _save_mpl(open_ends_figure(open_ends_data()), out, "open-ends")


def kappa_geometric_data(ks=range(5)):
    """Per k: the C-scheme's proved exponent, the κ-scheme's geometric range over the test polygons and
    its parametric exponent on collinear data (the L-scheme's, k + 1)."""
    from subdivstudio.analysis.geometric import geometric_exponent
    from subdivstudio.analysis.regularity import holder

    rows = []
    for k in ks:
        g = geometric_exponent(schemes.make("kappa", k=k))
        rows.append(
            {
                "k": k,
                "c_exponent": holder(schemes.make("C", k=k)).lower,
                "low": g.low,
                "high": g.high,
                "per_polygon": g.per_polygon,
                "parametric": k + 1.0,
            }
        )
    return rows


def kappa_geometric_figure(rows) -> Figure:
    from .figures import WIDTH

    fig = Figure(figsize=(WIDTH * 0.7, 3.4), layout="constrained")
    ax = fig.subplots()
    k = np.array([r["k"] for r in rows])
    ax.plot(
        k,
        [r["c_exponent"] for r in rows],
        "o-",
        color=CLOSED,
        ms=4,
        lw=1,
        label="C-scheme, proved (parametric = geometric)",
    )
    names = list(rows[0]["per_polygon"])
    markers = "v^<>"
    for i, name in enumerate(names):
        ax.plot(
            k + 0.06 * (i - 1.5),
            [r["per_polygon"][name] for r in rows],
            markers[i % 4],
            color=END,
            ms=3.5,
            mfc="none",
            lw=0,
            label="κ-scheme, geometric (measured; ▽△◁▷: " + ", ".join(names) + ")" if i == 0 else None,
        )
    ax.plot(
        k,
        [r["parametric"] for r in rows],
        "s--",
        color=OPEN,
        ms=3.5,
        lw=1,
        mfc="none",
        label="κ-scheme, parametric: $k + 1$ as the L-scheme ($S_κ = S_L$ on lines)",
    )
    ax.axhline(2, color="#777777", lw=0.6, ls=":")
    ax.text(k[-1], 2.02, "$G^2$ above", fontsize=6, ha="right", va="bottom", color="#555555")
    ax.set_xlabel("smoothing stages $k$")
    ax.set_ylabel("Hölder exponent")
    ax.set_xticks(k)
    ax.set_title("κ-schemes: shaped like C, parametrised like L")
    handles, labels = ax.get_legend_handles_labels()
    fig.legend(handles, labels, loc="outside lower center", ncol=1, fontsize=6, frameon=False)
    ax.grid(alpha=0.25)
    return fig


def kappa_geometric(out):
    from .figures import _save_mpl

    return _save_mpl(kappa_geometric_figure(kappa_geometric_data()), out, "kappa-geometric")


def dd_hypothesis_data(n_values=range(2, 7), k_values=range(0, 5)):
    """The float-certified cells of the Dubuc–Deslauriers table (docs/dd-hypothesis.md has the exact ones
    where they exist; the figure draws the exponents, which agree to 1e-9)."""
    from subdivstudio.analysis import dd_hypothesis as dd

    cells = dd.table(n_values, k_values, exact_max_dimension=0)
    return cells, dd.increases(cells)


def dd_hypothesis_figure(cells, verdict) -> Figure:
    from .figures import WIDTH

    fig = Figure(figsize=(WIDTH * 0.62, 2.8), layout="constrained")
    ax = fig.subplots()
    colours = ["#000000", "#d62728", "#1f4fd6", "#2ca02c", "#8c564b", "#9467bd", "#e377c2"]
    for i, n in enumerate(sorted({c.n for c in cells})):
        row = sorted((c for c in cells if c.n == n), key=lambda c: c.k)
        ok = all(v == "increases" for v in verdict.get(n, {}).values())
        ax.plot(
            [c.k for c in row],
            [c.lower for c in row],
            "o-",
            ms=3.5,
            lw=1,
            color=colours[i % 7],
            label=f"{2 * n}-point (n = {n}){'' if ok else ': not increasing'}",
        )
    ax.set_xlabel("smoothing stages $k$")
    ax.set_ylabel("Hölder exponent")
    ax.set_title("Generalized Dubuc–Deslauriers schemes: smoothness against $k$")
    ax.set_xticks(sorted({c.k for c in cells}))
    ax.legend(loc="lower right", fontsize=6.5)
    ax.grid(alpha=0.25)
    return fig


def dd_hypothesis(out):
    from .figures import _save_mpl

    return _save_mpl(dd_hypothesis_figure(*dd_hypothesis_data()), out, "dd-hypothesis")
