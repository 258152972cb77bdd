"""Hostile input as a test: hypothesis writes hostile session files, CSV files and command lines;
each runs through ``subdiv`` in a worker subprocess (tests/fuzz_driver.py) with resource limits.  For
every input: exit 0 with a correct result, or exactly one line on stderr and a non-zero exit; within
the time limit and the memory budget; every file that existed before intact unless it was the output
of a successful run.  ``make fuzz`` runs many more inputs (SUBDIV_FUZZ_EXAMPLES)."""

from __future__ import annotations

import base64
import hashlib
import json
import math
import os
import select
import shutil
import subprocess
import sys
from pathlib import Path

import numpy as np
import pytest
from hypothesis import HealthCheck, given, settings
from hypothesis import strategies as st

from subdivstudio import schemes
from subdivstudio.app import session_io

EXAMPLES = int(os.environ.get("SUBDIV_FUZZ_EXAMPLES", "250"))
BUDGET = 64 * 2**20  # the worker's memory budget (SUBDIV_MEMORY_BUDGET)
TIME_LIMIT = 20.0  # seconds per input (a loaded 2-core machine; typical: 0.01 s)
RSS_SLACK = 160 * 2**20  # VTK's offscreen context, numba's compiler, allocator slack

PRECIOUS = {"keep.csv": b"0,0\n1,0\n1,1\n", "keep.json": b'{"precious": true}\n', "keep.png": b"\x89PNG-ish"}


class Worker:
    def __init__(self, root: Path):
        self.root = root
        self.proc = None
        self.baseline = 0
        self.start()

    def start(self):
        env = dict(os.environ, SUBDIV_MEMORY_BUDGET=str(BUDGET), SUBDIV_TIME_BUDGET="3", SUBDIV_NO_NUMBA="1")
        env.pop("DISPLAY", None)
        env.pop("WAYLAND_DISPLAY", None)
        self.proc = subprocess.Popen(
            [sys.executable, "-m", "tests.fuzz_driver", "--address-space", str(8 * 2**30)],
            stdin=subprocess.PIPE,
            stdout=subprocess.PIPE,
            text=True,
            env=env,
            cwd=Path(__file__).resolve().parents[1],
        )
        hello = self._read(120)
        assert hello and hello.get("ready"), "fuzz worker did not start"
        self.baseline = hello["baseline"]

    def _read(self, timeout):
        r, _, _ = select.select([self.proc.stdout], [], [], timeout)
        if not r:
            return None
        line = self.proc.stdout.readline()
        return json.loads(line) if line else None

    def run(self, job):
        self.proc.stdin.write(json.dumps(job) + "\n")
        self.proc.stdin.flush()
        res = self._read(TIME_LIMIT + 30)
        if res is None:  # hung in C code past the alarm, or died (segfault, rlimit)
            rc = self.proc.poll()
            self.proc.kill()
            self.proc.wait()
            self.start()
            return {
                "code": None,
                "crash": f"worker {'died, rc=' + str(rc) if rc is not None else 'hung'}",
                "stdout": "",
                "stderr": "",
                "seconds": TIME_LIMIT + 30,
                "maxrss": 0,
            }
        return res

    def close(self):
        self.proc.stdin.close()
        self.proc.wait(30)


STATS: dict = {}


@pytest.fixture(scope="module")
def worker(tmp_path_factory):
    w = Worker(tmp_path_factory.mktemp("fuzz-worker"))
    yield w
    w.close()
    if os.environ.get("SUBDIV_FUZZ_STATS"):  # inputs tried: (command, exit code) -> count
        Path(os.environ["SUBDIV_FUZZ_STATS"]).write_text(
            json.dumps({f"{k[0]} exit {k[1]}": v for k, v in sorted(STATS.items(), key=str)}, indent=1)
        )


# strategies ---------------------------------------------------------------------------------------------

