"""The command line's conventions in the source tree: --version, strict JSON, '-' for stdin/stdout, the
umask, one-line failures with their exit codes, missing extras (imports blocked in a subprocess), logging
and progress bars only on a terminal.  tests/app/test_install.py runs the same on the installed wheel."""

import io
import json
import logging
import os
import stat
import subprocess
import sys

import numpy as np
import pytest

import subdivstudio
from subdivstudio import schemes
from subdivstudio.app import cli, console
from subdivstudio.app.filemode import current_umask
from subdivstudio.app.session_io import atomic_write


def subdiv(*args, stdin=None, pre=""):
    """``python -m subdivstudio ARGS`` without a display; ``pre`` runs first (e.g. an import blocker)."""
    env = {k: v for k, v in os.environ.items() if k not in ("DISPLAY", "WAYLAND_DISPLAY")}
    code = (
        f"{pre}\nimport sys, runpy; sys.argv = ['subdiv', *sys.argv[1:]]; "
        "runpy.run_module('subdivstudio', run_name='__main__')"
    )
    return subprocess.run(
        [sys.executable, "-c", code, *map(str, args)], capture_output=True, text=True, env=env, input=stdin, timeout=300
    )


def one_line(r, code=1):
    lines = [ln for ln in r.stderr.splitlines() if ln.strip()]
    assert r.returncode == code and len(lines) == 1 and lines[0].startswith("subdiv"), (r.returncode, r.stderr)
    return lines[0]


def strict(text):
    return json.loads(text, parse_constant=lambda c: pytest.fail(f"not strict JSON: {c}"))


#: a sys.meta_path finder that makes the app extra's modules unimportable, as in a venv without [app]
BLOCK_APP = f"""
import sys
class _Block:
    def find_spec(self, name, path=None, target=None):
        if name.split('.')[0] in {sorted(console.APP_MODULES)!r}:
            raise ModuleNotFoundError(f"No module named {{name!r}}", name=name)
sys.meta_path.insert(0, _Block())
"""


def test_version():
    r = subdiv("--version")
    assert r.returncode == 0 and r.stdout == f"subdiv {subdivstudio.__version__}\n"
    assert subdivstudio.__version__.count(".") == 2


def test_json_is_strict_and_says_why_a_value_is_null():
    (row,) = strict(subdiv("analyze", "support", "--scheme", "variational", "--order", "3", "--json").stdout)
    assert row["support"] is None and "global scheme" in row["null_because"]["support"]
    assert row["sigma(0.01)"] == pytest.approx(7.4467, abs=1e-4)
    text = console.strict_json({"a": [1.0, float("nan"), {"b": float("-inf")}], "c": float("inf")}, {"c": "why"})
    assert json.loads(text) == {
        "a": [1.0, None, {"b": None, "null_because": {"b": "not a finite number (-inf)"}}],
        "c": None,
        "null_because": {"c": "why"},
    }


def test_refine_reads_stdin_and_writes_stdout():
    square = "0,0\n2,0\n2,2\n0,2\n"
    r = subdiv("refine", "--scheme", "L", "--k", 1, "--levels", 2, "-", "-o", "-", stdin=square)
    Q = np.loadtxt(io.StringIO(r.stdout), delimiter=",", skiprows=1)
    P = np.array([[0, 0], [2, 0], [2, 2], [0, 2]], float)
    assert r.stderr == "" and np.abs(Q - schemes.make("L", k=1).subdivide(P, levels=2)).max() < 1e-15
    # level 1 of Chaikin's algorithm (L, k = 1) on this square, by hand: 1/4 and 3/4 of each edge
    Q1 = np.loadtxt(
        io.StringIO(subdiv("refine", "--scheme", "L", "--k", 1, "--levels", 1, "-", "-o", "-", stdin=square).stdout),
        delimiter=",",
        skiprows=1,
    )
    assert np.array_equal(Q1, [[0.5, 0], [1.5, 0], [2, 0.5], [2, 1.5], [1.5, 2], [0.5, 2], [0, 1.5], [0, 0.5]])
    d = strict(
        subdiv(
            "refine", "--scheme", "C", "--k", 1, "--levels", 1, "-", "-o", "-", "--format", "json", stdin=square
        ).stdout
    )
    assert d["scheme"] == {"name": "C", "params": {"k": 1}} and len(d["points"]) == 8
    assert "files only" in one_line(subdiv("refine", "--scheme", "C", "-", "-o", "-", "--format", "vtp", stdin=square))
    assert "<stdin>: line 2" in one_line(subdiv("refine", "--scheme", "C", "-", "-o", "-", stdin="0,0\n1,x\n"))


