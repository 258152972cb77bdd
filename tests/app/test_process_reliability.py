"""Process-level findings of issue 30, each as the user meets it (a shell, a pipe, a signal, a second
studio), run against the real command line in fresh processes.  Each failed at 90eb35f."""

import fcntl
import json
import os
import signal
import subprocess
import sys
import time
from pathlib import Path

import numpy as np
import pytest

from subdivstudio.app import fileio, session_io

from tests import process_helpers  # noqa: E402 - the run-and-check helpers shared with the fuzz and hostile runs
from tests.process_helpers import ROOT, one_line, shell  # noqa: E402,F401


def env(**extra):
    """The helpers' environment with the display kept (the screenshot and display cases) and the
    studio's autosave where the user's state folder is."""
    return process_helpers.env(display=True, autosave_dir=None, **extra)


SQUARE = "0,0\n1,0\n1,1\n0,1\n"


def subdiv_shell(cmd, tmp_path, **extra):
    """``cmd`` through /bin/sh with ``subdiv`` meaning this checkout's command line."""
    return shell(cmd, tmp_path, shell_path="/bin/sh", environ=env(**extra))


@pytest.fixture
def square(tmp_path):
    (tmp_path / "p.csv").write_text(SQUARE)
    return tmp_path


# -- 1. streams are written as streams ------------------------------------------------------------------


@pytest.mark.parametrize("dev, redirect", [("/dev/stdout", ">>"), ("/dev/stderr", "2>>"), ("/dev/fd/1", ">>")])
def test_output_to_a_descriptor_appends_where_the_shell_asked(square, dev, redirect):
    (square / "log").write_text("kept\n")
    r = subdiv_shell(f"subdiv refine --scheme C --k 1 --levels 2 p.csv -o {dev} {redirect} log", square)
    assert r.returncode == 0, r.stderr
    lines = (square / "log").read_text().splitlines()
    assert lines[0] == "kept" and lines[1] == "x,y" and len(lines) == 2 + 4 * 4
    P = np.array([[float(v) for v in ln.split(",")] for ln in lines[2:]])
    from subdivstudio import schemes

    Q = schemes.make("C", k=1).subdivide(np.array([[0, 0], [1, 0], [1, 1], [0, 1]], float), levels=2)
    assert np.array_equal(P, Q)
    assert sorted(p.name for p in square.iterdir()) == ["log", "p.csv"]  # no temporary beside it


def test_output_to_dev_null_and_a_full_device(square):
    r = subdiv_shell("subdiv refine --scheme C --k 1 p.csv -o /dev/null", square)
    assert r.returncode == 0 and r.stdout == "" and r.stderr == ""
    one_line(subdiv_shell("subdiv refine --scheme C --k 1 p.csv -o /dev/full", square), 1, "No space left")


def test_a_non_blocking_stdout_pipe_gets_every_byte(square):
    """65,536 of 2,563,876 bytes arrived, rc 0 (the reader had made the pipe non-blocking)."""
    import select

    for unbuffered in ("1", ""):
        r, w = os.pipe()
        fcntl.fcntl(w, fcntl.F_SETFL, fcntl.fcntl(w, fcntl.F_GETFL) | os.O_NONBLOCK)
        p = subprocess.Popen(
            [
                sys.executable,
                "-m",
                "subdivstudio",
                "refine",
                "--scheme",
                "C",
                "--k",
                "1",
                "--levels",
                "14",
                "p.csv",
                "-o",
                "-",
            ],
            cwd=square,
            stdout=w,
            stderr=subprocess.PIPE,
            env=env(PYTHONUNBUFFERED=unbuffered),
        )
        os.close(w)
        time.sleep(1.0)  # let the pipe fill up before reading
        got = bytearray()
        while True:
            select.select([r], [], [], 5.0)
            b = os.read(r, 1 << 16)
            if not b:
                break
            got += b
        os.close(r)
        err = p.stderr.read().decode()
        assert p.wait() == 0 and err == ""
        from subdivstudio import schemes

        Q = schemes.make("C", k=1).subdivide(np.array([[0, 0], [1, 0], [1, 1], [0, 1]], float), levels=14)
        (square / "got.csv").write_bytes(bytes(got))
        assert got.endswith(b"\n") and np.abs(session_io.read_points_csv(square / "got.csv") - Q).max() < 1e-14


