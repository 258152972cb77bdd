"""``subdiv atlas MASK --param w=LO:HI:COUNT [--param mu=...] --out DIR``: the regularity atlas of a
parameter family (app.atlas) as atlas.csv, atlas.json and atlas.png in DIR, with a progress bar on a
terminal."""

from __future__ import annotations

import logging
import sys
from pathlib import Path

LOG = logging.getLogger(__name__)


#: the commands that read a mask of expressions (``--mask``, ``analyze mask``'s coefficients)
MASK_COMMANDS = ("atlas", "refine", "analyze")


def protect_mask_lists(argv: list) -> list:
    """After ``atlas``, ``refine`` or ``analyze``, an argument that starts with one minus sign and holds a
    comma (``-w,0,1/2+w,...``) is a mask, not an option: it reaches argparse with a leading space (the
    mask reader strips it)."""
    start = next((i for i, t in enumerate(argv) if not t.startswith("-")), None)
    if start is None or argv[start] not in MASK_COMMANDS:
        return argv
    return argv[: start + 1] + [
        " " + t if t.startswith("-") and not t.startswith("--") and "," in t else t for t in argv[start + 1 :]
    ]


def add_parser(sub) -> None:
    at = sub.add_parser(
        "atlas",
        help="Hölder exponent of a parameter family over a grid of parameter values",
        description="The Hölder exponent (certified interval where possible) of every member "
        "of a mask family over a 1-D or 2-D grid.  MASK: comma-separated expressions of "
        "named parameters, e.g. '-w, 0, 1/2+w, 1, 1/2+w, 0, -w' (quote it).",
    )
    at.add_argument("mask", nargs="?", help="the family's mask, e.g. '-w, 0, 1/2+w, 1, 1/2+w, 0, -w'")
    at.add_argument("--mask", dest="mask_opt", metavar="MASK", help="the mask (for one that starts with '-')")
    at.add_argument(
        "--offset", type=int, default=None, help="power of the first coefficient (default: centred, -(len-1)/2)"
    )
    at.add_argument("--arity", type=int, default=2, help="refinement arity m >= 2 (default 2)")
    at.add_argument(
        "--param",
        action="append",
        required=True,
        metavar="NAME=LO:HI:COUNT",
        help="a parameter's grid (or NAME=V1,V2,...); give it once or twice",
    )
    at.add_argument("--out", required=True, help="output folder (atlas.csv, atlas.json, atlas.png)")
    at.add_argument("--workers", type=int, default=None, help="processes (default: all cores; 1: serial)")
    at.add_argument(
        "--scheduler",
        metavar="ADDRESS",
        help="run the cells on this Dask scheduler (tcp://host:8786; the 'dask' extra)",
    )
    at.add_argument("--no-cache", action="store_true", help="neither read nor write the cell cache")
    at.add_argument("--cache-dir", help="cell cache folder (default: the per-user cache, or SUBDIV_CACHE_DIR)")
    at.add_argument(
        "--verify",
        choices=("dyadic", "all", "none"),
        default="dyadic",
        help="which numerically certified cells are also verified in exact arithmetic: those with a dyadic "
        "mask (default; e.g. dyadic w of the four-point family), all (every cell: rational masks), none",
    )
    at.add_argument("--no-figure", action="store_true", help="write the CSV and JSON only")
    at.add_argument("--json", action="store_true", help="print the summary as JSON on stdout")


class _Bar:
    """A tqdm bar on a terminal (stderr), nothing elsewhere."""

    def __init__(self):
        self.bar = None
        if getattr(sys.stderr, "isatty", lambda: False)():
            try:
                from tqdm import tqdm

                self.tqdm = tqdm
            except ImportError:
                self.tqdm = None
        else:
            self.tqdm = None

    def __call__(self, done, total):
        if self.tqdm is None:
            return
        if self.bar is None:
            self.bar = self.tqdm(total=total, desc="atlas", unit="cell", file=sys.stderr)
        self.bar.n = done
        self.bar.refresh()

    def close(self):
        if self.bar is not None:
            self.bar.close()


def cmd_atlas(a) -> int:
    from subdivstudio import schemes
    from . import atlas
    from .console import strict_json

    text = a.mask_opt if a.mask_opt is not None else a.mask
    if not text:
        raise ValueError(
            "give the family's mask, e.g. subdiv atlas '-w, 0, 1/2+w, 1, 1/2+w, 0, -w' --param w=-0.1:0.3:401 --out DIR"
        )
    from subdivstudio.schemes.expressions import split_list

    offset = a.offset if a.offset is not None else -((len(split_list(text)) - 1) // 2)
    fam = schemes.family(text, offset=offset, arity=a.arity)
    params = [atlas.parse_param(p) for p in a.param]
    out = Path(a.out)
    out.mkdir(parents=True, exist_ok=True)
    bar = _Bar()
    try:
        result = atlas.run(
            fam,
            params,
            workers=a.workers,
            scheduler=a.scheduler,
            cache=not a.no_cache,
            cache_dir=a.cache_dir,
            options={"verify": a.verify},
            progress=bar,
        )
    finally:
        bar.close()
    atlas.write_csv(result, out / "atlas.csv")
    atlas.write_json(result, out / "atlas.json")
    written = [out / "atlas.csv", out / "atlas.json"]
    if not a.no_figure:
        from .atlas_plot import atlas_figure
        from .fileio import save_figure

        save_figure(atlas_figure(result), out / "atlas.png", dpi=200)
        written.append(out / "atlas.png")
    summary = {
        "family": repr(fam),
        "cells": result.stats["cells"],
        "computed": result.stats["computed"],
        "cache_hits": result.stats["cache_hits"],
        "seconds": round(result.stats["seconds"], 3),
        "thresholds": result.thresholds(),
        "written": [str(p) for p in written],
    }
    if a.json:
        sys.stdout.write(strict_json(summary) + "\n")
    else:
        labels = {}
        for c in result.cells:
            labels[c["label"]] = labels.get(c["label"], 0) + 1
        sys.stdout.write(
            f"{summary['cells']} cells ({summary['cache_hits']} from the cache) in "
            f"{summary['seconds']} s: " + ", ".join(f"{v} {k}" for k, v in labels.items()) + "\n"
        )
        for name, runs in summary["thresholds"].items():
            sys.stdout.write(f"  {name}: " + ", ".join(f"{lo:.6g} .. {hi:.6g}" for lo, hi in runs) + "\n")
        sys.stdout.write("wrote " + ", ".join(summary["written"]) + "\n")
    return 0
