import os
import tempfile

import numpy as np
import pytest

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


@pytest.fixture(autouse=True)
def _private_autosave(tmp_path_factory, monkeypatch):
    """Tests never touch the user's autosave file."""
    monkeypatch.setenv("SUBDIV_AUTOSAVE_DIR", str(tmp_path_factory.mktemp("autosave")))
