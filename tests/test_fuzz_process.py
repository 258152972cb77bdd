"""Process-level attacks of issue 30 as a test: ``subdiv`` run in fresh processes against hostile streams
and devices, signals at random moments, garbage in the environment, damaged kernel caches and studios
saving one session at once.  For every case: an exit code the case allows, at most one line on stderr
(never a traceback, never "Exception ignored"), no temporary left behind, and every file either as it
was or the complete new output.  The suite runs a few cases of each class; ``make fuzz`` runs
SUBDIV_FUZZ_PROCESS cases of each (fresh seeds with SUBDIV_FUZZ_RANDOM=1)."""

from __future__ import annotations

import importlib.util
import os
import random
import shutil
import signal
import subprocess
import sys
import time
from pathlib import Path

import numpy as np
import pytest

from subdivstudio import schemes

from tests.process_helpers import (  # noqa: E402 - one set of run-and-check helpers (D2, D13, D18, D21)
    POLY,
    ROOT,
    SUBDIV,
    clean_stderr,
    csv_points,
    env,
    expected,
    no_temporaries,
    shell,
    work_folder,
)

CASES = int(os.environ.get("SUBDIV_FUZZ_PROCESS", "4"))
SEED = random.SystemRandom().randrange(2**32) if os.environ.get("SUBDIV_FUZZ_RANDOM") else 30


def bash(cmd, cwd, timeout=120, **extra):
    return shell(cmd, cwd, timeout=timeout, **extra)


def parse_csv(text: str):
    P = csv_points(text)
    assert P is not None, text[:200]
    return P


def cases(name: str):
    rng = random.Random(f"{SEED}-{name}")
    return [random.Random(rng.random()) for _ in range(CASES)]


@pytest.fixture
def work(tmp_path):
    return work_folder(tmp_path)


# -- streams and devices ---------------------------------------------------------------------------------

STREAMS = [
    "file",
    "stdout-append",
    "stdout-trunc",
    "fd3-append",
    "stderr-append",
    "devnull",
    "devfull",
    "head",
    "closed",
    "nonblocking",
    "fifo-no-reader",
    "folder",
    "dev-stdout-closed",
]


@pytest.mark.parametrize("i", range(CASES))
def test_streams_and_devices(work, i):
    rng = cases("streams")[i]
    kind = rng.choice(STREAMS)
    levels = rng.choice([0, 1, 3, 6, 11])
    fmt = rng.choice(["csv", "json"])
    (work / "log").write_text("kept\n")
    base = f"{SUBDIV} refine --scheme C --k 1 --levels {levels} --format {fmt} p.csv"
    cmd = {
        "file": f"{base} -o out.{fmt}",
        "stdout-append": f"{base} -o /dev/stdout >> log",
        "stdout-trunc": f"{base} -o /dev/stdout > log",
        "fd3-append": f"{base} -o /dev/fd/3 3>> log",
        "stderr-append": f"{base} -o /dev/stderr 2>> log",
        "devnull": f"{base} -o /dev/null",
        "devfull": f"{base} -o /dev/full",
        "head": f"{base} -o - | head -c {rng.choice([1, 100, 5000])} > log; exit ${{PIPESTATUS[0]}}",
        "closed": f"{base} -o - >&-",
        "nonblocking": f"{sys.executable} -c 'import fcntl,os,subprocess,sys; r,w=os.pipe(); "
        f"fcntl.fcntl(w,fcntl.F_SETFL,os.O_NONBLOCK); p=subprocess.Popen(sys.argv[1:],stdout=w); "
        f'os.close(w); f=open("log","ab"); '
        f'[f.write(b) for b in iter(lambda: os.read(r,1<<16), b"")]; '
        f"sys.exit(p.wait())' {base.replace(SUBDIV, sys.executable + ' -m subdivstudio')} -o -",
        "fifo-no-reader": f"mkfifo fifo; {base} -o fifo",
        "folder": f"mkdir -p d.{fmt}; {base} -o d.{fmt}",
        "dev-stdout-closed": f"{base} -o /dev/stdout >&-",
    }[kind]
    r = bash(cmd, work)
    clean_stderr(r.stderr if kind != "stderr-append" else r.stderr)
    assert (work / "keep.csv").read_text() == "0,0\n1,0\n1,1\n"
    no_temporaries(work)
    log = (work / "log").read_text()
    if kind in ("devfull", "closed", "fifo-no-reader", "folder", "dev-stdout-closed"):
        assert r.returncode == 1 and r.stderr.startswith("subdiv: error: "), (kind, r.stderr)
        return
    assert r.returncode == 0, (kind, r.stderr)
    Q = expected(levels)
    if kind == "head":
        assert log and (log.startswith("x,y") if fmt == "csv" else log.startswith("{"))
        return
    if kind == "devnull":
        assert r.stdout == ""
        return
    text = (work / f"out.{fmt}").read_text() if kind == "file" else log
    if kind in ("stdout-append", "fd3-append", "stderr-append", "nonblocking"):
        assert text.startswith("kept\n")
        text = text[len("kept\n") :]
    if fmt == "csv":
        assert np.abs(parse_csv(text) - Q).max() < 1e-14
    else:
        import json

        assert np.abs(np.array(json.loads(text)["points"]) - Q).max() < 1e-14


