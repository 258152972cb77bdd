"""The regularity atlas: the Hölder exponent of every member of a parameter family over a 1-D or 2-D grid
of parameter values (``subdiv atlas``).

Each cell is one member, analysed by :func:`analysis.mary.holder` on its exact rational mask, and labelled
by what the interval is, in the words of :mod:`analysis.regularity`: ``verified in exact arithmetic`` or
``certified numerically (LP tolerance 1e-10)`` (lower = upper), ``bounds (not certified)`` (an interval
the invariant polytope did not close; its upper end, the spectral radius of the best product, is the
estimate), or ``no sum rule`` / ``error`` (no exponent).

The cells run in parallel: a process pool on this machine (``workers``), or a Dask cluster
(``scheduler``, an address or a ``dask.distributed.Client``; the ``dask`` extra).  Every finished cell is
written at once to an on-disk cache keyed by the exact normalised mask and the analysis options, so a
re-run, a finer grid or a run after a kill reuses every cell it already has.
"""

from __future__ import annotations

import csv
import hashlib
import logging
import io
import itertools
import json
import math
import os
import tempfile
import time
from concurrent.futures import ProcessPoolExecutor, as_completed
from dataclasses import dataclass, field
from fractions import Fraction
from pathlib import Path

from subdivstudio.analysis.regularity import CERTIFIED, VERIFIED
from subdivstudio.schemes.expressions import exact_number

LOG = logging.getLogger(__name__)

#: bump when the analysis of a cell changes: old cache entries are then never read
ANALYSIS_VERSION = "mary-holder-7"
#: ``verify``: which numerically certified cells are verified in exact arithmetic as well
#: (analysis.exact_cells): "dyadic" (masks whose coefficients are all dyadic rationals, e.g. the four-point
#: family at dyadic w), "all", or "none"; ``verify_seconds``: the budget of one cell's exact check
DEFAULT_OPTIONS = {"max_products": 600, "max_vertices": 120, "verify": "dyadic", "verify_seconds": 5.0}
VERIFY_CHOICES = ("dyadic", "all", "none")
MAX_CELLS = 250_000


def parse_param(text: str) -> tuple:
    """``"w=-0.1:0.3:401"`` -> ("w", [401 exact values from -1/10 to 3/10]); also ``"w=1/16"`` and
    ``"w=0,1/16,1/8"``.  Values are exact rationals read from their decimal or fraction text."""
    if not isinstance(text, str) or "=" not in text:
        raise ValueError(f"a parameter range is NAME=LO:HI:COUNT (e.g. w=-0.1:0.3:401) or NAME=V1,V2,...; got {text!r}")
    name, spec = (t.strip() for t in text.split("=", 1))
    if not name.isidentifier():
        raise ValueError(f"{name!r} is not a parameter name (in {text!r})")
    if ":" in spec:
        parts = spec.split(":")
        if len(parts) != 3:
            raise ValueError(f"a parameter range is NAME=LO:HI:COUNT, got {text!r}")
        lo, hi = (_exact(p, text) for p in parts[:2])
        try:
            count = int(parts[2])
        except ValueError:
            raise ValueError(f"the COUNT of {text!r} must be an integer") from None
        if count < 1:
            raise ValueError(f"the COUNT of {text!r} must be at least 1")
        if count == 1:
            return name, [lo]
        return name, [lo + (hi - lo) * i / (count - 1) for i in range(count)]
    return name, [_exact(p, text) for p in spec.split(",") if p.strip()]


def _exact(part: str, text: str) -> Fraction:
    v = exact_number(part, f"the value {part!r} of {text!r}")
    return v if isinstance(v, Fraction) else Fraction(v)


def normalised(coeffs, offset: int, arity: int) -> tuple:
    """The mask trimmed of zero ends and scaled so that its phases sum to 1 (when they are equal)."""
    c = [Fraction(x) for x in coeffs]
    while c and c[0] == 0:
        c, offset = c[1:], offset + 1
    while c and c[-1] == 0:
        c.pop()
    sums = [sum(c[i] for i in range(len(c)) if (offset + i) % arity == e) for e in range(arity)]
    if c and sums[0] != 0 and all(s == sums[0] for s in sums):
        c = [x / sums[0] for x in c]
    return c, offset, arity


