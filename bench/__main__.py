"""``make bench``: times as medians of several runs, and ratios measured in the same run."""

import statistics
import sys
import time
import tracemalloc

import numpy as np

from subdivstudio import schemes


def median_time(fn, repeat=5):
    ts = []
    for _ in range(repeat):
        t = time.perf_counter()
        fn()
        ts.append(time.perf_counter() - t)
    return statistics.median(ts)


def engine():
    from bench import kernels

    kernels.run()
    print()
    P = kernels.control_polygon()
    L = kernels.LEVELS
    v = schemes.make("variational", order=3)
    for closed in (True, False):
        base = 2**14 if closed else 2**12
        t1 = median_time(lambda: v.step(np.random.default_rng(1).random((base, 2)), closed=closed))
        t4 = median_time(lambda: v.step(np.random.default_rng(1).random((4 * base, 2)), closed=closed))
        kind = "closed (FFT)" if closed else "open (banded)"
        print(
            f"variational E3 {kind}: N={base}: {t1 * 1e3:.2f} ms, 4N: {t4 * 1e3:.2f} ms, ratio {t4 / t1:.2f} "
            f"(O(N) is 4, O(N log N) slightly above)"
        )
    big = np.random.default_rng(2).random((2**20, 2))
    tb = median_time(lambda: v.step(big, closed=True), repeat=3)
    print(f"variational E3 closed, 2^20 points, one level: {tb:.3f} s")
    tracemalloc.start()
    Q = schemes.make("C", k=8).subdivide(P, levels=L)
    peak = tracemalloc.get_traced_memory()[1]
    tracemalloc.stop()
    print(
        f"peak memory refining to {len(Q):,} points (C, k=8): {peak / 2**20:.1f} MiB = "
        f"{peak / Q.nbytes:.2f} x the output array ({Q.nbytes / 2**20:.1f} MiB)"
    )


def regularity():
    from subdivstudio.analysis import regularity as reg

    print()
    for k in range(5):
        s = schemes.make("C", k=k)
        t = median_time(lambda: reg.holder(s), repeat=3)
        h = reg.holder(s)
        print(f"holder(C, k={k}): {t:.3f} s, [{h.lower:.4f}, {h.upper:.4f}] {h.label}")


if __name__ == "__main__":
    engine()
    regularity()
    __import__("bench.studio").studio.main()  # stalls and drag frames (bench/studio.py)
    __import__("bench.big_polygons").big_polygons.main()  # big control polygons (bench/big_polygons.py)
    print()
    __import__("bench.commands").commands.main()  # the command line's goals (bench/commands.py)
    sys.exit(0)
