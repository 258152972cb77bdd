"""``subdiv figures``: every figure and table of the two papers, offscreen.  Every figure is one matplotlib
figure drawn with the panels' code (app.plots) and saved as PNG and as vector PDF from that same figure."""

from __future__ import annotations

import copy
import csv
import functools
import io
import json
import os
import re
from pathlib import Path

import numpy as np
from matplotlib import rc_context, rcParams
from matplotlib.figure import Figure
from matplotlib.ticker import MaxNLocator

from subdivstudio import schemes
from subdivstudio.analysis import basis, curves, shrinkage, tables
from . import plots
from .pipeline import OVERLAY_COLORS, measure
from .fileio import atomic_write, save_figure
from .session_io import examples

FIG_POLYGONS = ("circle8", "blob", "arrow")

#: Figures are made at the size they are printed, the text width of a two-column journal page, so that no
#: text is scaled below its size when the figure is put on the page, with no text under MIN_PT; PNGs at
#: DPI.
TEXT_WIDTH = 7.0
WIDTH = TEXT_WIDTH
MIN_PT = 6.0
DPI = 300
PRINT_STYLE = {
    "font.size": 8,
    "axes.titlesize": 8,
    "axes.labelsize": 8,
    "xtick.labelsize": 7,
    "ytick.labelsize": 7,
    "legend.fontsize": 7,
    "figure.titlesize": 8.5,
    "axes.linewidth": 0.6,
    "xtick.major.width": 0.6,
    "ytick.major.width": 0.6,
    "xtick.major.size": 2.5,
    "ytick.major.size": 2.5,
    "legend.handlelength": 1.5,
    "path.simplify": False,
}  # the PDF keeps every computed point (zoom in on a figure)


def print_style(make):
    """Run a figure function (which makes and saves its figure) in the print style."""

    @functools.wraps(make)
    def run(out):
        with rc_context(PRINT_STYLE):
            return make(out)

    return run


def _save_mpl(fig: Figure, out: Path, name: str) -> list[Path]:
    for ax in fig.axes:  # the panels' code writes 10 pt titles: one size in a figure
        ax.title.set_fontsize(rcParams["axes.titlesize"])
    plots.settle_legends(fig)
    paths = [out / f"{name}.png", out / f"{name}.pdf"]
    save_figure(fig, paths[1], metadata={"CreationDate": None})  # at the figure's size (every label in
    #                                                                it); no date: the same bytes every run
    save_figure(fig, paths[0], dpi=DPI)  # last: the figure keeps the PNG's layout (the tests read it)
    return paths


def _basis_figure(out, family, name):
    """Figures 1 and 3: the four basis functions on one u axis (each on its own, the wider ones were drawn
    narrower and the panels could not be compared), spanning the widest support."""
    fig = Figure(figsize=(WIDTH, 2.0), layout="constrained")
    axs = fig.subplots(1, 4, sharex=True, sharey=True)
    reach = 0.0
    for k, ax in enumerate(axs):
        s = schemes.make(family, k=k)
        u, phi = basis.basis_function(s, levels=10)
        plots.basis(ax, u, phi, {0.01: basis.effective_support(s, 0.01)}, color="#1f4fd6", corner=True)
        ax.set_title(f"{family}-scheme, k = {k}\nsupport {basis.support_width(s):g}")
        reach = max(reach, float(np.abs(u[phi != 0]).max()))
    axs[0].set_xlim(-1.08 * reach, 1.08 * reach)
    lo, hi = axs[0].get_ylim()
    axs[0].set_ylim(lo, hi + 0.2 * (hi - lo))  # headroom: the sigma labels above the peaks
    _one_ylabel(axs)
    return _save_mpl(fig, out, name)


def _one_ylabel(axs):
    """Panels that share their y axis: its label once, on the left."""
    for ax in axs[1:]:
        ax.set_ylabel("")


@print_style
def glr_fig1(out):
    """Generalized LR paper, Figure 1: basis functions of the L-schemes, k = 0..3."""
    return _basis_figure(out, "L", "glr-fig1")


@print_style
def glr_fig3(out):
    """Generalized LR paper, Figure 3: basis functions of the C-schemes, k = 0..3."""
    return _basis_figure(out, "C", "glr-fig3")


def limit_curves(family: str, polygons=FIG_POLYGONS, levels: int = 7) -> list:
    """(points, {k: curve}) for each control polygon: the data of Figures 2, 5, 7."""
    ex = examples()
    out = []
    for name in polygons:
        P, closed = ex[name]
        out.append(
            (P, {k: schemes.make(family, k=k).subdivide(P, levels=levels, closed=closed) for k in OVERLAY_COLORS})
        )
    return out


