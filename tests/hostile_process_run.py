"""A hostile process-level run with cases beyond issue 30's list (not collected by pytest):
``python -m tests.hostile_process_run [REPEATS]``.  Each case is a shell command run in a fresh folder
and a check of its outcome: an allowed exit code, at most one line on stderr and no traceback, no
temporary left, files either as they were or the complete output.  Prints one line per failure and
the tally."""

from __future__ import annotations

import os
import random
import shutil
import signal
import subprocess
import sys
import tempfile
import time
from pathlib import Path

import numpy as np

from tests.process_helpers import PY, ROOT, env, same, stderr_problems, temporaries  # noqa: E402,F401

SUB = f"{PY} -m subdivstudio"
POLY = "x,y\n0,0\n2,0\n2,1\n0.5,1.5\n"


def base_checks(r, d: Path):
    problems = stderr_problems(r.stderr)
    left = temporaries(d)
    if left:
        problems.append(f"temporaries left: {left}")
    if (d / "keep.csv").exists() and (d / "keep.csv").read_text() != "0,0\n1,0\n1,1\n":
        problems.append("keep.csv changed")
    return problems


REF = f"{SUB} refine --scheme C --k 1"
CASES = [
    # (name, command, check(r, d) -> list of problems)
    (
        "proc-self-fd-append",
        f"echo kept > log; {REF} --levels 3 p.csv -o /proc/self/fd/1 >> log",
        lambda r, d: (
            []
            if r.returncode == 0
            and (d / "log").read_text().startswith("kept\n")
            and same((d / "log").read_text()[5:], 3)
            else [f"rc {r.returncode}, log {(d / 'log').read_text()[:60]!r}"]
        ),
    ),
    (
        "symlink-to-stdout",
        f"echo kept > log; ln -s /dev/stdout out.csv; {REF} --levels 2 p.csv -o out.csv >> log",
        lambda r, d: (
            []
            if r.returncode == 0 and (d / "out.csv").is_symlink() and same((d / "log").read_text()[5:], 2)
            else [f"rc {r.returncode}, symlink kept {(d / 'out.csv').is_symlink()}"]
        ),
    ),
    (
        "fifo-with-reader",
        f"mkfifo f; (cat f > log &) ; sleep 0.3; {REF} --levels 5 p.csv -o f; sleep 0.5",
        lambda r, d: [] if r.returncode == 0 and same((d / "log").read_text(), 5) else [f"rc {r.returncode}"],
    ),
    (
        "fifo-as-input",
        f"mkfifo f; timeout 20 {REF} f -o out.csv",
        lambda r, d: [] if r.returncode == 1 and "FIFO" in r.stderr else [f"rc {r.returncode} {r.stderr!r}"],
    ),
    (
        "pipe-to-cat",
        f"{REF} --levels 9 p.csv -o /dev/stdout | cat > log",
        lambda r, d: [] if r.returncode == 0 and same((d / "log").read_text(), 9) else [f"rc {r.returncode}"],
    ),
    (
        "socket-stdout",
        f"{PY} -c 'import socket,subprocess,sys; a,b=socket.socketpair(); "
        f'p=subprocess.Popen(sys.argv[1:],stdout=a); a.close(); f=open("log","wb"); '
        f'[f.write(x) for x in iter(lambda: b.recv(65536), b"")]; sys.exit(p.wait())\' '
        f"{PY} -m subdivstudio refine --scheme C --k 1 --levels 8 p.csv -o -",
        lambda r, d: [] if r.returncode == 0 and same((d / "log").read_text(), 8) else [f"rc {r.returncode}"],
    ),
    (
        "file-size-limit",
        f"cp keep.csv out.csv; (ulimit -f 8; {REF} --levels 12 p.csv -o out.csv)",
        lambda r, d: (
            []
            if r.returncode == 1 and (d / "out.csv").read_text() == "0,0\n1,0\n1,1\n"
            else [f"rc {r.returncode}, out.csv kept {(d / 'out.csv').read_text()[:20]!r}"]
        ),
    ),
    (
        "name-too-long",
        f"{REF} p.csv -o {'x' * 300}.csv",
        lambda r, d: [] if r.returncode == 1 and "too long" in r.stderr else [f"rc {r.returncode} {r.stderr!r}"],
    ),
    (
        "symlink-loop-parent",
        f"ln -s loop loop; {REF} p.csv -o loop/x.csv",
        lambda r, d: [] if r.returncode == 1 and r.stderr.startswith("subdiv: error:") else [f"rc {r.returncode}"],
    ),
    (
        "unicode-name-C-locale",
        f"cp p.csv 'pé.csv'; LC_ALL=C {REF} 'pé.csv' -o 'é.csv'",
        lambda r, d: (
            [] if r.returncode == 0 and same((d / "é.csv").read_text(), 6) else [f"rc {r.returncode} {r.stderr!r}"]
        ),
    ),
    (
        "umask-077",
        f"umask 077; {REF} p.csv -o out.csv",
        lambda r, d: (
            [] if r.returncode == 0 and (d / "out.csv").stat().st_mode & 0o777 == 0o600 else [f"rc {r.returncode}"]
        ),
    ),
    (
        "output-through-symlink",
        f"mkdir real; cp keep.csv real/t.csv; ln -s real/t.csv link.csv; {REF} p.csv -o link.csv",
        lambda r, d: (
            []
            if r.returncode == 0 and (d / "link.csv").is_symlink() and same((d / "real/t.csv").read_text(), 6)
            else [f"rc {r.returncode}"]
        ),
    ),
    (
        "two-writers-one-file",
        f"{REF} --levels 14 p.csv -o out.csv & {REF} --levels 13 p.csv -o out.csv & wait",
        lambda r, d: (
            [] if same((d / "out.csv").read_text(), 14) or same((d / "out.csv").read_text(), 13) else ["torn file"]
        ),
    ),
    (
        "stdin-dev-stdin",
        f"cat p.csv | {REF} /dev/stdin -o out.csv",
        lambda r, d: (
            []
            if r.returncode in (0, 1) and (r.returncode or same((d / "out.csv").read_text(), 6))
            else [f"rc {r.returncode}"]
        ),
    ),
    (
        "stdin-dash-pipe",
        f"cat p.csv | {REF} - -o -  > log",
        lambda r, d: [] if r.returncode == 0 and same((d / "log").read_text(), 6) else [f"rc {r.returncode}"],
    ),
    (
        "analyze-json-head",
        f"{SUB} analyze holder --scheme L --k 0 1 2 3 4 --json | head -c 10 > log; exit ${{PIPESTATUS[0]}}",
        lambda r, d: [] if r.returncode == 0 and r.stderr == "" else [f"rc {r.returncode} {r.stderr!r}"],
    ),
    (
        "time-budget-tiny",
        f"SUBDIV_TIME_BUDGET=1e-9 {SUB} analyze holder --scheme C --k 3",
        lambda r, d: [] if r.returncode in (0, 1) else [f"rc {r.returncode}"],
    ),
    (
        "memory-budget-one-byte",
        f"SUBDIV_MEMORY_BUDGET=1 {REF} p.csv -o out.csv",
        lambda r, d: [] if r.returncode == 1 and "budget" in r.stderr else [f"rc {r.returncode} {r.stderr!r}"],
    ),
    (
        "xdg-cache-is-a-file",
        f"touch cachefile; SUBDIV_NO_NUMBA= XDG_CACHE_HOME=$PWD/cachefile {REF} --scheme C p.csv -o out.csv",
        lambda r, d: (
            [] if r.returncode == 0 and same((d / "out.csv").read_text(), 6) else [f"rc {r.returncode} {r.stderr!r}"]
        ),
    ),
    (
        "home-unwritable",
        f"mkdir ro; chmod 500 ro; HOME=$PWD/ro {SUB} figures --out figs --only glr-table1",
        lambda r, d: (
            [] if r.returncode == 0 and (d / "figs/glr-table1.csv").exists() else [f"rc {r.returncode} {r.stderr!r}"]
        ),
    ),
    ("session-is-folder-at-save", None, None),
    ("double-ctrl-c", None, None),
    ("sighup", None, None),
    ("inode-exhaustion", None, None),
]