finite = st.floats(allow_nan=False, allow_infinity=False) | st.sampled_from([1e-300, -1e300, 1.5e308, 5e-324, 0.0])
number_text = st.one_of(
    finite.map(repr),
    st.integers(-(10**30), 10**30).map(str),
    st.sampled_from(
        [
            "nan",
            "inf",
            "-inf",
            "1e999",
            "1+2j",
            "",
            " ",
            "0x10",
            "1_0",
            "9" * 400,
            "1" * 200000,
            '"1"',
            "1,5",
            "\ufeff1",
        ]
    ),
    st.text(max_size=8),
)


@st.composite
def csv_files(draw):
    mode = draw(st.sampled_from(["points", "points", "points", "text", "bytes"]))
    if mode == "bytes":
        return draw(st.binary(max_size=300))
    if mode == "text":
        return draw(st.text(max_size=300)).encode("utf-8", "surrogatepass")
    dim = draw(st.sampled_from([2, 2, 3]))
    rows = draw(
        st.lists(
            st.lists(number_text if draw(st.booleans()) else finite.map(repr), min_size=dim, max_size=dim),
            min_size=0,
            max_size=12,
        )
    )
    lines = [",".join(r) for r in rows]
    if draw(st.booleans()):
        lines.insert(0, "x,y" if dim == 2 else "x,y,z")
    if draw(st.booleans()):
        lines.insert(draw(st.integers(0, len(lines))), "# comment")
    text = "\n".join(lines) + draw(st.sampled_from(["\n", "", "\r\n"]))
    prefix = draw(st.sampled_from([b"", b"", b"\xef\xbb\xbf"]))
    return prefix + text.encode("utf-8", "surrogatepass")


SCHEME_NAMES = ["L", "C", "DD", "kappa", "variational", "implicit", "nope"]
small_or_huge = st.one_of(st.integers(-3, 20), st.sampled_from([64, 65, 1000, 10**6, 10**18, 2**63]))
OUTPUTS = [
    "out.csv",
    "out.vtp",
    "out.json",
    "keep.csv",
    "",
    "/dev/full",
    "DIR",
    "DIR/",
    "missing/x.csv",
    "out.txt",
    "/proc/version.csv",
    "keep.json",
]


@st.composite
def refine_argv(draw):
    name = draw(st.sampled_from(SCHEME_NAMES))
    argv = ["refine", "--scheme", name]
    for opt, prob in (("--k", 0.7), ("--n", 0.3), ("--order", 0.3), ("--window", 0.2), ("--levels", 0.8)):
        if draw(st.floats(0, 1)) < prob:
            argv += [opt, str(draw(small_or_huge))]
    if name == "implicit" or draw(st.floats(0, 1)) < 0.1:
        beta = draw(
            st.sampled_from([[1, 0, -9, 16, -9, 0, 1], [1, -2, 1], [1, 2, 1], [0, 0, 0], [1e308, -2e308, 1e308]])
        )
        argv += ["--beta", *map(str, beta)]
    if draw(st.booleans()):
        argv.append("--open")
    argv += [
        draw(st.sampled_from(["in.csv", "in.csv", "in.csv", "missing.csv", "DIR", "/dev/zero"])),
        "-o",
        draw(st.sampled_from(OUTPUTS)),
    ]
    return argv


def _hostile_value(draw):
    return draw(
        st.one_of(
            small_or_huge,
            finite,
            st.none(),
            st.booleans(),
            st.text(max_size=5),
            st.sampled_from([[], {}, [[0, 0]], "Infinity", 10**400]),
            st.just("__nest__"),
        )
    )