def test_a_closed_pipe_is_a_quiet_exit_0(square):
    r = subprocess.run(
        [
            "/bin/bash",
            "-c",
            f"{sys.executable} -m subdivstudio refine --scheme C --k 1 "
            "--levels 12 p.csv -o - | head -1; echo rc=${PIPESTATUS[0]}",
        ],
        cwd=square,
        env=env(),
        capture_output=True,
        text=True,
        timeout=120,
    )
    assert r.stdout == "x,y\nrc=0\n" and r.stderr == ""
    r = subprocess.run(
        [
            "/bin/bash",
            "-c",
            f"{sys.executable} -m subdivstudio analyze holder --scheme L "
            "--k 0 1 2 3 | head -1; echo rc=${PIPESTATUS[0]}",
        ],
        cwd=square,
        env=env(),
        capture_output=True,
        text=True,
        timeout=120,
    )
    assert r.stdout.endswith("\nrc=0\n") and r.stdout.count("\n") == 2 and r.stderr == ""


def test_stdout_closed_or_full_is_one_line_and_an_error(square):
    one_line(subdiv_shell("subdiv analyze holder --scheme C --k 1 >&-", square), 1, "standard output is closed")
    one_line(subdiv_shell("subdiv analyze holder --scheme C --k 1 > /dev/full", square), 1, "No space left")
    one_line(
        subdiv_shell("subdiv refine --scheme C --k 1 --levels 3 p.csv -o - > /dev/full", square), 1, "No space left"
    )


# -- 2. the atomic writer everywhere: screenshots -------------------------------------------------------


@pytest.mark.skipif(not os.environ.get("DISPLAY"), reason="needs an X display (pytest-xvfb provides one)")
def test_screenshot_on_a_full_disk_keeps_the_previous_picture(tmp_path):
    disk = tmp_path / "disk"
    disk.mkdir()
    r = subprocess.run(["mount", "-t", "tmpfs", "-o", "size=96k", "tmpfs", str(disk)], capture_output=True)
    if r.returncode != 0:
        pytest.skip("cannot mount a small file system here (not root)")
    try:
        good = fileio.png_bytes(np.full((40, 60, 3), 200, np.uint8))
        (disk / "shot.png").write_bytes(good)
        with open(disk / "filler", "wb", buffering=0) as f:  # fill the disk up to a few kB
            try:
                while True:
                    f.write(b"\0" * 4096)
            except OSError:
                pass
        os.truncate(disk / "filler", max(0, (disk / "filler").stat().st_size - 8192))
        r = subprocess.run(
            [sys.executable, "-m", "subdivstudio", "studio", "--screenshot", str(disk / "shot.png")],
            cwd=tmp_path,
            env=env(SUBDIV_AUTOSAVE_DIR=str(tmp_path / "as")),
            capture_output=True,
            text=True,
            timeout=300,
        )
        assert r.returncode == 1
        assert "could not write the screenshot" in r.stderr and "No space left" in r.stderr
        assert (disk / "shot.png").read_bytes() == good
        assert sorted(p.name for p in disk.iterdir()) == ["filler", "shot.png"]
    finally:
        subprocess.run(["umount", str(disk)], capture_output=True)


# -- 3. caps that agree --------------------------------------------------------------------------------


def test_what_the_studio_saves_it_can_open(tmp_path):
    """A 600k-point session saved fine (40 MB) and was refused on load (over 33,554,432 bytes)."""
    n = 600_000
    rng = np.random.default_rng(3)
    P = rng.normal(size=(n, 2)) * 1e-300  # long reprs: 22-24 characters each
    state = {"points": P.tolist(), "closed": True, "scheme": {"name": "L", "params": {"k": 1}}, "levels": 0, "view": {}}
    path = tmp_path / "big.json"
    session_io.write_session(path, state)
    back = session_io.read_session(path)
    assert np.array_equal(np.array(back["points"]), P)
    per_point = (path.stat().st_size - 1000) / n
    worst = "    [" + ", ".join([repr(-1.2345678901234567e-308)] * 3) + "],\n"
    assert per_point <= len(worst) == session_io.BYTES_PER_POINT
    assert session_io.MAX_SESSION_POINTS * session_io.BYTES_PER_POINT < session_io.MAX_SESSION_BYTES


