"""The benches' results as files: ``record(NAME, data)`` writes ``build/bench/NAME.json`` with the
conditions of the run (commit, date, load average before and after, cores, CPU, Python and the libraries),
for ``python -m bench.report`` to turn into docs/performance.md's tables.

``SUBDIV_BENCH_RESULTS=DIR`` writes them elsewhere."""

from __future__ import annotations

import json
from importlib import metadata
import os
import platform
import subprocess
import sys
import time
from pathlib import Path

ROOT = Path(__file__).resolve().parents[1]
#: a 1-minute load average above this (before the run) is not a quiet machine on 2 cores
QUIET_LOAD = 1.2


def folder() -> Path:
    return Path(os.environ.get("SUBDIV_BENCH_RESULTS", ROOT / "build" / "bench"))


def _git(*args) -> str:
    try:
        return subprocess.run(["git", *args], cwd=ROOT, capture_output=True, text=True, timeout=10).stdout.strip()
    except (OSError, subprocess.SubprocessError):
        return ""


def _cpu() -> str:
    try:
        for line in Path("/proc/cpuinfo").read_text().splitlines():
            if line.startswith("model name"):
                return line.split(":", 1)[1].strip()
    except OSError:
        pass
    return platform.processor() or platform.machine()


def conditions() -> dict:
    """The machine and the tree as a run starts."""
    libs = {}
    for name in ("numpy", "scipy", "vtk", "pyvista", "matplotlib", "numba", "PyQt5"):
        try:
            libs[name] = metadata.version(name)
        except metadata.PackageNotFoundError:
            continue
    dirty = bool(_git("status", "--porcelain", "--untracked-files=no"))
    return {
        "commit": _git("rev-parse", "--short", "HEAD") + ("+changes" if dirty else ""),
        "date": time.strftime("%Y-%m-%d %H:%M %Z"),
        "load_before": round(os.getloadavg()[0], 2),
        "cores": os.cpu_count(),
        "cpu": _cpu(),
        "python": platform.python_version(),
        "libraries": libs,
    }


def record(name: str, data: dict, started: dict) -> Path:
    """Write ``data`` with the conditions ``started`` (from ``conditions()`` at the start of the run) and
    the load average now; returns the file."""
    out = {**started, "load_after": round(os.getloadavg()[0], 2), **data}
    out["quiet"] = out["load_before"] <= QUIET_LOAD
    path = folder() / f"{name}.json"
    path.parent.mkdir(parents=True, exist_ok=True)
    tmp = path.with_suffix(".json.tmp")
    tmp.write_text(json.dumps(out, indent=1, sort_keys=True) + "\n")
    os.replace(tmp, path)
    print(f"results: {path}", file=sys.stderr)
    return path
