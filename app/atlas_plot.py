"""The atlas figure: for one parameter the Hölder exponent against it (the interval as a band, certified
cells as dots, bounded cells as bars) with the C^n thresholds marked; for two parameters a heat map of
the exponent with the contour lines at the integers (the C^n boundaries)."""

from __future__ import annotations

import math
import textwrap

import numpy as np
from matplotlib.figure import Figure

from .atlas import Atlas

from subdivstudio.analysis.regularity import CERTIFIED as _C, VERIFIED as _V

CERTIFIED = (_V, _C)


def _values(atlas: Atlas):
    lo = np.array([np.nan if c.get("lower") is None else c["lower"] for c in atlas.cells], float)
    hi = np.array([np.nan if c.get("upper") is None else c["upper"] for c in atlas.cells], float)
    cert = np.array([c.get("label") in CERTIFIED for c in atlas.cells])
    return lo, hi, cert


def atlas_figure(atlas: Atlas, title: str | None = None) -> Figure:
    """The atlas as a matplotlib figure (see the module docstring)."""
    fig = Figure(figsize=(7.0, 4.2), dpi=150, layout="constrained")
    ax = fig.add_subplot()
    lo, hi, cert = _values(atlas)
    family = atlas.family
    title = title or f"Hölder exponent of {family.text}  (offset {family.offset}, arity {family.arity})"
    ax.set_title(textwrap.fill(title, 110), fontsize=8)
    if len(atlas.names) == 1:
        _curve(ax, atlas, lo, hi, cert)
    else:
        _heat(fig, ax, atlas, lo, hi)
    return fig


def draw_atlas(ax, atlas: Atlas, current=None, legend: bool = True) -> None:
    """The atlas into ``ax`` (the studio's atlas panel): the 1-D curve with its band, certified cells and
    C^n thresholds, or the 2-D heat map; ``current``: the parameter value the studio shows, marked."""
    lo, hi, cert = _values(atlas)
    if len(atlas.names) == 1:
        _curve(ax, atlas, lo, hi, cert, legend)
        if current is not None:
            ax.axvline(float(current), color="#d62728", lw=1.0, ls=":", label=f"{atlas.names[0]} = {current}")
    else:
        _heat(ax.figure, ax, atlas, lo, hi)


def _curve(ax, atlas, lo, hi, cert, legend=True):
    x = np.array([float(v) for v in atlas.axes[0]])
    ax.fill_between(x, lo, hi, color="tab:blue", alpha=0.25, lw=0, label="interval [lower, upper]")
    ax.plot(x, hi, color="tab:blue", lw=0.9, label="exponent (upper end)")
    verified = np.array([c.get("label") == _V for c in atlas.cells])
    numerical = cert & ~verified
    if numerical.any():
        ax.plot(x[numerical], hi[numerical], ".", ms=2.2, color="tab:blue", label="certified numerically")
    if verified.any():
        ax.plot(
            x[verified],
            hi[verified],
            "o",
            ms=2.4,
            mfc="white",
            mec="#0b3d91",
            mew=0.7,
            label="verified (exact arithmetic)",
        )
    bad = ~cert & np.isfinite(hi)
    if bad.any():
        ax.vlines(x[bad], lo[bad], hi[bad], color="tab:red", lw=1.2, label="bounds only (not closed)")
    top = np.nanmax(hi) if np.isfinite(hi).any() else 1.0
    bottom = min(0.0, np.nanmin(lo)) if np.isfinite(lo).any() else 0.0
    for n in range(0, int(math.floor(top)) + 1):
        ax.axhline(n, color="0.5", lw=0.5, ls="--")
        ax.text(x[0], n, f" C{n} above" if n else " continuous above", fontsize=6, va="bottom", color="0.35")
    colors = ["tab:green", "tab:orange", "tab:purple", "tab:brown"]
    for name, runs in sorted(atlas.thresholds().items()):
        n = int(name[1:])
        if n == 0:
            continue
        for a, b in runs:
            for end in (a, b):
                if x[0] < end < x[-1]:
                    ax.axvline(end, color=colors[(n - 1) % len(colors)], lw=0.8)
                    ax.annotate(
                        f"C{n} ends: {atlas.names[0]} = {end:.5g}",
                        (end, bottom),
                        xytext=(3, 4),
                        textcoords="offset points",
                        fontsize=6,
                        rotation=90,
                        va="bottom",
                        color=colors[(n - 1) % len(colors)],
                    )
    ax.set_xlabel(atlas.names[0])
    ax.set_ylabel("Hölder exponent")
    ax.set_xlim(x[0], x[-1])
    ax.set_ylim(bottom - 0.05, top + 0.25)
    if legend:
        ax.legend(fontsize=6, loc="upper right")


def _heat(fig, ax, atlas, lo, hi):
    x = np.array([float(v) for v in atlas.axes[0]])
    y = np.array([float(v) for v in atlas.axes[1]])
    Z = hi.reshape(len(x), len(y)).T  # rows: second parameter
    mesh = ax.pcolormesh(x, y, Z, shading="nearest", cmap="viridis")
    fig.colorbar(mesh, ax=ax, label="Hölder exponent (upper end)")
    finite = Z[np.isfinite(Z)]
    if finite.size and len(x) > 1 and len(y) > 1:
        levels = [n for n in range(0, int(math.floor(finite.max())) + 1) if finite.min() < n < finite.max()]
        if levels:
            cs = ax.contour(x, y, Z, levels=levels, colors="white", linewidths=0.9)
            ax.clabel(cs, fmt=lambda v: f"C{int(v)}", fontsize=6)
    ax.set_xlabel(atlas.names[0])
    ax.set_ylabel(atlas.names[1])