def test_what_refine_writes_refine_can_read(tmp_path):
    """refine wrote CSVs over 256 MiB that it then refused: reading is bounded by the memory budget
    alone, and needs less than subdivide did for the same points."""
    (tmp_path / "p.csv").write_text(SQUARE)
    budget = 12 * 2**20
    levels = 0
    while True:  # the largest refinement the budget allows
        r = subdiv_shell(
            f"subdiv refine --scheme L --k 1 --levels {levels + 1} p.csv -o out.csv",
            tmp_path,
            SUBDIV_MEMORY_BUDGET=str(budget),
        )
        if r.returncode != 0:
            assert "memory budget" in r.stderr
            break
        levels += 1
    assert levels >= 10
    r = subdiv_shell(
        f"subdiv refine --scheme L --k 1 --levels {levels} p.csv -o out.csv", tmp_path, SUBDIV_MEMORY_BUDGET=str(budget)
    )
    r = subdiv_shell(
        "subdiv refine --scheme L --k 1 --levels 0 out.csv -o back.csv", tmp_path, SUBDIV_MEMORY_BUDGET=str(budget)
    )
    assert r.returncode == 0, r.stderr
    assert (tmp_path / "back.csv").read_bytes() == (tmp_path / "out.csv").read_bytes()


# -- 4. two studios saving one session -----------------------------------------------------------------


def test_a_session_changed_on_disk_since_it_was_opened_is_kept_beside(tmp_path):
    from subdivstudio.app import session_conflict

    path = tmp_path / "s.json"
    state = {
        "points": [[0.0, 0.0], [1.0, 0.0], [1.0, 1.0]],
        "closed": True,
        "scheme": {"name": "L", "params": {"k": 1}},
        "levels": 2,
        "view": {},
    }
    session_io.write_session(path, state)
    mine = session_conflict.stamp(path)  # studio A opens it
    theirs = dict(state, levels=5)
    session_conflict.save(path, theirs, session_conflict.stamp(path))  # studio B opens and saves
    ours = dict(state, levels=3)
    with pytest.raises(session_conflict.ConflictError, match="changed on disk since you opened it") as info:
        session_conflict.save(path, ours, mine)  # A saves: B's edit is not lost
    assert session_io.read_session(path)["levels"] == 5
    assert session_io.read_session(info.value.kept_as)["levels"] == 3
    assert info.value.kept_as.parent == tmp_path and ".conflict-" in info.value.kept_as.name
    new = session_conflict.save(path, ours, session_conflict.stamp(path))  # after looking: saved
    assert session_io.read_session(path)["levels"] == 3 and new == session_conflict.stamp(path)


# -- 12. CSV reading --------------------------------------------------------------------------------------


@pytest.mark.parametrize(
    "text, said",
    [
        ("0,O\n1,0\n1,1\n", "line 1, column 2: 'O' is not a number"),
        ("\ufeff\ufeff0,0\n1,0\n1,1\n", "line 1, column 1"),
        ("1,0\n0,O\n1,1\n", "line 2, column 2: 'O' is not a number"),
    ],
)
def test_a_typo_on_the_first_line_is_an_error_not_a_header(tmp_path, text, said):
    p = tmp_path / "p.csv"
    p.write_text(text, encoding="utf-8")
    with pytest.raises(session_io.SessionError, match=said):
        session_io.read_points_csv(p)


def test_headers_one_bom_and_savetxt_output_are_read(tmp_path):
    P = np.random.default_rng(2).normal(size=(50, 3))
    p = tmp_path / "s.txt"
    np.savetxt(p, P)
    assert np.array_equal(session_io.read_points_csv(p), P)
    np.savetxt(p, P[:, :2], delimiter="\t", header="x y", comments="")
    assert np.array_equal(session_io.read_points_csv(p), P[:, :2])
    p.write_bytes(b"\xef\xbb\xbfx,y\n0,0\n1,0\n")
    assert session_io.read_points_csv(p).tolist() == [[0, 0], [1, 0]]


# -- 13/14. no home; a live writer in another PID namespace ---------------------------------------------

NO_HOME = """import pwd, sys
def _none(uid):
    raise KeyError(uid)
pwd.getpwuid = _none
from subdivstudio.app import autosave
from subdivstudio.schemes import jit
print(autosave.folder())
print(jit.cache_dir() if jit.AVAILABLE else "")
"""