@pytest.mark.parametrize("umask,want", [(0o022, 0o644), (0o027, 0o640), (0o077, 0o600)])
def test_new_files_follow_the_umask_and_replaced_files_keep_their_mode(tmp_path, umask, want):
    old = os.umask(umask)
    try:
        assert current_umask() == umask
        atomic_write(tmp_path / "new.txt", "x")
        assert stat.S_IMODE((tmp_path / "new.txt").stat().st_mode) == want
        (tmp_path / "kept.txt").write_text("old")
        os.chmod(tmp_path / "kept.txt", 0o604)
        atomic_write(tmp_path / "kept.txt", "new")
        assert stat.S_IMODE((tmp_path / "kept.txt").stat().st_mode) == 0o604
        assert (tmp_path / "kept.txt").read_text() == "new"
    finally:
        os.umask(old)


def test_refine_outputs_get_the_umask(tmp_path):
    (tmp_path / "in.csv").write_text("0,0\n1,0\n1,1\n")
    pre = "import os; os.umask(0o027)"
    for out in ("o.csv", "o.json", "o.vtp"):
        r = subdiv("refine", "--scheme", "C", "--levels", 2, tmp_path / "in.csv", "-o", tmp_path / out, pre=pre)
        assert r.returncode == 0, r.stderr
        assert stat.S_IMODE((tmp_path / out).stat().st_mode) == 0o640, out


def test_failures_are_one_line(tmp_path):
    (tmp_path / "in.csv").write_text("0,0\n1,0\n1,1\n")
    src = tmp_path / "in.csv"
    assert "does not exist" in one_line(subdiv("refine", "--scheme", "C", src, "-o", tmp_path / "no" / "o.csv"))
    assert "must end in .csv" in one_line(subdiv("refine", "--scheme", "C", src, "-o", tmp_path / "o.txt"))
    assert "cannot read" in one_line(subdiv("studio", tmp_path / "missing.json", "--screenshot", tmp_path / "s.png"))
    assert "does not exist" in one_line(
        subdiv("render", subdivstudio.app.session_io.DEFAULT_SESSION, "-o", tmp_path / "no" / "v.png")
    )
    assert "invalid choice" in one_line(subdiv("analyze", "holdr"), code=2)


@pytest.fixture
def own_logging():
    """cli.main configures the subdivstudio loggers; put them back afterwards."""
    saved = {
        n: (lg.handlers[:], lg.level, lg.propagate)
        for n in ("subdivstudio", "py.warnings")
        for lg in [logging.getLogger(n)]
    }
    yield
    for n, (handlers, level, propagate) in saved.items():
        lg = logging.getLogger(n)
        lg.handlers[:], lg.level, lg.propagate = handlers, level, propagate
    logging.captureWarnings(False)


def test_internal_errors_and_interrupts_are_one_line(monkeypatch, capsys, own_logging):
    def boom(a):
        raise RuntimeError("kaput")

    monkeypatch.setitem(cli.COMMANDS, "analyze", boom)
    assert cli.main(["analyze", "holder"]) == 1
    err = capsys.readouterr().err
    assert err == "subdiv: error: internal error: RuntimeError: kaput (run with -vv for the traceback)\n"
    assert cli.main(["-vv", "analyze", "holder"]) == 1
    assert "Traceback" in capsys.readouterr().err  # -vv: the traceback, through logging

    def interrupted(a):
        raise KeyboardInterrupt

    monkeypatch.setitem(cli.COMMANDS, "analyze", interrupted)
    assert cli.main(["analyze", "holder"]) == 130
    assert capsys.readouterr().err == "subdiv: interrupted\n"


