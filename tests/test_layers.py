"""The engine and the analysis run without Qt, VTK or matplotlib (besides the import-linter contract)."""

import subprocess
import sys
from pathlib import Path

GUI = ("qtpy", "PyQt5", "vtk", "vtkmodules", "pyvista", "pyvistaqt", "matplotlib", "psygnal")


def test_engine_and_analysis_import_no_gui_modules():
    code = (
        "import sys, numpy as np\n"
        "from subdivstudio import schemes, analysis\n"
        "from subdivstudio.analysis import curves, basis, regularity, shrinkage\n"
        "s = schemes.make('C', k=1); regularity.holder(s); basis.basis_function(s)\n"
        "curves.curvature(s.subdivide(np.random.rand(6, 2), 3))\n"
        f"bad = [m for m in sys.modules if m.split('.')[0] in {GUI!r}]\n"
        "print(','.join(bad))"
    )
    out = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, check=True).stdout
    assert out.strip() == ""


def test_the_import_contracts_hold_on_the_installed_layout():
    """setup.cfg's import-linter contracts (app -> analysis -> schemes; no GUI below app), checked by
    tests/lint_imports.py on the modules laid out as the wheel installs them."""
    r = subprocess.run(
        [sys.executable, "-m", "tests.lint_imports"],
        capture_output=True,
        text=True,
        timeout=120,
        cwd=Path(__file__).resolve().parents[1],
    )
    assert r.returncode == 0, r.stdout + r.stderr
    assert "Contracts: 2 kept, 0 broken." in r.stdout and "Analyzed " in r.stdout
