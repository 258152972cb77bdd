"""The figure comparing circle reproduction: the non-stationary exponential four-point scheme and the
exponential B-spline (prescaled) against the κ-scheme and the stationary four-point scheme, on uniform and
on uneven samples of a circle: radius error and curvature error along the refined polygon."""

from __future__ import annotations

import numpy as np
from matplotlib.figure import Figure

from subdivstudio import schemes
from subdivstudio.analysis.circles import circle_errors, circle_samples


def comparison(n: int = 8, levels: int = 6, uneven: float = 0.3) -> dict:
    """{(case, scheme label): circle_errors(...)} for case 'uniform' and 'uneven'."""
    out = {}
    for case, u in (("uniform", 0.0), ("uneven", uneven)):
        P, _ = circle_samples(n, u)
        eb = schemes.make("exp-bspline", n=n)
        runs = {
            "exp-4point (non-stationary)": (schemes.make("exp-4point", n=n), P),
            "exp-bspline, prescaled": (eb, eb.prescale(P)),
            "kappa, k=2": (schemes.make("kappa", k=2), P),
            "four-point (DD, stationary)": (schemes.make("DD", n=2, k=0), P),
        }
        for label, (s, X) in runs.items():
            out[(case, label)] = circle_errors(s, X, levels=levels)
    return out


def circles_figure(n: int = 8, levels: int = 6, uneven: float = 0.3) -> Figure:
    data = comparison(n, levels, uneven)
    fig = Figure(figsize=(7.0, 4.6), dpi=150, layout="constrained")
    axes = fig.subplots(2, 2, sharex=True)
    colors = {
        "exp-4point (non-stationary)": "tab:blue",
        "exp-bspline, prescaled": "tab:green",
        "kappa, k=2": "tab:red",
        "four-point (DD, stationary)": "0.4",
    }
    for row, case in enumerate(("uniform", "uneven")):
        for col, key in enumerate(("radius_error", "curvature_error")):
            ax = axes[row, col]
            for label, color in colors.items():
                d = data[(case, label)]
                ang = np.mod(np.arctan2(d["Q"][:, 1], d["Q"][:, 0]), 2 * np.pi)
                order = np.argsort(ang)
                y = np.abs(d[key][order]) + 1e-17
                ax.semilogy(ang[order], y, lw=0.8, color=color, label=label)
            ax.set_title(
                f"{case} samples ({n}): |{'radius' if col == 0 else 'curvature'} error| (relative)", fontsize=7
            )
            ax.set_ylim(1e-17, 10)
            if row == 1:
                ax.set_xlabel("angle on the circle")
    handles, labels = axes[0, 0].get_legend_handles_labels()
    fig.legend(handles, labels, loc="outside lower center", ncol=4, fontsize=6)
    return fig