def test_without_the_app_extra_the_engine_works_and_the_rest_names_the_extra(tmp_path):
    (tmp_path / "in.csv").write_text("0,0\n1,0\n1,1\n0,1\n")
    rows = strict(subdiv("analyze", "holder", "--scheme", "C", "--k", 0, 1, "--json", pre=BLOCK_APP).stdout)
    assert [round(r["upper"], 4) for r in rows] == [2.0, 2.6251]
    r = subdiv(
        "refine",
        "--scheme",
        "C",
        "--k",
        1,
        "--levels",
        3,
        tmp_path / "in.csv",
        "-o",
        tmp_path / "o.json",
        pre=BLOCK_APP,
    )
    assert r.returncode == 0 and len(strict((tmp_path / "o.json").read_text())["points"]) == 32
    for args, missing, extra in (
        (["refine", "--scheme", "C", tmp_path / "in.csv", "-o", tmp_path / "o.vtp"], "'vtk'", "vtk"),
        (["figures", "--out", tmp_path / "f", "--only", "glr-fig2"], "'matplotlib'", "figures"),
    ):
        line = one_line(subdiv(*args, pre=BLOCK_APP))
        assert f"needs the '{extra}' extra" in line and f"pip install 'subdivision-studio[{extra}]'" in line, line
        assert missing in line, line
    r = subprocess.run([sys.executable, "-c", BLOCK_APP + "import matplotlib"], capture_output=True, text=True)
    assert "No module named 'matplotlib'" in r.stderr  # the blocker really blocks


def test_progress_bar_only_on_a_terminal():
    items = [1, 2, 3]
    plain = io.StringIO()
    assert list(console.progress(items, "x", stream=plain)) == items and plain.getvalue() == ""

    class Terminal(io.StringIO):
        def isatty(self):
            return True

    stream = Terminal()
    assert list(console.progress(items, "x", stream=stream)) == items
    assert "x: 100%" in stream.getvalue()


def test_missing_extra_message_names_the_extra():
    exc = ModuleNotFoundError("No module named 'pyvista'", name="pyvista")
    assert console.missing_extra(exc, "`subdiv render`", "vtk") == (
        "`subdiv render` needs the 'vtk' extra (missing module 'pyvista'): pip install 'subdivision-studio[vtk]'"
    )
    # the smallest extra: matplotlib alone for the figures, VTK for a render (which colours with matplotlib)
    mpl = ModuleNotFoundError("No module named 'matplotlib'", name="matplotlib")
    assert "needs the 'figures' extra" in console.missing_extra(mpl, "`subdiv figures`", "figures")
    assert "needs the 'vtk' extra" in console.missing_extra(mpl, "`subdiv render`", "vtk")
    # a module the requested extra does not bring: the smallest extra that does
    assert "needs the 'vtk' extra" in console.missing_extra(exc, "`subdiv figures`", "figures")
    qt = console.missing_extra(ModuleNotFoundError("x", name="qtpy"), "`subdiv studio`", "gui")
    assert qt == (
        "`subdiv studio` needs the 'gui' extra (missing module 'qtpy'): "
        "pip install 'subdivision-studio[gui]' (or 'subdivision-studio[qt6]' for Qt 6)"
    )
    assert console.missing_extra(ModuleNotFoundError("x", name="PyQt6"), "x", "gui").endswith(
        "needs the 'qt6' extra (missing module 'PyQt6'): pip install 'subdivision-studio[qt6]'"
    )
    assert console.missing_extra(ModuleNotFoundError("x", name="numpy"), "x") is None
