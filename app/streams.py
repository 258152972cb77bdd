"""Outputs that are streams, not files (docs/limits.md): standard output, a descriptor the shell opened
(``-o /dev/stdout >> log``, ``/dev/fd/3``), a pipe, a terminal, ``/dev/null``.

Such an output is written in place, as ``cat`` would write it: to the descriptor itself (so that the
shell's ``>>`` appends and its ``>`` offset is kept) or to the device opened without truncation.  It is
never replaced by a renamed temporary file (which would replace the file behind ``/dev/stdout``), and a
non-blocking descriptor is written fully (each ``EAGAIN`` waits until the reader drains the pipe).
Block devices are refused: an output never overwrites a disk.
"""

from __future__ import annotations

import errno
import os
import re
import select
import stat

_FD_PATH = re.compile(r"^/proc/(?P<pid>self|thread-self|\d+)/fd/(?P<fd>\d+)$")


class OutputError(OSError):
    """An output that could not be written, said in one line (its ``strerror``); ``errno`` kept."""

    def __init__(self, message: str, errno_: int | None = None):
        super().__init__(message)
        self.errno = errno_
        self.strerror = message

    def __str__(self) -> str:
        return self.strerror


class StreamError(OutputError):
    """A stream that cannot be written (closed, full, no reader); the message is one line."""


def mode_kind(mode: int) -> str | None:
    """What a file of ``st_mode`` ``mode`` is: "folder", "device" (character), "FIFO", "socket", "block
    device", or None for a regular file (the one test of a file's kind, for streams and for fileio)."""
    for test, kind in (
        (stat.S_ISDIR, "folder"),
        (stat.S_ISCHR, "device"),
        (stat.S_ISFIFO, "FIFO"),
        (stat.S_ISSOCK, "socket"),
        (stat.S_ISBLK, "block device"),
    ):
        if test(mode):
            return kind
    return None


def _own_fd(path: str) -> int | None:
    """The descriptor number of this process that ``path`` names (``/dev/stdout``, ``/dev/fd/N``,
    ``/proc/self/fd/N``), following symbolic links one at a time; None if it names none."""
    p = os.path.abspath(path)
    for _ in range(40):
        head, tail = os.path.split(p)
        try:
            head = os.path.realpath(head)
        except OSError:
            return None
        full = os.path.join(head, tail)
        m = _FD_PATH.match(full)
        if m:
            pid = m.group("pid")
            if pid in ("self", "thread-self") or int(pid) == os.getpid():
                return int(m.group("fd"))
            return None
        if not os.path.islink(full):
            return None
        try:
            p = os.path.join(head, os.readlink(full))
        except OSError:
            return None
    return None


def stream_kind(path) -> str | None:
    """What kind of stream ``path`` is (``"descriptor"``, ``"device"``, ``"FIFO"``), or None for a
    regular file or a name not yet taken (those are written atomically, see :mod:`fileio`)."""
    raw = os.fspath(path)
    if raw in ("", "-"):
        return "descriptor" if raw == "-" else None
    if _own_fd(raw) is not None:
        return "descriptor"
    try:
        st = os.stat(raw)
    except OSError:
        return None
    kind = mode_kind(st.st_mode)
    return None if kind == "folder" else kind


def open_stream(path) -> int:
    """A new descriptor to write the stream ``path`` to (close it after); :class:`StreamError` if it
    cannot be had (a closed descriptor, a FIFO nobody reads, a block device, a socket)."""
    raw = os.fspath(path)
    fd = 1 if raw == "-" else _own_fd(raw)
    if fd is not None:
        try:
            return os.dup(fd)
        except OSError:
            name = "standard output" if fd == 1 else f"descriptor {fd}"
            raise StreamError(f"cannot write {raw}: {name} is closed", errno.EBADF) from None
    kind = stream_kind(raw)
    if kind in ("block device", "socket"):
        raise StreamError(f"cannot write {raw}: it is a {kind}; outputs go to files, pipes and terminals")
    flags = os.O_WRONLY | getattr(os, "O_NOCTTY", 0) | getattr(os, "O_CLOEXEC", 0)
    try:
        if kind == "FIFO":  # never wait for a reader that may not come
            fd = os.open(raw, flags | os.O_NONBLOCK)
        else:
            fd = os.open(raw, flags)
    except OSError as exc:
        why = "no process reads the FIFO" if exc.errno == errno.ENXIO else exc.strerror or str(exc)
        raise StreamError(f"cannot write {raw}: {why}", exc.errno) from None
    return fd


def write_all(fd: int, data, name: str = "the output") -> int:
    """Write every byte of ``data`` (bytes, or an iterable of bytes chunks) to ``fd``, waiting where a
    non-blocking descriptor is full; returns the number of bytes.  Errors are :class:`StreamError`
    (a reader that went away keeps its BrokenPipeError, which the command line ends quietly)."""
    chunks = (data,) if isinstance(data, (bytes, bytearray, memoryview)) else data
    total = 0
    for chunk in chunks:
        view = memoryview(chunk).cast("B")
        while view:
            try:
                n = os.write(fd, view)
            except BlockingIOError:
                select.select([], [fd], [], 1.0)
                continue
            except InterruptedError:  # pragma: no cover - Python retries EINTR itself
                continue
            except BrokenPipeError:
                raise
            except OSError as exc:
                raise StreamError(f"cannot write {name}: {exc.strerror or exc}", exc.errno) from None
            view = view[n:]
            total += n
    return total


def write_stream(path, data) -> int:
    """Write ``data`` to the stream ``path`` (see the module docstring); returns the bytes written."""
    fd = open_stream(path)
    try:
        return write_all(fd, data, "standard output" if os.fspath(path) == "-" else os.fspath(path))
    finally:
        os.close(fd)
