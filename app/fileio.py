"""Safe file access for every reader and writer of the studio (docs/limits.md).

Reading: :func:`read_limited` opens without blocking (``O_NONBLOCK``), accepts regular files only (no
FIFO, device, folder) and reads at most ``limit + 1`` bytes, so ``/dev/zero``, a FIFO or a 2 GB file is a
one-line error, never a hang.

Writing: :func:`atomic_write` is the one writer behind every output (session and autosave JSON, CSV, VTP,
PNG, SVG, PDF, screenshots): the data go to a temporary file in the target folder (locked while written,
:mod:`fileio_temps`), are flushed, fsync'ed and checked (size and, where the format allows, parsed
back), then renamed over the target and the folder is fsync'ed.  Any failure (full disk, read-only
folder, a kill) leaves the previous file as it was; the temporary file is removed, and temporaries left
by killed processes are removed by a later write once unlocked and old.  Empty names, folders, block
devices and sockets are refused before anything is written.  A stream (``-o -``, ``-o /dev/stdout``
under ``>> log``, a pipe, a terminal, ``/dev/null``) is no file to replace: it is written in place, as
a stream (:mod:`streams`).
"""

from __future__ import annotations

import contextlib
import errno
import hashlib
import io
import os
import stat
import tempfile
from pathlib import Path

from .filemode import give_final_mode
from .fileio_temps import make_temp, remove_stale_temps  # noqa: F401
from .streams import OutputError, mode_kind, stream_kind, write_stream


class ReadError(ValueError):
    """An input file that cannot be read safely (missing, special, too large); the message says why."""


class WriteError(OutputError):
    """An output that could not be written; the previous file (if any) is unchanged."""


_KIND_WORDS = {"folder": "a folder", "FIFO": "a FIFO (named pipe)", "device": "a device", "socket": "a socket"}


def _kind(mode: int) -> str:
    """A file's kind in words (streams.mode_kind), for a message."""
    kind = mode_kind(mode)
    return _KIND_WORDS.get(kind, "a device" if kind == "block device" else "not a regular file")


def read_limited(path, limit: int, what: str = "file") -> bytes:
    """The bytes of the regular file ``path``, at most ``limit`` of them (else :class:`ReadError`)."""
    path = os.fspath(path)
    if path == "":
        raise ReadError(f"no {what} given (empty file name)")
    flags = os.O_RDONLY | getattr(os, "O_NONBLOCK", 0) | getattr(os, "O_NOCTTY", 0) | getattr(os, "O_CLOEXEC", 0)
    try:
        fd = os.open(path, flags)
    except OSError as exc:
        raise ReadError(f"cannot read {path}: {exc.strerror or exc}") from None
    try:
        st = os.fstat(fd)
        if not stat.S_ISREG(st.st_mode):
            raise ReadError(f"cannot read {path}: it is {_kind(st.st_mode)}, not a {what}")
        if st.st_size > limit:
            raise ReadError(f"{path} is {st.st_size:,} bytes, over the limit of {limit:,} bytes for a {what}")
        chunks, got = [], 0
        while got <= limit:
            try:
                b = os.read(fd, min(1 << 20, limit + 1 - got))
            except BlockingIOError:  # pragma: no cover - regular files do not block
                break
            if not b:
                break
            chunks.append(b)
            got += len(b)
        if got > limit:
            raise ReadError(f"{path} is over the limit of {limit:,} bytes for a {what}")
        return b"".join(chunks)
    except OSError as exc:
        raise ReadError(f"cannot read {path}: {exc.strerror or exc}") from None
    finally:
        os.close(fd)


# writing ----------------------------------------------------------------------------------------------


def _fail(path, exc: OSError) -> WriteError:
    return WriteError(f"cannot write {path}: {exc.strerror or exc}; nothing was changed", exc.errno)


