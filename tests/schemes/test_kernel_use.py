"""When the engine imports its compiled kernels (schemes.glr._kernels): not for closed outputs under
KERNEL_MIN_ROWS rows (numba's import and the kernels' load cost more than the numpy forms there), for
bigger ones, never with ``use_kernels(False)`` (the studio until its switch) and never first from a
worker thread of a process with a GUI toolkit loaded.  Each case in a fresh interpreter; the points equal
the numpy forms' to 1e-12 either way."""

import json
import subprocess
import sys

import pytest

PROBE = r"""
import json, sys, threading
import numpy as np
from subdivstudio import schemes
from subdivstudio.schemes import glr
case = sys.argv[1]
s = schemes.make("C", k=2)
t = np.linspace(0, 2 * np.pi, 16, endpoint=False)
P = np.c_[np.cos(t), np.sin(t)]
ref = P
for _ in range(12):
    ref = s.numpy_step_closed(ref)
levels = {"small": 4, "big": 12, "off": 12, "gui-thread": 12}[case]
if case == "off":
    glr.use_kernels(False)
if case == "gui-thread":
    import PyQt5.QtCore  # noqa: F401  (a GUI toolkit is loaded)
    box = []
    th = threading.Thread(target=lambda: box.append(s.subdivide(P, levels)))
    th.start(); th.join()
    Q = box[0]
else:
    Q = s.subdivide(P, levels)
err = float(np.abs(Q - ref).max()) if levels == 12 else 0.0
print(json.dumps({"kernels": "subdivstudio.schemes.kernels" in sys.modules, "numba": "numba" in sys.modules,
                  "rows": len(Q), "err": err}))
"""


def run(case):
    p = subprocess.run([sys.executable, "-c", PROBE, case], capture_output=True, text=True, timeout=300)
    assert p.returncode == 0, p.stderr
    return json.loads(p.stdout.strip().splitlines()[-1])


@pytest.mark.parametrize("case, loaded", [("small", False), ("big", True), ("off", False), ("gui-thread", False)])
def test_the_kernels_are_imported_only_where_they_pay(case, loaded):
    import importlib.util
    from subdivstudio.schemes import glr

    if case == "gui-thread":
        pytest.importorskip("PyQt5")
    r = run(case)
    assert r["kernels"] is loaded
    assert r["numba"] is (loaded and importlib.util.find_spec("numba") is not None)
    assert r["err"] < 1e-12
    assert (r["rows"] >= glr.KERNEL_MIN_ROWS) == (case != "small")