@st.composite
def session_files(draw):
    t = np.linspace(0, 2 * np.pi, draw(st.integers(3, 9)), endpoint=False)
    scale = draw(st.sampled_from([1.0, 1e-300, 1e300, 1.5e308, 1e-155]))
    d = {
        "format": session_io.FORMAT,
        "version": 1,
        "points": (scale * np.c_[np.cos(t), np.sin(t)]).tolist(),
        "closed": draw(st.booleans()),
        "scheme": {"name": draw(st.sampled_from(SCHEME_NAMES[:-1])), "params": {}},
        "levels": draw(st.integers(0, 6)),
        "view": {},
    }
    name = d["scheme"]["name"]
    d["scheme"]["params"] = {
        "L": {"k": 1},
        "C": {"k": 1},
        "DD": {"n": 2, "k": 1},
        "kappa": {"k": 2},
        "variational": {"order": 2},
        "implicit": {"beta": [1, 0, -9, 16, -9, 0, 1]},
    }[name]
    if draw(st.booleans()) and name == "kappa":
        d["points"] = [p + [draw(finite)] for p in d["points"]]
    for _ in range(draw(st.sampled_from([0, 0, 1, 1, 2, 3]))):  # corrupt some fields
        where = draw(
            st.sampled_from(["version", "levels", "closed", "points", "point", "param", "camera", "format", "view"])
        )
        v = _hostile_value(draw)
        pts = d["points"]
        if where == "point":
            if isinstance(pts, list) and pts and isinstance(pts[0], list):
                pts[draw(st.integers(0, len(pts) - 1))][0] = v
        elif where == "param":
            d["scheme"]["params"][draw(st.sampled_from(["k", "n", "order", "window", "beta"]))] = v
        elif where == "camera":
            if isinstance(d["view"], dict):
                d["view"]["camera"] = [0.0, 0.0, v]
        else:
            d[where] = v
    text = json.dumps(d)
    if "__nest__" in text:
        text = text.replace('"__nest__"', "[" * 5000 + "]" * 5000, 1)
    return text.encode()


@st.composite
def sane_refine(draw):
    """Mostly valid requests (so that successes are checked too): a polygon at an extreme scale."""
    name = draw(st.sampled_from(SCHEME_NAMES[:-1]))
    params = {
        "L": [],
        "C": [],
        "kappa": [],
        "DD": ["--n", str(draw(st.integers(1, 4)))],
        "variational": ["--order", str(draw(st.integers(1, 5)))]
        + (["--window", str(draw(st.integers(0, 3)))] if draw(st.booleans()) else []),
        "implicit": ["--beta", "1", "0", "-9", "16", "-9", "0", "1"],
    }[name]
    argv = [
        "refine",
        "--scheme",
        name,
        *params,
        "--k",
        str(draw(st.integers(0, 4))),
        "--levels",
        str(draw(st.integers(0, 5))),
    ]
    if draw(st.booleans()):
        argv.append("--open")
    n = draw(st.integers(2, 12))
    scale = draw(st.sampled_from([1.0, 1e-300, 1e300, 1e-100, 1e100, 1e155, 3.0]))
    t = np.sort(np.array(draw(st.lists(st.floats(0, 6.2), min_size=n, max_size=n, unique=True))))
    P = scale * np.c_[np.cos(t), np.sin(t)]
    if draw(st.booleans()):
        P = np.c_[P, np.zeros(n) if name == "kappa" else P[:, 0] * 0.5]
    text = "\n".join(",".join(repr(float(v)) for v in row) for row in P) + "\n"
    return argv + ["in.csv", "-o", draw(st.sampled_from(["out.csv", "out.vtp", "out.json", "keep.csv"]))], text.encode()


@st.composite
def jobs(draw):
    kind = draw(st.sampled_from(["refine", "refine", "sane", "sane", "session", "analyze"]))
    files = {"in.csv": draw(csv_files())}
    if kind == "sane":
        argv, files["in.csv"] = draw(sane_refine())
    elif kind == "refine":
        argv = draw(refine_argv())
    elif kind == "session":
        files["s.json"] = draw(session_files())
        argv = [
            "render",
            "s.json",
            "-o",
            draw(st.sampled_from(["r.png", "r.png", "keep.png", "r.jpg", "DIR", ""])),
            "--size",
            draw(st.sampled_from(["16x12", "16x12", "16x12", "0x0", "100000x100000", "axb"])),
        ]
    else:
        argv = [
            "analyze",
            draw(st.sampled_from(["holder", "support", "shrinkage"])),
            "--scheme",
            draw(st.sampled_from(SCHEME_NAMES)),
            "--k",
            *map(str, draw(st.lists(small_or_huge, min_size=1, max_size=2))),
        ]
        if draw(st.booleans()):
            argv += ["--polygon", str(draw(small_or_huge))]
        if draw(st.booleans()):
            argv += ["--order", str(draw(st.integers(-1, 8)))]
    return {"argv": argv, "files": files}


