"""``subdiv render`` takes a session, points (CSV or JSON) with the scheme options, its own ``refine``
JSON output, or ``--example NAME`` (app/render_input.py); bad arguments exit 2.  Each input is checked
against the render of the equivalent session file: the same pixels."""

import json

import numpy as np
import pytest
from PIL import Image

from subdivstudio.app import cli
from subdivstudio.app.session_io import examples

SIZE = "200x150"


def circle(n=8, seed=5):
    t = np.sort(np.random.default_rng(seed).random(n)) * 2 * np.pi
    return np.c_[np.cos(t), 0.7 * np.sin(t)]


def session(path, P, closed=True, scheme=("kappa", {"k": 2}), levels=6, view=None):
    path.write_text(
        json.dumps(
            {
                "format": "subdivision-studio-session",
                "version": 1,
                "points": P.tolist(),
                "closed": closed,
                "scheme": {"name": scheme[0], "params": scheme[1]},
                "levels": levels,
                "view": view or {},
            }
        )
    )
    return path


def render(tmp_path, name, *args):
    out = tmp_path / f"{name}.png"
    assert cli.main(["render", *map(str, args), "-o", str(out), "--size", SIZE]) == 0
    return np.asarray(Image.open(out).convert("RGB"))


def test_points_csv_and_json_render_as_the_same_session(tmp_path, capsys):
    P = circle()
    (tmp_path / "p.csv").write_text("x,y\n" + "".join(f"{float(x)!r},{float(y)!r}\n" for x, y in P))
    (tmp_path / "p.json").write_text(json.dumps(P.tolist()))
    (tmp_path / "q.json").write_text(json.dumps({"points": P.tolist(), "closed": False}))
    want = render(tmp_path, "s", session(tmp_path / "s.json", P, scheme=("C", {"k": 1}), levels=4))
    got = render(tmp_path, "csv", tmp_path / "p.csv", "--scheme", "C", "--k", 1, "--levels", 4)
    assert np.array_equal(got, want) and (want.sum(axis=2) < 600).mean() > 0.005  # something drawn
    assert np.array_equal(render(tmp_path, "json", tmp_path / "p.json", "--scheme", "C", "--k", 1, "--levels", 4), want)
    assert "rendered" in capsys.readouterr().out
    # open: from the file's "closed", or --open
    want_open = render(tmp_path, "so", session(tmp_path / "so.json", P, closed=False, scheme=("C", {"k": 1}), levels=4))
    assert not np.array_equal(want_open, want)
    assert np.array_equal(
        render(tmp_path, "qo", tmp_path / "q.json", "--scheme", "C", "--k", 1, "--levels", 4), want_open
    )


def test_refine_json_output_is_rendered_as_it_is(tmp_path):
    """The refined points are the curve: drawn as they are (no further level, the curvature of those
    points) and without a control polygon; the scheme options do not apply to it (see the exit-2 cases)."""
    from tests.app.images import colormap_pixels

    P = circle()
    (tmp_path / "p.csv").write_text("".join(f"{float(x)!r},{float(y)!r}\n" for x, y in P))
    assert (
        cli.main(
            [
                "refine",
                "--scheme",
                "kappa",
                "--k",
                "2",
                "--levels",
                "4",
                str(tmp_path / "p.csv"),
                "-o",
                str(tmp_path / "r.json"),
            ]
        )
        == 0
    )
    Q = np.array(json.loads((tmp_path / "r.json").read_text())["points"])
    got = render(tmp_path, "r", tmp_path / "r.json")
    curve_only = session(tmp_path / "q.json", Q, levels=0, view={"show_polygon": False})
    assert np.array_equal(got, render(tmp_path, "q", curve_only))
    with_polygon = session(tmp_path / "qp.json", Q, levels=0)
    assert not np.array_equal(got, render(tmp_path, "qp", with_polygon))
    assert colormap_pixels(got.astype(int)) > 200  # the curvature-coloured curve


def test_an_example_renders_as_its_session(tmp_path):
    P, closed = examples()["square"]
    want = render(tmp_path, "s", session(tmp_path / "s.json", P, closed=closed, scheme=("L", {"k": 2}), levels=5))
    assert np.array_equal(render(tmp_path, "e", "--example", "square", "--scheme", "L", "--k", 2, "--levels", 5), want)
    # a mask from the command line, read exactly (1/8 ...), as a session holding it
    mask = ("mask", {"coeffs": [0.125, 0.5, 0.75, 0.5, 0.125], "offset": -2})
    want = render(tmp_path, "sm", session(tmp_path / "sm.json", P, closed=closed, scheme=mask, levels=5))
    assert np.array_equal(
        render(
            tmp_path,
            "m",
            "--example",
            "square",
            "--scheme",
            "mask",
            "--mask",
            "1/8, 1/2, 3/4, 1/2, 1/8",
            "--offset=-2",
            "--levels",
            5,
        ),
        want,
    )


@pytest.mark.parametrize(
    "args,message",
    [
        (["render", "--example", "nope", "-o", "x.png"], "unknown example 'nope'; the examples are: arrow, blob"),
        (["render", "-o", "x.png"], "render takes one input"),
        (["render", "s.json", "--example", "square", "-o", "x.png"], "render takes one input"),
        (["render", "--example", "square", "--scheme", "Q", "-o", "x.png"], "unknown scheme 'Q'; valid names: L, C"),
        (["refine", "--scheme", "Q", "in.csv", "-o", "y.csv"], "unknown scheme 'Q'"),
        (["analyze", "holder", "--scheme", "Q"], "unknown scheme 'Q'"),
        (
            ["render", "r.json", "--levels", "3", "-o", "x.png"],
            "already refined: it is rendered as it is (without --levels)",
        ),
        (["render", "--example", "square", "--scheme", "mask", "-o", "x.png"], "--scheme mask needs --mask"),
    ],
)
def test_bad_arguments_exit_2_with_one_line(tmp_path, monkeypatch, capsys, args, message):
    monkeypatch.chdir(tmp_path)
    (tmp_path / "r.json").write_text(
        json.dumps(
            {"scheme": {"name": "C", "params": {"k": 1}}, "levels": 1, "closed": True, "points": circle().tolist()}
        )
    )
    assert cli.main(args) == 2
    err = capsys.readouterr().err.splitlines()
    assert len(err) == 1 and err[0].startswith("subdiv: error: ") and message in err[0], err
    assert not (tmp_path / "x.png").exists()


def test_a_bad_points_file_exits_1_naming_it(tmp_path, capsys):
    (tmp_path / "bad.json").write_text(json.dumps({"points": [[0, 0], [1, "x"], [2, 2]]}))
    assert cli.main(["render", str(tmp_path / "bad.json"), "-o", str(tmp_path / "x.png")]) == 1
    err = capsys.readouterr().err
    assert "points[1][1]" in err and err.count("\n") == 1
