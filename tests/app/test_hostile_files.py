"""Hostile files, full disks and huge requests in the app layer (docs/limits.md): reads that never
block or exhaust memory, one atomic and verified writer for every format, the autosave never deleted,
one-line errors from the command line."""

from __future__ import annotations

import errno
import json
import os
import subprocess
import sys
import threading
import time
import tracemalloc
from pathlib import Path

import numpy as np
import pytest

from subdivstudio import schemes
from subdivstudio.app import points_csv, autosave, fileio, session_io
from subdivstudio.app.session_io import SessionError

GOOD = {
    "points": [[0.0, 0.0], [1.0, 0.0], [1.0, 1.0], [0.0, 1.0]],
    "closed": True,
    "scheme": {"name": "C", "params": {"k": 1}},
    "levels": 3,
    "view": {},
}


def session_text(**over) -> str:
    return json.dumps({"format": session_io.FORMAT, "version": 1, **GOOD, **over})


def subdiv(*args, cwd=None, timeout=120, env=None):
    e = dict(os.environ, **(env or {}))
    e.pop("DISPLAY", None)
    return subprocess.run(
        [sys.executable, "-m", "subdivstudio", *map(str, args)],
        capture_output=True,
        text=True,
        timeout=timeout,
        cwd=cwd,
        env=e,
    )


class _Run:
    def __init__(self, returncode, stdout, stderr):
        self.returncode, self.stdout, self.stderr = returncode, stdout, stderr


@pytest.fixture
def cli_run(capfd, monkeypatch):
    """``subdiv`` in this process (the fd-level output captured, so C-level messages count): the same
    code as the subprocess without its 2-5 s of imports; the full-disk VTP case runs a real process."""
    from subdivstudio.app import cli

    def run(*args, cwd=None, env=None):
        for k, v in (env or {}).items():
            monkeypatch.setenv(k, v)
        if cwd is not None:
            monkeypatch.chdir(cwd)
        capfd.readouterr()
        try:
            code = cli.main([str(a) for a in args])
        except SystemExit as exc:
            code = exc.code
        out, err = capfd.readouterr()
        return _Run(code, out, err)

    return run


def one_line_error(r, match=None):
    lines = r.stderr.strip().splitlines()
    assert r.returncode != 0, r.stdout
    assert len(lines) == 1 and lines[0].startswith("subdiv: error: "), r.stderr
    assert "Traceback" not in r.stderr
    if match:
        assert match in lines[0], lines[0]
    return lines[0]


# --- case 2: reads never block, never read without a limit -------------------------------------------


@pytest.mark.parametrize("reader", [session_io.read_session, session_io.read_points_csv])
def test_special_files_are_refused_at_once(tmp_path, reader):
    fifo = tmp_path / "pipe.json"
    os.mkfifo(fifo)
    for target, kind in ((fifo, "FIFO"), ("/dev/zero", "device"), (tmp_path, "folder")):
        t0 = time.monotonic()
        with pytest.raises(SessionError, match=kind):
            reader(target)
        assert time.monotonic() - t0 < 2


def test_large_files_are_refused_by_size_before_reading(tmp_path, monkeypatch):
    big = tmp_path / "big.json"
    with open(big, "wb") as f:  # a 2 GB sparse file: nothing is read
        f.truncate(2 * 1024**3)
    tracemalloc.start()
    with pytest.raises(SessionError, match="over the limit"):
        session_io.read_session(big)
    peak = tracemalloc.get_traced_memory()[1]
    tracemalloc.stop()
    assert peak < 1024**2
    # a file that grows after its size was checked: at most limit + 1 bytes are read
    monkeypatch.setattr(session_io, "MAX_SESSION_BYTES", 100)
    small = tmp_path / "small.json"
    small.write_text(" " * 99 + session_text())
    with pytest.raises(SessionError):
        session_io.read_session(small)


# --- case 3: one atomic, verified writer; full disks --------------------------------------------------