def cell_key(coeffs, offset: int, arity: int, options: dict) -> str:
    c, offset, arity = normalised(coeffs, offset, arity)
    text = json.dumps(
        {"v": ANALYSIS_VERSION, "mask": [str(x) for x in c], "offset": offset, "arity": arity, "options": options},
        sort_keys=True,
    )
    return hashlib.sha256(text.encode()).hexdigest()


def compute_cell(item: tuple) -> dict:
    """The analysis of one cell: item = (coeff strings, offset, arity, options).  A top-level function of
    plain data, so that process pools and Dask workers can run it."""
    from subdivstudio.analysis import mary

    coeffs, offset, arity, options = item
    t0 = time.perf_counter()
    c, offset, arity = normalised([Fraction(x) for x in coeffs], offset, arity)
    options = dict(options)
    verify, seconds = options.pop("verify", "none"), options.pop("verify_seconds", 5.0)
    try:
        h = mary.holder((c, offset, arity), **options)
    except ValueError as exc:
        label = "no sum rule" if "sum rule" in str(exc) else "error"
        return {
            "lower": None,
            "upper": None,
            "label": label,
            "factors": 0,
            "continuity": None,
            "method": str(exc),
            "seconds": time.perf_counter() - t0,
        }
    out = {
        "lower": h.lower,
        "upper": h.upper,
        "label": h.label,
        "factors": h.factors,
        "continuity": h.continuity,
        "method": h.method,
    }
    if h.label == CERTIFIED and wants_exact(c, verify):
        from subdivstudio.analysis import exact_cells

        v = exact_cells.verify(c, offset, arity, seconds=seconds)
        if v is not None:
            out.update(
                lower=v.lower,
                upper=v.upper,
                label=VERIFIED,
                continuity=int(math.ceil(v.lower - 1e-9)) - 1,
                method=f"{v.method}; numerically {h.lower:.12g}",
            )
    return {**out, "seconds": time.perf_counter() - t0}


def wants_exact(coeffs, verify: str) -> bool:
    """Whether a cell's mask is verified in exact arithmetic under the ``verify`` option."""
    if verify not in VERIFY_CHOICES:
        raise ValueError(f"verify must be one of {', '.join(VERIFY_CHOICES)}, got {verify!r}")
    if verify == "dyadic":
        return all(Fraction(x).denominator & (Fraction(x).denominator - 1) == 0 for x in coeffs)
    return verify == "all"


def default_cache_dir() -> Path:
    """The per-user cache folder (platformdirs), overridable by SUBDIV_CACHE_DIR."""
    env = os.environ.get("SUBDIV_CACHE_DIR")
    if env:
        return Path(env) / "atlas"
    try:
        import platformdirs
    except ImportError:
        base = Path(os.environ.get("XDG_CACHE_HOME") or Path.home() / ".cache") / "subdivstudio"
    else:
        base = Path(platformdirs.user_cache_dir("subdivstudio"))
    return base / "atlas"


class CellCache:
    """One small JSON file per cell, ``DIR/<key[:2]>/<key>.json``, written atomically."""

    def __init__(self, directory=None):
        self.dir = Path(directory) if directory is not None else default_cache_dir()

    def _path(self, key: str) -> Path:
        return self.dir / key[:2] / f"{key}.json"

    def get(self, key: str):
        try:
            with open(self._path(key), encoding="utf-8") as fh:
                value = json.load(fh)
        except (OSError, ValueError):
            return None
        return value if isinstance(value, dict) and value.get("key") == key else None

    def put(self, key: str, value: dict) -> None:
        path = self._path(key)
        path.parent.mkdir(parents=True, exist_ok=True)
        fd, tmp = tempfile.mkstemp(dir=path.parent, prefix=".cell-", suffix=".tmp")
        try:
            with os.fdopen(fd, "w", encoding="utf-8") as fh:
                json.dump({**value, "key": key}, fh)
            os.replace(tmp, path)
        except BaseException:
            try:
                os.unlink(tmp)
            except OSError:
                pass
            raise