CURVES_SIZE = (WIDTH, 2.3)  # inches of Figures 2, 5, 7


def curves_figure(family: str, data=None) -> Figure:
    """Figures 2, 5, 7 of the generalized LR paper (limit curves for k = 0, 2, 4, 8 in black, red, blue,
    brown, with their legend): the data of :func:`limit_curves`, as one matplotlib figure."""
    data = limit_curves(family) if data is None else data
    fig = Figure(figsize=CURVES_SIZE, layout="constrained")
    axs = fig.subplots(1, len(data))
    for ax, (P, overlays) in zip(axs, data):
        plots.limit_curves(ax, P, overlays, OVERLAY_COLORS)
    plots.legend_clear_of_data(axs[-1], loc="lower right", frameon=False)
    return fig


def _curves_figure(out, family, name):
    """The PNG and the PDF from the same figure, so that both have the legend, the colours and the line
    widths (the PNG was a VTK render: no legend, and Mesa's software rasterizer left a 1-pixel gap in
    every wide line at each 64-pixel tile seam; VTK's own PDF export is a raster image)."""
    return _save_mpl(curves_figure(family), out, name)


@print_style
def glr_fig2(out):
    """Generalized LR paper, Figure 2: limit curves of the L-schemes."""
    return _curves_figure(out, "L", "glr-fig2")


@print_style
def glr_fig5(out):
    """Generalized LR paper, Figure 5: limit curves of the C-schemes."""
    return _curves_figure(out, "C", "glr-fig5")


@print_style
def glr_fig7(out):
    """Generalized LR paper, Figure 7: limit curves of the κ-schemes."""
    return _curves_figure(out, "kappa", "glr-fig7")


def effective_support_data(ks=range(0, 9), taus=(0.0, 0.001, 0.01, 0.1)):
    return {
        fam: {tau: [basis.effective_support(schemes.make(fam, k=k), tau, levels=9) for k in ks] for tau in taus}
        for fam in ("L", "C")
    }


@print_style
def glr_fig4(out):
    ks = list(range(0, 9))
    data = effective_support_data(ks)
    fig = Figure(figsize=(WIDTH, 2.5), layout="constrained")
    axs = fig.subplots(1, 2, sharey=True)
    for ax, fam, sub in zip(axs, ("L", "C"), "ab"):
        for (tau, vals), c in zip(data[fam].items(), plots.STAGE_COLORS):
            ax.plot(ks, vals, "o-", ms=2.5, lw=1, color=c, label=f"τ = {tau:g}")
        ax.set_xlabel("smoothing stages k")
        ax.set_title(f"({sub}) σ(τ) for the {fam}-schemes")
        plots.legend_clear_of_data(ax)
    axs[0].set_ylabel("effective support σ(τ)")
    return _save_mpl(fig, out, "glr-fig4")


def shrinkage_data(ks=None, ns=(4, 8, 16)):
    ks = np.arange(0, 21) if ks is None else np.asarray(ks)
    return {fam: {n: shrinkage.subdominant(schemes.make(fam, k=0), n) ** ks for n in ns} for fam in ("L", "C")}


@print_style
def glr_fig6(out):
    data = shrinkage_data()
    fig = Figure(figsize=(WIDTH, 2.5), layout="constrained")
    axs = fig.subplots(1, 2, sharey=True)
    for ax, fam, sub in zip(axs, ("L", "C"), "ab"):
        plots.shrinkage(ax, data[fam], title=f"({sub}) $|\\lambda_1|^k$ of $S_{fam}$")
        ax.set_ylabel(r"$|\lambda_1|^k$")
        ax.xaxis.set_major_locator(MaxNLocator(integer=True, steps=[1, 2, 5, 10]))  # k counts stages
    _one_ylabel(axs)
    axs[0].get_legend().remove()  # the same n = 4, 8, 16 as (b)'s, where no data is under it
    return _save_mpl(fig, out, "glr-fig6")


def kappa_steps(P, closed=True, levels=6, ks=range(4)):
    return {k: measure(schemes.make("kappa", k=k).subdivide(P, levels=levels, closed=closed), closed) for k in ks}


