"""`subdiv refine` with a closed standard stream (``-o - >&-``, ``- <&-``) says so in one line, and a
curve leaving the float64 range says that, not 'coordinates near 1einf'."""

import os
import subprocess
import sys

import pytest

from subdivstudio import schemes


def run(args, close_fd, tmp_path):
    (tmp_path / "p.csv").write_text("0,0\n1,0\n1,1\n0,1\n")
    return subprocess.run(
        [sys.executable, "-m", "subdivstudio", *args],
        cwd=tmp_path,
        text=True,
        stdin=subprocess.DEVNULL,
        stdout=subprocess.DEVNULL,
        stderr=subprocess.PIPE,
        preexec_fn=lambda: os.close(close_fd),
        timeout=120,
    )


@pytest.mark.parametrize(
    "fd, args, said",
    [
        (1, ["refine", "--scheme", "C", "--k", "1", "p.csv", "-o", "-"], "standard output is closed"),
        (0, ["refine", "--scheme", "C", "--k", "1", "-", "-o", "out.csv"], "standard input is closed"),
    ],
)
def test_closed_standard_stream_is_one_clear_line(tmp_path, fd, args, said):
    r = run(args, fd, tmp_path)
    assert r.returncode == 1
    assert r.stderr.count("\n") == 1 and r.stderr.startswith("subdiv: error: ") and said in r.stderr
    assert "internal error" not in r.stderr
    assert not (tmp_path / "out.csv").exists()


def test_leaving_the_float64_range_names_a_magnitude():
    P = [[0.0, 0.0], [-1e308, 0.0], [1e308, 1e308], [0.0, -1.7976931348623157e308]]
    with pytest.raises(ValueError, match="leaves the float64 range") as info:
        schemes.make("DD", n=2, k=0).subdivide(P, levels=4, closed=True)
    assert "inf" not in str(info.value) and "1.8e308" in str(info.value)