def check_target(path) -> Path:
    """The file an output really goes to (symbolic links followed), or :class:`WriteError` before any
    work: empty name, a folder, a missing or non-folder parent.  A stream (standard output, a pipe, a
    terminal, ``/dev/null``; :mod:`streams`) is returned as given: it is written in place."""
    raw = os.fspath(path)
    if raw == "" or raw.endswith(os.sep):
        raise WriteError(f"cannot write {raw!r}: not a file name")
    kind = stream_kind(raw)
    if kind in ("block device", "socket"):
        raise WriteError(f"cannot write {raw}: it is a {kind}; outputs go to files, pipes and terminals")
    if kind is not None:
        return Path(raw)
    p = Path(os.path.realpath(raw))
    try:
        st = os.stat(p)
    except FileNotFoundError:
        st = None
    except OSError as exc:
        raise _fail(raw, exc) from None
    if st is not None and not stat.S_ISREG(st.st_mode):
        raise WriteError(f"cannot write {raw}: it is {_kind(st.st_mode)}, not a regular file")
    parent = p.parent
    if not parent.is_dir():
        raise WriteError(f"cannot write {raw}: the folder {parent} does not exist")
    if not os.access(parent, os.W_OK | os.X_OK):
        raise WriteError(f"cannot write {raw}: the folder {parent} is not writable")
    return p


def _fsync_dir(folder: Path) -> None:
    fd = os.open(folder, os.O_RDONLY | getattr(os, "O_DIRECTORY", 0))
    try:
        os.fsync(fd)
    except OSError as exc:  # some file systems cannot fsync a folder
        if exc.errno not in (errno.EINVAL, errno.ENOTSUP, errno.EBADF):
            raise
    finally:
        os.close(fd)


def _chunks(data):
    if isinstance(data, str):
        yield data.encode("utf-8")
    elif isinstance(data, (bytes, bytearray, memoryview)):
        yield bytes(data)
    else:
        for c in data:
            yield c.encode("utf-8") if isinstance(c, str) else bytes(c)


def atomic_write(path, data, verify=None) -> Path:
    """Write ``data`` to ``path`` atomically (see the module docstring); ``verify(bytes)`` may raise
    ValueError to refuse what was read back.  Returns the path written; raises :class:`WriteError`.

    ``data`` is bytes, text (UTF-8), or an iterable of bytes/text chunks (streamed: never all in memory;
    the file read back is compared by SHA-256, and ``verify`` is not called).  A stream target
    (``-o /dev/stdout``, a pipe, ``/dev/null``) is written in place (:func:`streams.write_stream`),
    after ``verify`` has checked the bytes in memory."""
    target = check_target(path)
    whole = isinstance(data, (bytes, bytearray, memoryview, str))
    if whole:
        data = data.encode("utf-8") if isinstance(data, str) else bytes(data)
        if not data:
            raise WriteError(f"cannot write {path}: nothing to write (0 bytes); nothing was changed")
    if stream_kind(path) is not None:
        if whole and verify is not None:
            try:
                verify(data)
            except ValueError as exc:
                raise WriteError(f"cannot write {path}: the output does not read back ({exc})") from None
        write_stream(path, data if whole else _chunks(data))
        return Path(path)
    remove_stale_temps(target.parent, target.name)
    try:
        fd, tmp = make_temp(target)
    except OSError as exc:
        raise _fail(path, exc) from None
    try:
        try:
            digest, size = hashlib.sha256(), 0
            for chunk in _chunks(data):
                view = memoryview(chunk)
                digest.update(view)
                size += len(view)
                while view:
                    view = view[os.write(fd, view) :]
            if size == 0:
                raise WriteError(f"cannot write {path}: nothing to write (0 bytes); nothing was changed")
            os.fsync(fd)
            os.lseek(fd, 0, os.SEEK_SET)
            if whole:
                back = b"".join(iter(lambda: os.read(fd, 1 << 22), b""))
                same, got = back == data, len(back)
            else:
                check, got = hashlib.sha256(), 0
                for b in iter(lambda: os.read(fd, 1 << 22), b""):
                    check.update(b)
                    got += len(b)
                same = check.digest() == digest.digest()
            if not same:
                raise WriteError(
                    f"cannot write {path}: the file read back differs from what was written "
                    f"({got} of {size} bytes); nothing was changed"
                )
            if verify is not None and whole:
                try:
                    verify(back)
                except ValueError as exc:
                    raise WriteError(
                        f"cannot write {path}: the output does not read back ({exc}); nothing was changed"
                    ) from None
            give_final_mode(tmp, target)  # the umask's mode, or the replaced file's
            os.replace(tmp, target)
        finally:
            os.close(fd)  # releases the temporary's lock (fileio_temps)
        _fsync_dir(target.parent)
    except WriteError:
        with contextlib.suppress(OSError):
            os.unlink(tmp)
        raise
    except OSError as exc:
        with contextlib.suppress(OSError):
            os.unlink(tmp)
        raise _fail(path, exc) from None
    except BaseException:
        with contextlib.suppress(OSError):
            os.unlink(tmp)
        raise
    return Path(path)