@print_style
def glr_fig8(out):
    P, closed = examples()["circle8"]
    data = kappa_steps(P, closed)
    fig = Figure(figsize=(WIDTH, 1.9), layout="constrained")
    axs = fig.subplots(1, 4, sharey=True)
    for (k, cur), ax in zip(data.items(), axs):
        plots.edge_lengths(ax, cur, title=f"κ-scheme, k = {k}")
    _one_ylabel(axs)
    return _save_mpl(fig, out, "glr-fig8")


#: Figure 9's comb: one tooth every COMB_EVERY points of the 512 (all 512 were a solid band)
COMB_EVERY = 4


@print_style
def glr_fig9(out):
    """Generalized LR paper, Figure 9: curvature combs of the κ-schemes k = 0..3 on one polygon, and κ
    and κ' against arc length after six steps.  The combs are vector paths at one scale for all four
    (the largest of the four curves' automatic scales keeps k = 0's spikes inside its panel)."""
    P, closed = examples()["blob"]
    data = kappa_steps(P, closed)
    scale = min(plots.auto_comb_scale(cur.Q, cur.kappa) for cur in data.values())
    fig = Figure(figsize=(WIDTH, 4.6), layout="constrained")
    gs = fig.add_gridspec(3, 4, height_ratios=[1.35, 1, 1])
    combs = [fig.add_subplot(gs[0, col]) for col in range(len(data))]
    for ax, (k, cur) in zip(combs, data.items()):
        plots.curvature_comb(ax, P, cur.Q, cur.kappa, scale, closed, every=COMB_EVERY)
        ax.set_title(f"κ-scheme, k = {k}")
    lo, hi = (f([f(ax.dataLim.get_points(), axis=0) for ax in combs], axis=0) for f in (np.min, np.max))
    lo, hi = lo - 0.03 * (hi - lo), hi + 0.03 * (hi - lo)  # lines and points are not cut at the edge
    for ax in combs:  # one frame for the four: the same scale, titles in line
        ax.set_xlim(lo[0], hi[0])
        ax.set_ylim(lo[1], hi[1])
    for col, cur in enumerate(data.values()):
        plots.curvature(fig.add_subplot(gs[1, col]), fig.add_subplot(gs[2, col]), cur)
    return _save_mpl(fig, out, "glr-fig9")


#: Figure 10's polygons: the three of Figures 2, 5, 7 and a 16-gon, which shows the paper's behaviour of
#: more than 100 stages (S_kappa's slowest mode on an n-gon decays like cos^2(pi/n) per stage, so the
#: settling time grows like n^2: docs/kobbelt-conjecture.md)
FIG10_POLYGONS = FIG_POLYGONS + ("blob16",)


def settling_stage(values, tol: float = 1e-3):
    """The first smoothing stage after which |c/sqrt(a) - 1| stays below tol (None if never)."""
    bad = np.flatnonzero(np.abs(np.asarray(values) - 1) >= tol)
    if bad.size == 0:
        return 0
    return None if bad[-1] == len(values) - 1 else int(bad[-1] + 1)


def smoothing_data(stages=200, polygons=FIG10_POLYGONS):
    ex = examples()
    S = schemes.make("kappa", k=1)
    return {name: curves.smoothing_ratios(ex[name][0], S, stages) for name in polygons}


@print_style
def glr_fig10(out):
    data = smoothing_data()
    ex = examples()
    fig = Figure(figsize=(WIDTH, 2.3), layout="constrained")
    axs = fig.subplots(1, len(data))
    for ax, (name, vals) in zip(axs, data.items()):
        plots.ratios(ax, vals)
        st = settling_stage(vals)
        ax.set_title(f"{name} ($n = {len(ex[name][0])}$)\nsettled after {st} stage{'' if st == 1 else 's'}")
    _one_ylabel(axs)
    axs[0].set_ylabel(r"$c/\sqrt{a}$ (normalized)")  # typeset as in the title
    fig.suptitle(
        "$S_\\kappa$ smoothing stages: $c/\\sqrt{a}$ settles (to within $10^{-3}$ of 1) in a time that "
        "grows like $n^2$\n(the slowest mode decays like $\\cos^2(\\pi/n)$ per stage)"
    )
    return _save_mpl(fig, out, "glr-fig10")


def _write_table(out, name, rows, columns):
    f = io.StringIO(newline="")
    w = csv.DictWriter(f, fieldnames=columns, extrasaction="ignore")
    w.writeheader()
    w.writerows(rows)
    atomic_write(out / f"{name}.csv", f.getvalue())
    fmt = lambda v: f"{v:.4f}" if isinstance(v, float) else ("" if v is None else str(v))  # noqa: E731
    md = ["| " + " | ".join(columns) + " |", "|" + "---|" * len(columns)]
    md += ["| " + " | ".join(fmt(r[c]) for c in columns) + " |" for r in rows]
    atomic_write(out / f"{name}.md", "\n".join(md) + "\n")
    return [out / f"{name}.csv", out / f"{name}.md"]


