"""The figure comparing circle reproduction: the non-stationary exponential four-point scheme and the
exponential B-spline (prescaled) against the κ-scheme and the stationary four-point scheme, on uniform and
on uneven samples of a circle: radius error and curvature error along the refined polygon."""

from __future__ import annotations

import numpy as np
from matplotlib.figure import Figure

from subdivstudio import schemes
from subdivstudio.analysis.circles import circle_errors, circle_samples


#: the schemes compared, in the order drawn, with their colours (the κ-scheme's label takes its k)
COLORS = {
    "exp-4point (non-stationary)": "tab:blue",
    "exp-bspline, prescaled": "tab:green",
    "kappa": "tab:red",
    "four-point (DD, stationary)": "0.4",
}


def comparison(n: int = 8, levels: int = 6, uneven: float = 0.3, k: int = 2) -> dict:
    """{(case, scheme label): circle_errors(...)} for case 'uniform' and 'uneven' (the κ-scheme with
    ``k`` smoothing stages, labelled ``kappa, k=K``)."""
    out = {}
    for case, u in (("uniform", 0.0), ("uneven", uneven)):
        P, _ = circle_samples(n, u)
        eb = schemes.make("exp-bspline", n=n)
        runs = {
            "exp-4point (non-stationary)": (schemes.make("exp-4point", n=n), P),
            "exp-bspline, prescaled": (eb, eb.prescale(P)),
            f"kappa, k={k}": (schemes.make("kappa", k=k), P),
            "four-point (DD, stationary)": (schemes.make("DD", n=2, k=0), P),
        }
        for label, (s, X) in runs.items():
            out[(case, label)] = circle_errors(s, X, levels=levels)
    return out


def circles_figure(n: int = 8, levels: int = 6, uneven: float = 0.3) -> Figure:
    fig = Figure(figsize=(7.0, 4.6), dpi=150, layout="constrained")
    draw_comparison(fig, comparison(n, levels, uneven), n)
    return fig


def line_color(label: str) -> str:
    return COLORS.get(label.split(",")[0] if label.startswith("kappa") else label, "k")


def draw_comparison(fig, data: dict, n: int, fontsize: float = 7, legend_size: float = 6, legend: bool = True) -> None:
    """The 2 x 2 comparison into ``fig``: rows uniform and uneven samples, columns |radius error| and
    |curvature error| (relative, log scale) against the angle on the circle; ``legend``: the schemes'
    legend under the plots (the studio's panel names them in its table instead)."""
    axes = fig.subplots(2, 2, sharex=True)
    labels = list(dict.fromkeys(label for _, label in data))
    for row, case in enumerate(("uniform", "uneven")):
        for col, key in enumerate(("radius_error", "curvature_error")):
            ax = axes[row, col]
            for label in labels:
                d = data[(case, label)]
                ang = np.mod(np.arctan2(d["Q"][:, 1], d["Q"][:, 0]), 2 * np.pi)
                order = np.argsort(ang)
                y = np.abs(d[key][order]) + 1e-17
                ax.semilogy(ang[order], y, lw=0.8, color=line_color(label), label=label)
            ax.set_title(
                f"{case} samples ({n}): |{'radius' if col == 0 else 'curvature'} error| (relative)", fontsize=fontsize
            )
            ax.set_ylim(1e-17, 10)
            ax.tick_params(labelsize=fontsize)
            if row == 1:
                ax.set_xlabel("angle on the circle", fontsize=fontsize)
    handles, labels = axes[0, 0].get_legend_handles_labels()
    if legend:
        fig.legend(handles, labels, loc="outside lower center", ncol=4, fontsize=legend_size)