def run_shell(cmd, d, timeout=180):
    return subprocess.run(["/bin/bash", "-c", cmd], cwd=d, env=env(), capture_output=True, text=True, timeout=timeout)


def special(name, d: Path, rng):
    if name == "double-ctrl-c" or name == "sighup":
        sig = signal.SIGHUP if name == "sighup" else signal.SIGINT
        p = subprocess.Popen(
            [
                PY,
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
                "keep.csv",
            ],
            cwd=d,
            env=env(),
            stdout=subprocess.PIPE,
            stderr=subprocess.PIPE,
            text=True,
        )
        time.sleep(rng.uniform(0.3, 4.0))
        for _ in range(2 if name == "double-ctrl-c" else 1):
            if p.poll() is None:
                p.send_signal(sig)
                time.sleep(rng.uniform(0, 0.05))
        out, err = p.communicate(timeout=120)
        r = subprocess.CompletedProcess(p.args, p.returncode, out, err)
        ok = p.returncode in (0, 128 + sig)
        kept = (d / "keep.csv").read_text()
        intact = kept == "0,0\n1,0\n1,1\n" or (p.returncode == 0 and len(kept.splitlines()) == 1 + 4 * 2**19)
        probs = [f"rc {p.returncode}"] if not ok else []
        if not intact:
            probs.append("keep.csv neither old nor complete")
        if (d / "keep.csv").read_text() != "0,0\n1,0\n1,1\n" and p.returncode == 0:
            (d / "keep.csv").write_text("0,0\n1,0\n1,1\n")
        return r, probs
    if name == "inode-exhaustion":
        disk = d / "disk"
        disk.mkdir()
        if subprocess.run(["mount", "-t", "tmpfs", "-o", "size=1m,nr_inodes=4", "tmpfs", str(disk)]).returncode:
            return None, []
        try:
            (disk / "t.csv").write_text("0,0\n1,0\n1,1\n")
            n = 0
            try:
                while True:
                    (disk / f"f{n}").write_text("")
                    n += 1
            except OSError:
                pass
            r = run_shell(f"{REF} p.csv -o disk/t.csv", d)
            probs = (
                []
                if r.returncode == 1 and (disk / "t.csv").read_text() == "0,0\n1,0\n1,1\n"
                else [f"rc {r.returncode} {r.stderr!r}"]
            )
            return r, probs
        finally:
            subprocess.run(["umount", str(disk)])
    if name == "session-is-folder-at-save":
        code = (
            "from subdivstudio.app import session_io, session_conflict as c; import os, shutil\n"
            "st={'points':[[0.,0.],[1.,0.],[1.,1.]],'closed':True,'scheme':{'name':'L','params':{'k':1}},'levels':1,'view':{}}\n"
            "session_io.write_session('s.json', st); seen=c.stamp('s.json'); os.unlink('s.json'); "
            "os.mkdir('s.json')\n"
            "try:\n    c.save('s.json', st, seen)\nexcept (OSError, ValueError) as e:\n"
            "    print('refused', str(e).count(chr(10)))\n"
        )
        r = subprocess.run([PY, "-c", code], cwd=d, env=env(), capture_output=True, text=True, timeout=60)
        return r, ([] if r.stdout.strip() == "refused 0" and not r.stderr else [f"{r.stdout!r} {r.stderr[-200:]!r}"])
    raise KeyError(name)


def main(repeats: int = 1) -> int:
    rng = random.Random()
    total = failed = 0
    for _ in range(repeats):
        for name, cmd, check in CASES:
            d = Path(tempfile.mkdtemp(prefix="hostile-"))
            (d / "p.csv").write_text(POLY)
            (d / "keep.csv").write_text("0,0\n1,0\n1,1\n")
            try:
                if cmd is None:
                    r, probs = special(name, d, rng)
                    if r is None:
                        continue
                else:
                    r = run_shell(cmd, d)
                    probs = check(r, d)
                probs = base_checks(r, d) + probs
            except Exception as exc:  # noqa: BLE001 - a case that broke the harness
                probs = [f"harness: {type(exc).__name__}: {exc}"]
            total += 1
            if probs:
                failed += 1
                print(f"FAIL {name}: {'; '.join(probs)}")
            subprocess.run(["chmod", "-R", "u+rwx", str(d)])
            shutil.rmtree(d, ignore_errors=True)
    print(f"{total - failed} of {total} cases passed")
    return 1 if failed else 0


if __name__ == "__main__":
    sys.exit(main(int(sys.argv[1]) if len(sys.argv) > 1 else 1))
