"""PyVista in and out (subdivstudio/pyvista.py, schemes/inputs.py), with pyvista's own objects."""

import subprocess
import sys

import numpy as np
import pytest
import pyvista as pv

from subdivstudio import pyvista as spv
from subdivstudio import schemes
from subdivstudio.analysis import curves


def test_the_engine_takes_a_polydata_as_it_is():
    """``s.subdivide(pv.PolyData(...))`` failed with 'setting an array element with a sequence'."""
    P = np.array([[0, 0, 0], [2, 0, 0], [2, 1, 0], [0, 1, 0.0]])
    s = schemes.make("L", k=1)
    closed = pv.PolyData(P, lines=[5, 0, 1, 2, 3, 0])
    Q = s.subdivide(closed, levels=1)
    # Chaikin on the closed rectangle: the points at 1/4 and 3/4 of each of its four edges
    assert np.allclose(
        Q,
        [[0.5, 0, 0], [1.5, 0, 0], [2, 0.25, 0], [2, 0.75, 0], [1.5, 1, 0], [0.5, 1, 0], [0, 0.75, 0], [0, 0.25, 0]],
        atol=1e-15,
    )
    assert (
        s.subdivide(pv.PolyData(P, lines=[4, 0, 1, 2, 3]), levels=1).shape
        == s.subdivide(P, levels=1, closed=False).shape
    )


def test_a_circle_refined_by_the_kappa_scheme_keeps_curvature_one_over_r():
    """The κ-scheme reproduces circles (generalized LR paper, §4): from pyvista's Circle (a polygon face),
    its points stay on the circle and the curvature array is 1/r at every vertex."""
    circle = pv.Circle(radius=2.5, resolution=7)
    out = spv.subdivide(schemes.make("kappa", k=2), circle, levels=5)
    assert out.n_points == 7 * 32 and out.n_lines == 1
    assert np.abs(np.linalg.norm(out.points[:, :2], axis=1) - 2.5).max() < 1e-12
    assert np.abs(out["curvature"] - 1 / 2.5).max() < 1e-9  # signed: pyvista's circle turns CCW
    lines = out.lines
    assert lines[0] == out.n_points + 1 and lines[1] == lines[-1] == 0  # closed: first index repeated
    assert out.field_data["scheme"][0] == "schemes.make('kappa', k=2)" and out.field_data["levels"][0] == 5


def test_arc_length_and_curvature_match_independent_computations():
    pts = np.c_[np.cos(np.linspace(0, 3, 9)), np.sin(np.linspace(0, 3, 9)) ** 2, np.zeros(9)]
    line = pv.MultipleLines(pts)  # one open polyline (float32 points)
    s = schemes.make("C", k=1)
    out = spv.subdivide(s, line, levels=4)
    assert out.points.dtype == np.float64
    assert np.array_equal(out.points, s.subdivide(np.asarray(line.points, float), 4, closed=False))
    Q = out.points[:, :2]
    assert np.all(out.points[:, 2] == 0)
    steps = np.linalg.norm(np.diff(Q, axis=0), axis=1)
    assert np.abs(out["arc_length"] - np.r_[0, np.cumsum(steps)]).max() < 1e-14
    # circumcircle curvature, written out: 2 sin(angle at b) / |a - c|, signed by the turn
    a, b, c = Q[:-2], Q[1:-1], Q[2:]
    cross = (b - a)[:, 0] * (c - b)[:, 1] - (b - a)[:, 1] * (c - b)[:, 0]
    k = 2 * cross / (np.linalg.norm(b - a, axis=1) * np.linalg.norm(c - b, axis=1) * np.linalg.norm(c - a, axis=1))
    assert np.abs(out["curvature"][1:-1] - k).max() < 1e-9 * np.abs(k).max()
    assert out.lines[0] == out.n_points and out.lines[-1] == out.n_points - 1  # open


def test_segments_from_lines_from_points_close_when_they_loop():
    t = np.linspace(0, 2 * np.pi, 10)[:-1]
    P = np.c_[np.cos(t), np.sin(t), np.zeros(9)]
    s = schemes.make("DD", n=2, k=0)
    for close in (True, False):
        mesh = pv.lines_from_points(P, close=close)
        points, closed = spv.from_polydata(mesh)
        assert closed is close and np.array_equal(points, P)
        assert np.array_equal(s.subdivide(mesh, 2), s.subdivide(P, 2, closed=close))


def test_a_space_curve_has_unsigned_curvature_and_round_trips_through_a_vtp_file(tmp_path):
    t = np.linspace(0, 4 * np.pi, 40)
    helix = pv.Spline(np.c_[np.cos(t), np.sin(t), 0.3 * t], 60)  # open, not planar
    out = spv.subdivide(schemes.make("variational", order=2), helix, levels=3)
    assert np.array_equal(out["curvature"], curves.curvature(out.points, closed=False))
    assert out["curvature"].min() >= 0
    out.save(tmp_path / "helix.vtp")
    back = pv.read(tmp_path / "helix.vtp")
    assert np.array_equal(back.points, out.points) and np.array_equal(back["curvature"], out["curvature"])
    points, closed = spv.from_polydata(back)
    assert closed is False and np.array_equal(points, out.points)


def test_to_polydata_round_trips_and_refuses_bad_input():
    Q = np.random.default_rng(3).random((12, 2))
    for closed in (True, False):
        mesh = spv.to_polydata(Q, closed)
        points, c = spv.from_polydata(mesh)
        assert c is closed and np.array_equal(points[:, :2], Q) and np.all(points[:, 2] == 0)
        assert np.array_equal(mesh["curvature"], curves.curvature(Q, closed=closed))
    assert np.all(spv.to_polydata(Q, z=1.5).points[:, 2] == 1.5)
    with pytest.raises(TypeError, match="closed must be True or False"):
        spv.to_polydata(Q, "yes")
    with pytest.raises(ValueError, match=r"\(n, 2\) or \(n, 3\) polygon"):
        spv.to_polydata(np.zeros((5, 4)))


def test_without_pyvista_the_import_names_the_vtk_extra():
    block = (
        "import sys\n"
        "class B:\n"
        "    def find_spec(self, name, path=None, target=None):\n"
        "        if name.split('.')[0] in ('pyvista', 'vtk', 'vtkmodules'):\n"
        "            raise ModuleNotFoundError(f'No module named {name!r}', name=name)\n"
        "sys.meta_path.insert(0, B())\n"
        "from subdivstudio import schemes\n"
        "import numpy as np\n"
        "print(schemes.make('C', k=1).subdivide(np.eye(4)[:, :2], 1).shape)\n"
        "import subdivstudio.pyvista\n"
    )
    r = subprocess.run([sys.executable, "-c", block], capture_output=True, text=True)
    assert r.stdout == "(8, 2)\n"
    assert r.stderr.strip().splitlines()[-1] == (
        "ImportError: subdivstudio.pyvista needs the 'vtk' extra (missing module 'pyvista'): "
        "pip install 'subdivision-studio[vtk]'"
    )
