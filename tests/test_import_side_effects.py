"""Importing the package changes nothing of the process: every module of ``subdivstudio`` imported in one
fresh process, after the libraries it uses, leaves the thread switch interval, the garbage collector,
matplotlib's classes, the warning filters, the exception hook, the signal handlers and the environment as
they were.  The studio makes its process-wide settings in its entry point only (app.qt.process.install,
called by ``subdiv studio``), and the same probe sees that call change them."""

import json
import os
import subprocess
import sys

from tests.layout import ROOT, module_files

LIBRARIES = (
    "numpy",
    "scipy",
    "scipy.signal",
    "scipy.linalg",
    "matplotlib",
    "matplotlib.figure",
    "matplotlib.backends.backend_agg",
    "PIL.Image",
    "vtk",
    "pyvista",
    "qtpy.QtCore",
    "qtpy.QtWidgets",
    "pyvistaqt",
    "psygnal",
    "numba",
    "tqdm",
)

PROBE = """
import gc, importlib, inspect, json, os, signal, sys, warnings

def matplotlib_methods():
    import matplotlib.artist, matplotlib.axis, matplotlib.lines, matplotlib.text, matplotlib.figure
    import matplotlib.axes, matplotlib.collections, matplotlib.patches, matplotlib.backends.backend_agg
    out = {}
    for mod in (matplotlib.artist, matplotlib.axis, matplotlib.lines, matplotlib.text, matplotlib.figure,
                matplotlib.axes, matplotlib.collections, matplotlib.patches, matplotlib.backends.backend_agg):
        for cname, cls in vars(mod).items():
            if inspect.isclass(cls) and cls.__module__.startswith("matplotlib"):
                for name, f in vars(cls).items():
                    if callable(f):
                        out[f"{cls.__module__}.{cname}.{name}"] = id(f)
    return out

def state():
    return {"switchinterval": sys.getswitchinterval(), "gc_threshold": list(gc.get_threshold()),
            "gc_enabled": gc.isenabled(), "gc_frozen": gc.get_freeze_count(),
            "warning_filters": [repr(f) for f in warnings.filters],
            "excepthook": repr(sys.excepthook), "displayhook": repr(sys.displayhook),
            "signals": {str(int(s)): repr(signal.getsignal(s)) for s in signal.valid_signals()
                        if s not in (signal.SIGKILL, signal.SIGSTOP)},
            "environ": dict(os.environ), "matplotlib": matplotlib_methods(),
            "recursionlimit": sys.getrecursionlimit()}

for lib in LIBRARIES:
    importlib.import_module(lib)
before = state()
for name in MODULES:
    importlib.import_module(name)
after = state()
from subdivstudio.app.qt import figure_view, process
figure_view.new_figure((2, 2), 72)            # not installed: a panel figure patches nothing
unchanged = state()
process.install()
figure_view.new_figure((2, 2), 72)            # installed: the first panel figure makes the steps yield
installed = state()
print(json.dumps({"before": before, "after": after, "unchanged": unchanged, "installed": installed}))
"""


def probe():
    modules = sorted(files := module_files())
    assert "subdivstudio.app.qt.figure_view" in files and len(modules) > 60
    code = f"LIBRARIES = {LIBRARIES!r}\nMODULES = {modules!r}\n" + PROBE
    env = {**os.environ, "QT_QPA_PLATFORM": "offscreen"}
    r = subprocess.run([sys.executable, "-c", code], cwd=ROOT, capture_output=True, text=True, timeout=300, env=env)
    assert r.returncode == 0, r.stderr
    return json.loads(r.stdout.splitlines()[-1])


def test_importing_every_module_leaves_the_process_as_it_was():
    out = probe()
    before, after, installed = out["before"], out["after"], out["installed"]
    assert out["unchanged"]["matplotlib"] == before["matplotlib"]
    changed = {k: (before[k], after[k]) for k in before if before[k] != after[k] and k != "matplotlib"}
    assert not changed, changed
    patched = sorted(k for k in before["matplotlib"] if after["matplotlib"].get(k) != before["matplotlib"][k])
    assert not patched and set(after["matplotlib"]) == set(before["matplotlib"]), patched
    assert len(before["matplotlib"]) > 1000  # the probe sees matplotlib's methods
    # the entry point's install() (and, in its process, the first panel figure) does change them, and the
    # probe sees it
    assert installed["switchinterval"] == 0.0005 != before["switchinterval"]
    patched = sorted(k for k in before["matplotlib"] if installed["matplotlib"].get(k) != before["matplotlib"][k])
    assert patched == [
        "matplotlib.axis.Axis._update_ticks",
        "matplotlib.axis.Axis.get_tightbbox",
        "matplotlib.lines.Line2D.draw",
        "matplotlib.text.Text._get_layout",
    ]
    assert len(installed["warning_filters"]) == len(before["warning_filters"]) + 1
