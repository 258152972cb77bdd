"""The fuzz test's worker: runs ``subdiv`` command lines in-process, one JSON job per stdin line, under
``resource`` limits (address space) and a per-input alarm, and answers one JSON line per job:
exit code, stdout, stderr (the real file descriptors 1 and 2, so C-level messages count too), seconds,
and the process's peak RSS so far.  Run as ``python -m tests.fuzz_driver --memory BYTES``; the test kills
and restarts it when an input hangs past the outer limit or kills it."""

from __future__ import annotations

import argparse
import base64
import json
import os
import resource
import signal
import sys
import tempfile
import time


class InputTimeout(BaseException):
    """Raised by the alarm: an input ran past its time limit (BaseException: nothing may swallow it)."""


def _alarm(signum, frame):
    raise InputTimeout()


def run_job(job: dict, workdir: str) -> dict:
    from subdivstudio.app import cli

    for name, content in job.get("files", {}).items():
        path = os.path.join(workdir, name)
        with open(path, "wb") as f:
            f.write(base64.b64decode(content))
    out_fd, err_fd = tempfile.TemporaryFile(), tempfile.TemporaryFile()
    saved = os.dup(1), os.dup(2)
    sys.stdout.flush()
    sys.stderr.flush()
    os.dup2(out_fd.fileno(), 1)
    os.dup2(err_fd.fileno(), 2)
    t0 = time.monotonic()
    code, crash = None, ""
    cwd = os.getcwd()
    os.chdir(workdir)
    signal.setitimer(signal.ITIMER_REAL, float(job.get("time_limit", 20)))
    try:
        code = cli.main(job["argv"])
    except SystemExit as exc:
        code = exc.code if isinstance(exc.code, int) else 1
    except InputTimeout:
        crash = "timeout"
    except BaseException as exc:  # noqa: BLE001 - any escaping exception is a finding
        import traceback

        crash = "".join(traceback.format_exception(type(exc), exc, exc.__traceback__))[-2000:]
    finally:
        signal.setitimer(signal.ITIMER_REAL, 0)
        os.chdir(cwd)
        sys.stdout.flush()
        sys.stderr.flush()
        os.dup2(saved[0], 1)
        os.dup2(saved[1], 2)
        os.close(saved[0])
        os.close(saved[1])
    seconds = time.monotonic() - t0
    out_fd.seek(0)
    err_fd.seek(0)
    return {
        "code": code,
        "crash": crash,
        "stdout": out_fd.read().decode("utf-8", "replace")[-4000:],
        "stderr": err_fd.read().decode("utf-8", "replace")[-4000:],
        "seconds": seconds,
        "maxrss": resource.getrusage(resource.RUSAGE_SELF).ru_maxrss * 1024,
    }


def _warm_up(render):
    from subdivstudio.app.session_io import DEFAULT_SESSION, read_session

    render.render_session(render.session_from_state(read_session(DEFAULT_SESSION)), None, (16, 12))


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("--address-space", type=int, default=0, help="RLIMIT_AS in bytes (0: none)")
    a = ap.parse_args()
    import numpy  # noqa: F401 - import the heavy modules before the baseline
    from subdivstudio.app import cli  # noqa: F401
    from subdivstudio.app import render  # noqa: F401

    _warm_up(render)  # the offscreen GL context's memory belongs to the baseline
    if a.address_space:
        resource.setrlimit(resource.RLIMIT_AS, (a.address_space, a.address_space))
    signal.signal(signal.SIGALRM, _alarm)
    base = resource.getrusage(resource.RUSAGE_SELF).ru_maxrss * 1024
    out = sys.stdout
    out.write(json.dumps({"ready": True, "baseline": base}) + "\n")
    out.flush()
    for line in sys.stdin:
        job = json.loads(line)
        res = run_job(job, job["workdir"])
        out.write(json.dumps(res) + "\n")
        out.flush()


if __name__ == "__main__":
    main()
