"""``make bench``: times as medians of several runs, and ratios measured in the same run."""
import os
import statistics
import sys
import time
import tracemalloc

import numpy as np

from subdivstudio import schemes
from bench import reference


def median_time(fn, repeat=5):
    ts = []
    for _ in range(repeat):
        t = time.perf_counter()
        fn()
        ts.append(time.perf_counter() - t)
    return statistics.median(ts)


def engine():
    rng = np.random.default_rng(0)
    t = np.sort(rng.random(512)) * 2 * np.pi
    P = np.c_[np.cos(t), np.sin(t)] * (1 + 0.1 * rng.random((512, 1)))
    k, L = 8, 11
    print(f"closed polygon of 512 points, {L} levels, k = {k}: {512 * 2 ** L:,} output points\n")
    floor = median_time(lambda: reference.copy_floor(P, k, L))
    print(f"{'scheme':<22}{'time':>10}{'plain numpy':>14}{'speed-up':>10}{'/ floor':>9}")
    rows = []
    for label, s in [("L", schemes.make("L", k=k)), ("C", schemes.make("C", k=k)),
                     ("DD n=3", schemes.make("DD", n=3, k=k)), ("kappa", schemes.make("kappa", k=k))]:
        ours = median_time(lambda: s.subdivide(P, levels=L))
        if s.linear:
            mask, off = s.smoothing_mask()
            plain = median_time(lambda: reference.linear_subdivide(P, mask, off, k, L), repeat=3)
        else:
            plain = median_time(lambda: reference.kappa_subdivide(P, k, L), repeat=3)
        rows.append((label, ours, plain))
        print(f"{label:<22}{ours * 1e3:>8.1f}ms{plain * 1e3:>12.1f}ms{plain / ours:>9.1f}x{ours / floor:>8.1f}x")
    print(f"{'memory-copy floor':<22}{floor * 1e3:>8.1f}ms")
    v = schemes.make("variational", order=3)
    for closed in (True, False):
        base = 2 ** 14 if closed else 2 ** 12
        t1 = median_time(lambda: v.step(np.random.default_rng(1).random((base, 2)), closed=closed))
        t4 = median_time(lambda: v.step(np.random.default_rng(1).random((4 * base, 2)), closed=closed))
        kind = "closed (FFT)" if closed else "open (banded)"
        print(f"variational E3 {kind}: N={base}: {t1 * 1e3:.2f} ms, 4N: {t4 * 1e3:.2f} ms, ratio {t4 / t1:.2f} "
              f"(O(N) is 4, O(N log N) slightly above)")
    big = np.random.default_rng(2).random((2 ** 20, 2))
    tb = median_time(lambda: v.step(big, closed=True), repeat=3)
    print(f"variational E3 closed, 2^20 points, one level: {tb:.3f} s")
    tracemalloc.start()
    Q = schemes.make("C", k=8).subdivide(P, levels=L)
    peak = tracemalloc.get_traced_memory()[1]
    tracemalloc.stop()
    print(f"peak memory refining to {len(Q):,} points (C, k=8): {peak / 2 ** 20:.1f} MiB = "
          f"{peak / Q.nbytes:.2f} x the output array ({Q.nbytes / 2 ** 20:.1f} MiB)")


def regularity():
    from subdivstudio.analysis import regularity as reg
    print()
    for k in range(5):
        s = schemes.make("C", k=k)
        t = median_time(lambda: reg.holder(s), repeat=3)
        h = reg.holder(s)
        print(f"holder(C, k={k}): {t:.3f} s, [{h.lower:.4f}, {h.upper:.4f}] exact={h.exact}")


def studio():
    if not os.environ.get("DISPLAY"):
        print("\nstudio: skipped (no DISPLAY; `make bench` runs it under xvfb-run)")
        return
    from qtpy.QtWidgets import QApplication
    from subdivstudio.app.qt.main_window import MainWindow
    from subdivstudio.app.session_io import DEFAULT_SESSION
    app = QApplication.instance() or QApplication([])
    print()
    for label, npts, levels in (("default session (8 points, 6 levels)", None, None),
                                ("64-point polygon, 8 levels", 64, 8)):
        w = MainWindow(ask_on_close=False)
        w.load(DEFAULT_SESSION)
        if npts:
            t = np.linspace(0, 2 * np.pi, npts, endpoint=False)
            w.session.set_points(np.c_[np.cos(t), np.sin(t)] * (1 + 0.2 * np.sin(5 * t))[:, None])
            w.session.set_levels(levels)
        w.show()
        for _ in range(30):
            app.processEvents()
        w.runner.wait(20000)
        P = w.session.points
        ts, tv, tr = [], [], []
        w.viewport._drag = 1                    # as during a drag: the viewport path, no anti-aliasing
        w.viewport.plotter.disable_anti_aliasing()
        w.session.begin_drag()
        for i in range(40):
            t0 = time.perf_counter()
            w.session.move_point(1, P[1] + [0.002 * i, 0.001 * i])
            w.update_viewport()                 # pipeline (curve only) + scene update + render
            tv.append(time.perf_counter() - t0)
            t0 = time.perf_counter()
            w.viewport.plotter.render()
            tr.append(time.perf_counter() - t0)
        w.viewport._drag = None
        w.viewport.plotter.enable_anti_aliasing("fxaa")
        w.session.end_drag()
        for i in range(15):
            t0 = time.perf_counter()
            w.session.move_point(1, P[1] + [0.002 * i, 0.001 * i])
            w.update_all("points")              # everything, panels drawn synchronously
            for p in w.panels.values():
                p.canvas.draw()
            ts.append(time.perf_counter() - t0)
        print(f"studio, {label}: during a drag, move -> finished render {statistics.median(tv) * 1e3:.1f} ms "
              f"(of which the bare VTK render {statistics.median(tr) * 1e3:.1f} ms); with every panel "
              f"redrawn {statistics.median(ts) * 1e3:.1f} ms (panels refresh at most every "
              "120 ms while dragging)")
        w.close()


if __name__ == "__main__":
    engine()
    regularity()
    __import__("bench.studio").studio.main()      # stalls and drag frames (bench/studio.py)
    sys.exit(0)