@pytest.fixture
def tiny_disk(tmp_path):
    """A 64 KiB tmpfs when we may mount one (root), else a folder whose writes fail with ENOSPC past
    64 KiB (os.write patched): either way a disk that fills up mid-write."""
    mnt = tmp_path / "tiny"
    mnt.mkdir()
    r = subprocess.run(["mount", "-t", "tmpfs", "-o", "size=64k", "tmpfs", str(mnt)], capture_output=True)
    if r.returncode == 0:
        yield mnt, None
        subprocess.run(["umount", "-l", str(mnt)])
        return
    real = os.write
    state = {"used": 0}

    def write(fd, data):
        if state["used"] + len(data) > 64 * 1024:
            raise OSError(errno.ENOSPC, "No space left on device")
        state["used"] += len(data)
        return real(fd, data)

    mp = pytest.MonkeyPatch()
    mp.setattr(fileio.os, "write", write)
    yield mnt, state
    mp.undo()


def _fill(mnt, keep: int):
    """Fill the tiny disk, then free about ``keep`` bytes (whole pages on tmpfs)."""
    filler = mnt / "filler"
    fd = os.open(filler, os.O_WRONLY | os.O_CREAT)
    try:
        while True:
            try:
                if os.write(fd, b"\0" * 1024) < 1024:
                    break
            except OSError:
                break
        size = os.fstat(fd).st_size
        os.ftruncate(fd, max(0, size - keep))
    finally:
        os.close(fd)


def big_curve(n=20000):
    t = np.linspace(0, 2 * np.pi, n, endpoint=False)
    return np.c_[np.cos(t), np.sin(t)]


WRITERS = {
    "json": lambda p, Q: session_io.write_session(p, {**GOOD, "points": Q.tolist()}),
    "csv": lambda p, Q: session_io.write_points_csv(p, Q),
    "vtp": lambda p, Q: session_io.write_vtp(p, Q, True, {"curvature": np.ones(len(Q))}),
    "png": lambda p, Q: fileio.save_png(
        np.random.default_rng(0).integers(0, 255, (40 if len(Q) < 10 else 400, 40, 3), np.uint8), p
    ),
}


@pytest.mark.parametrize("kind", list(WRITERS))
def test_full_disk_keeps_the_previous_file(tiny_disk, kind):
    """write_vtp replaced a 4,932-byte file with 0 bytes and said 'written'; render truncated the PNG.
    Now a full disk is an OSError, the previous file is byte-identical and no temporary is left."""
    mnt, _ = tiny_disk
    target = mnt / f"out.{kind}"
    WRITERS[kind](target, big_curve(8)[:4])
    before = target.read_bytes()
    assert len(before) > 0
    _fill(mnt, keep=2048)
    with pytest.raises(OSError, match="cannot write"):
        WRITERS[kind](target, big_curve())
    assert target.read_bytes() == before
    assert sorted(p.name for p in mnt.iterdir()) == sorted(["filler", target.name])


def test_refine_vtp_to_a_full_disk_is_one_line_not_a_segfault(tiny_disk, tmp_path):
    mnt, state = tiny_disk
    if state is not None:
        pytest.skip("needs a real tiny file system (root): the subprocess cannot be monkeypatched")
    src = tmp_path / "c.csv"
    session_io.write_points_csv(src, big_curve(64))
    target = mnt / "x.vtp"
    r = subdiv("refine", "--scheme", "L", "--k", "1", "--levels", "1", src, "-o", target)
    assert r.returncode == 0
    before = target.read_bytes()
    _fill(mnt, keep=4096)
    r = subdiv("refine", "--scheme", "L", "--k", "1", "--levels", "8", src, "-o", target)
    one_line_error(r, "No space left on device")
    assert "written" not in r.stdout
    assert target.read_bytes() == before


def test_verified_write_refuses_what_does_not_read_back(tmp_path):
    p = tmp_path / "a.png"
    fileio.atomic_write(p, b"old")
    with pytest.raises(OSError, match="does not read back"):
        fileio.atomic_write(p, b"\x89PNG\r\n\x1a\n truncated", verify=fileio.magic_check(".png"))
    with pytest.raises(OSError, match="0 bytes"):
        fileio.atomic_write(p, b"")
    assert p.read_bytes() == b"old" and [q.name for q in tmp_path.iterdir()] == ["a.png"]