def test_no_home_and_no_passwd_entry(tmp_path):
    """docker --user 4242: "internal error: RuntimeError: Could not determine home directory"."""
    e = {k: v for k, v in env().items() if k not in ("HOME", "XDG_CACHE_HOME", "XDG_STATE_HOME")}
    e.pop("SUBDIV_NO_NUMBA")
    r = subprocess.run([sys.executable, "-c", NO_HOME], env=e, capture_output=True, text=True, timeout=120)
    assert r.returncode == 0, r.stderr
    folders = r.stdout.split("\n")
    assert all(f.startswith("/") for f in folders if f) and "subdivstudio-" in folders[0]


def test_relative_xdg_folders_are_ignored(tmp_path):
    e = dict(env(), XDG_STATE_HOME="rel/state", HOME=str(tmp_path))
    r = subprocess.run(
        [sys.executable, "-c", "from subdivstudio.app import autosave; print(autosave.folder())"],
        cwd=tmp_path,
        env=e,
        capture_output=True,
        text=True,
        timeout=60,
    )
    assert r.stdout.strip() == str(tmp_path / ".local" / "state" / "subdivision-studio")


WRITER = """import fcntl, os, sys, time
fd = os.open(sys.argv[1], os.O_WRONLY | os.O_CREAT, 0o600)
fcntl.flock(fd, fcntl.LOCK_EX)
os.write(fd, b"half a session")
print("ready", flush=True)
time.sleep(60)
"""


def test_a_live_writer_in_another_pid_namespace_keeps_its_temporary(tmp_path):
    """Its pid is not visible here (another container): pid liveness said "gone" and removed its file."""
    from subdivstudio.app import fileio_temps

    target = tmp_path / "s.json"
    free_pid = 4_000_000  # above pid_max: no process here has it
    tmp = tmp_path / f".s.json.{free_pid}.abcd1234.tmp"
    w = subprocess.Popen([sys.executable, "-c", WRITER, str(tmp)], stdout=subprocess.PIPE, text=True)
    try:
        assert w.stdout.readline().strip() == "ready"
        old = time.time() - fileio_temps.STALE_AFTER - 10
        os.utime(tmp, (old, old))  # even old: its lock says it is alive
        fileio.atomic_write(target, b"ours")
        assert tmp.exists() and target.read_bytes() == b"ours"
    finally:
        w.kill()
        w.wait()
    fileio.atomic_write(target, b"ours again")  # unlocked and old now: removed
    assert not tmp.exists()


# -- 15. signals ----------------------------------------------------------------------------------------


def test_sigterm_leaves_no_hidden_temporary(square):
    p = subprocess.Popen(
        [
            sys.executable,
            "-m",
            "subdivstudio",
            "refine",
            "--scheme",
            "L",
            "--k",
            "1",
            "--levels",
            "19",
            "p.csv",
            "-o",
            "big.csv",
        ],
        cwd=square,
        env=env(),
        stdout=subprocess.PIPE,
        stderr=subprocess.PIPE,
        text=True,
    )
    deadline = time.monotonic() + 100
    while not any(n.name.endswith(".tmp") for n in square.iterdir()) and time.monotonic() < deadline:
        assert p.poll() is None, p.stderr.read()
        time.sleep(0.01)
    p.send_signal(signal.SIGTERM)
    out, err = p.communicate(timeout=60)
    assert p.returncode == 143 and err == "subdiv: terminated\n"
    assert sorted(n.name for n in square.iterdir()) == ["p.csv"]


def test_an_interrupt_lost_in_a_callback_still_ends_the_command():
    """The KeyboardInterrupt landed in a weakref callback: a traceback, and the run went on to exit 0."""
    code = """
import gc, os, signal, sys, weakref
from subdivstudio.app import exits
from subdivstudio.app.console import progress
class T: pass
with exits.signals_raised():
    try:
        t = T()
        r = weakref.ref(t, lambda _: os.kill(os.getpid(), signal.SIGINT))
        del t                                   # the callback runs: the raise in it is swallowed
        for i in progress(range(3), "x"):
            pass
        print("went on")
    except KeyboardInterrupt as exc:
        print("stopped", exc.code)
"""
    r = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, timeout=60, env=env())
    assert r.stdout == "stopped 130\n" and r.stderr == "", r.stderr


