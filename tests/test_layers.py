"""The engine and the analysis run without Qt, VTK or matplotlib (besides the import-linter contract)."""
import subprocess
import sys

GUI = ("qtpy", "PyQt5", "vtk", "vtkmodules", "pyvista", "pyvistaqt", "matplotlib", "psygnal")


def test_engine_and_analysis_import_no_gui_modules():
    code = ("import sys, numpy as np\n"
            "from subdivstudio import schemes, analysis\n"
            "from subdivstudio.analysis import curves, basis, regularity, shrinkage\n"
            "s = schemes.make('C', k=1); regularity.holder(s); basis.basis_function(s)\n"
            "curves.curvature(s.subdivide(np.random.rand(6, 2), 3))\n"
            f"bad = [m for m in sys.modules if m.split('.')[0] in {GUI!r}]\n"
            "print(','.join(bad))")
    out = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, check=True).stdout
    assert out.strip() == ""
