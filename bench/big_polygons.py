"""Big control polygons in the studio's window: the longest GUI-thread stall, the wall time and the peak
memory of each case, each case in a child process of its own (its peak RSS is its own).

Cases: import a CSV of N points; open a session of N points; autosave with N points; move one point of
an N-point session.  A 2 ms QTimer heartbeat on the GUI thread measures the longest stall (bench/studio.py's
Heartbeat).  ``python -m bench.big_polygons`` runs the full sizes under xvfb-run (``make bench`` runs it);
``python -m bench.big_polygons CASE N`` one case (what the parent runs in each child)."""

from __future__ import annotations

import os
import resource
import subprocess
import sys
import tempfile
import time
from pathlib import Path

import numpy as np

CASES = (
    ("import-csv", 1_000_000),
    ("open", 1_400_000),
    ("open", 780_000),
    ("open", 100_000),
    ("autosave", 300_000),
    ("autosave", 1_000_000),
    ("move", 100_000),
    ("move", 1_000_000),
)


def ring(n):
    t = np.linspace(0, 2 * np.pi, n, endpoint=False)
    r = 1 + 0.25 * np.sin(5 * t)
    return np.c_[r * np.cos(t), r * np.sin(t)]


def session_file(folder: Path, n: int, levels: int = 0) -> Path:
    from subdivstudio.app.model import Session
    from subdivstudio.app.session_io import write_session

    s = Session()
    s.set_points(ring(n))
    s.set_levels(levels)
    p = folder / f"ring-{n}.json"
    write_session(p, s.to_dict())
    return p


def one(case: str, n: int) -> str:
    """Run one case in this process (under a display); a line of its numbers."""
    from qtpy.QtWidgets import QApplication

    from bench.studio import Heartbeat, idle
    from subdivstudio.app.qt.main_window import MainWindow
    from subdivstudio.app.qt.process import install
    from subdivstudio.app.session_io import DEFAULT_SESSION, write_points_csv

    install()
    app = QApplication.instance() or QApplication([])
    folder = Path(tempfile.mkdtemp(prefix="subdiv-big-"))
    os.environ["SUBDIV_AUTOSAVE_DIR"] = str(folder / "autosave")
    win = MainWindow(ask_on_close=False)
    win.load(DEFAULT_SESSION)
    win.show()
    hb = Heartbeat(app)
    hb.run(until=lambda: idle(win), limit=60)
    hb.run(seconds=0.5)
    if case == "import-csv":
        p = folder / "points.csv"
        write_points_csv(p, ring(n))
        win.session.set_levels(0)
        hb.run(until=lambda: idle(win), limit=60)
        act = lambda: win.import_csv(p)  # noqa: E731 (the checks below read the array, never a copy of it)
        done = lambda: idle(win) and len(win.session._points) == n  # noqa: E731
    elif case == "open":
        p = session_file(folder, n)
        act = lambda: win.load(p)  # noqa: E731
        done = lambda: idle(win) and len(win.session._points) == n and getattr(win, "_loading", None) is None  # noqa: E731
    elif case == "autosave":
        win.session.set_levels(0)
        win.session.set_points(ring(n))
        hb.run(until=lambda: idle(win), limit=600)
        from subdivstudio.app import autosave

        act = win.autosave_now
        done = lambda: idle(win) and autosave.path().exists() and not getattr(win, "_autosaving", None)  # noqa: E731
    elif case == "move":
        win.load(session_file(folder, n))
        hb.run(until=lambda: idle(win) and len(win.session._points) == n, limit=900)
        hb.run(seconds=0.5)
        P = win.session.points
        act = lambda: win.session.set_point(n // 3, P[n // 3] + [0.01, 0.02])  # noqa: E731
        done = lambda: idle(win) and win.results is not None and len(win.results.curve.Q) == n  # noqa: E731
    else:
        raise SystemExit(f"unknown case {case!r}")
    hb.start()
    t0 = time.perf_counter()
    act()
    ok = hb.run(until=done, limit=900)
    wall = time.perf_counter() - t0
    hb.run(seconds=0.3)
    stall = hb.stop()
    peak = resource.getrusage(resource.RUSAGE_SELF).ru_maxrss / 1024
    win.close()
    state = "" if ok else " (NOT DONE after 900 s)"
    return (
        f"{case:<10} {n:>9,} points: {wall:7.2f} s to done{state}, longest GUI stall {stall:8.1f} ms, "
        f"peak RSS {peak:6.0f} MB"
    )


def main():
    if len(sys.argv) == 3:
        print(one(sys.argv[1], int(float(sys.argv[2]))), flush=True)
        return
    if not os.environ.get("DISPLAY"):
        print("\nbig polygons: skipped (no DISPLAY; `make bench` runs it under xvfb-run)")
        return
    print(f"\nbig polygons in the window (load average {os.getloadavg()[0]:.1f} on {os.cpu_count()} cores)")
    for case, n in CASES:
        r = subprocess.run([sys.executable, "-m", "bench.big_polygons", case, str(n)], capture_output=True, text=True)
        last = (r.stdout.strip().splitlines() or [""])[-1]
        print(last if r.returncode == 0 else f"{case} {n:,}: failed rc {r.returncode}: {r.stderr.strip()[-300:]}")


if __name__ == "__main__":
    main()
