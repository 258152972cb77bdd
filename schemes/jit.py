"""How the compiled kernels are built, safely (the reasons are in ``docs/kernels.md``).

- numba is optional: without it, with ``SUBDIV_NO_NUMBA=1`` or ``NUMBA_DISABLE_JIT=1``, :data:`AVAILABLE`
  is False and the engine uses its numpy forms.
- Nothing is parallel: no ``parallel=True``, no ``prange``, no threading layer.  The thread count
  (``NUMBA_NUM_THREADS``) and layer (``NUMBA_THREADING_LAYER``) play no part, and the kernels are ``nogil``
  so that two threads can run them at once.
- Each hot path is one :class:`Kernel` with one explicit signature, compiled on first use under a lock
  (one thread compiles, the others wait), or all at once by ``kernels.warm_up``; after :func:`freeze`
  nothing is compiled any more (the studio freezes, then only loads: :func:`load`).  A
  thread other than the main thread does not compile once a GUI/OpenGL toolkit is loaded: it uses the numpy
  form until the kernel exists.
- The disk cache, if any, is a per-user directory (``platformdirs.user_cache_dir``: on Linux
  ``$XDG_CACHE_HOME/subdivstudio/<tag>/``, else the OS's cache folder; or ``SUBDIV_KERNEL_CACHE``;
  ``SUBDIV_KERNEL_CACHE=off`` disables it), never the package.  ``<tag>`` names the
  package version, a hash of the kernels' sources, numba, Python and the CPU (name and features), so that a
  directory only ever holds one entry per kernel: whatever concurrent writers race to write is the same.
  numba writes each file to a temporary name and renames it; compiling and writing hold an advisory file
  lock (``flock``), so processes starting together compile once and the others load the result.  A
  directory that cannot be written, a lock that cannot be had in time or a cache that fails to load means
  compiling without the cache; a kernel that cannot be compiled means the numpy form.
"""

from __future__ import annotations

import contextlib
import hashlib
import logging
import os
import sys
import threading
import time
from pathlib import Path

from .jit_cache import LOCK_TIMEOUT, checked_file_class  # noqa: F401
from .jit_cache import file_lock as _file_lock

try:
    if os.environ.get("SUBDIV_NO_NUMBA") or os.environ.get("NUMBA_DISABLE_JIT", "0") not in ("", "0"):
        raise ImportError("disabled by SUBDIV_NO_NUMBA / NUMBA_DISABLE_JIT")
    import numba
    from numba.core import caching

    AVAILABLE = True
except Exception:  # noqa: BLE001 - any failure to import means: numpy forms
    numba = caching = None  # type: ignore[assignment]
    AVAILABLE = False

_HERE = Path(__file__).resolve().parent
_SOURCES = ("jit.py", "fused.py", "kernels.py")  # the files whose contents name the cache directory
_lock = threading.RLock()
_frozen = False


def helper(**flags):
    """Decorator for a function a kernel calls: numba-compiled with the kernel (never parallel, never
    cached on its own); the plain function without numba."""

    def wrap(f):
        return numba.njit(nogil=True, **flags)(f) if AVAILABLE else f

    return wrap


# the cache directory ----------------------------------------------------------------------------------


def _tag() -> str:
    import platform

    try:
        from numba.core.registry import cpu_target

        cpu = repr(cpu_target.target_context.codegen().magic_tuple())
    except Exception:  # noqa: BLE001
        cpu = platform.machine() + platform.processor()
    try:
        version = sys.modules["subdivstudio"].__version__
    except (KeyError, AttributeError):
        version = "0"
    h = hashlib.sha256()
    for name in _SOURCES:
        h.update((_HERE / name).read_bytes())
    flags = [
        os.environ.get(v, "")
        for v in (
            "NUMBA_OPT",
            "NUMBA_BOUNDSCHECK",
            "NUMBA_DEBUGINFO",
            "NUMBA_CPU_NAME",
            "NUMBA_CPU_FEATURES",
            "NUMBA_FASTMATH",
        )
    ]
    h.update(repr((cpu, flags)).encode())
    py = f"py{sys.version_info[0]}{sys.version_info[1]}"
    return f"{version}-numba{numba.__version__}-{py}-{h.hexdigest()[:16]}"


