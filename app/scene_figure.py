"""The viewport's scene redrawn with matplotlib, for publication: PNG at a chosen size and DPI, SVG and
PDF as vector paths.

The same data as the viewport (app.scene) and the same choices: the decimated curve coloured by the
view's quantity over its range (app.colouring: the map, the clipped ends as the colour bar's extensions,
the zero marked), the control polygon and points, the comb with its envelope, the k overlay and any
extra curve (the comparison), inside the region the viewport's camera shows.  Nothing transient is
drawn (the hover marker, the banner): the picture is of the session, not of the pointer."""

from __future__ import annotations

import numpy as np
from matplotlib.collections import LineCollection
from matplotlib.colors import Normalize
from matplotlib.figure import Figure

from . import colouring
from .meshes import comb_tips
from .pipeline import OVERLAY_COLORS
from .plots import POINT_COLOR, POLYGON_COLOR, auto_comb_scale

STALE_COLOR = "#9a9a9a"
BAR_WIDTH = 0.025  # the colour bar's share of the figure's width


def _closed_line(Q, closed):
    Q = np.asarray(Q, dtype=float)[:, :2]
    return np.vstack([Q, Q[:1]]) if closed and len(Q) else Q


def scene_figure(
    view: dict,
    P,
    closed: bool,
    results,
    camera,
    aspect: float,
    size_in,
    dpi: float,
    extras=(),
    comb_teeth: int = 160,
    teeth_color="#b7a4e3",
    envelope_color="#5b33a8",
) -> Figure:
    """A Figure of ``size_in`` inches at ``dpi`` showing the scene in the region of ``camera``
    ([centre x, centre y, half height]) with the viewport's ``aspect`` (width / height).  ``extras``:
    (Q, closed, colour) further curves (the comparison)."""
    fig = Figure(figsize=size_in, dpi=dpi)
    bar = (
        bool(view.get("show_scalar_bar", True))
        and results is not None
        and results.drawn is not None
        and not results.stale
    )
    share = 0.86 if bar else 1.0
    ax = fig.add_axes([0.0, 0.0, share, 1.0])
    ax.set_axis_off()
    cx, cy, half = camera
    xh, yh = half * aspect, half  # the viewport's region, widened to the axes' aspect
    box = share * size_in[0] / size_in[1]
    if xh / yh < box:
        xh = yh * box
    else:
        yh = xh / box
    ax.set_xlim(cx - xh, cx + xh)
    ax.set_ylim(cy - yh, cy + yh)
    ax.set_aspect("equal", adjustable="box")
    curve = results.drawn if results is not None else None
    P = np.asarray(P, dtype=float)
    if curve is not None:
        quantity, values, (lo, hi, clip_lo, clip_hi, diverging) = colouring.colour_of(curve, view)
        cmap = colouring.DIVERGING if diverging else colouring.SEQUENTIAL
        line = _closed_line(curve.Q, curve.closed)
        segments = np.stack([line[:-1], line[1:]], axis=1)
        v = np.r_[values, values[:1]] if curve.closed else values
        lc = LineCollection(segments, cmap=cmap, norm=Normalize(lo, hi), linewidths=2.2, capstyle="round", zorder=3)
        lc.set_array(0.5 * (v[:-1] + v[1:]))
        if results.stale:
            lc.set_array(None)
            lc.set_color(STALE_COLOR)
            lc.set_alpha(0.45)
        ax.add_collection(lc)
        if view.get("show_comb"):
            scale = float(view.get("comb_scale", 0.3)) * auto_comb_scale(curve.Q, curve.kappa) / 0.3
            tips = comb_tips(curve.Q, curve.closed, scale, curve.kappa)
            every = max(1, -(-len(tips) // comb_teeth))
            idx = np.arange(0, len(tips), every)
            ax.add_collection(
                LineCollection(
                    np.stack([curve.Q[idx, :2], tips[idx]], axis=1), colors=teeth_color, linewidths=0.6, zorder=1
                )
            )
            env = _closed_line(tips, curve.closed)
            ax.plot(env[:, 0], env[:, 1], color=envelope_color, lw=1.0, zorder=2)
        if bar:
            _colour_bar(fig, lc, quantity, lo, hi, clip_lo, clip_hi, diverging)
    if results is not None and not results.stale:
        for k, color in OVERLAY_COLORS.items():
            if k in results.overlays:
                Qk = _closed_line(results.overlays[k], closed)
                ax.plot(Qk[:, 0], Qk[:, 1], color=color, lw=1.2, zorder=4, label=f"k = {k}")
        if results.overlays and view.get("overlay_k"):
            ax.legend(loc="upper left", fontsize=8, frameon=False)
    for Q, c_closed, color in extras:
        E = _closed_line(Q, c_closed)
        ax.plot(E[:, 0], E[:, 1], color=color, lw=1.5, zorder=5)
    if view.get("show_polygon", True) and len(P):
        poly = _closed_line(P, closed)
        ax.plot(poly[:, 0], poly[:, 1], color=POLYGON_COLOR, lw=0.9, zorder=2)
        ax.plot(P[:, 0], P[:, 1], "o", color=POINT_COLOR, ms=6, mec="#8a4a00", mew=0.6, zorder=6)
    return fig


def _colour_bar(fig, mappable, quantity, lo, hi, clip_lo, clip_hi, diverging):
    """The colour bar as the viewport's: the quantity in its title, five labels with the digits the range
    needs (an offset said in the title), the clipped ends as extension triangles, zero marked."""
    extend = {(False, False): "neither", (True, False): "min", (False, True): "max", (True, True): "both"}
    cax = fig.add_axes([0.89, 0.15, BAR_WIDTH, 0.7])
    cb = fig.colorbar(mappable, cax=cax, extend=extend[(bool(clip_lo), bool(clip_hi))])
    if cb.solids is not None:
        cb.solids.set_rasterized(False)  # matplotlib rasterizes a bar of many colours: vectors here
    labels, offset = colouring.tick_labels(lo, hi, 5)
    cb.set_ticks(np.linspace(lo, hi, 5))
    cb.set_ticklabels(labels)
    cb.ax.tick_params(labelsize=7)
    title = colouring.QUANTITIES[quantity]
    if offset:
        title += f" − {offset}" if not offset.startswith("-") else f" + {offset[1:]}"
    cb.ax.set_title(title, fontsize=8)
    if diverging:
        cb.ax.axhline(0.0, color="black", lw=1.2)
    return cb
