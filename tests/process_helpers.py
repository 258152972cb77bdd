"""Run-and-check helpers of the process-level tests (tests/app/test_process_reliability.py,
tests/test_fuzz_process.py, tests/test_one_line_round3 and the hostile run tests/hostile_process_run.py):
this checkout's ``subdiv`` in a clean environment, its output parsed, its stderr held to the one-line
rule, no temporary left behind."""

from __future__ import annotations

import os
import subprocess
import sys
from pathlib import Path

import numpy as np

ROOT = Path(__file__).resolve().parents[1]
PY = sys.executable
SUBDIV = f"{PY} -m subdivstudio"
#: the polygon the stream, signal and environment cases refine (C k = 1)
POLY = np.array([[0.0, 0.0], [2.0, 0.0], [2.0, 1.0], [0.5, 1.5]])
KEEP = "0,0\n1,0\n1,1\n"  # a file that must never change (keep.csv)


def env(display: bool = False, autosave_dir: str | None = "autosave", **extra) -> dict:
    """This process's environment without numba's and the studio's settings (and, unless ``display``,
    without a display's), on this checkout (kernels off: the numpy forms), autosaves in ``autosave_dir``
    (None: the user's state folder, as HOME and XDG_STATE_HOME say); ``extra`` added last."""
    strip = ("NUMBA_", "SUBDIV_") + (() if display else ("DISPLAY", "WAYLAND"))
    e = {k: v for k, v in os.environ.items() if not k.startswith(strip)}
    e.update(SUBDIV_NO_NUMBA="1", PYTHONPATH=str(ROOT))
    if autosave_dir is not None:
        e["SUBDIV_AUTOSAVE_DIR"] = autosave_dir
    e.update(extra)
    return e


def shell(cmd: str, cwd, timeout: float = 120, shell_path: str = "/bin/bash", environ=None, **extra):
    """``cmd`` through a shell in ``cwd`` with ``environ`` (default :func:`env` of ``extra``); ``subdiv ``
    in it means this checkout's."""
    return subprocess.run(
        [shell_path, "-c", cmd.replace("subdiv ", SUBDIV + " ")],
        cwd=cwd,
        env=environ if environ is not None else env(**extra),
        capture_output=True,
        text=True,
        timeout=timeout,
    )


def stderr_problems(err: str, allowed_lines: int = 1) -> list:
    """What breaks the one-line rule in ``err`` (empty when nothing does)."""
    lines = [ln for ln in err.splitlines() if ln.strip()]
    out = []
    if len(lines) > allowed_lines:
        out.append(f"{len(lines)} lines on stderr: {err[-300:]!r}")
    if "Traceback" in err or "Exception ignored" in err:
        out.append(f"a traceback: {err[-300:]!r}")
    return out


def clean_stderr(err: str, allowed_lines: int = 1) -> None:
    problems = stderr_problems(err, allowed_lines)
    assert not problems, problems


def one_line(r, rc: int, said: str) -> None:
    """An error said in one line starting "subdiv: error: " and holding ``said``, with exit code ``rc``."""
    assert r.returncode == rc, (r.returncode, r.stderr)
    assert r.stderr.count("\n") == 1 and r.stderr.startswith("subdiv: error: ") and said in r.stderr, r.stderr
    clean_stderr(r.stderr)


def temporaries(folder: Path) -> list:
    """The hidden temporaries (``.*.tmp``) left under ``folder``."""
    return [p.name for p in Path(folder).rglob(".*.tmp")]


def no_temporaries(folder: Path) -> None:
    left = temporaries(folder)
    assert not left, left


def expected(levels: int, k: int = 1) -> np.ndarray:
    """POLY refined by C k ``levels`` times (what every refine case must print)."""
    from subdivstudio import schemes

    return schemes.make("C", k=k).subdivide(POLY, levels=levels)


def csv_points(text: str):
    """The points of refine's CSV output (header x,y), None when it is not that."""
    lines = text.strip().splitlines()
    if not lines or lines[0] != "x,y":
        return None
    try:
        return np.array([[float(v) for v in ln.split(",")] for ln in lines[1:]])
    except ValueError:
        return None


def same(text: str, levels: int, k: int = 1) -> bool:
    """``text`` is refine's CSV of POLY at ``levels`` (to 1e-14)."""
    P, E = csv_points(text), expected(levels, k)
    return P is not None and P.shape == E.shape and float(np.abs(P - E).max()) < 1e-14


def work_folder(folder: Path) -> Path:
    """POLY as p.csv (with header) and keep.csv in ``folder``."""
    np.savetxt(folder / "p.csv", POLY, delimiter=",", header="x,y", comments="")
    (folder / "keep.csv").write_text(KEEP)
    return folder
