"""Round three's hostile process-level run, with cases not in tests/hostile_process_run.py nor in the
suite (not collected by pytest): ``python -m tests.hostile_round3``.  Streams and devices, signals, the
environment, damaged and oversized files, concurrent writers, big inputs.  Each case is a shell command in
a fresh folder with p.csv and keep.csv, checked by hostile_process_run.base_checks (one line on stderr, no
traceback, no temporary left, keep.csv unchanged) and its own check.  Prints each failure and the tally."""

from __future__ import annotations

import json
import shutil
import subprocess
import sys
import tempfile
from pathlib import Path

from tests.hostile_process_run import POLY, base_checks
from tests.process_helpers import PY, same, shell

REF = "subdiv refine --scheme C --k 1"


def rc(*codes, said=""):
    """A check: the exit code is one of ``codes`` and stderr holds ``said``."""

    def check(r, d):
        ok = r.returncode in codes and said in r.stderr
        return [] if ok else [f"rc {r.returncode} (wanted {codes}), stderr {r.stderr[-200:]!r}"]

    return check


def output_is(levels, name="out.csv", codes=(0,)):
    def check(r, d):
        p = d / name
        ok = r.returncode in codes and p.exists() and same(p.read_text(), levels)
        return [] if ok else [f"rc {r.returncode}, {name} {'present' if p.exists() else 'missing'} {r.stderr[-160:]!r}"]

    return check


def kept(name="keep.csv", codes=(1,)):
    def check(r, d):
        ok = r.returncode in codes and (d / name).read_text() == "0,0\n1,0\n1,1\n"
        return [] if ok else [f"rc {r.returncode}, {name} {(d / name).read_text()[:30]!r}"]

    return check


def big_session(n, path="big.json", truncate=None, tail=""):
    """A python one-liner writing an n-point session (cut to ``truncate`` bytes, or ``tail`` appended)."""
    return (
        f"{PY} -c 'import numpy as np; from subdivstudio.app.model import Session; "
        f"from subdivstudio.app.session_io import session_text; s=Session(); "
        f"t=np.linspace(0,6.28,{n},endpoint=False); s.set_points(np.c_[np.cos(t),np.sin(t)]); s.set_levels(0); "
        f'txt=session_text({{"format": "subdivision-studio-session", "version": 1, **s.to_dict()}}); '
        f"txt=txt[:{truncate}] if {truncate!r} else txt; "
        f'open("{path}","w").write(txt + {json.dumps(tail)})\''
    )


CASES = [
    # streams and devices
    ("stdout-closed-output-dev-stdout", f"{REF} p.csv -o /dev/stdout >&-", rc(1, 120, said="subdiv: error:")),
    ("no-tty-output-dev-tty", f"setsid {REF} p.csv -o /dev/tty < /dev/null", rc(1, said="subdiv: error:")),
    ("analyze-json-to-dev-full", "subdiv analyze mask 1,2,1 --json > /dev/full", rc(1, said="subdiv: error:")),
    ("input-dev-zero", f"timeout 20 {REF} /dev/zero -o out.csv", rc(1, said="subdiv: error:")),
    ("input-a-folder", f"mkdir d.csv; {REF} d.csv -o out.csv", rc(1, said="folder")),
    (
        "render-png-into-head",
        "set -o pipefail; subdiv render big.json -o /dev/stdout 2>err | head -c 100 > /dev/null; cat err >&2",
        None,
    ),
    ("stdin-closed-dash", f"{REF} - -o out.csv <&-", rc(1, said="subdiv: error:")),
    # signals
    (
        "sigstop-sigcont-mid-refine",
        f"({REF} --levels 16 p.csv -o out.csv & p=$!; sleep 1; kill -STOP $p; sleep 1; kill -CONT $p; wait $p)",
        output_is(16),
    ),
    ("sigterm-mid-render-keeps-picture", None, None),
    # the environment
    (
        "memory-budget-1e999",
        f"SUBDIV_MEMORY_BUDGET=1e999 {REF} p.csv -o out.csv",
        rc(1, 2, said="SUBDIV_MEMORY_BUDGET"),
    ),
    ("time-budget-underscores", f"SUBDIV_TIME_BUDGET=1_000 {REF} p.csv -o out.csv", rc(0, 1, 2)),
    ("turkish-locale", f"LC_ALL=tr_TR.UTF-8 LANG=tr_TR.UTF-8 {REF} --levels 3 p.csv -o out.csv", output_is(3)),
    ("tmpdir-missing", f"TMPDIR=/nonexistent/tmp {REF} --levels 3 p.csv -o out.csv", output_is(3)),
    ("columns-zero-help", "COLUMNS=0 subdiv refine --help > /dev/null", rc(0)),
    ("path-empty", f"PATH= {PY} -m subdivstudio refine --scheme C --k 1 --levels 2 p.csv -o out.csv", output_is(2)),
    # damaged and oversized files
    (
        "truncated-big-session-render",
        f"{big_session(200_000, truncate=3_000_000)}; subdiv render big.json -o out.png",
        rc(1, said="not valid JSON"),
    ),
    (
        "session-over-the-point-cap",
        f"{big_session(2**21 + 1)}; subdiv render big.json -o out.png",
        rc(1, said="subdiv: error:"),
    ),
    ("csv-with-a-nul", f"printf 'x,y\\n0,0\\n1,\\0001\\n2,2\\n' > n.csv; {REF} n.csv -o keep.csv", kept()),
    (
        "csv-crlf-and-spaces",
        f"printf 'x,y\\r\\n0 , 0\\r\\n2,0 \\r\\n2,1\\r\\n0.5,1.5\\r\\n' > c.csv; {REF} --levels 2 c.csv -o out.csv",
        output_is(2),
    ),
    (
        "session-child-read-fifo",
        f"mkfifo f.json; timeout 20 {PY} -m subdivstudio.app.session_child read f.json",
        rc(2, said="FIFO"),
    ),
    (
        "session-child-write-readonly",
        f"mkdir ro; chmod 500 ro; {PY} -c 'import sys' ; printf '{{\"points\": [0, 2]}}\\n' | "
        f"{PY} -m subdivstudio.app.session_child write ro/s.json",
        rc(2, 3),
    ),
    # concurrent writers, big inputs
    ("two-big-autosaves-at-once", None, None),
    (
        "refine-levels-21-vtp-small-budget",
        f"SUBDIV_MEMORY_BUDGET=300000000 {REF} --levels 21 p.csv -o out.vtp",
        rc(0, 1, said=""),
    ),
]


