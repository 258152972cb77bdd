"""The 3-D viewport's scene (app/scene3d.py) of this tree against the one of a git revision, in one run:
each in a native VTK window of the same size, fed the same drag (the default session made 3-D, point 1
moved in its plane, 89 moves), the two alternating frame by frame.  A frame is the scene's update and its
render; the bench prints wall and CPU time (every thread of the process: llvmpipe rasterizes on its own
threads) and their ratios.  Under a display:

    xvfb-run -a -s "-screen 0 1600x1000x24" .venv/bin/python -m bench.space_scene [REVISION]

(REVISION: main by default; its app/scene3d.py is read with ``git show``, the rest of the app is this
tree's)."""

from __future__ import annotations

import importlib.util
import os
import statistics
import subprocess
import sys
import tempfile
import time
from pathlib import Path

import numpy as np

SIZE = (777, 591)  # the studio's viewport at its default window size
MOVES = 90


def scene_module(revision: str):
    """app/scene3d.py of ``revision`` as a module of this tree's package (its relative imports are this
    tree's modules)."""
    root = Path(__file__).resolve().parents[1]
    text = subprocess.run(
        ["git", "show", f"{revision}:app/scene3d.py"], cwd=root, capture_output=True, text=True, check=True
    ).stdout
    path = Path(tempfile.mkdtemp()) / "scene3d.py"
    path.write_text(text)
    name = "subdivstudio.app.scene3d_at_revision"
    spec = importlib.util.spec_from_file_location(name, path)
    module = importlib.util.module_from_spec(spec)
    sys.modules[name] = module
    spec.loader.exec_module(module)
    return module


def drag_results():
    """(points, Results) of each move of the drag."""
    from subdivstudio.app.model import Session
    from subdivstudio.app.pipeline import Pipeline
    from subdivstudio.app.session_io import DEFAULT_SESSION, read_session

    d = read_session(DEFAULT_SESSION)
    s = Session(d["points"], closed=d["closed"], scheme=(d["scheme"]["name"], d["scheme"]["params"]))
    s.set_dimension(3)
    pipeline, P0, out = Pipeline(), s.points, []
    for k in range(MOVES):
        s.move_point(1, P0[1] + [0.05 * np.sin(k / 6), 0.04 * (1 - np.cos(k / 6)), 0.0])
        out.append((s.points, pipeline.compute(s, panels=False, budget=5000, scheme=False)))
    return s, out


def main():
    if not os.environ.get("DISPLAY"):
        print("space_scene: skipped (no DISPLAY; run it under xvfb-run)")
        return
    from qtpy.QtWidgets import QApplication, QVBoxLayout, QWidget

    revision = sys.argv[1] if len(sys.argv) > 1 else "main"
    app = QApplication.instance() or QApplication([])
    from subdivstudio.app import scene3d
    from subdivstudio.app.qt.native_view import make_plotter

    session, results = drag_results()
    views = {}
    for name, module in ((revision, scene_module(revision)), ("this tree", scene3d)):
        w = QWidget()
        layout = QVBoxLayout(w)
        layout.setContentsMargins(0, 0, 0, 0)
        p = make_plotter(w, multi_samples=1)
        layout.addWidget(p.interactor)
        scene = module.Scene3D(p)
        p.add_axes(line_width=2, labels_off=True)  # as the viewport
        w.resize(*SIZE)
        w.show()
        views[name] = (w, p, scene)
    for _ in range(20):
        app.processEvents()
        time.sleep(0.01)
    view = session.view
    for _, p, scene in views.values():
        scene.update(view, results[0][0], session.closed, results[0][1])
        p.view_xy()
        scene.fit(results[0][0], results[0][1].drawn.Q)
        p.render()
    times = {name: ([], []) for name in views}
    for k, (P, res) in enumerate(results[1:]):
        for name in list(views)[:: 1 if k % 2 else -1]:
            _, p, scene = views[name]
            t0, c0 = time.perf_counter(), time.process_time()
            scene.update(view, P, session.closed, res)
            p.render()
            times[name][0].append((time.perf_counter() - t0) * 1000)
            times[name][1].append((time.process_time() - c0) * 1000)
        app.processEvents()
    print(
        f"space scene: {len(results) - 1} drag frames each, alternating; load average {os.getloadavg()[0]:.1f} "
        f"on {os.cpu_count()} cores"
    )
    for name, (wall, cpu) in times.items():
        print(
            f"  {name:<10} update + render: wall p50 {statistics.median(wall):5.1f} p95 {np.percentile(wall, 95):5.1f}"
            f" ms; CPU p50 {statistics.median(cpu):5.1f} p95 {np.percentile(cpu, 95):5.1f} ms"
        )
    (wa, ca), (wb, cb) = times.values()
    print(
        f"  this tree / {revision}: CPU {statistics.median(cb) / statistics.median(ca):.2f}, "
        f"wall {statistics.median(wb) / statistics.median(wa):.2f}"
    )
    for w, _, _ in views.values():
        w.close()


if __name__ == "__main__":
    main()
