"""fileio.remove_stale_temps tells a running writer from a gone one with psutil (no signal 0, which on
Windows is CTRL_C_EVENT): a running writer's temporary stays, a gone one's goes."""
import subprocess
import sys

from subdivstudio.app import fileio


def test_a_running_writers_temporary_stays_and_a_gone_ones_goes(tmp_path):
    running = subprocess.Popen([sys.executable, "-c", "import time; time.sleep(60)"])
    gone = subprocess.Popen([sys.executable, "-c", "pass"])
    gone.wait()
    try:
        live = tmp_path / f".s.json.{running.pid}.abc.tmp"
        dead = tmp_path / f".s.json.{gone.pid}.abc.tmp"
        other = tmp_path / f".t.json.{gone.pid}.abc.tmp"           # another target's: not ours to remove
        for p in (live, dead, other):
            p.write_bytes(b"x")
        assert fileio.remove_stale_temps(tmp_path, "s.json") == 1
        assert live.exists() and not dead.exists() and other.exists()
        assert running.poll() is None                              # and the running one was not signalled
    finally:
        running.kill()
        running.wait()