@dataclass
class Atlas:
    family: object
    names: tuple
    axes: list  # one list of exact values per parameter
    cells: list  # dicts in grid order (the last parameter varies fastest)
    stats: dict = field(default_factory=dict)

    @property
    def shape(self) -> tuple:
        return tuple(len(a) for a in self.axes)

    def rows(self) -> list:
        out = []
        for values, cell in zip(itertools.product(*self.axes), self.cells):
            row = {}
            for n, v in zip(self.names, values):
                row[n] = float(v)
                row[n + "_exact"] = str(v)
            row.update({k: cell.get(k) for k in ("lower", "upper", "label", "factors", "continuity", "cached")})
            out.append(row)
        return out

    def thresholds(self) -> dict:
        """1-D atlases: for each n, the parameter intervals where the certified or bounded lower exponent
        exceeds n (C^n there), their ends interpolated linearly between neighbouring cells."""
        if len(self.names) != 1:
            return {}
        x = [float(v) for v in self.axes[0]]
        lo = [c.get("lower") for c in self.cells]
        top = max((v for v in lo if v is not None), default=0)
        out = {}
        for n in range(0, int(math.floor(top)) + 1):
            runs, start = [], None
            for i, v in enumerate(lo):
                inside = v is not None and v > n
                if inside and start is None:
                    start = _cross(x, lo, i - 1, i, n) if i > 0 and lo[i - 1] is not None else x[i]
                if not inside and start is not None:
                    runs.append([start, _cross(x, lo, i - 1, i, n) if v is not None else x[i - 1]])
                    start = None
            if start is not None:
                runs.append([start, x[-1]])
            if runs:
                out[f"C{n}"] = runs
        return out

    def as_dict(self) -> dict:
        return {
            "family": {"coeffs": self.family.text, "offset": self.family.offset, "arity": self.family.arity},
            "parameters": {
                n: {"count": len(a), "min": float(a[0]), "max": float(a[-1])} for n, a in zip(self.names, self.axes)
            },
            "analysis": ANALYSIS_VERSION,
            "cells": self.rows(),
            "thresholds": self.thresholds(),
            "stats": self.stats,
        }


def _cross(x, y, i, j, level):
    """Where the segment (x_i, y_i) - (x_j, y_j) crosses y = level."""
    if y[i] == y[j]:
        return x[j]
    t = (level - y[i]) / (y[j] - y[i])
    return x[i] + min(max(t, 0.0), 1.0) * (x[j] - x[i])


def run(
    fam,
    params,
    workers: int | None = None,
    scheduler=None,
    cache=True,
    cache_dir=None,
    options: dict | None = None,
    progress=None,
) -> Atlas:
    """The atlas of family ``fam`` over ``params`` = [(name, values), ...] (one or two parameters, the
    family's parameters all given).  ``progress(done, total)`` is called as cells finish."""
    names = tuple(n for n, _ in params)
    if not 1 <= len(names) <= 2:
        raise ValueError(f"an atlas takes one or two parameters, got {len(names)}")
    if len(set(names)) != len(names):
        raise ValueError(f"a parameter is given twice: {', '.join(names)}")
    missing = [n for n in fam.parameters if n not in names and n not in fam.defaults]
    if missing or set(names) - set(fam.parameters):
        raise ValueError(
            f"the family's parameters are {', '.join(fam.parameters) or '(none)'}; the atlas "
            f"got {', '.join(names)}" + (f" (missing {', '.join(missing)})" if missing else "")
        )
    axes = [list(v) for _, v in params]
    total = math.prod(len(a) for a in axes)
    if total > MAX_CELLS:
        raise ValueError(f"the grid has {total} cells; the limit is {MAX_CELLS}")
    options = {**DEFAULT_OPTIONS, **(options or {})}
    store = CellCache(cache_dir) if cache else None
    cells, todo, keys = [None] * total, {}, []
    for i, values in enumerate(itertools.product(*axes)):
        c, offset, arity = fam.exact_member(**dict(zip(names, values)))
        key = cell_key(c, offset, arity, options)
        keys.append(key)
        hit = store.get(key) if store is not None else None
        if hit is not None:
            cells[i] = {**hit, "cached": True}
        else:
            todo.setdefault(key, ([str(x) for x in c], offset, arity, options, []))[4].append(i)
    hits = sum(c is not None for c in cells)
    t0 = time.perf_counter()
    done = hits
    if progress is not None and not todo:
        progress(done, total)
    # the first progress call comes after the pool has started: a progress bar's thread would make the
    # pool spawn its processes instead of forking them
    for key, result in _compute(todo, workers, scheduler):
        if store is not None:
            store.put(key, result)
        for i in todo[key][4]:
            cells[i] = {**result, "cached": False}
            done += 1
        if progress is not None:
            progress(done, total)
    seconds = time.perf_counter() - t0
    stats = {
        "cells": total,
        "computed": len(todo),
        "cache_hits": hits,
        "hit_rate": hits / total if total else 0.0,
        "seconds": seconds,
        "workers": _worker_count(workers, scheduler),
        "backend": "dask" if scheduler is not None else ("serial" if workers == 1 else "process pool"),
    }
    return Atlas(fam, names, axes, cells, stats)


