"""The notebooks in examples/ run on a real Jupyter kernel (nbclient, ipykernel) whose Python is the one
running the tests, and their outputs say what the papers and the engine say."""

import json
import re
import sys
from pathlib import Path

import nbformat
import numpy as np
import pytest
from nbclient import NotebookClient

from subdivstudio.analysis import curves

ROOT = Path(__file__).resolve().parents[1]
EXAMPLES = ROOT / "examples"
KERNEL = "subdiv-test-python"


@pytest.fixture(scope="module")
def kernel(tmp_path_factory):
    """A kernel spec whose argv is this interpreter, found first on JUPYTER_PATH; matplotlib draws inline
    whatever MPLBACKEND the test process has."""
    root = tmp_path_factory.mktemp("jupyter")
    spec = root / "kernels" / KERNEL
    spec.mkdir(parents=True)
    (spec / "kernel.json").write_text(
        json.dumps(
            {
                "argv": [sys.executable, "-m", "ipykernel_launcher", "-f", "{connection_file}"],
                "display_name": "Subdivision Studio tests",
                "language": "python",
                "env": {"MPLBACKEND": "module://matplotlib_inline.backend_inline"},
            }
        )
    )
    mp = pytest.MonkeyPatch()
    mp.setenv("JUPYTER_PATH", str(root))
    yield KERNEL
    mp.undo()


def run(name, kernel, tmp_path):
    """Execute examples/NAME with a last cell that prints the kernel's interpreter; returns the cells'
    text outputs (list of str, one per code cell), and the notebook."""
    nb = nbformat.read(EXAMPLES / name, as_version=4)
    nb.cells.append(nbformat.v4.new_code_cell("import sys; print(sys.executable)"))
    NotebookClient(nb, kernel_name=kernel, timeout=120, resources={"metadata": {"path": str(tmp_path)}}).execute()
    texts = []
    for cell in nb.cells:
        if cell.cell_type != "code":
            continue
        parts = []
        for out in cell.outputs:
            assert out.output_type != "error", f"{name}: {out.ename}: {out.evalue}"
            if out.output_type == "stream":
                parts.append(out.text)
            elif "text/plain" in out.get("data", {}):
                parts.append(out.data["text/plain"])
        texts.append("".join(parts))
    assert texts[-1].strip() == sys.executable, "the kernel is not the tests' Python"
    return texts, nb


def images(cell):
    return [o for o in cell.outputs if "image/png" in o.get("data", {})]


def code_cells(nb):
    return [c for c in nb.cells if c.cell_type == "code"]


def test_quickstart(kernel, tmp_path):
    texts, nb = run("quickstart.ipynb", kernel, tmp_path)
    assert "'kappa'" in texts[0] and "'variational'" in texts[0]
    m = re.search(r"(\d+) points, largest radius error ([0-9.e+-]+)", texts[1])
    assert m and int(m.group(1)) == 8 * 2**6 and float(m.group(2)) < 1e-14
    assert images(code_cells(nb)[2])
    assert re.search(r"\[2\.62511860\d, 2\.62511860\d\], exact: True, C\^2", texts[3])  # Table 1: 2.625
    assert "σ(0.01) of C, k = 2: 4.1442" in texts[3]
    assert "on an 8-gon: 0.99153" in texts[3]
    m = re.search(r"(\d+) points, ends kept: True, largest distance to the parabola: ([0-9.e+-]+)", texts[4])
    assert m and int(m.group(1)) == 6 * 2**4 + 1 and float(m.group(2)) < 1e-12  # quadratics kept
    assert texts[4].split("\n")[1].startswith("True schemes.make('variational', order=3")


def test_papers_figures(kernel, tmp_path):
    texts, nb = run("papers-figures.ipynb", kernel, tmp_path)
    cells = code_cells(nb)
    assert "['glr-fig7.png', 'glr-fig7.pdf']" in texts[0] and images(cells[0])
    assert images(cells[1])
    rows = [line.split() for line in texts[2].strip().splitlines()[1:]]
    assert [r[0] for r in rows] == ["0", "1", "2", "3", "4"]
    printed_upper = [float(r[2]) for r in rows]
    assert [round(float(r[3]), 3) for r in rows] == printed_upper  # the paper's upper bounds, its digits
    assert all(r[4] == "True" for r in rows)


def test_kobbelt_conjecture(kernel, tmp_path):
    texts, nb = run("kobbelt-conjecture.ipynb", kernel, tmp_path)
    rows = {int(line.split()[0]): line for line in texts[0].strip().splitlines()[1:]}
    assert sorted(rows) == list(range(2, 9))
    assert " 2.51279 " in rows[2] and rows[2].endswith("holds") and rows[3].endswith("holds")
    assert rows[4].endswith("disproved by the verified interval")  # its upper bound is below 6, proved
    assert all(rows[k].endswith("disproved by the cycle bound") for k in range(5, 9))
    for line in texts[1].strip().splitlines():
        m = re.match(r"k = (\d): shrink per level ([0-9.]+), 1/\(1\+3\^k\) = ([0-9.]+)", line)
        assert m and abs(float(m.group(2)) - float(m.group(3))) < 1e-9, line
    assert images(code_cells(nb)[2])
    assert "disproved by the cycle bound: k = 5, 6, 7, 8" in texts[2]
    assert "not sharp for k = 8 (printed C^11, true C^12)" in texts[2]


def test_interactive_sliders_drive_the_view(kernel, tmp_path):
    texts, nb = run("interactive.ipynb", kernel, tmp_path)
    shown = code_cells(nb)[0].outputs
    assert any("application/vnd.jupyter.widget-view+json" in o.get("data", {}) for o in shown)
    assert "levels 3: 64 points" in texts[1]
    m = re.search(r"L, k = 0: 64 points, κ in \[(-?[0-9.]+), (-?[0-9.]+)\]", texts[1])
    t = np.linspace(0, 2 * np.pi, 8, endpoint=False)  # the notebook's polygon, refined here by midpoints
    Q = np.c_[np.cos(t), np.sin(t)] * (1 + 0.3 * np.cos(2 * t))[:, None]
    for _ in range(3):
        Q = np.stack([Q, (Q + np.roll(Q, -1, axis=0)) / 2], axis=1).reshape(-1, 2)
    kappa = curves.curvature(Q)
    assert m and (float(m.group(1)), float(m.group(2))) == (round(kappa.min(), 3), round(kappa.max(), 3))


def test_the_notebooks_are_stored_without_outputs():
    names = sorted(p.name for p in EXAMPLES.glob("*.ipynb"))
    assert names == ["interactive.ipynb", "kobbelt-conjecture.ipynb", "papers-figures.ipynb", "quickstart.ipynb"]
    for name in names:
        nb = nbformat.read(EXAMPLES / name, as_version=4)
        nbformat.validate(nb)
        assert all(not c.outputs and c.execution_count is None for c in code_cells(nb)), name