def special(name, d: Path):
    if name == "sigterm-mid-render-keeps-picture":
        shell(big_session(400_000), d, timeout=300)
        (d / "out.png").write_bytes(b"\x89PNG old picture")
        r = shell("(subdiv render big.json -o out.png & p=$!; sleep 4; kill -TERM $p; wait $p)", d, timeout=300)
        data = (d / "out.png").read_bytes()
        ok = data == b"\x89PNG old picture" or (r.returncode == 0 and data[:8] == b"\x89PNG\r\n\x1a\n")
        return r, [] if ok else [f"rc {r.returncode}, out.png {data[:16]!r}"]
    if name == "two-big-autosaves-at-once":
        code = (
            "import numpy as np, sys; from subdivstudio.app import autosave; "
            "P=np.random.default_rng(int(sys.argv[1])).random((60000, 2)); "
            "autosave.write({'points': P, 'closed': True, 'scheme': {'name': 'C', 'params': {'k': 1}}, "
            "'levels': 0, 'view': {}}, None); np.save(f'p{sys.argv[1]}.npy', P); print(autosave.path())"
        )
        r = shell(f'{PY} -c "{code}" 1 > a1 & {PY} -c "{code}" 2 > a2; wait', d, timeout=300)
        import numpy as np

        probs = []
        for i in (1, 2):
            p = Path((d / f"a{i}").read_text().strip() or "missing")
            p = p if p.is_absolute() else d / p
            try:
                got = np.array(json.loads(p.read_text())["points"])
                if not np.array_equal(got, np.load(d / f"p{i}.npy")):
                    probs.append(f"autosave {i} holds other points")
            except (OSError, ValueError, KeyError) as exc:
                probs.append(f"autosave {i}: {exc}")
        return r, probs
    raise KeyError(name)


def main(only=()) -> int:
    total = failed = 0
    for name, cmd, check in CASES:
        if only and name not in only:
            continue
        d = Path(tempfile.mkdtemp(prefix="hostile3-"))
        (d / "p.csv").write_text(POLY)
        (d / "keep.csv").write_text("0,0\n1,0\n1,1\n")
        try:
            if cmd is None:
                r, probs = special(name, d)
            else:
                if name == "render-png-into-head":
                    shell(big_session(20_000), d, timeout=300)
                r = shell(cmd, d, timeout=600)
                probs = check(r, d) if check else []
            probs = base_checks(r, d) + probs
        except Exception as exc:  # noqa: BLE001 - a case that broke the harness
            probs = [f"harness: {type(exc).__name__}: {exc}"]
        total += 1
        if probs:
            failed += 1
            print(f"FAIL {name}: {'; '.join(probs)}", flush=True)
        else:
            print(f"ok   {name}", flush=True)
        subprocess.run(["chmod", "-R", "u+rwx", str(d)])
        shutil.rmtree(d, ignore_errors=True)
    print(f"{total - failed} of {total} cases passed")
    return 1 if failed else 0


if __name__ == "__main__":
    sys.exit(main(sys.argv[1:]))
