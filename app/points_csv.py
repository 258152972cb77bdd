"""Points as text: the one reader and writer of control points and refined curves in CSV (docs/limits.md).

Reading (:func:`read_points_csv`): ``x,y[,z]`` per line, or the same separated by blanks or tabs
(``numpy.savetxt``'s output); ``#`` comments and blank lines skipped; one UTF-8 byte-order mark at the
start skipped.  A *header* is a first line none of whose fields is a number (``x,y``); a first line with
one number and one typo (``0,O``) is an error naming the line and column, as on any other line.  The
file is read in blocks and parsed line by line into float64 blocks, so the peak memory is the result's
array and one block, checked against the memory budget before parsing (regular files: from the line
count) and while parsing (standard input); see :func:`read_points_csv`.  There is no size limit beyond the
budget: what ``refine`` writes within the budget it can read back.

Writing (:func:`points_csv_chunks`): the shortest round-trip ``repr`` of each float, in chunks of
:data:`ROWS_PER_CHUNK` lines, so that a refined curve is streamed to its file or pipe.
"""

from __future__ import annotations

import codecs
import csv
import math
import os
import stat
import sys
import warnings

import numpy as np

from .fileio import _kind

#: memory for the block being parsed (its bytes, text, lines and numpy's parse) per byte read, at most
BLOCK_FACTOR = 10
#: lines written per chunk
ROWS_PER_CHUNK = 1 << 16
_BLOCK = 1 << 20


class CSVError(ValueError):
    """A points file that cannot be read; the message names the file, the line and the column."""


def _short(x: str, n: int = 40) -> str:
    r = repr(x)
    return r if len(r) <= n else r[:n] + "..."


def _open(path):
    """(descriptor or file object, name, size-or-None) of ``path`` (``-``: standard input)."""
    if str(path) == "-":
        if sys.stdin is None:  # started with stdin closed (<&-)
            raise CSVError("standard input is closed; give a points CSV file instead of -")
        return sys.stdin.buffer, "<stdin>", None
    p = os.fspath(path)
    if p == "":
        raise CSVError("no points CSV file given (empty file name)")
    flags = os.O_RDONLY | getattr(os, "O_NONBLOCK", 0) | getattr(os, "O_NOCTTY", 0) | getattr(os, "O_CLOEXEC", 0)
    try:
        fd = os.open(p, flags)
    except OSError as exc:
        raise CSVError(f"cannot read {p}: {exc.strerror or exc}") from None
    st = os.fstat(fd)
    if not stat.S_ISREG(st.st_mode):
        os.close(fd)
        raise CSVError(f"cannot read {p}: it is {_kind(st.st_mode)}, not a points CSV file")
    return os.fdopen(fd, "rb", buffering=0), p, st.st_size


def _count_lines(f, nbytes: int) -> int:
    lines, last, buf = 0, b"\n", bytearray(nbytes)
    view = memoryview(buf)
    while True:
        n = f.readinto(buf)
        if not n:
            break
        lines += buf.count(b"\n", 0, n)
        last = bytes(view[n - 1 : n])
    view.release()
    f.seek(0)
    return lines + (last != b"\n")


def _budget_message(name, lines: int, budget: int, per_line: int, overhead: int) -> str:
    need = lines * per_line + overhead
    return (
        f"{name}: {lines:,} lines need about {need / 2**20:.0f} MiB to read, over the memory budget "
        f"of {budget / 2**20:.0f} MiB (SUBDIV_MEMORY_BUDGET)"
    )


def _line_blocks(f, name, nbytes: int, rows: int):
    """Lists of at most ``rows`` decoded lines of ``f`` (one BOM at the start skipped), read ``nbytes``
    at a time."""
    dec = codecs.getincrementaldecoder("utf-8-sig")()
    offset, rest, pending = 0, "", []
    while True:
        b = f.read(nbytes)
        try:
            text = dec.decode(b, final=not b)
        except UnicodeDecodeError as exc:
            raise CSVError(
                f"cannot read {name}: not UTF-8 text ({exc.reason} at byte {offset + max(exc.start, 0)})"
            ) from None
        offset += len(b)
        parts = (rest + text).split("\n")
        rest = parts.pop()
        pending.extend(parts)
        while len(pending) >= rows:
            yield pending[:rows]
            del pending[:rows]
        if not b:
            if rest:
                pending.append(rest)
            if pending:
                yield pending
            return


def _fast(lines, dim):
    """The block's points by numpy's C parser, or None (then the lines are parsed one by one, which
    names the line and column of any error)."""
    first = next((ln for ln in lines if ln.strip() and not ln.lstrip().startswith("#")), None)
    if first is None:
        return np.empty((0, dim))
    try:
        with warnings.catch_warnings():
            warnings.simplefilter("error")
            arr = np.loadtxt(
                lines, delimiter="," if "," in first else None, ndmin=2, comments="#", quotechar='"', dtype=float
            )
    except (ValueError, UserWarning):
        return None
    if arr.shape[1] != dim or not np.isfinite(arr).all():
        return None
    return arr


def _fields(line: str, name, lineno):
    if "," in line:
        if '"' in line:
            try:
                return next(csv.reader([line]))
            except csv.Error as exc:
                raise CSVError(f"{name}: line {lineno}: {exc}") from None
        return line.split(",")
    return line.split()


