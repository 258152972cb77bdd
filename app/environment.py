"""Every environment variable that ``subdiv`` or numba reads, checked once at the start into one line
(docs/limits.md): a value that cannot be used is refused before any work, never ignored, never a
warning with a traceback.

- ``SUBDIV_TIME_BUDGET``: seconds, a finite positive number (``nan``, ``inf``, ``-1``, ``0`` are refused:
  each would remove the time cap or make it meaningless).
- ``SUBDIV_MEMORY_BUDGET``: bytes, a finite positive number.
- ``NUMBA_*``: parsed by numba's own configuration reader; a value it cannot parse (numba would warn
  with a traceback and use its default) is refused.  ``NUMBA_CPU_NAME`` (and ``NUMBA_CPU_FEATURES``) are
  tried on LLVM's target machine; a processor LLVM does not know is refused (LLVM would print a line at
  every compile and use a generic processor).
"""

from __future__ import annotations

import math
import os
import re
import warnings


def positive_seconds(name: str, default: float) -> float:
    """The environment variable ``name`` as a finite positive number of seconds (``default`` when
    unset or empty); ValueError with one line otherwise."""
    raw = os.environ.get(name)
    if raw is None or not raw.strip():
        return default
    try:
        value = float(raw)
    except ValueError:
        raise ValueError(f"{name} must be a number of seconds, got {raw!r}") from None
    if not math.isfinite(value) or value <= 0:
        raise ValueError(f"{name} must be a finite positive number of seconds, got {raw!r}")
    return value


def _memory_budget() -> str | None:
    raw = os.environ.get("SUBDIV_MEMORY_BUDGET")
    if raw is None or not raw.strip():
        return None
    try:
        value = float(raw)
    except ValueError:
        return f"SUBDIV_MEMORY_BUDGET must be a number of bytes, got {raw!r}"
    if not math.isfinite(value) or value < 1:
        return f"SUBDIV_MEMORY_BUDGET must be a finite positive number of bytes, got {raw!r}"
    return None


def _numba_disabled() -> bool:
    return bool(os.environ.get("SUBDIV_NO_NUMBA")) or os.environ.get("NUMBA_DISABLE_JIT", "0") not in ("", "0")


def _numba_config() -> str | None:
    """The first NUMBA_* value numba's configuration reader cannot parse, as one line."""
    if not any(k.startswith("NUMBA_") for k in os.environ) or os.environ.get("SUBDIV_NO_NUMBA"):
        return None
    with warnings.catch_warnings(record=True) as seen:
        warnings.simplefilter("always")
        try:
            import numba.core.config  # noqa: F401 - parses the NUMBA_* variables, warning on each
        except ImportError:
            return None
        except Exception as exc:  # noqa: BLE001 - a value numba raises on
            return f"numba refuses its environment: {type(exc).__name__}: {exc}"
    for w in seen:
        m = re.search(
            r"Environment variable '([A-Z0-9_]+)' is defined but its associated value '(.*?)' "
            r"could not be parsed",
            str(w.message),
        )
        if m:
            last = [ln for ln in str(w.message).strip().splitlines() if ln.strip()][-1].strip()
            return f"{m.group(1)}={m.group(2)!r} is not a value numba accepts ({last})"
    return None


def _cpu_name() -> str | None:
    """A NUMBA_CPU_NAME that LLVM does not know (LLVM's complaint is caught from stderr)."""
    name = os.environ.get("NUMBA_CPU_NAME")
    if not name or name in ("host", "generic") or _numba_disabled():
        return None
    try:
        import llvmlite.binding as llvm
    except ImportError:
        return None
    import tempfile

    with tempfile.TemporaryFile() as err:
        saved = os.dup(2)
        try:
            os.dup2(err.fileno(), 2)
            try:
                llvm.initialize_native_target()
                target = llvm.Target.from_default_triple()
                target.create_target_machine(cpu=name, features=os.environ.get("NUMBA_CPU_FEATURES", ""))
            except Exception as exc:  # noqa: BLE001 - whatever LLVM raises: not usable
                return f"NUMBA_CPU_NAME={name!r} is not a processor LLVM knows ({exc})"
        finally:
            os.dup2(saved, 2)
            os.close(saved)
        err.seek(0)
        said = err.read().decode("utf-8", "replace").strip()
    if said:
        return f"NUMBA_CPU_NAME={name!r} is not usable: {said.splitlines()[0]}"
    return None


def check_environment() -> str | None:
    """The one-line reason the environment cannot be used, or None."""
    try:
        positive_seconds("SUBDIV_TIME_BUDGET", 1.0)
    except ValueError as exc:
        return str(exc)
    return _memory_budget() or _numba_config() or _cpu_name()


def matplotlib_folder() -> None:
    """Give matplotlib a writable configuration folder (MPLCONFIGDIR) where its own default is not
    writable (an unwritable or missing home): it would otherwise warn in two lines at every command.
    Only the command line calls this, before matplotlib is imported; a set MPLCONFIGDIR is kept."""
    if os.environ.get("MPLCONFIGDIR"):
        return
    from subdivstudio.schemes import userdirs

    def usable(d) -> bool:
        try:
            d.mkdir(parents=True, exist_ok=True)
            return os.access(d, os.W_OK | os.X_OK)
        except OSError:
            return False

    try:
        default = userdirs.base("config") / "matplotlib"
    except OSError:
        default = None
    if default is not None and userdirs.home() is not None and usable(default):
        return
    for make in (
        lambda: userdirs.base("cache") / "subdivstudio" / "matplotlib",
        lambda: userdirs.private_temp() / "matplotlib",
    ):
        try:
            d = make()
        except OSError:
            continue
        if usable(d):
            os.environ["MPLCONFIGDIR"] = str(d)
            return


def text_streams() -> None:
    """Standard output and error that cannot encode a character (``PYTHONIOENCODING=ascii``, a C
    locale) show it as an escape instead of failing the command (``±`` in a result)."""
    import sys

    for stream in (sys.stdout, sys.stderr):
        try:
            "±κ".encode(stream.encoding or "ascii")
        except (UnicodeEncodeError, LookupError):
            try:
                stream.reconfigure(errors="backslashreplace")
            except (AttributeError, ValueError):
                pass
        except AttributeError:
            pass