def test_temporaries_of_killed_writers_are_removed(tmp_path):
    """300 kill -9s left 12 temporaries: a killed writer cannot clean up, so the next write removes
    temporaries of the same target that are unlocked (their writer is gone) and old (fileio_temps)."""
    from subdivstudio.app import fileio_temps

    target = tmp_path / "s.json"
    code = (
        "import os, sys; from subdivstudio.app import fileio; "
        "os.fsync = lambda fd: os.kill(os.getpid(), 9); "
        f"fileio.atomic_write({str(target)!r}, b'x' * 1000)"
    )
    for _ in range(3):  # each killed writer's next one removes its temporary
        r = subprocess.run([sys.executable, "-c", code], capture_output=True)
        assert r.returncode == -9
        left = [p for p in tmp_path.iterdir()]
        assert len(left) == 1 and left[0].name.startswith(".s.json.") and left[0].name.endswith(".tmp")
        old = time.time() - fileio_temps.STALE_AFTER - 1
        os.utime(left[0], (old, old))
    fileio.atomic_write(target, b"fresh")
    assert [p.name for p in tmp_path.iterdir()] == ["s.json"] and target.read_bytes() == b"fresh"


@pytest.mark.parametrize(
    "target,match",
    [
        ("", "not a file name"),
        ("/dev/full", "No space left on device"),
        ("DIR", "folder"),
        ("missing/x.csv", "does not exist"),
    ],
)
def test_bad_targets_are_refused_before_anything_is_written(tmp_path, target, match):
    (tmp_path / "DIR").mkdir()
    path = target if target.startswith("/") or not target else tmp_path / target
    with pytest.raises(OSError, match=match):
        session_io.write_points_csv(path, np.eye(3)[:, :2])
    assert Path("/dev/full").is_char_device() and Path("/dev/null").is_char_device()


def test_read_only_folder(tmp_path):
    ro = tmp_path / "ro"
    ro.mkdir()
    r = subprocess.run(["mount", "-t", "tmpfs", "-o", "size=64k,ro", "tmpfs", str(ro)], capture_output=True)
    if r.returncode != 0:
        os.chmod(ro, 0o500)
        if os.access(ro, os.W_OK):
            pytest.skip("cannot make a read-only folder here (root without mount)")
    try:
        with pytest.raises(OSError, match="cannot write"):
            session_io.write_session(ro / "s.json", GOOD)
    finally:
        subprocess.run(["umount", "-l", str(ro)], capture_output=True)
        os.chmod(ro, 0o700)


# --- case 4: validate before writing; the autosave is never deleted ---------------------------------


def test_camera_of_infinity_is_never_saved(tmp_path):
    """Points near +-1.5e308 gave a camera of Infinity: saved 'successfully', refused on reopen."""
    P = [[1.5e308, 0.0], [0.0, 1.5e308], [-1.5e308, 0.0], [0.0, -1.5e308]]
    p = tmp_path / "s.json"
    session_io.write_session(p, {**GOOD, "points": P, "view": {"camera": [0.0, 0.0, float("inf")]}})
    assert "Infinity" not in p.read_text()
    back = session_io.read_session(p)
    assert back["points"] == P and back["view"]["camera"] is None
    with pytest.raises(SessionError, match="cannot save"):
        session_io.write_session(p, {**GOOD, "points": [[0.0, float("nan")], [1.0, 0.0]]})
    assert session_io.read_session(p)["points"] == P


def test_unreadable_autosave_is_moved_aside_and_said_where():
    autosave.write(GOOD)
    p = autosave.path()
    p.write_text(session_text(levels=99))  # fails validation
    assert autosave.read() is None
    aside = list(p.parent.glob(f"{p.name}.unreadable-*"))
    assert len(aside) == 1 and json.loads(aside[0].read_text())["levels"] == 99
    assert str(aside[0]) in autosave.problem() and "levels" in autosave.problem()
    assert not p.exists()


def test_autosave_from_a_newer_version_is_kept():
    p = autosave.path()
    p.parent.mkdir(parents=True, exist_ok=True)
    text = session_text(version=session_io.VERSION + 1, future_field={"x": 1})
    p.write_text(text)
    assert autosave.read() is None
    kept = list(p.parent.glob(f"{p.name}.version-{session_io.VERSION + 1}-*"))
    assert len(kept) == 1 and kept[0].read_text() == text
    assert str(kept[0]) in autosave.problem() and "newer version" in autosave.problem()
    autosave.write(GOOD)  # this version's autosave leaves it alone
    assert kept[0].read_text() == text


def test_autosave_info_is_sanitised():
    d = json.loads(session_text())
    d["autosave"] = {"time": "yesterday", "source": 5}
    autosave.path().parent.mkdir(parents=True, exist_ok=True)
    autosave.path().write_text(json.dumps(d))
    state, info = autosave.read()
    assert isinstance(info["time"], float) and info["source"] is None and state["levels"] == 3


