"""How a ``subdiv`` command ends (docs/limits.md): signals, closed and broken streams, exit codes.

- Ctrl-C (SIGINT), SIGTERM and SIGHUP raise :class:`Interrupted` in the main thread, so that every ``finally``
  and the atomic writer's clean-up run (no hidden temporary is left behind), and they are *recorded*:
  where the exception lands in a place that swallows it (a weakref callback, a ``__del__``), the next
  :func:`checkpoint` raises it again and the command still ends with 130 (SIGINT) or 143 (SIGTERM).
- A reader that goes away (``subdiv analyze ... | head``) ends the command quietly with exit 0, as
  ``head`` users expect; standard output is then pointed at ``/dev/null`` so that Python's shutdown
  flush says nothing.
- Standard output that cannot take the output (a full disk, ``>&-`` for a command whose result is its
  output) is one line on stderr and exit 1, never Python's "Exception ignored" at shutdown.
"""

from __future__ import annotations

import contextlib
import io
import os
import signal
import sys
import threading

#: exit codes by signal: the shell's 128 + signal number
EXIT_CODES = {signal.SIGINT: 130, signal.SIGTERM: 143}
#: the signals that end a command through an exception (so its clean-up runs): Ctrl-C, kill, and the
#: terminal hanging up where the platform has it
HANDLED = tuple(s for s in (signal.SIGINT, signal.SIGTERM, getattr(signal, "SIGHUP", None)) if s is not None)


class Interrupted(KeyboardInterrupt):
    """Raised in the main thread by SIGINT or SIGTERM; ``code`` is the exit code to end with."""

    def __init__(self, signum: int):
        super().__init__(signal.Signals(signum).name)
        self.signum = signum
        self.code = EXIT_CODES.get(signum, 128 + signum)


_received: int | None = None


def _handler(signum, frame):
    global _received
    _received = signum
    raise Interrupted(signum)


@contextlib.contextmanager
def signals_raised():
    """Within: SIGINT and SIGTERM raise :class:`Interrupted` (main thread only), and an
    :class:`Interrupted` that lands where Python cannot raise it (a weakref callback, ``__del__``) is
    recorded without a traceback instead of printed; the previous handlers are restored after."""
    global _received
    _received = None
    if threading.current_thread() is not threading.main_thread():
        yield
        return
    saved = {}
    for sig in HANDLED:
        try:
            old = signal.getsignal(sig)
            if old is signal.SIG_IGN:
                continue  # started ignoring it (nohup, a background job): kept
            saved[sig] = old
            signal.signal(sig, _handler)
        except (ValueError, OSError):  # pragma: no cover
            pass
    old_hook = sys.unraisablehook

    def hook(unraisable):
        if isinstance(unraisable.exc_value, KeyboardInterrupt):
            return  # recorded by the handler; checkpoint() raises it again
        old_hook(unraisable)

    sys.unraisablehook = hook
    try:
        yield
    finally:
        sys.unraisablehook = old_hook
        for sig, old in saved.items():
            with contextlib.suppress(ValueError, OSError, TypeError):
                signal.signal(sig, old)


def received() -> int | None:
    """The signal received since :func:`install` (None if none)."""
    return _received


def checkpoint() -> None:
    """Raise :class:`Interrupted` again if a signal was received (its first raise may have been lost)."""
    if _received is not None:
        raise Interrupted(_received)


def silence_stdout() -> None:
    """Point standard output at /dev/null (after a broken pipe), so that the shutdown flush is quiet."""
    try:
        devnull = os.open(os.devnull, os.O_WRONLY)
        os.dup2(devnull, 1)
        os.close(devnull)
    except OSError:
        pass


def stdout_closed() -> bool:
    """Whether the process was started with standard output closed (``>&-``)."""
    if sys.stdout is None:
        return True
    try:
        os.fstat(1)
        return False
    except OSError:
        return True


def flush_stdout() -> str | None:
    """Flush standard output; the one-line reason if it cannot take the output (None if all went)."""
    out = sys.stdout
    if out is None:
        return None
    try:
        out.flush()
        return None
    except BrokenPipeError:
        raise
    except OSError as exc:
        silence_stdout()  # what is left in the buffer goes to /dev/null at exit
        return f"cannot write standard output: {exc.strerror or exc}"
    except ValueError:  # closed by the command itself
        return None


class _WaitingRaw(io.RawIOBase):
    """Descriptor 1 as a raw stream whose writes wait on a full non-blocking pipe instead of failing."""

    def __init__(self, fd: int):
        super().__init__()
        self._fd = fd

    def writable(self) -> bool:
        return True

    def fileno(self) -> int:
        return self._fd

    def write(self, b) -> int:
        from .streams import write_all

        return write_all(self._fd, b, "standard output")


def wait_on_nonblocking_stdout() -> None:
    """Where standard output is a non-blocking descriptor (a pipe its reader made non-blocking),
    write it through a stream that waits for the reader, so that every byte arrives (the descriptor's
    flags are shared with other processes and left as they are)."""
    try:
        import fcntl

        nonblocking = (
            sys.stdout is sys.__stdout__ and sys.stdout is not None and fcntl.fcntl(1, fcntl.F_GETFL) & os.O_NONBLOCK
        )
    except (ImportError, OSError, ValueError):
        return
    if not nonblocking:
        return
    old = sys.stdout
    old.flush()
    sys.stdout = io.TextIOWrapper(
        io.BufferedWriter(_WaitingRaw(1)), encoding=old.encoding, errors=old.errors, line_buffering=old.line_buffering
    )
