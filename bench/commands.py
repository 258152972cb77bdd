"""The command line's goals (issue 26), whole processes timed from outside: ``python -m bench.commands``
(part of ``make bench``).

- ``subdiv analyze holder --scheme C --k 2 --json``: the median wall and CPU time of RUNS runs (after one
  not counted), against the 0.6 s goal (quiet);
- ``subdiv figures``: serial (``--jobs 1``) and in a pool of two (``--jobs 2``), alternated, and the ratio
  of the medians against the 0.6 goal.

Prints the load average with each: on a shared machine the absolute times are pessimistic; the ratio is
measured in one run."""

from __future__ import annotations

import os
import resource
import statistics
import subprocess
import sys
import tempfile
import time

ANALYZE = ["analyze", "holder", "--scheme", "C", "--k", "2", "--json"]
RUNS = 7
FIGURE_RUNS = 2


def timed(args, **kw) -> tuple:
    """(wall s, CPU s of the child) of one ``python -m subdivstudio ARGS`` run."""
    before = resource.getrusage(resource.RUSAGE_CHILDREN)
    t = time.perf_counter()
    p = subprocess.run([sys.executable, "-m", "subdivstudio", *args], capture_output=True, text=True, **kw)
    wall = time.perf_counter() - t
    after = resource.getrusage(resource.RUSAGE_CHILDREN)
    if p.returncode != 0:
        raise SystemExit(f"subdiv {' '.join(args)} failed: {p.stderr.strip()[-500:]}")
    return wall, (after.ru_utime - before.ru_utime) + (after.ru_stime - before.ru_stime)


def verdict(ok: bool) -> str:
    return "met" if ok else "NOT met"


def analyze() -> dict:
    load = round(os.getloadavg()[0], 2)
    timed(ANALYZE)
    runs = [timed(ANALYZE) for _ in range(RUNS)]
    wall, cpu = statistics.median(r[0] for r in runs), statistics.median(r[1] for r in runs)
    print(
        f"subdiv {' '.join(ANALYZE)} (load {os.getloadavg()[0]:.2f}): median of {RUNS}: {wall:.2f} s wall, "
        f"{cpu:.2f} s CPU"
    )
    ok = wall <= 0.6
    print(
        f"  goal <= 0.6 s (quiet): {wall:.2f} s wall -> {verdict(ok)}"
        + ("" if ok or cpu > 0.6 else f" (CPU {cpu:.2f} s: the machine's load, not the command)")
    )
    return {
        "command": "subdiv " + " ".join(ANALYZE),
        "runs": RUNS,
        "load": load,
        "wall_s": wall,
        "cpu_s": cpu,
        "limit_s": 0.6,
        "met": ok,
    }


def figures() -> dict:
    load = round(os.getloadavg()[0], 2)
    env = {k: v for k, v in os.environ.items() if k not in ("DISPLAY", "WAYLAND_DISPLAY")}
    times = {1: [], 2: []}
    with tempfile.TemporaryDirectory() as tmp:
        print(
            f"subdiv figures, --jobs 1 and --jobs 2 alternated, {FIGURE_RUNS} each (load {os.getloadavg()[0]:.2f}):",
            flush=True,
        )
        for i in range(FIGURE_RUNS):
            for jobs in (1, 2):
                wall, _ = timed(["figures", "--out", f"{tmp}/{jobs}-{i}", "--jobs", str(jobs)], env=env)
                times[jobs].append(wall)
                print(f"  --jobs {jobs}: {wall:.1f} s", flush=True)
    serial, pool = statistics.median(times[1]), statistics.median(times[2])
    ok = pool <= 0.6 * serial
    print(
        f"  goal: the pool of two <= 0.6 x serial on 2 cores: {pool:.1f} / {serial:.1f} s = {pool / serial:.2f}"
        f" -> {verdict(ok)} (load {os.getloadavg()[0]:.2f})"
    )
    return {
        "runs": FIGURE_RUNS,
        "load": load,
        "serial_s": serial,
        "pool_s": pool,
        "ratio": pool / serial,
        "limit": 0.6,
        "met": ok,
        "serial_runs_s": times[1],
        "pool_runs_s": times[2],
    }


def main() -> int:
    """Both goals, each into its results file (bench/results.py); ``--no-figures``: the analyze one only."""
    from bench import results

    started = results.conditions()
    results.record("analyze", analyze(), started)
    if "--no-figures" not in sys.argv:
        started = results.conditions()
        results.record("figures", figures(), started)
    return 0


if __name__ == "__main__":
    sys.exit(main())
