"""The closed-polygon kernels against their yardsticks, as ratios measured in one run, on the machine as
it is ("quiet") and again with one CPU-bound process that this bench starts beside it ("loaded").

Yardsticks: the plain numpy references (``bench/reference.py``); ``scipy.signal.upfirdn`` applied level
by level with periodic padding (linear schemes; the points must agree to 1e-12); and the true floor of a
level-by-level refinement, allocating and writing each level's output once.  The engine fuses all levels
(only the final output is written), so the floor of writing the final output once is shown as well.
Every time is the median of interleaved rounds (the yardsticks run between the engine's runs, so a burst
of load on the machine hits both)."""

import os
import statistics
import subprocess
import sys
import time

import numpy as np

from subdivstudio import schemes
from subdivstudio.schemes import kernels
from bench import reference

K, LEVELS, N0 = 8, 11, 512
GOALS = {"upfirdn": (4.0, 3.0), "plain_kappa": (40.0, 40.0), "floor": 2.0}


def control_polygon():
    rng = np.random.default_rng(0)
    t = np.sort(rng.random(N0)) * 2 * np.pi
    return np.c_[np.cos(t), np.sin(t)] * (1 + 0.1 * rng.random((N0, 1)))


def interleaved(fns: dict, rounds: int, slow=()) -> dict:
    """Median seconds of each function over ``rounds`` interleaved rounds (``slow`` ones: every third)."""
    ts = {name: [] for name in fns}
    for r in range(rounds):
        for name, fn in fns.items():
            if name in slow and r % 3:
                continue
            t = time.perf_counter()
            fn()
            ts[name].append(time.perf_counter() - t)
    return {name: statistics.median(v) for name, v in ts.items()}


def measure(P) -> list:
    rows = []
    for label, s in [
        ("L", schemes.make("L", k=K)),
        ("C", schemes.make("C", k=K)),
        ("DD n=3", schemes.make("DD", n=3, k=K)),
        ("kappa", schemes.make("kappa", k=K)),
    ]:
        fns = {
            "engine": lambda: s.subdivide(P, levels=LEVELS),
            "floor": lambda: reference.output_floor(P, LEVELS),
            "final": lambda: reference.final_floor(P, LEVELS),
        }
        if s.linear:
            mask, off = s.smoothing_mask()
            fns["plain"] = lambda: reference.linear_subdivide(P, mask, off, K, LEVELS)
            fns["upfirdn"] = lambda: reference.upfirdn_subdivide(P, s.response(), LEVELS)
            diff = np.abs(fns["engine"]() - fns["upfirdn"]()).max()
            assert diff < 1e-12, f"{label}: engine and upfirdn differ by {diff:.3g}"
        else:
            fns["plain"] = lambda: reference.kappa_subdivide(P, K, LEVELS)
        rows.append((label, interleaved(fns, 9, slow=("plain",))))
    return rows


def report(rows, loaded: bool) -> None:
    print(
        f"{'scheme':<8}{'engine':>9}{'plain numpy':>13}{'x':>7}{'upfirdn':>10}{'x':>7}"
        f"{'floor':>9}{'engine/floor':>14}{'final floor':>13}{'engine/final':>14}"
    )
    for label, t in rows:
        e = t["engine"]
        up = f"{t['upfirdn'] * 1e3:>8.1f}ms{t['upfirdn'] / e:>6.1f}x" if "upfirdn" in t else f"{'-':>10}{'':>7}"
        print(
            f"{label:<8}{e * 1e3:>7.1f}ms{t['plain'] * 1e3:>11.0f}ms{t['plain'] / e:>6.1f}x{up}"
            f"{t['floor'] * 1e3:>7.1f}ms{e / t['floor']:>13.2f}x"
            f"{t['final'] * 1e3:>11.1f}ms{e / t['final']:>13.2f}x"
        )
    goals = []
    for label, t in rows:
        e = t["engine"]
        if "upfirdn" in t:
            need = GOALS["upfirdn"][loaded]
            goals.append(f"{label} vs upfirdn >= {need:g}x: {'met' if t['upfirdn'] / e >= need else 'NOT met'}")
            if not loaded:
                goals.append(
                    f"{label} within {GOALS['floor']:g}x the floor: "
                    f"{'met' if e / t['floor'] <= GOALS['floor'] else 'NOT met'}"
                )
        else:
            need = GOALS["plain_kappa"][loaded]
            goals.append(f"{label} vs plain numpy >= {need:g}x: {'met' if t['plain'] / e >= need else 'NOT met'}")
    print("goals: " + "; ".join(goals))
    kappa = dict(rows).get("kappa")
    share = kappa_stage_share(kappa["engine"]) if kappa else None
    if share:
        print(
            f"kappa: its stage alone over the kernel's {share[0] / 1e6:.1f}M point evaluations takes "
            f"{share[1]:.2f}x the kernel's time (the kernel is its arithmetic)"
        )