# -- 10/16. the environment and one-line messages ---------------------------------------------------------


@pytest.mark.parametrize(
    "var, value, said",
    [
        ("SUBDIV_TIME_BUDGET", "nan", "SUBDIV_TIME_BUDGET must be a finite positive number"),
        ("SUBDIV_TIME_BUDGET", "inf", "SUBDIV_TIME_BUDGET must be a finite positive number"),
        ("SUBDIV_TIME_BUDGET", "-5", "SUBDIV_TIME_BUDGET must be a finite positive number"),
        ("SUBDIV_MEMORY_BUDGET", "nan", "SUBDIV_MEMORY_BUDGET must be a finite positive number"),
        ("NUMBA_NUM_THREADS", "many", "NUMBA_NUM_THREADS='many' is not a value numba accepts"),
        ("NUMBA_OPT", "fast", "NUMBA_OPT='fast' is not a value numba accepts"),
        ("NUMBA_BOUNDSCHECK", "yes", "NUMBA_BOUNDSCHECK='yes' is not a value numba accepts"),
        ("NUMBA_CPU_NAME", "nosuchcpu", "NUMBA_CPU_NAME='nosuchcpu'"),
    ],
)
def test_a_bad_environment_variable_is_one_line(square, var, value, said):
    e = {var: value}
    if var.startswith("NUMBA_"):
        pytest.importorskip("numba")
    r = subprocess.run(
        [sys.executable, "-m", "subdivstudio", "refine", "--scheme", "C", "p.csv", "-o", "-"],
        cwd=square,
        env={**env(**e), **({"SUBDIV_NO_NUMBA": ""} if var.startswith("NUMBA_") else {})},
        capture_output=True,
        text=True,
        timeout=120,
    )
    one_line(r, 2, said)


def test_a_newline_in_a_path_stays_on_one_line(square):
    r = subprocess.run(
        [sys.executable, "-m", "subdivstudio", "refine", "--scheme", "C", "no\nsuch.csv", "-o", "-"],
        cwd=square,
        env=env(),
        capture_output=True,
        text=True,
        timeout=60,
    )
    one_line(r, 1, "no\\nsuch.csv")


# -- 6. the display, probed before Qt ----------------------------------------------------------------------


@pytest.mark.parametrize(
    "extra, said",
    [
        ({"DISPLAY": ":77"}, "no X server answers at DISPLAY=:77"),
        ({"DISPLAY": "", "WAYLAND_DISPLAY": "wayland-77"}, "DISPLAY is not set"),
        ({"QT_QPA_PLATFORM": "bogus"}, "QT_QPA_PLATFORM=bogus: no such Qt platform plugin"),
        ({"QT_QPA_PLATFORM": "minimal"}, "QT_QPA_PLATFORM=minimal has no OpenGL window"),
        ({"QT_QPA_PLATFORM": "offscreen"}, "QT_QPA_PLATFORM=offscreen has no OpenGL window"),
    ],
)
def test_an_unusable_display_is_one_line_and_exit_3(tmp_path, extra, said):
    pytest.importorskip("qtpy")
    r = subprocess.run(
        [sys.executable, "-m", "subdivstudio", "studio", "--screenshot", str(tmp_path / "s.png")],
        cwd=tmp_path,
        env=env(**extra, SUBDIV_AUTOSAVE_DIR=str(tmp_path)),
        capture_output=True,
        text=True,
        timeout=120,
    )
    one_line(r, 3, said)
    assert not (tmp_path / "s.png").exists()


def test_every_autosave_moved_aside_is_reported(tmp_path, monkeypatch):
    """Two unreadable autosaves of studios that are gone: both were moved aside, only the last was said."""
    from subdivstudio.app import autosave

    monkeypatch.setenv("SUBDIV_AUTOSAVE_DIR", str(tmp_path))
    for i, text in enumerate(["{not json", '{"format": "subdivision-studio-session", "version": 1}']):
        (tmp_path / f"autosave-99999{i}-abcd000{i}.json").write_text(text)
    assert autosave.read() is None
    said = autosave.problem()
    moved = sorted(p.name for p in tmp_path.glob("*.unreadable-*"))
    assert len(moved) == 2 and all(m in said for m in moved) and said.count("could not be read") == 2