# checks --------------------------------------------------------------------------------------------------


def _digest(folder: Path) -> dict:
    out = {}
    for p in folder.rglob("*"):
        if p.is_file():
            out[p.relative_to(folder).as_posix()] = hashlib.sha256(p.read_bytes()).hexdigest()
    return out


def check_refine_result(work: Path, argv):
    """A successful refine wrote exactly what the engine gives for the input (re-read from the file)."""
    from subdivstudio.app import cli

    a = cli.build_parser().parse_args(argv)
    out = work / a.output
    P = session_io.read_points_csv(work / a.input)
    closed = not a.open
    Q = schemes.make(a.scheme, **cli._params(a)).subdivide(P, levels=a.levels, closed=closed)
    if out.suffix == ".csv":
        got = session_io.read_points_csv(out)
        got = got[:, : Q.shape[1]]
    elif out.suffix == ".json":
        got = np.array(json.loads(out.read_text())["points"], dtype=float)
    else:
        import pyvista as pv

        got = pv.read(out).points[:, : Q.shape[1]].astype(float)
        Q = Q.astype(np.float32).astype(float) if got.dtype != np.float64 else Q
    # the worker runs the numpy forms, this process maybe the compiled kernels: equal to rounding
    tol = (1e-6 if out.suffix == ".vtp" else 1e-12) * max(float(np.abs(Q).max()), np.finfo(float).tiny)
    assert got.shape == Q.shape and np.abs(got - Q).max() <= tol


def check(job, res, work: Path, before: dict):
    argv = job["argv"]
    label = f"subdiv {' '.join(map(repr, argv))}"
    assert not res["crash"], f"{label}: {res['crash']}"
    assert res["seconds"] < TIME_LIMIT, f"{label}: took {res['seconds']:.1f} s"
    err = res["stderr"].strip().splitlines()
    if res["code"] == 0:
        assert not err, f"{label}: exit 0 but stderr {res['stderr']!r}"
    else:
        assert isinstance(res["code"], int) and res["code"] != 0
        assert len(err) == 1 and err[0].startswith("subdiv"), f"{label}: stderr {res['stderr']!r}"
    assert res["maxrss"] <= res["baseline"] + BUDGET + RSS_SLACK, f"{label}: peak RSS {res['maxrss'] / 2**20:.0f} MiB"
    after = _digest(work)
    target = None
    if res["code"] == 0 and "-o" in argv:
        target = os.path.normpath(argv[argv.index("-o") + 1])
    for name, h in before.items():
        if name != target and name not in job["files"]:
            assert after.get(name) == h, f"{label}: pre-existing {name} changed or removed"
    leftovers = [n for n in after if n.endswith(".tmp")]
    assert not leftovers, f"{label}: temporaries left: {leftovers}"
    if res["code"] == 0 and argv[0] == "refine":
        check_refine_result(work, argv)
    if res["code"] == 0 and argv[0] == "render":
        from PIL import Image

        with Image.open(work / argv[3]) as im:
            assert im.size == tuple(int(x) for x in argv[5].split("x"))


@settings(
    max_examples=EXAMPLES,
    deadline=None,
    derandomize=os.environ.get("SUBDIV_FUZZ_RANDOM") is None,
    suppress_health_check=list(HealthCheck),
)
@given(job=jobs())
def test_fuzz_sessions_csv_and_command_lines(worker, job):
    work = worker.root / "work"
    if work.exists():
        shutil.rmtree(work)
    (work / "DIR").mkdir(parents=True)
    for name, content in PRECIOUS.items():
        (work / name).write_bytes(content)
    for name, content in job["files"].items():
        (work / name).write_bytes(content)
    before = _digest(work)
    res = worker.run(
        {
            "argv": job["argv"],
            "workdir": str(work),
            "time_limit": TIME_LIMIT,
            "files": {n: base64.b64encode(c).decode() for n, c in job["files"].items()},
        }
    )
    res["baseline"] = worker.baseline
    key = (job["argv"][0], res["code"])
    STATS[key] = STATS.get(key, 0) + 1
    check({**job, "files": job["files"]}, res, work, before)
    assert math.isfinite(res["seconds"])
