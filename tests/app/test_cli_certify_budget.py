"""`subdiv analyze certify` keeps SUBDIV_TIME_BUDGET as `analyze holder` does: the certificate has
cancel points, and a request over the budget ends with one line on stderr."""

import os
import subprocess
import sys
import time


def test_certify_keeps_the_time_budget(tmp_path):
    env = dict(os.environ, SUBDIV_TIME_BUDGET="3")
    env.pop("DISPLAY", None)
    t0 = time.monotonic()
    r = subprocess.run(
        # C k = 12 takes about 13 s here with python-flint (k = 8 fits in 3 s on a quiet machine)
        [sys.executable, "-m", "subdivstudio", "analyze", "certify", "--scheme", "C", "--k", "12"],
        capture_output=True,
        text=True,
        timeout=60,
        cwd=tmp_path,
        env=env,
    )
    assert time.monotonic() - t0 < 30
    assert r.returncode == 1 and r.stdout == ""
    assert r.stderr.count("\n") == 1 and r.stderr.startswith("subdiv: error: certify of ")
    assert "time budget of 3 s" in r.stderr


def test_certify_within_the_budget_still_certifies(tmp_path):
    env = dict(os.environ, SUBDIV_TIME_BUDGET="60")
    env.pop("DISPLAY", None)
    r = subprocess.run(
        [sys.executable, "-m", "subdivstudio", "analyze", "certify", "--scheme", "C", "--k", "1"],
        capture_output=True,
        text=True,
        timeout=120,
        cwd=tmp_path,
        env=env,
    )
    assert r.returncode == 0 and "verified in exact arithmetic" in r.stdout, r.stderr