# --- case 5: CSV against the memory budget, before parsing ------------------------------------------


def test_csv_is_refused_by_the_budget_before_it_is_parsed(tmp_path, monkeypatch):
    """A 10M-line CSV was parsed in full (2.7 GB, 20 s) before the budget refused it."""
    monkeypatch.setattr(schemes.validate, "_budget", 8 * 2**20)
    p = tmp_path / "many.csv"
    p.write_bytes(b"0,0\n" * 400_000)  # 1.6 MB, 400k lines
    tracemalloc.start()
    t0 = time.monotonic()
    with pytest.raises(SessionError, match="memory budget"):
        session_io.read_points_csv(p)
    peak = tracemalloc.get_traced_memory()[1]
    tracemalloc.stop()
    assert time.monotonic() - t0 < 1 and peak < 2 * 1.6e6 + 2**20
    q = tmp_path / "ok.csv"  # within the budget: read, peak bounded
    rows = np.random.default_rng(1).random((20000, 3))
    q.write_text("\n".join(",".join(map(repr, r)) for r in rows.tolist()))
    tracemalloc.start()
    P = session_io.read_points_csv(q)
    peak = tracemalloc.get_traced_memory()[1]
    tracemalloc.stop()
    assert np.array_equal(P, rows) and peak <= P.nbytes + points_csv.BLOCK_FACTOR * points_csv.block_bytes(8 * 2**20)


# --- case 6: one-line errors ---------------------------------------------------------------------------


@pytest.mark.parametrize(
    "text,match",
    [
        ("[" * 3000 + "]" * 3000, "nested too deeply"),
        ('{"a":' * 100000 + "1" + "}" * 100000, "nested too deeply"),
        (session_text(points=[[10**400, 0], [1, 0], [0, 1]]), "too large for a float64"),
        (session_text().replace("[0.0, 0.0]", "[" + "9" * 5000 + ", 0.0]", 1), "not a valid session"),
        (session_text(version=-5), "version must be 1 or more"),
        (session_text(levels=10**400), "levels"),
        (session_text(scheme={"name": "DD", "params": {"n": 10000, "k": 1}}), "over the cap"),
        (session_text(scheme={"name": "C", "params": {"k": 10**18}}), "over the cap"),
        (session_text(scheme={"name": "variational", "params": {"order": 1000000}}), "over the cap"),
        (session_text(scheme={"name": "variational", "params": {"order": 3, "window": 10000}}), "over the cap"),
        (session_text().replace("0.0", "NaN", 1), "not a number"),
        (session_text().replace("0.0", "Infinity", 1), "not a number"),
        (session_text().replace("0.0", "1e999", 1), "finite"),
    ],
)
def test_hostile_sessions_are_one_clear_error(tmp_path, text, match):
    p = tmp_path / "s.json"
    p.write_text(text)
    t0 = time.monotonic()
    with pytest.raises(SessionError, match=match):
        session_io.read_session(p)
    assert time.monotonic() - t0 < 2


def test_csv_oddities(tmp_path):
    """A field over csv's 131,072-character limit is an error naming the line; a byte-order mark with
    no header keeps every point (7 were read from 8); complex values are not numbers."""
    p = tmp_path / "p.csv"
    p.write_text("0,0\n1," + "1" * 200000 + "\n")
    with pytest.raises(SessionError, match="line 2"):
        session_io.read_points_csv(p)
    P = np.arange(16.0).reshape(8, 2)
    p.write_bytes(b"\xef\xbb\xbf" + "\n".join(f"{x},{y}" for x, y in P).encode())
    assert np.array_equal(session_io.read_points_csv(p), P)
    p.write_text("0,0\n1+2j,0\n1,0\n0,1\n")
    with pytest.raises(SessionError, match="not a number"):
        session_io.read_points_csv(p)


@pytest.fixture
def square_csv(tmp_path):
    p = tmp_path / "sq.csv"
    p.write_text("0,0\n1,0\n1,1\n0,1\n")
    return p


@pytest.mark.parametrize(
    "args,match",
    [
        (["--scheme", "variational", "--order", "3000"], "over the cap"),
        (["--scheme", "variational", "--order", "3", "--window", "100000"], "over the cap"),
        (["--scheme", "DD", "--n", "10000"], "over the cap"),
        (["--scheme", "C", "--k", "1000000"], "over the cap"),
        (["--scheme", "L", "--levels", "1000000000"], "over the cap"),
        (["--scheme", "L", "--levels", "35"], "memory budget"),
    ],
)
def test_cli_caps_are_one_line(square_csv, tmp_path, args, match, cli_run):
    r = cli_run("refine", *args, square_csv, "-o", tmp_path / "o.csv")
    one_line_error(r, match)


