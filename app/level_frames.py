"""Watch the levels (the teaching view): the control polygon and each refined polygon up to a level,
one at a time or all at once in fading colours, as pictures for an animated GIF or a sequence of PNG
frames.  No Qt: the studio's level player (app/qt/levels.py) and scripts share it."""

from __future__ import annotations

import io
from pathlib import Path
from typing import TYPE_CHECKING

import numpy as np
from matplotlib.colors import to_rgb

if TYPE_CHECKING:
    from matplotlib.figure import Figure

from .fileio import atomic_write, check_target
from .plots import POINT_COLOR, POLYGON_COLOR

LEVEL_COLOR = "#1f4fd6"  # the level shown; the earlier ones fade towards the background
MAX_POINTS = 300_000  # levels are shown up to the first with more points than this


def level_polygons(scheme, P, closed: bool, levels: int, max_points: int = MAX_POINTS) -> list:
    """[P, S P, S² P, ...] up to ``levels`` (one ``step`` each, so level j is exactly ``subdivide(P, j)``)
    and no further than the first polygon over ``max_points`` points."""
    out = [np.asarray(P, dtype=float)]
    for _ in range(int(levels)):
        if len(out[-1]) * 2 > max_points:
            break
        out.append(scheme.step(out[-1], closed=closed))
    return out


def fade(j: int, level: int) -> str:
    """The colour of level ``j`` when ``level`` is shown: LEVEL_COLOR at ``level``, paler further back."""
    if j >= level:
        return LEVEL_COLOR
    t = 0.15 + 0.6 * (j + 1) / (level + 1)
    rgb = np.array(to_rgb(LEVEL_COLOR))
    return "#%02x%02x%02x" % tuple(int(round(255 * (1 - t + t * c))) for c in rgb)


def _closed(Q, closed):
    return np.vstack([Q, Q[:1]]) if closed and len(Q) else Q


def level_figure(
    polys,
    level: int,
    closed: bool,
    all_levels: bool = False,
    size_in=(6.0, 4.5),
    dpi: float = 100,
    title: str = "",
    frame=None,
) -> Figure:
    """The control polygon and level ``level`` (with every level before it, fading, if ``all_levels``),
    framed on the control polygon and the curve, titled with the level and its point count.  ``frame``
    (app.level_stages.Frame): a stage within the step to ``frame.level`` is drawn instead of the level,
    over the step's input (level - 1, faded), titled with the stage."""
    from matplotlib.figure import Figure  # at the first picture: not before the studio's first frame

    fig = Figure(figsize=size_in, dpi=dpi)
    ax = fig.add_axes([0.02, 0.02, 0.96, 0.88])
    ax.set_axis_off()
    P = polys[0]
    allpts = np.vstack([p[:, :2] for p in polys])
    lo, hi = allpts.min(axis=0), allpts.max(axis=0)
    centre, half = 0.5 * (lo + hi), 0.5 * (hi - lo) * 1.08 + 1e-12
    box = 0.96 * size_in[0] / (0.88 * size_in[1])  # the axes' width / height
    half = np.array([max(half[0], half[1] * box), max(half[1], half[0] / box)])
    ax.set_xlim(centre[0] - half[0], centre[0] + half[0])
    ax.set_ylim(centre[1] - half[1], centre[1] + half[1])
    ax.set_aspect("equal", adjustable="box")
    poly = _closed(P[:, :2], closed)
    ax.plot(poly[:, 0], poly[:, 1], color=POLYGON_COLOR, lw=1.0, zorder=1)
    ax.plot(P[:, 0], P[:, 1], "o", color=POINT_COLOR, ms=5, zorder=5)
    staged = frame is not None and frame.stage is not None and frame.level > 0
    level = min(int(frame.level if frame is not None else level), len(polys) - 1)
    current = frame.Q if staged else polys[level]
    for j in range(1, level + 1):
        if j < level and not all_levels and not (staged and j == level - 1):
            continue
        if staged and j == level:
            continue
        Q = _closed(polys[j][:, :2], closed)
        ax.plot(Q[:, 0], Q[:, 1], color=fade(j, level), lw=1.6 if j == level else 1.0, zorder=2 + j / 100)
    Q = _closed(current[:, :2], closed)
    if level > 0:
        ax.plot(Q[:, 0], Q[:, 1], color=LEVEL_COLOR, lw=1.6, zorder=2 + level / 100)
        if len(current) <= 400:
            ax.plot(current[:, 0], current[:, 1], ".", color=LEVEL_COLOR, ms=3.5, zorder=3)
    head = f"{frame.label() if staged else f'level {level}'}: {len(current)} points"
    fig.suptitle(f"{title} — {head}" if title else head, fontsize=10, y=0.97)
    return fig


def figure_rgb(fig) -> np.ndarray:
    """The figure drawn into an RGB uint8 array (Agg, in memory)."""
    from matplotlib.backends.backend_agg import FigureCanvasAgg

    canvas = FigureCanvasAgg(fig)
    canvas.draw()
    return np.asarray(canvas.buffer_rgba())[..., :3].copy()


def frames(
    polys,
    closed: bool,
    all_levels: bool = False,
    size_in=(6.0, 4.5),
    dpi: float = 100,
    title: str = "",
    stages=None,
) -> list:
    """One RGB picture per level, 0 .. the last of ``polys``; or one per frame of ``stages`` (the
    smoothing stages within each step, app.level_stages.stage_frames)."""
    if stages is not None:
        return [
            figure_rgb(level_figure(polys, f.level, closed, all_levels, size_in, dpi, title, frame=f)) for f in stages
        ]
    return [figure_rgb(level_figure(polys, j, closed, all_levels, size_in, dpi, title)) for j in range(len(polys))]


def write_gif(path, pictures, fps: float = 1.5, loop: int = 0) -> Path:
    """An animated GIF of ``pictures`` at ``fps`` frames a second (looping), written atomically."""
    import imageio.v3 as iio

    check_target(path)
    buf = io.BytesIO()
    iio.imwrite(buf, np.stack(pictures), extension=".gif", duration=1000.0 / fps, loop=loop)
    return atomic_write(path, buf.getvalue())


def write_pngs(folder, pictures, stem: str = "level") -> list:
    """``stem``-00.png, -01.png, ... in ``folder`` (made if missing); the paths written."""
    from .fileio import png_bytes

    folder = Path(folder)
    folder.mkdir(parents=True, exist_ok=True)
    out = []
    for j, pic in enumerate(pictures):
        path = folder / f"{stem}-{j:02d}.png"
        check_target(path)
        out.append(atomic_write(path, png_bytes(pic)))
    return out