@contextlib.contextmanager
def atomic_output(path):
    """For writers that only write to a file name (e.g. VTK's gl2ps PDF export): yields a temporary
    path in a private folder with the target's suffix; its bytes then go through :func:`atomic_write`."""
    check_target(path)
    with tempfile.TemporaryDirectory(prefix=".subdiv-") as d:
        tmp = Path(d) / f"out{Path(path).suffix}"
        yield tmp
        try:
            data = tmp.read_bytes()
        except OSError as exc:
            raise _fail(path, exc) from None
        atomic_write(path, data, verify=magic_check(Path(path).suffix))


# formats ----------------------------------------------------------------------------------------------

_MAGIC = {".png": b"\x89PNG\r\n\x1a\n", ".pdf": b"%PDF", ".svg": b"<?xml", ".vtp": b"<?xml"}


def magic_check(suffix: str):
    """A verify callback: the bytes start like a ``suffix`` file (PNG, PDF, SVG, VTP) and are complete."""
    magic = _MAGIC.get(suffix.lower())

    def verify(data: bytes):
        if magic is not None and not data.startswith(magic):
            raise ValueError(f"not a {suffix} file")
        if suffix.lower() == ".png":
            from PIL import Image

            try:
                with Image.open(io.BytesIO(data)) as im:
                    im.load()
            except Exception as exc:  # noqa: BLE001 - any decoder failure means a bad PNG
                raise ValueError(f"the PNG does not decode: {exc}") from None
        if suffix.lower() == ".pdf" and b"%%EOF" not in data[-1024:]:
            raise ValueError("the PDF is incomplete")
        if suffix.lower() == ".svg" and b"</svg>" not in data[-256:]:
            raise ValueError("the SVG is incomplete")

    return verify


FIGURE_FORMATS = (".png", ".svg", ".pdf")


#: fonts embedded as TrueType (Type 42), not as matplotlib's default Type 3 fonts (glyphs as PDF
#: procedures), which journals' PDF checkers reject
EMBED_TRUETYPE = {"pdf.fonttype": 42, "ps.fonttype": 42}


def save_figure(fig, path, **savefig_kw) -> Path:
    """A matplotlib figure as PNG, SVG or PDF (by the suffix), rendered in memory, written atomically."""
    from matplotlib import rc_context

    suffix = Path(path).suffix.lower()
    if suffix not in FIGURE_FORMATS:
        raise WriteError(f"cannot write {path}: a figure is saved as {', '.join(FIGURE_FORMATS)}")
    check_target(path)
    buf = io.BytesIO()
    with rc_context(EMBED_TRUETYPE):
        fig.savefig(buf, format=suffix[1:], **savefig_kw)
    return atomic_write(path, buf.getvalue(), verify=magic_check(suffix))


def png_bytes(image) -> bytes:
    """An RGB(A) uint8 image array encoded as PNG in memory."""
    import numpy as np
    from PIL import Image

    buf = io.BytesIO()
    Image.fromarray(np.ascontiguousarray(image)).save(buf, format="PNG")
    return buf.getvalue()


def save_png(image, path) -> Path:
    """An image array as a PNG file (atomically; the suffix must be .png)."""
    if Path(path).suffix.lower() != ".png" and stream_kind(path) is None:
        raise WriteError(f"cannot write {path}: the image is saved as PNG, so the name must end in .png")
    check_target(path)
    return atomic_write(path, png_bytes(image), verify=magic_check(".png"))
