"""The streamed .vtp writer (app.vtp_stream) of big curves: what VTK reads back is the curve, its arrays
and its one polyline cell exactly, as from VTK's own writer."""

import numpy as np
import pytest
import pyvista as pv

from subdivstudio.app import session_io, vtp_stream


@pytest.mark.parametrize("closed, dim", [(True, 2), (False, 2), (True, 3)])
def test_the_streamed_file_reads_back_as_vtks_own(tmp_path, monkeypatch, closed, dim):
    rng = np.random.default_rng(dim + closed)
    Q = rng.normal(size=(1000, dim)) * 1e3
    kappa = rng.normal(size=1000)
    kappa[7] = np.nan  # curvature is NaN where undefined: kept as such
    arrays = {"curvature": kappa, "torsion": rng.normal(size=1000)} if dim == 3 else {"curvature": kappa}
    session_io.write_vtp(tmp_path / "vtk.vtp", Q, closed, arrays)  # VTK's writer (small)
    monkeypatch.setattr(session_io, "VTP_STREAM_POINTS", 10)
    monkeypatch.setattr(vtp_stream, "CHUNK", 64)  # many chunks, the last one short
    session_io.write_vtp(tmp_path / "stream.vtp", Q, closed, arrays)
    a, b = pv.read(tmp_path / "vtk.vtp"), pv.read(tmp_path / "stream.vtp")
    assert b.n_points == 1000 and np.array_equal(a.points, b.points)
    assert np.array_equal(b.points[:, :dim], Q) and (dim == 3 or not b.points[:, 2].any())
    assert np.array_equal(a.lines, b.lines) and b.n_lines == 1
    for name, v in arrays.items():
        assert np.array_equal(b.point_data[name], v, equal_nan=True)
    assert b"AppendedData" in (tmp_path / "stream.vtp").read_bytes()[:2000]


def test_the_streamed_writer_holds_one_chunk_at_a_time():
    Q = np.zeros((10 * vtp_stream.CHUNK, 2))
    sizes = [len(c) for c in vtp_stream.vtp_chunks(Q, True, {"curvature": np.zeros(len(Q))})]
    assert max(sizes) <= 24 * vtp_stream.CHUNK  # one chunk of xyz float64, never the whole curve
    assert sum(sizes) > 24 * len(Q)