def kappa_evaluations(n0: int, k: int, levels: int, block: int) -> int:
    """How many S_kappa point evaluations ``fused.kappa_levels`` makes for the whole output (the same
    block and halo arithmetic: the odd points of each level, then k stages each 3 points shorter)."""
    total, n_out = 0, n0 << levels
    for ba in range(0, n_out, block):
        lo, hi = ba, min(ba + block, n_out)
        for _ in range(levels, 0, -1):
            ilo, ihi = (lo - k) // 2, (hi + 2 * k + 1) // 2
            cnt = ihi - ilo
            total += cnt + sum(2 * cnt - 3 * (s + 1) for s in range(k))
            lo, hi = ilo - 1, ihi + 2
    return total


def kappa_stage_share(seconds_engine: float):
    """The kappa kernel's arithmetic alone: its stage function run over as many point evaluations as the
    kernel makes (on a buffer in cache), as a fraction of the kernel's time; None without numba."""
    from subdivstudio.schemes import fused, jit

    if not jit.AVAILABLE:
        return None
    import numba

    stage = fused._kappa_stage

    @numba.njit(nogil=True, fastmath=True, error_model="numpy")
    def repeat(x, y, u, v, w, times, count):
        for _ in range(times):
            stage(x, y, 0, u, v, count, w)

    count = 8192
    t = np.linspace(0, 2 * np.pi, count + 3)
    x, y, u, v = 0.5 * np.cos(t), 0.5 * np.sin(t), np.empty(count), np.empty(count)
    w = np.empty((3, count + 2))
    evaluations = kappa_evaluations(N0, K, LEVELS, 2 * kernels.BLOCK)
    repeat(x, y, u, v, w, 1, count)
    times = []
    for _ in range(7):
        t0 = time.perf_counter()
        repeat(x, y, u, v, w, evaluations // count, count)
        times.append(time.perf_counter() - t0)
    return evaluations, statistics.median(times) / seconds_engine


def machine() -> str:
    """The CPU (model name, family/model, vector extensions) and the library versions."""
    import platform
    import scipy

    try:
        import numba

        jit_version = numba.__version__
    except ImportError:
        jit_version = "not installed"
    info = {}
    try:
        with open("/proc/cpuinfo") as f:
            for line in f:
                key, _, value = line.partition(":")
                info.setdefault(key.strip(), value.strip())
    except OSError:
        pass
    flags = info.get("flags", "").split()
    vector = "AVX-512" if "avx512f" in flags else ("AVX2" if "avx2" in flags else "no AVX2")
    cpu = (
        f"{info.get('model name', platform.processor() or platform.machine())} (family "
        f"{info.get('cpu family', '?')}, model {info.get('model', '?')}, {vector})"
    )
    return (
        f"{cpu}, {os.cpu_count()} cores; Python {platform.python_version()}, numpy {np.__version__}, "
        f"scipy {scipy.__version__}, numba {jit_version}"
    )


def run() -> None:
    st = kernels.warm_up()
    P = control_polygon()
    print(machine())
    print(
        f"closed {N0}-gon, {LEVELS} levels, k = {K}: {N0 * 2**LEVELS:,} output points; kernels {st['linear']}"
        f" / {st['kappa']}, one thread; medians of interleaved rounds"
    )
    for loaded in (False, True):
        hog = None
        if loaded:
            hog = subprocess.Popen([sys.executable, "-c", "while True: pass"])
            time.sleep(1.0)
        try:
            load = os.getloadavg()[0]
            what = "loaded: one CPU-bound process beside the bench" if loaded else "quiet: nothing started by the bench"
            print(f"\n{what} (1-min load average {load:.2f} on {os.cpu_count()} cores as it starts)")
            report(measure(P), loaded)
        finally:
            if hog is not None:
                hog.kill()
                hog.wait()


if __name__ == "__main__":
    run()