@pytest.mark.parametrize(
    "out,match",
    [
        ("/dev/full", "No space left on device"),
        ("", "must end in"),
        ("DIR/x.csv", "does not exist"),
        ("folder.csv", "folder"),
    ],
)
def test_cli_output_paths(square_csv, tmp_path, out, match, cli_run):
    (tmp_path / "folder.csv").mkdir()
    r = cli_run("refine", "--scheme", "L", "--k", "1", square_csv, "-o", out, cwd=tmp_path)
    one_line_error(r, match)
    assert Path("/dev/full").is_char_device()


def test_cli_analyze_limits(tmp_path, cli_run):
    one_line_error(cli_run("analyze", "shrinkage", "--polygon", "1000000000"), "over the cap")
    one_line_error(cli_run("analyze", "holder", "--scheme", "L", "--k", "2000"), "over the cap")
    r = cli_run("analyze", "holder", "--scheme", "C", "--k", "60", env={"SUBDIV_TIME_BUDGET": "3"})
    one_line_error(r, "time budget of 3 s")
    r = cli_run("analyze", "holder", "--scheme", "DD", "--n", "16", "--k", "30")
    one_line_error(r, "symbol coefficients")
    r = cli_run("analyze", "holder", "--scheme", "DD", "--n", "16", "--k", "8", env={"SUBDIV_TIME_BUDGET": "60"})
    one_line_error(r, "270 x 270 difference matrices")
    (tmp_path / "file").write_text("x")
    one_line_error(cli_run("figures", "--out", tmp_path / "file", "--only", "glr-table1"), "not a folder")


def test_cli_render_limits(tmp_path, cli_run):
    s = tmp_path / "s.json"
    s.write_text(session_text())
    (tmp_path / "DIR").mkdir()
    for size, match in (("100000x100000", "between 1x1"), ("0x0", "between 1x1"), ("8000x8000", "limit")):
        one_line_error(
            cli_run("render", s, "-o", tmp_path / "r.png", "--size", size, env={"SUBDIV_MEMORY_BUDGET": str(2**30)}),
            match,
        )
    one_line_error(cli_run("render", s, "-o", tmp_path / "DIR", "--size", "64x64"), "it is a folder")
    one_line_error(cli_run("render", s, "-o", "/dev/full", "--size", "64x64"), "No space left on device")
    one_line_error(cli_run("render", s, "-o", "", "--size", "64x64"), "not a file name")
    assert sorted(p.name for p in tmp_path.iterdir()) == ["DIR", "s.json"]


def test_bad_session_at_studio_start_shows_the_load_error(tmp_path, qtbot):
    """The studio started on a bad session showed 'internal error: zero-size array'."""
    from subdivstudio.app.qt.main_window import MainWindow, load_at_start

    bad = tmp_path / "bad.json"
    bad.write_text(session_text(version=-5))
    win = MainWindow(ask_on_close=False)
    qtbot.addWidget(win)
    msg = load_at_start(win, bad)
    assert "version must be 1 or more" in msg and str(bad) in msg
    assert len(win.session.points) == len(session_io.read_session(session_io.DEFAULT_SESSION)["points"])
    assert win.session.path is None
    win.close()


@pytest.mark.parametrize("scale", [1.5e308, 1e200, 1e-200])
def test_render_refuses_what_the_viewport_cannot_draw(tmp_path, scale):
    """Found by the fuzz test: rendering points near 1.5e308 overflowed the camera fit (inf - inf) and
    'succeeded'.  The engine works at any scale; the viewport draws within 1e+-150 and says so."""
    from subdivstudio.app import render

    t = np.linspace(0, 2 * np.pi, 6, endpoint=False)
    state = {**GOOD, "points": (scale * np.c_[np.cos(t), np.sin(t)]).tolist()}
    (tmp_path / "r.png").write_bytes(b"previous")
    with pytest.raises(ValueError, match="viewport cannot draw"):
        render.render_session(render.session_from_state(state), tmp_path / "r.png", (16, 12))
    assert (tmp_path / "r.png").read_bytes() == b"previous"
