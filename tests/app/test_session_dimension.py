"""Sessions of dimension 2 or 3 (app.model.Session.set_dimension, app.session_io's "view3d")."""

import json

import numpy as np
import pytest

from subdivstudio.app import session_io
from subdivstudio.app.model import DEFAULT_VIEW, Session


def square():
    return np.array([[0, 0], [1, 0], [1, 1], [0, 1]], float)


def test_a_2d_session_file_is_unchanged_by_the_3d_options(tmp_path):
    s = Session(square())
    text = session_io.session_json(s.to_dict())
    assert "view3d" not in text and set(json.loads(text)["view"]) == set(DEFAULT_VIEW)
    s.set_view(colour_by="torsion")  # a 3-D option set on a 2-D session: not written
    s.set_view(frenet_at=0.5)
    assert session_io.session_json(s.to_dict()) == text
    path = tmp_path / "a.json"
    session_io.write_session(path, s.to_dict())
    s2 = Session()
    s2.load_dict(session_io.read_session(path))
    assert session_io.session_json(s2.to_dict()) == text and s2.dim == 2


def test_2d_to_3d_and_back_is_one_undoable_action():
    s = Session(square())
    s.set_dimension(3)
    assert s.dim == 3 and np.array_equal(s.points, np.c_[square(), np.zeros(4)])
    s.undo()
    assert s.dim == 2 and np.array_equal(s.points, square())
    s.redo()
    s.set_point(2, [1, 1, 0.5])
    with pytest.raises(ValueError, match="not in one plane z = const .*point 2 has z = 0.5"):
        s.set_dimension(2)
    assert s.dim == 3
    s.set_point(2, [1, 1, 0.0])
    s.set_dimension(2)
    assert s.dim == 2 and np.array_equal(s.points, square())
    with pytest.raises(ValueError, match="2-D or 3-D"):
        s.set_dimension(4)


def test_a_3d_session_keeps_its_points_and_view_through_a_file(tmp_path):
    t = np.linspace(0, 4 * np.pi, 9)
    H = np.c_[np.cos(t), np.sin(t), 0.3 * t]
    s = Session(H, closed=False, scheme=("C", {"k": 2}))
    s.set_view(colour_by="torsion", perspective=False, frenet_at=0.25)
    s.load_view_camera3d([5, 5, 5, 0, 0, 1, 0, 0, 1, 2.5])
    path = tmp_path / "h.json"
    session_io.write_session(path, s.to_dict())
    d = session_io.read_session(path)
    assert d["view3d"] == {
        "colour_by": "torsion",
        "show_tube": True,
        "perspective": False,
        "camera3d": [5.0, 5.0, 5.0, 0.0, 0.0, 1.0, 0.0, 0.0, 1.0, 2.5],
        "frenet_at": 0.25,
    }
    s2 = Session()
    s2.load_dict(d)
    assert s2.dim == 3 and np.array_equal(s2.points, H) and s2.view["colour_by"] == "torsion"
    s2.move_point(1, [9.0, 8.0, 7.0])  # a 3-D drag moves all three coordinates
    assert np.array_equal(s2.points[1], [9, 8, 7])
    s2.insert_point(0, [0.5, 0.5, 0.25])
    assert np.array_equal(s2.points[1], [0.5, 0.5, 0.25])


@pytest.mark.parametrize(
    "view3d, message",
    [
        ({"color_by": "speed"}, "view3d.color_by: expected one of curvature, torsion"),
        ({"colour_by": "kappa"}, "view3d.colour_by: expected one of curvature, torsion"),
        ({"frenet_at": 1.5}, r"view3d.frenet_at: expected a fraction in \[0, 1\]"),
        ({"frenet_at": "half"}, "view3d.frenet_at: expected a finite number"),
        ({"camera3d": [1, 2, 3]}, "view3d.camera3d: expected"),
        ({"camera3d": [0, 0, 0, 0, 0, 0, 0, 0, 1, 1]}, "position away from the focal point"),
        ({"show_tube": 1}, "view3d.show_tube: expected true or false"),
        ([], "view3d: expected an object"),
    ],
)
def test_bad_3d_view_options_are_refused_with_a_message(view3d, message):
    d = {
        "format": session_io.FORMAT,
        "version": 1,
        "points": [[0, 0, 0], [1, 0, 0], [1, 1, 1]],
        "scheme": {"name": "L", "params": {"k": 1}},
        "view3d": view3d,
    }
    with pytest.raises(session_io.SessionError, match=message):
        session_io.validate_session(d)


def test_examples_include_3d_polygons():
    ex = session_io.examples()
    for name in ("helix", "trefoil knot", "space inflection"):
        P, closed = ex[name]
        assert P.shape[1] == 3 and np.ptp(P[:, 2]) > 0


def test_one_spelling_colour_by_in_2d_and_3d_and_old_files_still_read(tmp_path):
    s = Session(np.c_[square(), [0, 0, 0.5, 0]])
    s.set_view(colour_by="torsion")  # a 3-D word: the tube's colours
    s.set_view(colour_by="edge")  # a 2-D word: the 2-D viewport's, kept for a return to 2-D
    assert s.view["colour_by"] == "torsion" and s.to_dict()["view"]["colour_by"] == "edge"
    with pytest.raises(ValueError, match="colour_by: expected one of kappa, abs_kappa, kappa_prime, edge, curvature"):
        s.set_view(colour_by="speed")
    old = {  # written before the option had one spelling
        "format": session_io.FORMAT,
        "version": 1,
        "points": s.points.tolist(),
        "scheme": {"name": "L", "params": {"k": 1}},
        "view3d": {"color_by": "torsion", "show_tube": False},
    }
    path = tmp_path / "old.json"
    path.write_text(json.dumps(old))
    d = session_io.read_session(path)
    assert d["view3d"] == {"colour_by": "torsion", "show_tube": False}
    s2 = Session()
    s2.load_dict(d)
    assert s2.view["colour_by"] == "torsion" and "color_by" not in s2.view
    session_io.write_session(path, s2.to_dict())
    assert "color_by" not in path.read_text() and json.loads(path.read_text())["view3d"]["colour_by"] == "torsion"


def test_the_frenet_position_is_a_fraction_of_the_length():
    s = Session(np.c_[square(), [0, 0, 0.5, 0]])
    for bad, err in ((1.01, ValueError), (-0.1, ValueError), (float("nan"), ValueError), ("0.5", TypeError)):
        with pytest.raises(err, match="frenet_at"):
            s.set_view(frenet_at=bad)
    s.set_view(frenet_at=1)
    assert s.view["frenet_at"] == 1.0
    s.set_view(frenet_at=None)
    assert s.view["frenet_at"] is None