def glr_table1(out):
    rows = tables.glr_table1()
    cols = [
        "k",
        "support",
        "theorem7",
        "paper_lower",
        "paper_upper",
        "lower",
        "upper",
        "certified",
        "continuity",
        "paper_continuity",
    ]
    return _write_table(out, "glr-table1", rows, cols)


@functools.lru_cache(maxsize=1)
def _kobbelt_rows() -> tuple:
    """The default rows of Kobbelt's Table 1 (6 s of exact arithmetic), computed once per process for
    the table and the conjecture figure."""
    return tuple(tables.kobbelt_table1())


def kobbelt_rows() -> list[dict]:
    return copy.deepcopy(list(_kobbelt_rows()))


def kobbelt_table1(out):
    rows = kobbelt_rows()
    cols = [
        "k",
        "paper_steps",
        "paper_class",
        "class",
        "paper_sharp",
        "conjectured",
        "lower",
        "upper",
        "width",
        "cycle_bound",
        "verdict",
        "certificate",
    ]
    digits = {"lower": "{:.10f}", "upper": "{:.10f}", "width": "{:.1e}", "cycle_bound": "{:.6f}"}
    rows = [{c: (digits[c].format(v) if c in digits else v) for c, v in r.items()} for r in rows]
    return _write_table(out, "kobbelt-table1", rows, cols)


@print_style
def kobbelt_conjecture(out):
    """Kobbelt's C^(2k-2) conjecture against the exponents, the cycle bound and his Table 1."""
    rows = kobbelt_rows()
    fig = Figure(figsize=(WIDTH, 3.8), layout="constrained")
    ax = fig.subplots()
    plots.kobbelt_conjecture(ax, rows)
    ax.set_title("$E_k$: Hölder exponent (verified in exact arithmetic) vs Kobbelt's conjecture $C^{2k-2}$")
    return _save_mpl(fig, out, "kobbelt-conjecture")


