"""Several studios at once share the autosave folder (issue: one shared autosave.json let a second
studio offer, and on a clean exit delete, the live work of the first).  Each process writes its own
file under a lock it holds while alive; these tests use real processes, one of them killed with -9."""

import json
import os
import signal
import subprocess
import sys
import time
from pathlib import Path

from subdivstudio.app import autosave
from subdivstudio.app.model import Session

ROOT = os.path.dirname(os.path.dirname(os.path.dirname(os.path.abspath(__file__))))

# a studio's autosave side, without the window: autosave the given levels, say so, then wait
WRITER = """
import sys, time
from subdivstudio.app import autosave
from subdivstudio.app.model import Session
autosave.write(Session(points=[[0, 0], [1, 0], [1, 1], [0, 1]], closed=True, levels=int(sys.argv[1])).to_dict(), None)
print(autosave.path(), flush=True)
time.sleep(600)
"""


def _session(levels):
    return Session(points=[[0, 0], [1, 0], [1, 1], [0, 1]], closed=True, levels=levels).to_dict()


def _studio(levels, folder):
    env = {**os.environ, "SUBDIV_AUTOSAVE_DIR": str(folder), "PYTHONPATH": ROOT}
    p = subprocess.Popen([sys.executable, "-c", WRITER, str(levels)], env=env, stdout=subprocess.PIPE, text=True)
    return p, p.stdout.readline().strip()


def test_a_running_studios_work_is_neither_offered_nor_deleted_by_another(tmp_path, monkeypatch):
    monkeypatch.setenv("SUBDIV_AUTOSAVE_DIR", str(tmp_path))
    a, a_file = _studio(7, tmp_path)
    try:
        assert json.loads(open(a_file).read())["levels"] == 7
        assert autosave.read() is None  # A is alive: its work is not a left-over
        autosave.write(_session(8), None)  # this studio's own work
        autosave.clear()  # ... saved: a clean exit removes only ours
        autosave.release()
        assert os.path.exists(a_file) and not autosave.path().exists()
        a.send_signal(signal.SIGKILL)  # A dies without closing
        a.wait()
        state, info = autosave.read()  # now its work is offered
        assert state["levels"] == 7
        autosave.write(_session(7), None)  # restored: autosaved as ours, then resolved
        autosave.resolve()
        assert not os.path.exists(a_file) and autosave.path().exists()
    finally:
        if a.poll() is None:
            a.kill()
            a.wait()
        autosave.clear()


def test_two_studios_starting_after_a_crash_restore_it_once(tmp_path, monkeypatch):
    """The newest left-over is claimed by the first reader; a second one sees the next (or nothing)."""
    monkeypatch.setenv("SUBDIV_AUTOSAVE_DIR", str(tmp_path))
    dead = []
    for levels in (5, 6):
        p, f = _studio(levels, tmp_path)
        p.kill()
        p.wait()
        dead.append(f)
        time.sleep(0.05)  # distinct times: 6 is the newest
    os.utime(dead[0], (time.time() - 60, time.time() - 60))
    reader = """
import json, sys, time
from subdivstudio.app import autosave
found = autosave.read()
print(json.dumps(None if found is None else found[0]["levels"]), flush=True)
time.sleep(600)
"""
    env = {**os.environ, "SUBDIV_AUTOSAVE_DIR": str(tmp_path), "PYTHONPATH": ROOT}
    first = subprocess.Popen([sys.executable, "-c", reader], env=env, stdout=subprocess.PIPE, text=True)
    try:
        assert json.loads(first.stdout.readline()) == 6  # the newest, claimed while first lives
        assert autosave.read()[0]["levels"] == 5  # this one gets the other left-over
        autosave.resolve()
        assert autosave.read() is None  # 6 stays claimed by the first reader
        assert os.path.exists(dead[1]) and not os.path.exists(dead[0])
    finally:
        first.kill()
        first.wait()
    assert autosave.read()[0]["levels"] == 6  # its reader died: offered again, not lost


def test_the_folder_is_the_users_state_directory(tmp_path, monkeypatch):
    import platformdirs

    monkeypatch.delenv("SUBDIV_AUTOSAVE_DIR", raising=False)
    monkeypatch.setenv("XDG_STATE_HOME", str(tmp_path / "state"))
    assert autosave.folder() == Path(platformdirs.user_state_dir("subdivision-studio", appauthor=False))
    if sys.platform.startswith("linux"):
        assert autosave.folder() == tmp_path / "state" / "subdivision-studio"
    monkeypatch.setenv("SUBDIV_AUTOSAVE_DIR", str(tmp_path / "mine"))
    assert autosave.folder() == tmp_path / "mine"


def test_a_claimed_autosave_is_locked_for_other_processes(tmp_path, monkeypatch):
    """The claim is an operating-system lock (filelock): another process cannot take it until it is
    released, and then can."""
    monkeypatch.setenv("SUBDIV_AUTOSAVE_DIR", str(tmp_path))
    left = tmp_path / "autosave-1-dead.json"
    left.write_text(autosave.session_json(_session(5)))
    state, _ = autosave.read()
    assert state["levels"] == 5
    probe = (
        "import filelock, sys\n"
        "try:\n    filelock.FileLock(sys.argv[1], thread_local=False).acquire(timeout=0); print('free')\n"
        "except filelock.Timeout:\n    print('held')\n"
    )
    lock = str(left.with_suffix(".lock"))
    assert subprocess.run([sys.executable, "-c", probe, lock], capture_output=True, text=True).stdout == "held\n"
    autosave.read()  # a second read gives the claim back first, then claims again
    autosave._release_claim()
    assert subprocess.run([sys.executable, "-c", probe, lock], capture_output=True, text=True).stdout == "free\n"
    autosave.clear()
