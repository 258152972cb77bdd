"""app/qt/deferred.py and the studio's start preparation (app/qt/process.prepare_start): a deferred
module is imported at its first use, once, whatever imports it before; pyvista's plotting package then
imports without matplotlib's pyplot, figure and axes, and works as before once something uses them; the
window's modules import neither those nor scipy.signal, scipy.optimize, scipy.linalg, numba or flint."""

import json
import subprocess
import sys
import textwrap

from tests.layout import ROOT

PACKAGE = {
    "pkg/__init__.py": "",
    "pkg/heavy.py": "import os\nRUNS = int(os.environ.get('HEAVY_RUNS', '0')) + 1\n"
    "os.environ['HEAVY_RUNS'] = str(RUNS)\nVALUE = 42\ndef twice(x):\n    return 2 * x\n",
}


def run(code: str, cwd, package: bool = False) -> dict:
    if package:
        for name, text in PACKAGE.items():
            (cwd / name).parent.mkdir(exist_ok=True)
            (cwd / name).write_text(text)
    r = subprocess.run(
        [sys.executable, "-c", textwrap.dedent(code)], cwd=cwd, capture_output=True, text=True, timeout=120
    )
    assert r.returncode == 0, r.stderr
    return json.loads(r.stdout.splitlines()[-1])


def test_a_deferred_module_runs_once_at_its_first_attribute(tmp_path):
    out = run(
        """
        import json, os, sys, threading
        from subdivstudio.app.qt import deferred
        stub = deferred.defer("pkg.heavy")
        import pkg.heavy as h                # the way pyvista imports pyplot
        from pkg import heavy                # and the other way
        import pkg.heavy
        same = h is stub and heavy is stub and pkg.heavy is stub
        before = os.environ.get("HEAVY_RUNS"), stub.loaded(), hasattr(h, "__path__")
        got = []
        ts = [threading.Thread(target=lambda: got.append(h.twice(h.VALUE))) for _ in range(4)]
        [t.start() for t in ts]; [t.join() for t in ts]
        real = sys.modules["pkg.heavy"]
        import pkg.heavy as again
        print(json.dumps({"same": same, "before": before, "got": got, "runs": os.environ["HEAVY_RUNS"],
                          "loaded": stub.loaded(), "real": real is not stub and again is real,
                          "value": real.VALUE, "dir": "twice" in dir(stub),
                          "again": deferred.defer("pkg.heavy"), "missing": deferred.defer("pkg.nothing")}))
        """,
        tmp_path,
        package=True,
    )
    assert out["same"]
    assert out["before"] == [None, False, False]  # imported three times, run never; probing is not a use
    assert out["got"] == [84] * 4 and out["runs"] == "1"  # four threads' first use: one run
    assert out["loaded"] and out["real"] and out["value"] == 42 and out["dir"]
    assert out["again"] is None and out["missing"] is None  # imported already / not there: nothing done


def test_prepare_start_keeps_pyplot_out_of_pyvistas_import_until_it_is_used():
    out = run(
        """
        import gc, json, sys
        from subdivstudio.app.qt import heap, process
        process.prepare_start()
        paused = not gc.isenabled()
        import pyvista, pyvista.plotting
        from subdivstudio.app.qt import main_window
        early = sorted(m for m in ("matplotlib.figure", "matplotlib.axes", "matplotlib.projections",
                                   "scipy.signal", "scipy.optimize", "scipy.linalg", "numba", "flint")
                       if m in sys.modules)   # nothing the first frame does not need (docs/performance.md)
        stub = sys.modules["matplotlib.pyplot"]
        was = stub.loaded()
        cycler = pyvista.plotting.colors.get_matplotlib_theme_cycler()   # pyvista's use of pyplot
        import matplotlib.pyplot as plt
        frozen = heap.settle()
        print(json.dumps({"paused": paused, "early": early, "was": was, "now": stub.loaded(),
                          "real": plt is not stub and plt.rcParams is stub.rcParams,
                          "cycler": len(list(cycler)), "enabled": gc.isenabled(), "frozen": frozen,
                          "fig": plt.Figure.__name__}))
        """,
        ROOT,
    )
    assert out["paused"] and out["early"] == [] and out["was"] is False
    assert out["now"] and out["real"] and out["cycler"] == 10 and out["fig"] == "Figure"
    assert out["enabled"] and out["frozen"] > 100_000  # settle resumed the collector and froze the imports