# -- signals -------------------------------------------------------------------------------------------------


@pytest.mark.parametrize("i", range(CASES))
def test_signals_at_random_moments(work, i):
    rng = cases("signals")[i]
    sig = rng.choice([signal.SIGINT, signal.SIGTERM])
    delay = rng.uniform(0.2, 3.0)
    before = (work / "keep.csv").read_bytes()
    if rng.random() < 0.3:
        argv = ["figures", "--out", "figs", "--only", "glr-table1", "glr-fig2", "kobbelt-fig2"]
    else:
        argv = [
            "refine",
            "--scheme",
            "L",
            "--k",
            "1",
            "--levels",
            str(rng.choice([14, 17, 19])),
            "p.csv",
            "-o",
            rng.choice(["keep.csv", "out.csv", "out.json"]),
        ]
    p = subprocess.Popen(
        [sys.executable, "-m", "subdivstudio", *argv],
        cwd=work,
        env=env(),
        stdout=subprocess.PIPE,
        stderr=subprocess.PIPE,
        text=True,
    )
    time.sleep(delay)
    sent = p.poll() is None
    if sent:
        p.send_signal(sig)
    out, err = p.communicate(timeout=300)
    clean_stderr(err)
    no_temporaries(work)
    code = {signal.SIGINT: 130, signal.SIGTERM: 143}[sig]
    assert p.returncode in ((0, code) if sent else (0,)), (p.returncode, err)
    if p.returncode == code:
        assert err == ("subdiv: interrupted\n" if code == 130 else "subdiv: terminated\n")
        if "keep.csv" in argv:
            assert (work / "keep.csv").read_bytes() == before  # the old file, byte for byte
    elif argv[0] == "refine":
        target = work / argv[-1]
        assert target.stat().st_size > 0
        if target.suffix == ".csv":
            assert len(target.read_text().splitlines()) == 1 + 4 * 2 ** int(argv[7])


# -- the environment -------------------------------------------------------------------------------------------

GARBAGE = ["", " ", "nan", "inf", "-inf", "-1", "0", "1e999", "abc", "1,5", "0x10", "\u00e9", "9" * 40, "1 2", "-0"]
VARIABLES = [
    "SUBDIV_TIME_BUDGET",
    "SUBDIV_MEMORY_BUDGET",
    "SUBDIV_KERNEL_CACHE",
    "XDG_CACHE_HOME",
    "XDG_STATE_HOME",
    "HOME",
    "NUMBA_NUM_THREADS",
    "NUMBA_OPT",
    "NUMBA_BOUNDSCHECK",
    "NUMBA_CPU_NAME",
    "NUMBA_DEBUGINFO",
    "NUMBA_THREADING_LAYER",
    "PYTHONIOENCODING",
    "MPLCONFIGDIR",
    "LC_ALL",
]