def _worker_count(workers, scheduler):
    if scheduler is not None:
        return None
    return workers or os.cpu_count() or 1


def _compute(todo: dict, workers, scheduler):
    """Yield (key, result) as the cells finish."""
    if not todo:
        return
    items = {k: v[:4] for k, v in todo.items()}
    if scheduler is not None:
        yield from _compute_dask(items, scheduler)
        return
    workers = workers or os.cpu_count() or 1
    if workers == 1 or len(items) == 1:
        for k, item in items.items():
            yield k, compute_cell(item)
        return
    import multiprocessing
    import threading
    from concurrent.futures.process import BrokenProcessPool

    # forked where that is safe (POSIX, this process runs one thread; as app.figures' pool), else spawned:
    # a spawned worker imports numpy and scipy again, seconds on a busy machine
    fork = "fork" in multiprocessing.get_all_start_methods() and threading.active_count() == 1
    ctx = multiprocessing.get_context("fork" if fork else "spawn")
    finished = set()
    try:
        with ProcessPoolExecutor(max_workers=min(workers, len(items)), mp_context=ctx) as pool:
            futures = {pool.submit(compute_cell, item): k for k, item in items.items()}
            try:
                for f in as_completed(futures):
                    result = f.result()
                    finished.add(futures[f])
                    yield futures[f], result
            except BaseException:
                for f in futures:
                    f.cancel()
                raise
    except BrokenProcessPool:
        # a main module that a spawned process cannot import again (code from stdin, no __main__
        # guard), or a worker that died: the remaining cells run here
        LOG.warning(
            "the process pool could not start (run the atlas from a script with an "
            "`if __name__ == '__main__':` guard to use it); computing the cells serially"
        )
        for k, item in items.items():
            if k not in finished:
                yield k, compute_cell(item)


def _compute_dask(items: dict, scheduler):
    try:
        from dask.distributed import Client, as_completed as dask_completed
    except ImportError as exc:
        raise ImportError(
            "an atlas on a Dask cluster needs the 'dask' extra: pip install 'subdivision-studio[dask]'", name=exc.name
        ) from exc
    client = scheduler if isinstance(scheduler, Client) else Client(scheduler)
    try:
        keys = list(items)
        futures = client.map(compute_cell, [items[k] for k in keys], key=[f"atlas-{k}" for k in keys], pure=False)
        where = {f.key: k for f, k in zip(futures, keys)}
        for f in dask_completed(futures):
            yield where[f.key], f.result()
    finally:
        if client is not scheduler:
            client.close()


def write_csv(atlas: Atlas, path) -> None:
    rows = atlas.rows()
    buf = io.StringIO()
    w = csv.DictWriter(buf, fieldnames=list(rows[0]) if rows else [], lineterminator="\n")
    w.writeheader()
    for r in rows:
        w.writerow({k: ("" if v is None else v) for k, v in r.items()})
    _atomic_write(path, buf.getvalue())


def write_json(atlas: Atlas, path) -> None:
    from .console import strict_json

    _atomic_write(path, strict_json(atlas.as_dict(), indent=1) + "\n")


def _atomic_write(path, text: str) -> None:
    from .fileio import atomic_write

    atomic_write(path, text)
