"""Studio starts: ``python -m bench.starts [N] [HOGS]`` (default 20 starts, 2 CPU-bound
processes), under a display (xvfb-run; ``make bench-starts``).

Each start is ``subdiv studio --screenshot`` on the default session, timed from launch by the studio's own
milestones (``SUBDIV_START_TIMES``, app/qt/start_times.py): the first interactive viewport frame and every
panel drawn.  A cold start runs on an empty kernel cache; the bench then waits for the kernels' child it
left behind to fill the cache (so that no compile runs beside the next start).  Prints medians quiet and
beside HOGS CPU-bound processes, then N starts beside them, the first cold (each must exit 0 with its
screenshot within 30 s), and each goal of docs/performance.md with whether it is met.  The load average is
printed with each block: on a shared machine the absolute times are pessimistic."""

from __future__ import annotations

import contextlib
import json
import os
import signal
import statistics
import subprocess
import sys
import tempfile
import time
from pathlib import Path

QUIET = {"warm": 5, "cold": 3}
BUSY = {"warm": 3, "cold": 2}
LIMIT_S = 30.0
#: (what, block, measure, seconds)
GOALS = [
    ("first frame, quiet, warm cache", "quiet warm", "first_frame", 1.5),
    ("first frame, quiet, cold cache", "quiet cold", "first_frame", 2.0),
    ("every panel drawn, quiet", "quiet warm", "panels", 3.0),
    ("first frame beside the CPU-bound processes (warm)", "busy warm", "first_frame", 4.0),
    ("every panel drawn beside them (warm)", "busy warm", "panels", 8.0),
]


_COUNT = [0]
LOADS = {}  # block -> the 1-minute load average as it began


def one(i: int, cache: Path, out: Path) -> dict:
    """One start: {ok, what, wall, first_frame, panels, kernels} in seconds from launch."""
    _COUNT[0] += 1
    shot, times = out / f"start-{_COUNT[0]}.png", out / f"times-{_COUNT[0]}.json"
    env = {k: v for k, v in os.environ.items() if not k.startswith(("NUMBA_", "SUBDIV_NO_NUMBA"))}
    env.update(SUBDIV_KERNEL_CACHE=str(cache), PYTHONFAULTHANDLER="1", SUBDIV_START_TIMES=str(times))
    t0 = time.time()
    try:
        p = subprocess.run(
            [sys.executable, "-m", "subdivstudio", "studio", "--screenshot", str(shot)],
            env=env,
            cwd=out,
            capture_output=True,
            text=True,
            timeout=300,
        )
        rc, err = p.returncode, p.stderr
    except subprocess.TimeoutExpired:
        rc, err = None, "timed out after 300 s"
    wall = time.time() - t0
    ok = rc == 0 and shot.exists() and shot.stat().st_size > 10000
    what = (
        "ok" if ok else ("timeout" if rc is None else f"signal {signal.Signals(-rc).name}" if rc < 0 else f"exit {rc}")
    )
    got = {}
    with contextlib.suppress(OSError, ValueError):
        got = json.loads(times.read_text())
    res = {"ok": ok, "what": what, "wall": wall, "tail": err.strip().splitlines()[-1:] if not ok else []}
    for key in ("first_frame", "panels"):
        res[key] = got[key] - t0 if key in got else None
    res["kernels"] = got["kernels"][1] if "kernels" in got else "-"
    res["cpu"] = got.get("first_frame_cpu")
    res["switch_ms"] = got.get("switch_ms")
    return res


def _lock_held(cache: Path) -> bool:
    import fcntl

    for lock in cache.rglob(".lock"):
        with open(lock, "rb") as f:
            try:
                fcntl.flock(f, fcntl.LOCK_EX | fcntl.LOCK_NB)
            except OSError:
                return True
            fcntl.flock(f, fcntl.LOCK_UN)
    return False


def wait_for_cache(cache: Path, limit_s: float = 300.0) -> float:
    """Wait until the kernels' child of a cold start has filled ``cache`` (both kernels, lock free)."""
    t0 = time.monotonic()
    while time.monotonic() - t0 < limit_s:
        if len(list(cache.rglob("*.nbi"))) >= 2 and not _lock_held(cache):
            break
        time.sleep(0.2)
    return time.monotonic() - t0


@contextlib.contextmanager
def hogs(n: int):
    procs = [subprocess.Popen([sys.executable, "-c", "while True: pass"]) for _ in range(n)]
    try:
        time.sleep(1.0 if n else 0.0)
        yield
    finally:
        for p in procs:
            p.kill()
            p.wait()


def _fmt(x):
    return "  -  " if x is None else f"{x:5.2f}"


