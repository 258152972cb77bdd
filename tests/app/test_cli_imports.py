"""The command line imports only what a command uses: ``--version`` and ``--help`` no numerical library,
``refine`` and ``analyze`` no GUI toolkit, plotting library, VTK, numba or scipy.signal (each command run
in a fresh interpreter, its ``sys.modules`` read after it returned)."""

from __future__ import annotations

import json
import subprocess
import sys

import pytest

GUI = ("PyQt5", "PyQt6", "PySide2", "PySide6", "qtpy", "matplotlib", "vtkmodules", "vtk", "pyvista", "pyvistaqt")
PROBE = r"""
import json, sys
from subdivstudio.app import cli
try:
    rc = cli.main(sys.argv[2:])
except SystemExit as exc:             # --version and --help exit through argparse
    rc = exc.code
with open(sys.argv[1], "w") as f:
    json.dump({"rc": rc, "modules": sorted(sys.modules)}, f)
"""


def loaded(tmp_path, *argv, stdin=None):
    out = tmp_path / "modules.json"
    p = subprocess.run(
        [sys.executable, "-c", PROBE, str(out), *argv], input=stdin, capture_output=True, text=True, timeout=120
    )
    got = json.loads(out.read_text())
    assert got["rc"] == 0, p.stderr
    return set(got["modules"]), p.stdout


def under(modules, *roots):
    return sorted(m for m in modules if m.split(".")[0] in roots or m in roots)


@pytest.mark.parametrize("argv", [["--version"], ["--help"], ["refine", "--help"]])
def test_version_and_help_import_no_numerical_library(tmp_path, argv):
    modules, stdout = loaded(tmp_path, *argv)
    assert stdout.startswith("subdiv ") or "usage:" in stdout
    assert under(modules, "numpy", "scipy", "numba", "llvmlite", *GUI) == []


def test_refine_to_csv_imports_neither_gui_nor_numba(tmp_path):
    modules, stdout = loaded(
        tmp_path, "refine", "--scheme", "C", "--k", "2", "--levels", "5", "-", "-o", "-", stdin="0,0\n1,0\n1,1\n0,1\n"
    )
    rows = stdout.strip().splitlines()
    assert rows[0] == "x,y" and len(rows) == 1 + 4 * 2**5
    assert under(modules, "numba", "llvmlite", *GUI) == []
    assert "scipy.signal" not in modules and "scipy.optimize" not in modules


def test_analyze_holder_imports_neither_gui_nor_numba_nor_scipy_signal(tmp_path):
    modules, stdout = loaded(tmp_path, "analyze", "holder", "--scheme", "C", "--k", "2", "--json")
    (row,) = json.loads(stdout)
    assert round(row["upper"], 3) == 3.239 == round(row["lower"], 3)  # Table 1 of the generalized LR paper
    assert under(modules, "numba", "llvmlite", *GUI) == []
    assert "scipy.signal" not in modules