def kobbelt_fig2_data(levels=7, n=16):
    """Discrete curvature of the limit of (..., 0, 1, 0, ...) for the four-point scheme and E2, E3, E5."""
    delta = np.zeros((n, 1))
    delta[n // 2] = 1
    out = {}
    for label, s in (
        ("four-point F", schemes.make("C", k=0)),
        ("E2", schemes.make("variational", order=2)),
        ("E3", schemes.make("variational", order=3)),
        ("E5", schemes.make("variational", order=5)),
    ):
        f = s.subdivide(delta, levels=levels, closed=True)[:, 0]
        u = np.arange(len(f)) * 2.0**-levels - n // 2
        G = np.c_[u, f]
        out[label] = (u, f, curves.curvature(G, closed=False))
    return out


@print_style
def kobbelt_fig2(out):
    data = kobbelt_fig2_data()
    fig = Figure(figsize=(WIDTH, 3.3), layout="constrained")
    axs = fig.subplots(2, 4, sharex=True)
    for col, (label, (u, f, k)) in enumerate(data.items()):
        mid = np.abs(u) <= 4
        axs[0, col].plot(u[mid], f[mid], color="#000000", lw=1)
        axs[0, col].set_title(re.sub(r"^E(\d+)$", r"$E_{\1}$", label))
        axs[1, col].plot(u[mid], k[mid], color="#1f4fd6", lw=0.8)
        axs[1, col].set_xlabel("u")
    axs[0, 0].set_ylabel("limit of\n(…, 0, 1, 0, …)")
    axs[1, 0].set_ylabel("discrete curvature")
    return _save_mpl(fig, out, "kobbelt-fig2")


def _open_questions(name: str, out):
    """The figures of the papers' open questions (app.figures_open), in the print style."""
    from . import figures_open

    return print_style(getattr(figures_open, name))(out)


FIGURES = {
    "glr-fig1": glr_fig1,
    "glr-fig2": glr_fig2,
    "glr-fig3": glr_fig3,
    "glr-fig4": glr_fig4,
    "glr-fig5": glr_fig5,
    "glr-fig6": glr_fig6,
    "glr-fig7": glr_fig7,
    "glr-fig8": glr_fig8,
    "glr-fig9": glr_fig9,
    "glr-fig10": glr_fig10,
    "glr-table1": glr_table1,
    "kobbelt-fig2": kobbelt_fig2,
    "kobbelt-table1": kobbelt_table1,
    "kobbelt-conjecture": kobbelt_conjecture,
    "space-curve": lambda out: __import__("subdivstudio.app.figure_space", fromlist=["space_curve"]).space_curve(out),
    "open-ends": lambda out: _open_questions("open_ends", out),
    "kappa-geometric": lambda out: _open_questions("kappa_geometric", out),
    "dd-hypothesis": lambda out: _open_questions("dd_hypothesis", out),
}


#: the items' relative costs (seconds of one serial run on this project's 2-core machine): the pool starts
#: the longest first, so that the workers end together
COST = {
    "glr-fig1": 5.2,
    "glr-fig2": 1.7,
    "glr-fig3": 4.7,
    "glr-fig4": 4.7,
    "glr-fig5": 1.3,
    "glr-fig6": 4.0,
    "glr-fig7": 1.5,
    "glr-fig8": 2.7,
    "glr-fig9": 6.9,
    "glr-fig10": 5.3,
    "glr-table1": 2.6,
    "kobbelt-fig2": 6.3,
    "kobbelt-table1": 22.1,
    "kobbelt-conjecture": 4.5,
}
#: items made from the same cached data (``_kobbelt_rows``): one worker makes them, one after the other
TOGETHER = (("kobbelt-table1", "kobbelt-conjecture"),)


def _make(names: tuple, out: Path) -> dict:
    """Some items of ``make_figures``, in order (in a worker process of its pool): {name: files}."""
    return {name: FIGURES[name](out) for name in names}


def _tasks(names: list) -> list:
    """``names`` in the pool's tasks: the TOGETHER groups kept together, the costliest task first."""
    tasks, left = [], list(names)
    for group in TOGETHER:
        mine = tuple(n for n in left if n in group)
        if mine:
            tasks.append(mine)
            left = [n for n in left if n not in mine]
    tasks += [(n,) for n in left]
    return sorted(tasks, key=lambda t: -sum(COST.get(n, 1.0) for n in t))


def _pool(jobs: int):
    """A process pool of ``jobs`` workers: forked where that is safe (Linux, this process runs one
    thread), else spawned (macOS's system libraries do not survive a fork)."""
    import multiprocessing
    import sys
    import threading
    from concurrent.futures import ProcessPoolExecutor

    method = "fork" if sys.platform.startswith("linux") and threading.active_count() == 1 else "spawn"
    return ProcessPoolExecutor(jobs, mp_context=multiprocessing.get_context(method))


def make_figures(out, only=None, progress=True, jobs=None) -> list[Path]:
    """Make the figures and tables ``only`` (default all of FIGURES) in ``out``; returns the files written,
    in FIGURES' order, and writes their names to ``out/index.json``.  ``jobs`` worker processes make the
    items at once (default: the number of cores; 1: in this process); each item's files are the same
    bytes either way."""
    if not str(out).strip():
        raise ValueError("--out needs a folder name (got an empty one)")
    out = Path(out)
    names = list(FIGURES) if not only else list(dict.fromkeys(only))  # a name given twice is made once
    unknown = [n for n in names if n not in FIGURES]
    if unknown:  # checked before the folder is made
        raise ValueError(f"unknown figure(s): {', '.join(unknown)}; valid: {', '.join(FIGURES)}")
    if out.exists() and not out.is_dir():
        raise ValueError(f"--out {out} exists and is not a folder")
    if jobs is not None and (isinstance(jobs, bool) or not isinstance(jobs, int)):
        raise TypeError(f"jobs must be an int (worker processes), got {type(jobs).__name__}")
    if jobs is not None and jobs < 1:
        raise ValueError(f"jobs must be >= 1 (worker processes), got {jobs}")
    out.mkdir(parents=True, exist_ok=True)
    from .console import progress as bar

    tasks = _tasks(names)
    jobs = min(jobs or os.cpu_count() or 1, len(tasks))
    done = {}
    if jobs <= 1:
        for name in bar(names, desc="figures", unit="fig") if progress else names:
            done.update(_make((name,), out))
    else:
        from concurrent.futures import as_completed

        with _pool(jobs) as pool:
            finished = as_completed([pool.submit(_make, task, out) for task in tasks])
            for _ in bar(range(len(tasks)), desc="figures", unit="task") if progress else tasks:
                done.update(next(finished).result())
    written = [p for name in names for p in done[name]]
    atomic_write(out / "index.json", json.dumps([p.name for p in written], indent=1))
    return written