def cache_dir() -> Path | None:
    """The directory the kernels are cached in, or None (no numba, or ``SUBDIV_KERNEL_CACHE=off``)."""
    if not AVAILABLE:
        return None
    env = os.environ.get("SUBDIV_KERNEL_CACHE")
    if env is not None and env.strip().lower() in ("", "0", "off", "no", "none"):
        return None
    if env:
        try:
            base = Path(env).expanduser()
        except RuntimeError:  # "~" with no home folder: taken as written
            base = Path(env)
    else:
        from .userdirs import base as user_base

        base = user_base("cache") / "subdivstudio"
    return base / _tag()


_TAG_RE = r"^[0-9][^/]*-numba[0-9][^/]*-py[0-9]+-[0-9a-f]{16}$"
PRUNE_AFTER_DAYS = 30


def prune(max_age_days: float = PRUNE_AFTER_DAYS) -> list:
    """Remove the cache directories of other kernel versions not used for ``max_age_days`` (a directory's
    time is touched each time a process uses it); returns the removed paths.  Only directories named like
    a tag are touched, so a shared ``SUBDIV_KERNEL_CACHE`` folder keeps everything else.  A directory
    another process holds the lock of is left alone."""
    import re
    import shutil

    current = cache_dir()
    if current is None:
        return []
    removed = []
    with contextlib.suppress(OSError):
        os.utime(current)
    cutoff = time.time() - max_age_days * 86400
    try:
        siblings = list(current.parent.iterdir())
    except OSError:
        return []
    for d in siblings:
        try:
            if (
                d == current
                or not re.match(_TAG_RE, d.name)
                or not d.is_dir()
                or d.is_symlink()
                or d.stat().st_mtime > cutoff
            ):
                continue
            with _file_lock(d, timeout=0.0) as locked:
                if locked:
                    shutil.rmtree(d)
                    removed.append(d)
        except OSError:
            continue
    return removed


def cached(name: str) -> bool:
    """Whether the cache directory holds an entry (index file) for the kernel function ``name``."""
    path = cache_dir()
    if path is None:
        return False
    try:
        return any(path.glob(f"fused.{name}-*.nbi"))
    except OSError:
        return False


def _writable(path: Path) -> bool:
    try:
        path.mkdir(parents=True, exist_ok=True)
        probe = path / f".probe-{os.getpid()}-{threading.get_ident()}"
        probe.write_bytes(b"")
        probe.unlink()
        return True
    except OSError:
        return False


_Cache: type | None = None
if AVAILABLE:
    try:  # numba internals: without them, the kernels compile uncached
        _CheckedFile = checked_file_class(caching)

        class _Locator(caching._CacheLocator):
            """Everything in one versioned directory; the source stamp is the sources' content hash."""

            def __init__(self, py_func, path: Path):
                self._py_file = str(_HERE / "fused.py")
                self._lineno = py_func.__code__.co_firstlineno
                self._path = str(path)

            def get_cache_path(self):
                return self._path

            def get_source_stamp(self):
                return self._path

            def get_disambiguator(self):
                return str(self._lineno)

        class _Impl(caching.CompileResultCacheImpl):
            def __init__(self, py_func, path):  # noqa: D401 - numba's locator search bypassed
                self._lineno = py_func.__code__.co_firstlineno
                self._locator = _Locator(py_func, path)
                abiflags = getattr(sys, "abiflags", "")
                self._filename_base = self.get_filename_base(f"fused.{py_func.__qualname__}", abiflags)

        class _Cache(caching.FunctionCache):  # type: ignore[no-redef]
            def __init__(self, py_func, path):  # as numba's Cache.__init__, with our locator
                self._name = repr(py_func)
                self._py_func = py_func
                self._impl = _Impl(py_func, path)
                self._cache_path = str(path)
                self._cache_file = _CheckedFile(
                    cache_path=self._cache_path,
                    filename_base=self._impl.filename_base,
                    source_stamp=self._impl.locator.get_source_stamp(),
                )
                self.enable()
    except Exception:  # noqa: BLE001
        _Cache = None


