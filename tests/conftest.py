import os
import tempfile
from pathlib import Path

import numpy as np
import pytest


def _this_checkout_is_installed():
    """The tests import ``subdivstudio.*``: setup.cfg's package_dir maps it onto this checkout's folders
    through the editable install (``make venv``); another checkout's install would mix two copies."""
    root = Path(__file__).resolve().parents[1]
    try:
        from subdivstudio import schemes
    except ImportError as e:
        raise pytest.UsageError(
            f"subdivstudio is not installed in this Python ({e}): run `make venv` "
            "(or `pip install -e .`) in the repository and use .venv/bin/python"
        ) from None
    if Path(schemes.__file__).resolve().parents[1] != root:
        raise pytest.UsageError(
            f"this Python's subdivstudio.schemes is {schemes.__file__}, not this checkout's "
            f"({root}): run `pip install -e .` here"
        )


_this_checkout_is_installed()

# the studio's QSettings (recent files) go to a private folder during the tests
os.environ["XDG_CONFIG_HOME"] = tempfile.mkdtemp(prefix="subdiv-test-config-")


@pytest.fixture
def rng():
    return np.random.default_rng(20261212)


def circle_points(n, radius=2.0, center=(1.0, -0.5), uneven=True, seed=3, arc=2 * np.pi):
    r = np.random.default_rng(seed)
    if uneven:
        t = np.sort(r.random(n)) * arc
    else:
        t = np.arange(n) * arc / n
    return np.c_[center[0] + radius * np.cos(t), center[1] + radius * np.sin(t)]


# The longest test files (serial seconds on the 2-core machine: the kernel-safety subprocesses ~150, the
# installed wheel ~100 plus ~90 to make its environments on a fresh clone, all figures ~30) go first, so
# that `pytest -n` (one file per worker, make test) does not end waiting for one of them.
SLOW_FIRST = (
    "tests/app/test_install.py",
    "tests/schemes/test_kernel_safety.py",
    "tests/app/test_figures.py",
    "tests/app/test_window_messages.py",
    "tests/app/test_cli_conventions.py",
    "tests/test_notebooks.py",
)


def pytest_collection_modifyitems(config, items):
    rank = {name: i for i, name in enumerate(SLOW_FIRST)}
    items.sort(key=lambda item: rank.get(item.nodeid.split("::")[0], len(rank)))  # stable: else as found


@pytest.fixture
def qtbot(qtbot):
    """pytest-qt's qtbot, whose ``waitUntil`` fails after 30 s instead of 5 s unless told otherwise.  The
    window tests wait for off-thread jobs and panel redraws; on a loaded 2-core machine running two test
    workers (``make test`` runs ``pytest -n``) these can take longer than 5 s.  A wait returns as soon as
    its condition holds, so the limit changes no result, only how long a hung condition takes to fail."""
    wait_until = qtbot.waitUntil

    def patient(callback, *, timeout=30000):
        return wait_until(callback, timeout=timeout)

    qtbot.waitUntil = patient
    return qtbot


@pytest.fixture(autouse=True)
def _private_autosave(tmp_path_factory, monkeypatch):
    """Tests never touch the user's autosave file."""
    monkeypatch.setenv("SUBDIV_AUTOSAVE_DIR", str(tmp_path_factory.mktemp("autosave")))
