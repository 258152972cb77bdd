"""Sessions, CSV and VTP files: validated, atomic, never pickled."""

import json
import os

import numpy as np
import pytest

from subdivstudio.app import session_io
from subdivstudio.app.model import Session
from subdivstudio.app.session_io import SessionError


def test_save_and_reopen(tmp_path):
    s = Session()
    s.load_dict(session_io.read_session(session_io.DEFAULT_SESSION))
    s.set_scheme("DD", {"n": 3, "k": 1})
    s.set_view(show_comb=True)
    p = tmp_path / "a.json"
    session_io.write_session(p, s.to_dict())
    d = json.loads(p.read_text())
    assert d["format"] == session_io.FORMAT and d["version"] == session_io.VERSION
    t = Session()
    t.load_dict(session_io.read_session(p))
    assert t.to_dict() == s.to_dict()


@pytest.mark.parametrize(
    "text,match",
    [
        ("{not json", "not valid JSON"),
        ('{"format": "other"}', "not a Subdivision Studio session"),
        ('{"format": "subdivision-studio-session", "version": 99, "points": [[0,0],[1,1]]}', "newer"),
        ('{"format": "subdivision-studio-session", "version": 1, "points": [[0,0],[1,"x"]]}', r"points\[1\]\[1\]"),
        (
            '{"format": "subdivision-studio-session", "version": 1, "points": [[0,0],[1,1],[2,0]],'
            ' "scheme": {"name": "C", "params": {"k": -2}}}',
            "scheme: k must be",
        ),
        (
            '{"format": "subdivision-studio-session", "version": 1, "points": [[0,0],[1,1],[2,0]],'
            ' "scheme": {"name": "implicit", "params": {"beta": "__import__(\'os\')"}}}',
            "beta: expected a list",
        ),
        (
            '{"format": "subdivision-studio-session", "version": 1, "points": [[0,0],[1,1]], "levels": 40,'
            ' "scheme": {"name": "L", "params": {"k": 1}}}',
            "levels",
        ),
    ],
)
def test_bad_sessions_are_clear_errors(tmp_path, text, match):
    p = tmp_path / "bad.json"
    p.write_text(text)
    with pytest.raises(SessionError, match=match):
        session_io.read_session(p)


def test_failed_save_keeps_previous_file(tmp_path, monkeypatch):
    p = tmp_path / "s.json"
    session_io.write_session(
        p,
        {
            "points": [[0, 0], [1, 0]],
            "closed": True,
            "scheme": {"name": "L", "params": {"k": 1}},
            "levels": 2,
            "view": {},
        },
    )
    before = p.read_bytes()

    def boom(fd):
        raise OSError(28, "No space left on device")

    monkeypatch.setattr(os, "fsync", boom)
    with pytest.raises(OSError):
        session_io.write_session(
            p,
            {
                "points": [[5, 5], [6, 5], [6, 6]],
                "closed": True,
                "scheme": {"name": "L", "params": {"k": 1}},
                "levels": 2,
                "view": {},
            },
        )
    assert p.read_bytes() == before
    assert [f.name for f in tmp_path.iterdir()] == ["s.json"]  # no temporary left behind


def test_csv_roundtrip_and_errors(tmp_path):
    P = np.random.default_rng(0).random((7, 2))
    p = tmp_path / "p.csv"
    session_io.write_points_csv(p, P)
    assert np.array_equal(session_io.read_points_csv(p), P)
    bad = tmp_path / "bad.csv"
    bad.write_text("x,y\n0,0\n1,oops\n2,2\n")
    with pytest.raises(SessionError, match="line 3, column 2: 'oops'"):
        session_io.read_points_csv(bad)
    bad.write_text("0,0\n1,\n")
    with pytest.raises(SessionError, match="line 2, column 2"):
        session_io.read_points_csv(bad)
    bad.write_text("0,0,0\n1,1\n")
    with pytest.raises(SessionError, match="line 2: expected 3 values"):
        session_io.read_points_csv(bad)


def test_vtp_export(tmp_path):
    import pyvista as pv

    Q = np.c_[np.cos(np.linspace(0, 6, 50)), np.sin(np.linspace(0, 6, 50))]
    p = tmp_path / "c.vtp"
    session_io.write_vtp(p, Q, True, {"curvature": np.ones(50)})
    m = pv.read(p)
    assert m.n_points == 50 and np.allclose(m.points[:, :2], Q) and "curvature" in m.point_data


def test_examples_are_shipped():
    ex = session_io.examples()
    assert {"circle8", "blob", "arrow"} <= set(ex)
    P, closed = ex["circle8"]
    assert len(P) == 8 and closed and np.allclose(np.linalg.norm(P, axis=1), 1, atol=1e-6)
