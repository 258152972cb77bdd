"""The kernel cache's folder is the user's cache directory as platformdirs gives it for the OS."""

import sys
from pathlib import Path

import platformdirs

from subdivstudio.schemes import jit


def test_the_kernel_cache_is_in_the_users_cache_directory(tmp_path, monkeypatch):
    monkeypatch.delenv("SUBDIV_KERNEL_CACHE", raising=False)
    monkeypatch.setenv("XDG_CACHE_HOME", str(tmp_path / "cache"))
    d = jit.cache_dir()
    if not jit.AVAILABLE:  # without numba there is nothing to cache
        assert d is None
        return
    assert d.parent == Path(platformdirs.user_cache_dir("subdivstudio", appauthor=False))
    if sys.platform.startswith("linux"):
        assert d.parent == tmp_path / "cache" / "subdivstudio"
    monkeypatch.setenv("SUBDIV_KERNEL_CACHE", str(tmp_path / "mine"))
    assert jit.cache_dir().parent == tmp_path / "mine"
    monkeypatch.setenv("SUBDIV_KERNEL_CACHE", "off")
    assert jit.cache_dir() is None
