"""Studio starts on a busy machine: ``python -m bench.starts [N] [HOGS]`` (default 20 starts, 2
CPU-bound processes beside them), under a display (xvfb-run).  The first start runs on an empty kernel
cache (the cold first start after installing), the others on the cache it filled.  Each start opens the
default session and saves a screenshot (``subdiv studio --screenshot``); a start succeeds when it exits 0
and the screenshot is written.  Prints each start's exit status and wall time, and the tally."""
from __future__ import annotations

import os
import signal
import subprocess
import sys
import tempfile
import time
from pathlib import Path


def one(i: int, cache: Path, out: Path) -> tuple:
    shot = out / f"start-{i}.png"
    env = {k: v for k, v in os.environ.items() if not k.startswith(("NUMBA_", "SUBDIV_NO_NUMBA"))}
    env.update(SUBDIV_KERNEL_CACHE=str(cache), PYTHONFAULTHANDLER="1")
    t = time.perf_counter()
    p = subprocess.run([sys.executable, "-m", "subdivstudio", "studio", "--screenshot", str(shot)], env=env,
                       cwd=out, capture_output=True, text=True, timeout=300)
    dt = time.perf_counter() - t
    ok = p.returncode == 0 and shot.exists() and shot.stat().st_size > 10000
    what = "ok" if ok else (f"signal {signal.Signals(-p.returncode).name}" if p.returncode < 0
                            else f"exit {p.returncode}")
    return ok, what, dt, p.stderr.strip().splitlines()[-1:] if not ok else []


def main(n: int = 20, hogs: int = 2) -> int:
    procs = [subprocess.Popen([sys.executable, "-c", "while True: pass"]) for _ in range(hogs)]
    good = 0
    try:
        time.sleep(1.0)
        with tempfile.TemporaryDirectory() as tmp:
            cache, out = Path(tmp) / "cache", Path(tmp)
            print(f"{n} studio starts beside {hogs} CPU-bound processes on {os.cpu_count()} cores "
                  f"(load {os.getloadavg()[0]:.2f}); start 1 on an empty kernel cache")
            for i in range(1, n + 1):
                ok, what, dt, tail = one(i, cache, out)
                good += ok
                print(f"  start {i:2d} ({'cold' if i == 1 else 'warm'}): {what:<10} {dt:6.1f} s"
                      + (f"  {tail[0]}" if tail else ""), flush=True)
    finally:
        for p in procs:
            p.kill()
            p.wait()
    print(f"{good}/{n} starts succeeded")
    return 0 if good == n else 1


if __name__ == "__main__":
    args = [int(a) for a in sys.argv[1:3]]
    sys.exit(main(*args))