def block(name: str, label: str, tmp: Path, counts: dict) -> dict:
    """Cold and warm starts; returns {"<name> cold": [results], "<name> warm": [...]}."""
    out = {}
    LOADS[name] = round(os.getloadavg()[0], 2)
    print(f"{label} (load {LOADS[name]:.2f}):", flush=True)
    warm_cache = None
    for kind in ("cold", "warm"):
        out[f"{name} {kind}"] = []
        for _ in range(counts[kind]):
            if kind == "cold" or warm_cache is None:
                cache = Path(tempfile.mkdtemp(dir=tmp, prefix="cache-"))
            else:
                cache = warm_cache
            r = one(len(out[f"{name} {kind}"]) + 100 * (kind == "warm"), cache, tmp)
            out[f"{name} {kind}"].append(r)
            print(
                f"  {kind}: first frame {_fmt(r['first_frame'])} s ({_fmt(r['cpu'])} s CPU), panels "
                f"{_fmt(r['panels'])} s, exit after "
                f"{r['wall']:5.2f} s, kernels {r['kernels']:<6} {r['what']}"
                + (f"  {r['tail'][0]}" if r["tail"] else ""),
                flush=True,
            )
            if kind == "cold":
                wait_for_cache(cache)
                warm_cache = cache
    return out


def median(rs, key):
    vals = [r[key] for r in rs if r[key] is not None]
    return statistics.median(vals) if vals else None


def main(n: int = 20, n_hogs: int = 2) -> int:
    from bench import results as bench_results

    started = bench_results.conditions()
    print(
        f"studio starts on {os.cpu_count()} cores, default session; seconds from launch (load "
        f"{os.getloadavg()[0]:.2f}: a 'quiet' block above a load of about 1 is not quiet)"
    )
    with tempfile.TemporaryDirectory() as tmpdir:
        tmp = Path(tmpdir)
        results = block("quiet", "quiet", tmp, QUIET)
        with hogs(n_hogs):
            results.update(block("busy", f"beside {n_hogs} CPU-bound processes", tmp, BUSY))
            cache = Path(tempfile.mkdtemp(dir=tmp, prefix="cache-"))
            print(
                f"{n} starts beside {n_hogs} CPU-bound processes (load {os.getloadavg()[0]:.2f}); start 1 on an "
                "empty kernel cache",
                flush=True,
            )
            tally = []
            for i in range(1, n + 1):
                r = one(i, cache, tmp)
                tally.append(r)
                print(
                    f"  start {i:2d} ({'cold' if i == 1 else 'warm'}): {r['what']:<8} exit after {r['wall']:5.1f} s,"
                    f" first frame {_fmt(r['first_frame'])} s" + (f"  {r['tail'][0]}" if r["tail"] else ""),
                    flush=True,
                )
    good = sum(r["ok"] and r["wall"] <= LIMIT_S for r in tally)
    print(f"{good}/{n} starts succeeded within {LIMIT_S:.0f} s")
    print("goals (medians):")
    met_all = good == n
    goals = []
    for what, key, measure, limit in GOALS:
        m = median(results.get(key, []), measure)
        met = m is not None and m <= limit
        met_all &= met
        cpu = median(results.get(key, []), "cpu") if measure == "first_frame" else None
        goals.append({"what": what, "block": key, "limit_s": limit, "median_s": m, "cpu_s": cpu, "met": met})
        print(
            f"  {what} <= {limit:g} s: {_fmt(m)} s -> {'met' if met else 'NOT met'}"
            + (f" (CPU to the first frame {cpu:.2f} s)" if cpu is not None else "")
        )
    print(
        f"  {n} of {n} starts beside {n_hogs} CPU-bound processes within {LIMIT_S:.0f} s, cold first: {good}/{n} "
        f"-> {'met' if good == n else 'NOT met'}"
    )
    blocks = {}
    for key, rs in results.items():
        stalls = [sum(r["switch_ms"]) for r in rs if r.get("switch_ms")]
        longest = [max(r["switch_ms"]) for r in rs if r.get("switch_ms")]
        blocks[key] = {
            "starts": len(rs),
            "load": LOADS.get(key.split()[0]),
            "first_frame_s": median(rs, "first_frame"),
            "first_frame_cpu_s": median(rs, "cpu"),
            "panels_s": median(rs, "panels"),
            "switch_stall_ms": statistics.median(stalls) if stalls else None,
            "switch_longest_ms": statistics.median(longest) if longest else None,
        }
    bench_results.record(
        "starts",
        {
            "hogs": n_hogs,
            "blocks": blocks,
            "goals": goals,
            "under_load": {"starts": n, "within_limit": good, "limit_s": LIMIT_S},
        },
        started,
    )
    return 0 if all(r["ok"] for r in tally) else 1


if __name__ == "__main__":
    args = [int(a) for a in sys.argv[1:3]]
    sys.exit(main(*args))
