"""Terminal conventions of the ``subdiv`` command: diagnostics through ``logging`` (on stderr), progress bars
only on a terminal, strict JSON on stdout, and a one-line message naming the extra to install when an
optional dependency is missing.  Nothing here imports Qt, VTK or matplotlib; tqdm is optional."""

from __future__ import annotations

import json
import logging
import math
import sys
import warnings

LOG = logging.getLogger("subdivstudio")

#: the top-level modules each extra brings (pyproject.toml's [project.optional-dependencies]), smallest first
EXTRA_MODULES = {
    "figures": frozenset({"matplotlib", "PIL", "tqdm"}),
    "vtk": frozenset({"vtk", "vtkmodules", "pyvista", "matplotlib", "PIL", "psygnal"}),
    "gui": frozenset({"vtk", "vtkmodules", "pyvista", "matplotlib", "PIL", "psygnal", "pyvistaqt", "qtpy", "PyQt5"}),
    "qt6": frozenset({"PyQt6"}),
    "video": frozenset({"imageio", "imageio_ffmpeg"}),
    "app": frozenset({"tqdm"}),
    "dask": frozenset({"dask", "distributed"}),
}
#: the modules of the studio's whole set, ``pip install 'subdivision-studio[app]'``
APP_MODULES = frozenset().union(*EXTRA_MODULES.values())
#: the smallest extra each command needs beyond numpy and scipy (refine: for VTP)
COMMAND_EXTRA = {"figures": "figures", "render": "vtk", "refine": "vtk", "studio": "gui", "atlas": "figures"}
DISTRIBUTION = "subdivision-studio"


class UsageError(ValueError):
    """A request the command's arguments make impossible: one line and exit 2, as argparse's own errors."""


def setup_logging(verbosity: int = 0) -> None:
    """Messages of the ``subdivstudio`` loggers to stderr as ``subdiv: LEVEL: text``; -v shows info, -vv debug.
    Python warnings (e.g. from VTK or matplotlib) go through the same handler, one line each."""
    level = logging.WARNING if verbosity <= 0 else logging.INFO if verbosity == 1 else logging.DEBUG
    handler = logging.StreamHandler(sys.stderr)
    handler.setFormatter(logging.Formatter("subdiv: %(levelname)s: %(message)s"))
    for name in ("subdivstudio", "py.warnings"):
        logger = logging.getLogger(name)
        logger.handlers[:] = [handler]
        logger.setLevel(level)
        logger.propagate = False
    logging.captureWarnings(True)
    warnings.showwarning = _warning_line


def _warning_line(message, category, filename, lineno, file=None, line=None):
    """A Python warning (numpy's overflow, VTK, matplotlib) as one line: its category and text, never
    the source line or a traceback the text carries (-vv adds where it came from)."""
    text = " ".join(str(message).split()) or category.__name__
    where = f" ({filename}:{lineno})" if logging.getLogger("py.warnings").isEnabledFor(logging.DEBUG) else ""
    logging.getLogger("py.warnings").warning("%s: %s%s", category.__name__, text, where)


def progress(iterable, desc: str, unit: str = "it", stream=None):
    """``iterable`` with a tqdm bar when ``stream`` (stderr by default) is a terminal and tqdm is installed
    (no bar in pipes, logs or CI); each item first checks for a recorded interrupt
    (:func:`exits.checkpoint`), so that a Ctrl-C swallowed on the way still stops the loop."""
    stream = sys.stderr if stream is None else stream
    if getattr(stream, "isatty", lambda: False)():
        try:
            from tqdm import tqdm

            iterable = tqdm(iterable, desc=desc, unit=unit, file=stream)
        except ImportError:
            pass
    return _checked(iterable)


def _checked(iterable):
    from .exits import checkpoint

    for item in iterable:
        checkpoint()
        yield item


def one_line(text: str) -> str:
    """``text`` on one line: line breaks and other control characters (a newline in a file name) shown
    as escapes, so that a message is never split over lines."""
    if text.isprintable():
        return text
    return "".join(c if c.isprintable() or c == " " else repr(c)[1:-1] for c in text)


def strict_json(obj, why: dict | None = None, **dumps_kw) -> str:
    """JSON that strict parsers accept: every non-finite float becomes ``null``; a dict holding one gets a
    ``"null_because"`` field ``{key: reason}``, the reason taken from ``why[key]`` or else describing the
    value (``"inf"``, ``"-inf"``, ``"nan"``).  ``allow_nan=False`` guards the rest."""
    why = why or {}

    def clean(x):
        if isinstance(x, float) and not math.isfinite(x):
            return None
        if isinstance(x, dict):
            out, reasons = {}, {}
            for k, v in x.items():
                out[k] = clean(v)
                if isinstance(v, float) and not math.isfinite(v):
                    reasons[k] = why.get(k, f"not a finite number ({v!r})")
            if reasons:
                out["null_because"] = {**out.get("null_because", {}), **reasons}
            return out
        if isinstance(x, (list, tuple)):
            return [clean(v) for v in x]
        return x

    return json.dumps(clean(obj), allow_nan=False, **dumps_kw)


def missing_extra(exc: ImportError, what: str, extra: str = "app") -> str | None:
    """The one-line message for an ImportError of an optional module (None for any other): the extra named
    is ``extra`` (the smallest one for ``what``, see COMMAND_EXTRA) if it brings the missing module, else the
    smallest extra that does."""
    name = (getattr(exc, "name", None) or "").split(".")[0]
    if type(exc).__name__ == "QtBindingsNotFoundError":  # qtpy without PyQt5/PyQt6
        name = "PyQt5"
    if name not in APP_MODULES:
        return None
    if name not in EXTRA_MODULES.get(extra, APP_MODULES):
        extra = next(e for e, mods in EXTRA_MODULES.items() if name in mods)
    qt6 = f" (or '{DISTRIBUTION}[qt6]' for Qt 6)" if extra == "gui" else ""
    return f"{what} needs the '{extra}' extra (missing module {name!r}): pip install '{DISTRIBUTION}[{extra}]'{qt6}"
