"""The command line, run as a user would (subprocesses, no display)."""

import json
import os
import subprocess
import sys

import numpy as np
import pytest

from subdivstudio.app.session_io import DEFAULT_SESSION


def subdiv(*args, check=True):
    env = {k: v for k, v in os.environ.items() if k not in ("DISPLAY", "WAYLAND_DISPLAY")}
    r = subprocess.run(
        [sys.executable, "-m", "subdivstudio", *map(str, args)], capture_output=True, text=True, env=env, timeout=300
    )
    if check and r.returncode:
        raise AssertionError(r.stderr)
    return r


def test_refine_csv_and_json(tmp_path):
    inp = tmp_path / "in.csv"
    t = np.sort(np.random.default_rng(1).random(7)) * 2 * np.pi
    inp.write_text("x,y\n" + "\n".join(f"{np.cos(a)},{np.sin(a)}" for a in t))
    out = tmp_path / "out.csv"
    subdiv("refine", "--scheme", "kappa", "--k", 2, "--levels", 4, inp, "-o", out)
    Q = np.loadtxt(out, delimiter=",", skiprows=1)
    assert len(Q) == 7 * 16 and np.abs(np.linalg.norm(Q, axis=1) - 1).max() < 1e-9
    subdiv("refine", "--scheme", "C", "--k", 1, "--levels", 2, "--open", inp, "-o", tmp_path / "o.json")
    d = json.loads((tmp_path / "o.json").read_text())
    assert d["closed"] is False and d["scheme"] == {"name": "C", "params": {"k": 1}}


def test_analyze_holder_json():
    r = subdiv("analyze", "holder", "--scheme", "C", "--k", 0, 1, 2, "--json")
    rows = json.loads(r.stdout)
    assert [round(x["upper"], 3) for x in rows] == [2.0, 2.625, 3.239]
    assert all(x["certified"] for x in rows)


@pytest.mark.parametrize(
    "args,match",
    [
        (["refine", "--scheme", "C", "--levels", "2", "x.csv", "-o", "y.csv"], "cannot read"),
        (["refine", "--scheme", "Q", "--levels", "2", "x.csv", "-o", "y.csv"], "unknown scheme 'Q'"),
        (["analyze", "holder", "--scheme", "kappa"], "non-linear"),
        (["analyze", "nonsense"], "invalid choice"),
        (["render", "missing.json", "-o", "x.png"], "cannot read"),
        (["figures", "--out", "/tmp/x", "--only", "fig99"], "unknown figure"),
    ],
)
def test_bad_arguments_exit_nonzero_with_one_line(args, match):
    r = subdiv(*args, check=False)
    assert r.returncode != 0
    lines = [ln for ln in r.stderr.splitlines() if ln.strip()]
    assert len(lines) == 1 and match in lines[0], r.stderr


def test_studio_without_display_says_what_to_do():
    r = subdiv("studio", check=False)
    assert r.returncode != 0 and "no display" in r.stderr and "subdiv figures" in r.stderr
    assert "Traceback" not in r.stderr


def test_render_offscreen(tmp_path):
    out = tmp_path / "v.png"
    subdiv("render", DEFAULT_SESSION, "-o", out, "--size", "640x480")
    from PIL import Image

    img = np.asarray(Image.open(out).convert("RGB"))
    assert img.shape == (480, 640, 3)
    assert (img.sum(axis=2) < 600).mean() > 0.005  # the curve and polygon are drawn


def test_help_everywhere():
    for cmd in ([], ["studio"], ["figures"], ["render"], ["refine"], ["analyze"]):
        assert "usage" in subdiv(*cmd, "--help").stdout