def _parse(fields, name, lineno, header_ok):
    """The numbers of one line; None for a header (only where allowed: no field is a number)."""
    vals, bad = [], None
    for col, cell in enumerate(fields, start=1):
        try:
            v = float(cell)
        except ValueError:
            if bad is None:
                bad = (col, cell)
            continue
        if not math.isfinite(v):
            raise CSVError(f"{name}: line {lineno}, column {col}: {_short(cell.strip())} is not finite")
        vals.append(v)
    if bad is not None:
        if header_ok and not vals:
            return None
        col, cell = bad
        raise CSVError(f"{name}: line {lineno}, column {col}: {_short(cell.strip())} is not a number")
    if len(vals) not in (2, 3):
        raise CSVError(f"{name}: line {lineno}: expected 2 or 3 values, got {len(vals)}")
    return vals


def block_bytes(budget: int) -> int:
    """Bytes read per block: 1/32 of the budget, between 64 KiB and 1 MiB (the block's text, lines and
    parse take at most :data:`BLOCK_FACTOR` times as much, measured with tracemalloc)."""
    return int(min(max(budget // 32, 1 << 16), _BLOCK))


def read_points_csv(path, max_points: int | None = None) -> np.ndarray:
    """The points of a CSV file (see the module docstring) as a float64 (n, 2|3) array; ``-`` reads
    standard input; at most ``max_points`` points if given.  Errors are :class:`CSVError`.

    Peak memory: a regular file is counted first and parsed into one array of its line count, so
    ``8 * d`` bytes a line and the block (``BLOCK_FACTOR * block_bytes(budget)``, at most 5/16 of the
    budget) -- well under what ``subdivide`` needs for as many points (5 or more output-sized arrays,
    ``Scheme.peak_copies``), so whatever refine wrote within the budget it reads back.  Standard input, of
    unknown length, is gathered in blocks and joined at the end: twice that."""
    from subdivstudio.schemes import memory_budget

    budget = memory_budget()
    nbytes = block_bytes(budget)
    overhead = BLOCK_FACTOR * nbytes
    f, name, size = _open(path)
    copies = 1 if size is not None else 2
    try:
        lines = _count_lines(f, nbytes) if size is not None else None
        if lines is not None and lines * 8 * 2 + overhead > budget:
            raise CSVError(_budget_message(name, lines, budget, 8 * 2, overhead))
        sink = None
        blocks, count, dim, seen_data, lineno = [], 0, None, False, 0
        for chunk in _line_blocks(f, name, nbytes, max(1024, nbytes // 64)):
            parts = []
            if not seen_data:  # up to the first line with data: the header rule
                first = next(
                    (i for i, ln in enumerate(chunk) if ln.strip() and not ln.lstrip().startswith("#")), len(chunk) - 1
                )
                arr, dim, seen_data = _slow(chunk[: first + 1], lineno, name, dim, seen_data)
                parts.append(arr)
                lineno += first + 1
                chunk = chunk[first + 1 :]
            arr = _fast(chunk, dim) if dim is not None else None
            if arr is None:
                arr, dim, seen_data = _slow(chunk, lineno, name, dim, seen_data)
            parts.append(arr)
            lineno += len(chunk)
            if dim is not None and sink is None and lines is not None:
                if lines * 8 * dim + overhead > budget:
                    raise CSVError(_budget_message(name, lines, budget, 8 * dim, overhead))
                sink = np.empty((lines, dim))
            for arr in parts:
                if not len(arr):
                    continue
                if max_points is not None and count + len(arr) > max_points:
                    raise CSVError(f"{name}: more than {max_points:,} points (the most a session holds)")
                if sink is not None:
                    sink[count : count + len(arr)] = arr
                else:
                    if (count + len(arr)) * 8 * dim * copies + overhead > budget:
                        raise CSVError(_budget_message(name, count + len(arr), budget, 8 * dim * copies, overhead))
                    blocks.append(arr)
                count += len(arr)
    finally:
        if size is not None:  # our own descriptor, not standard input
            f.close()
    if count < 2:
        raise CSVError(f"{name}: needs at least 2 points, found {count}")
    if sink is not None:
        return sink[:count] if count == len(sink) else sink[:count].copy()
    return np.concatenate(blocks) if len(blocks) > 1 else blocks[0].copy()


def _slow(lines, lineno, name, dim, seen_data):
    """(points, dim, seen_data) of a block, line by line (the header rule applies to the first line
    with data); errors name the line and column."""
    out, row = np.empty((len(lines), 3)), 0
    first = lineno + 1
    for lineno, line in enumerate(lines, start=first):
        s = line.strip()
        if not s or s.startswith("#"):
            continue
        fields = _fields(line, name, lineno)
        if not "".join(fields).strip():
            continue
        vals = _parse(fields, name, lineno, header_ok=not seen_data)
        seen_data = True
        if vals is None:
            continue
        if dim is not None and len(vals) != dim:
            raise CSVError(f"{name}: line {lineno}: expected {dim} values like the lines before, got {len(vals)}")
        dim = len(vals)
        out[row, :dim] = vals
        row += 1
    return out[:row, : dim if dim else 2], dim, seen_data


def _row_text(row) -> str:
    return ",".join(repr(float(v)) for v in row)


def points_csv_chunks(P):
    """The CSV text of finite (n, 2|3) points, in chunks: a header line, then one line per point."""
    yield ("x,y" if P.shape[1] == 2 else "x,y,z") + "\n"
    for i in range(0, len(P), ROWS_PER_CHUNK):
        yield "\n".join(_row_text(r) for r in P[i : i + ROWS_PER_CHUNK].tolist()) + "\n"