@pytest.mark.parametrize("i", range(CASES))
def test_garbage_in_the_environment(work, i):
    rng = cases("environment")[i]
    extra = {v: rng.choice(GARBAGE) for v in rng.sample(VARIABLES, rng.randint(1, 3))}
    if any(k.startswith("NUMBA_") for k in extra) and importlib.util.find_spec("numba"):
        extra["SUBDIV_NO_NUMBA"] = ""
        extra.setdefault("SUBDIV_KERNEL_CACHE", "off")
    argv = rng.choice(
        [
            ["refine", "--scheme", "C", "--k", "1", "p.csv", "-o", "-"],
            ["analyze", "estimate", "--scheme", "C", "--k", "1"],
            ["analyze", "holder", "--scheme", "L", "--k", "2"],
        ]
    )
    r = subprocess.run(
        [sys.executable, "-m", "subdivstudio", *argv], cwd=work, env=env(**extra), capture_output=True, timeout=180
    )
    err = r.stderr.decode("utf-8", "replace")
    clean_stderr(err)
    assert r.returncode in (0, 1, 2), (extra, r.returncode, err)
    if r.returncode:
        assert err.startswith("subdiv: error: "), (extra, err)
    assert not (work / "0x10").exists() and not (work / "abc").exists()  # no folder made from garbage


# -- damaged kernel caches ---------------------------------------------------------------------------------


@pytest.fixture(scope="module")
def warm_cache(tmp_path_factory):
    if importlib.util.find_spec("numba") is None:
        pytest.skip("numba not installed")
    cache = tmp_path_factory.mktemp("warm")
    from tests.schemes.test_kernel_safety import finish, start

    finish(start(cache, "--threads", "1"))
    return cache


@pytest.mark.parametrize("i", range(CASES))
def test_damaged_kernel_caches(warm_cache, tmp_path, i):
    from tests.schemes.test_kernel_safety import finish, start

    rng = cases("caches")[i]
    cache = tmp_path / "cache"
    shutil.copytree(warm_cache, cache)
    files = sorted(p for p in cache.rglob("*") if p.is_file() and p.suffix in (".nbi", ".nbc", ".sha256"))
    for f in rng.sample(files, rng.randint(1, 3)):
        data = bytearray(f.read_bytes())
        how = rng.choice(["zeros", "bit", "truncate", "garbage", "swap", "empty"])
        if how == "zeros" and data:
            at = rng.randrange(len(data))
            data[at : at + 512] = bytes(len(data[at : at + 512]))
        elif how == "bit" and data:
            data[rng.randrange(len(data))] ^= 1 << rng.randrange(8)
        elif how == "truncate":
            data = data[: rng.randrange(len(data) + 1)]
        elif how == "garbage":
            data = bytearray(os.urandom(rng.randint(1, 4096)))
        elif how == "swap":
            other = rng.choice(files)
            data = bytearray(other.read_bytes()) if other.exists() else data
        else:
            data = bytearray()
        f.write_bytes(bytes(data))
    finish(start(cache, "--threads", "1"))  # every result equal to the numpy forms', no crash


# -- studios saving one session at once -----------------------------------------------------------------------

SAVER = """import sys, time
from subdivstudio.app import session_conflict, session_io
path, level, go = sys.argv[1], int(sys.argv[2]), float(sys.argv[3])
seen = session_conflict.stamp(path)                      # opened
state = session_io.read_session(path)
state["levels"] = level
while time.time() < go:
    time.sleep(0.001)
try:
    session_conflict.save(path, state, seen)
    print("saved")
except session_conflict.ConflictError as exc:
    print("kept", exc.kept_as)
"""


@pytest.mark.parametrize("i", range(CASES))
def test_studios_saving_one_session_lose_nothing(work, i):
    from subdivstudio.app import session_io

    rng = cases("studios")[i]
    n = rng.randint(2, 5)
    path = work / "s.json"
    session_io.write_session(
        path,
        {"points": POLY.tolist(), "closed": True, "scheme": {"name": "C", "params": {"k": 1}}, "levels": 0, "view": {}},
    )
    go = time.time() + 3.0
    procs = [
        subprocess.Popen(
            [sys.executable, "-c", SAVER, str(path), str(lv), str(go + rng.uniform(0, 0.05))],
            cwd=work,
            env=env(),
            stdout=subprocess.PIPE,
            stderr=subprocess.PIPE,
            text=True,
        )
        for lv in range(1, n + 1)
    ]
    outs = [p.communicate(timeout=120) for p in procs]
    assert all(p.returncode == 0 and not err for p, (out, err) in zip(procs, outs)), outs
    assert sum(out.startswith("saved") for out, _ in outs) >= 1
    kept = {session_io.read_session(p)["levels"] for p in work.glob("s.conflict-*.json")}
    in_place = session_io.read_session(path)["levels"]
    assert kept | {in_place} == set(range(1, n + 1))  # every studio's edit is somewhere
    no_temporaries(work)