class Kernel:
    """One compiled kernel: a plain Python function, its numba flags and its one signature."""

    def __init__(self, py_func, signature: str, **flags):
        self.py_func, self.signature, self.flags = py_func, signature, flags
        self.state = "cold" if AVAILABLE else "off"  # cold -> ready | off
        self.source = None  # "cache" or "compiled" once ready
        self._dispatcher = None

    def get(self):
        """The compiled kernel, compiling it now if allowed; None means: use the numpy form."""
        if self.state == "cold" and not _frozen and may_compile_here():
            with _lock:
                if self.state == "cold" and not _frozen:
                    self._build()
        return self._dispatcher if self.state == "ready" else None

    def _build(self):
        path = _usable_cache_dir()
        try:
            with _file_lock(path) as locked:
                d = None
                if locked and _Cache is not None:
                    d = self._compile_cached(path)
                if d is None:
                    d = self._compile(None)  # in memory: no cache, or it failed
                hits = sum(getattr(d, "_cache_hits", {}).values())
            d.disable_compile()  # a call with other types raises, never compiles
            self._dispatcher, self.state = d, "ready"
            self.source = "cache" if hits else "compiled"
        except Exception as exc:  # noqa: BLE001 - numpy form instead
            self.state = "off"
            _LOG.warning("kernel %s unavailable (%s); using the numpy form", self.py_func.__name__, _one_line(exc))

    def _compile(self, cache):
        d = numba.njit(nogil=True, **self.flags)(self.py_func)
        if cache is not None:
            d._cache = cache
        d.compile(self.signature)
        return d

    def _compile_cached(self, path):
        """The kernel through the disk cache (loaded, or compiled and saved); an entry that does not
        load is replaced once; None if the cache cannot be used (a full disk: then in memory)."""
        for fresh in (False, True):
            try:
                cache = _Cache(self.py_func, path)
                if fresh:
                    cache.flush()  # an empty index: the entry is written afresh
                return self._compile(cache)
            except OSError as exc:
                _warn_once(f"the kernel cache {path} cannot be written ({exc.strerror or exc}); compiling in memory")
                return None
            except Exception as exc:  # noqa: BLE001 - an entry numba cannot use
                _LOG.info("kernel cache entry of %s unusable (%s)", self.py_func.__name__, _one_line(exc))
        return None


_LOG = logging.getLogger("subdivstudio.kernels")
_warned: set = set()


def _warn_once(message: str) -> None:
    if message not in _warned:
        _warned.add(message)
        _LOG.warning("%s", message)


def _one_line(exc) -> str:
    return " ".join(str(exc).split()) or type(exc).__name__


def _usable_cache_dir():
    try:
        path = cache_dir()
    except Exception:  # noqa: BLE001 - no home directory, ...: no cache
        return None
    return path if path is not None and _writable(path) else None


class _LoadOnly:
    """Stands in for a dispatcher's compiler while it loads from the cache: a cache miss raises instead of
    compiling (:meth:`Kernel.load`)."""

    def __init__(self, compiler):
        self.compiler = compiler

    def compile(self, args, return_type):
        raise LookupError("not in the kernel cache")

    def __getattr__(self, name):
        return getattr(self.compiler, name)


def load(kernel) -> bool:
    """Make ``kernel`` ready from the disk cache alone, never compiling (also after :func:`freeze`): True
    when it is ready.  False, the kernel unchanged (its numpy form), when there is no cache entry, another
    process holds the cache's lock (it is writing; try again later, this never waits) or the entry does not
    load.  The studio's switch to the kernels, on its GUI thread while nothing renders (docs/kernels.md)."""
    if kernel.state == "ready":
        return True
    if kernel.state != "cold" or _Cache is None or not cached(kernel.py_func.__name__):
        return False
    path = cache_dir()
    with _lock, _file_lock(path, timeout=0.0) as locked:
        if not locked or kernel.state != "cold":
            return kernel.state == "ready"
        try:
            d = numba.njit(nogil=True, **kernel.flags)(kernel.py_func)
            d._cache = _Cache(kernel.py_func, path)
            compiler, d._compiler = d._compiler, _LoadOnly(d._compiler)
            try:
                d.compile(kernel.signature)
            finally:
                d._compiler = compiler
            d.disable_compile()
        except Exception:  # noqa: BLE001 - a miss or an unreadable entry
            return False
        kernel._dispatcher, kernel.state, kernel.source = d, "ready", "cache"
        return True


_GUI_MODULES = ("vtkmodules", "vtk", "PyQt5", "PyQt6", "PySide2", "PySide6", "matplotlib.backends")


def may_compile_here() -> bool:
    """Compiling is allowed in the main thread, and in other threads of a process that has loaded no
    OpenGL / GUI toolkit: never beside a render running in another thread (docs/kernels.md)."""
    if threading.current_thread() is threading.main_thread():
        return True
    return not any(name in sys.modules for name in _GUI_MODULES)


def freeze() -> None:
    """No compiling from now on: kernels not compiled yet stay on their numpy forms in this process."""
    global _frozen
    _frozen = True


def frozen() -> bool:
    return _frozen
