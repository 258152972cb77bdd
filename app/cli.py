"""``subdiv``: the command line.  studio · figures · render · refine · analyze.

Conventions: ``--version``; ``-v``/``-vv`` diagnostics through ``logging`` on stderr; ``--json`` is strict
JSON; ``-`` is stdin/stdout for ``refine``; every failure is one line on stderr and a non-zero exit
(1: the request failed, 2: bad arguments, 3: no display, 130: interrupted).  ``refine`` to CSV/JSON and
``analyze`` need only numpy and scipy; the rest says which extra to install (see app.console)."""

from __future__ import annotations

import argparse
import logging
import sys
import time
from pathlib import Path

from subdivstudio import __version__
from . import exits
from .console import COMMAND_EXTRA, UsageError, missing_extra, one_line, progress, setup_logging, strict_json
from .environment import check_environment, matplotlib_folder, text_streams

LOG = logging.getLogger(__name__)

#: why a --json field can be null (non-finite numbers are not JSON)
NULL_BECAUSE = {
    "support": "infinite: a global scheme (variational or implicit); every limit point depends on every "
    "control point; see the sigma(tau) effective supports",
}


class _Parser(argparse.ArgumentParser):
    def error(self, message):  # one clear line, non-zero exit
        sys.stderr.write(f"{self.prog}: error: {message} (see --help)\n")
        sys.exit(2)


def _scheme_args(p, required=True):
    p.add_argument(
        "--scheme",
        required=required,
        help="L, C, DD, kappa, variational, implicit or mask"
        + ("" if required else " (for points and examples; default: the default session's, kappa)"),
    )
    p.add_argument("--mask", help="mask: its coefficients a_offset.., e.g. 1,4,6,4,1 (read exactly)")
    p.add_argument("--offset", type=int, default=0, help="mask: power of the first coefficient")
    p.add_argument("--n", type=int, help="DD: the 2n-point rule")
    p.add_argument("--order", type=int, help="variational: minimize the order-th differences")
    p.add_argument("--window", type=int, help="variational: local scheme over 2r+2 points")
    p.add_argument("--beta", type=float, nargs="+", help="implicit: the symmetric coefficients beta(-k) .. beta(k)")


def _family_args(p):
    """--arity and --param: a mask of any arity, and the values of a mask's named parameters."""
    p.add_argument("--arity", type=int, default=2, help="mask: the arity m (one step splits every edge into m)")
    p.add_argument(
        "--param",
        action="append",
        default=[],
        metavar="NAME=VALUE",
        help="mask: the value of a named parameter of the mask, exact (e.g. --mask='-w,0,1/2+w,1,1/2+w,0,-w' "
        "--param w=1/16); once per parameter",
    )


def param_values(items) -> dict:
    """``["w=1/16", "mu=0.1"]`` -> {"w": "1/16", "mu": "0.1"} (the engine reads the values exactly)."""
    out = {}
    for item in items or ():
        name, eq, value = str(item).partition("=")
        name, value = name.strip(), value.strip()
        if not eq or not name.isidentifier() or not value:
            raise ValueError(f"--param takes NAME=VALUE (e.g. w=1/16), got {item!r}")
        if name in out:
            raise ValueError(f"--param {name} is given twice")
        out[name] = value
    return out


def mask_scheme(coeffs: str, offset: int, arity: int = 2, values: dict | None = None, **tol):
    """The scheme of a mask from the command line: with ``values``, the member of the family of its named
    parameters (schemes.family); else the mask's numbers (``tol``: schemes.from_mask's), and a mask with
    names but no values is refused naming them and the option to give."""
    from subdivstudio import schemes

    if values:
        return schemes.make("family", coeffs=coeffs, offset=offset, arity=arity, values=values)
    try:
        return schemes.from_mask(coeffs, offset, arity=arity, **tol)
    except ValueError:
        try:
            names = schemes.family(coeffs, offset, arity).parameters
        except (ValueError, TypeError):
            names = ()
        if names:
            raise ValueError(
                f"the mask has the parameter(s) {', '.join(names)}: give each a value, e.g. "
                + " ".join(f"--param {n}=1/16" for n in names)
            ) from None
        raise


def make_scheme(a, k=None):
    """The scheme the options name: ``--scheme mask`` with ``--arity`` and the ``--param`` values of a
    mask with named parameters (:func:`mask_scheme`); else ``schemes.make``."""
    from subdivstudio import schemes

    if a.scheme != "mask":
        return schemes.make(a.scheme, **_params(a, k))
    params = _params(a, k)
    return mask_scheme(
        params["coeffs"], params["offset"], getattr(a, "arity", 2), param_values(getattr(a, "param", ()))
    )


def _params(a, k=None):
    if a.scheme == "mask":
        if not getattr(a, "mask", None):
            raise ValueError("--scheme mask needs --mask, e.g. `--scheme mask --mask 1,4,6,4,1 --offset -2`")
        return {"coeffs": a.mask.strip(), "offset": a.offset}
    params = {}
    if a.scheme in ("L", "C", "DD", "kappa"):
        params["k"] = a.k if k is None else k
    for key in ("n", "order", "window", "beta"):
        v = getattr(a, key, None)
        if v is not None:
            params[key] = v
    return params


def _positive_int(text: str) -> int:
    try:
        n = int(text)
    except ValueError:
        n = 0
    if n < 1:
        raise argparse.ArgumentTypeError(f"expected a whole number >= 1, got {text!r}")
    return n


def build_parser() -> argparse.ArgumentParser:
    p = _Parser(prog="subdiv", description="Subdivision Studio: a laboratory for univariate subdivision schemes")
    p.add_argument("--version", action="version", version=f"subdiv {__version__}")
    p.add_argument("-v", "--verbose", action="count", default=0, help="diagnostics on stderr (-vv: debug)")
    sub = p.add_subparsers(dest="command", required=True, parser_class=_Parser)

    st = sub.add_parser("studio", help="open the desktop app")
    st.add_argument(
        "session",
        nargs="?",
        help="a session (.json); default: the bundled default session (subdivstudio/resources/default_session.json)",
    )
    st.add_argument("--screenshot", metavar="PNG", help="render, save a grab of the whole window, exit")

    fg = sub.add_parser("figures", help="regenerate the papers' figures and tables offscreen")
    fg.add_argument("--out", required=True, help="output folder")
    fg.add_argument(
        "--only", nargs="+", metavar="NAME", help="only these (e.g. glr-fig2 glr-table1; a wrong name lists them all)"
    )
    fg.add_argument(
        "--jobs",
        type=_positive_int,
        metavar="N",
        help="worker processes (default: the number of cores; 1: one process); the files are the same either way",
    )

    rd = sub.add_parser(
        "render",
        help="render the viewport offscreen to PNG: of a session, points (CSV/JSON), "
        "refine's JSON output or an example",
    )
    rd.add_argument(
        "input",
        nargs="?",
        help="a session (.json), points (.csv, '-' for stdin, or .json: "
        "[[x, y], ...]), or `subdiv refine` JSON output (rendered as it is)",
    )
    rd.add_argument(
        "--example", metavar="NAME", help="a bundled example polygon instead of a file (square, circle8, blob, ...)"
    )
    rd.add_argument("-o", "--output", required=True)
    rd.add_argument("--size", default="1200x900", help="WIDTHxHEIGHT in pixels (default 1200x900)")
    _scheme_args(rd, required=False)
    rd.add_argument("--k", type=int, help="smoothing stages (L, C, DD, kappa)")
    rd.add_argument("--levels", type=int, help="subdivision levels (default: the default session's, 6)")
    oc = rd.add_mutually_exclusive_group()
    oc.add_argument("--open", dest="closed", action="store_const", const=False, help="an open polygon")
    oc.add_argument("--closed", dest="closed", action="store_const", const=True, help="a closed polygon")

    rf = sub.add_parser("refine", help="subdivide a polygon from CSV; write CSV, VTP or JSON ('-': stdin/stdout)")
    _scheme_args(rf)
    _family_args(rf)
    rf.add_argument("--k", type=int, default=0, help="smoothing stages (L, C, DD, kappa)")
    rf.add_argument("--levels", type=int, default=6)
    rf.add_argument("--open", action="store_true", help="treat the polygon as open")
    rf.add_argument("input", help="points CSV: x,y[,z] per line; - reads stdin")
    rf.add_argument("-o", "--output", required=True, help=".csv, .vtp or .json; - writes stdout")
    rf.add_argument("--format", choices=["csv", "json", "vtp"], help="default: from the output's suffix (csv for -)")

    from .cli_analyze import add_analyze_parser

    add_analyze_parser(sub, _Parser)
    from .cli_atlas import add_parser as add_atlas

    add_atlas(sub)
    return p


def _fail(msg: str) -> int:
    sys.stderr.write(f"subdiv: error: {one_line(msg)}\n")
    return 1


def _refined_json(s, a, closed, Q):
    """The refined curve as strict JSON, in chunks (the points are finite: ``subdivide`` checks)."""
    from .points_csv import ROWS_PER_CHUNK

    head = strict_json({"scheme": {"name": s.name, "params": s.params}, "levels": a.levels, "closed": closed})
    yield head[:-1] + ', "points": ['
    for i in range(0, len(Q), ROWS_PER_CHUNK):
        rows = Q[i : i + ROWS_PER_CHUNK].tolist()
        yield (", " if i else "") + ", ".join("[" + ", ".join(map(repr, r)) + "]" for r in rows)
    yield "]}\n"


def cmd_refine(a) -> int:
    from .session_io import read_points_csv, write_points_csv, write_vtp, atomic_write
    from .fileio import check_target
    from .streams import stream_kind

    to_stdout = a.output == "-"
    suffix = Path(a.output).suffix.lstrip(".").lower()
    if not suffix and stream_kind(a.output) is not None:  # -, /dev/stdout, a pipe: CSV unless told
        suffix = "csv"
    fmt = a.format or suffix
    if fmt not in ("csv", "vtp", "json"):
        return _fail(f"output must end in .csv, .vtp or .json (or give --format), got {a.output!r}")
    if fmt == "vtp" and to_stdout:
        return _fail("VTP is written to files only; give -o FILE.vtp, or --format csv|json for stdout")
    if to_stdout and exits.stdout_closed():  # started with stdout closed (>&-)
        return _fail("standard output is closed; give -o FILE instead of -")
    check_target(a.output)  # before any work: a folder, no folder, a disk ...
    P = read_points_csv(a.input)
    s = make_scheme(a)
    closed = not a.open
    Q = s.subdivide(P, levels=a.levels, closed=closed)
    if fmt == "csv":
        write_points_csv(a.output, Q)
    elif fmt == "vtp":
        from .curve_arrays import vtp_arrays

        # curvature, and torsion of space curves (docs/space-curves.md), block by block: bounded memory
        write_vtp(a.output, Q, closed, vtp_arrays(Q, closed) if Q.shape[1] in (2, 3) else {})
    else:
        atomic_write(a.output, _refined_json(s, a, closed, Q))
    summary = f"{len(P)} -> {len(Q)} points, written to {a.output}"
    if stream_kind(a.output) is None:
        print(summary)
    else:  # the output is the stream: no line mixed into it
        LOG.info(summary)
    return 0


def cmd_analyze(a) -> int:
    from subdivstudio import schemes
    from subdivstudio.analysis import basis, regularity, shrinkage, tables
    from . import cli_analyze

    if a.what in cli_analyze.HANDLED:
        return cli_analyze.run(a, _params)
    if a.what in ("table1", "kobbelt-table1"):
        rows = tables.glr_table1() if a.what == "table1" else tables.kobbelt_table1()
        if a.json:
            print(strict_json(rows, NULL_BECAUSE, indent=1))
        else:
            cols = list(rows[0])
            print("\t".join(cols))
            for r in rows:
                print("\t".join(f"{r[c]:.4f}" if isinstance(r[c], float) else str(r[c]) for c in cols))
        return 0
    ks = a.k if a.scheme in ("L", "C", "DD", "kappa") else [None]
    rows = []
    for k in progress(ks, desc=a.what) if len(ks) > 1 else ks:
        s = schemes.make(a.scheme, **_params(a, k))
        row = {"scheme": s.name, "params": s.params}
        if a.what == "holder":
            row.update(regularity.holder(s, cancel=_deadline(f"holder of {s!r}")).as_dict())
        elif a.what == "support":
            row.update(
                {
                    "support": basis.support_width(s),
                    **{f"sigma({t})": basis.effective_support(s, t) for t in (0.001, 0.01, 0.1)},
                }
            )
        else:
            row.update(
                {
                    "n": a.polygon,
                    "lambda1": shrinkage.subdominant(s, a.polygon),
                    "lambda1^k": shrinkage.stage_shrinkage(s, a.polygon),
                }
            )
        rows.append(row)
    if a.json:
        print(strict_json(rows, NULL_BECAUSE, indent=1))
    else:
        for r in rows:
            extra = {k: v for k, v in r.items() if k not in ("scheme", "params", "notes", "smp")}
            text = "  ".join(f"{k}={v:.6g}" if isinstance(v, float) else f"{k}={v}" for k, v in extra.items())
            print(f"{r['scheme']} {r['params']}: {text}")
    return 0


def _writable(path) -> None:
    """Fail before the work, not after it: an empty name, a folder, a device, a missing or read-only
    folder (fileio.check_target)."""
    from .fileio import check_target

    check_target(path)


def _written(path) -> None:
    if not (Path(path).is_file() and Path(path).stat().st_size > 0):
        raise ValueError(f"{path} was not written")


def cmd_figures(a) -> int:
    from .figures import make_figures

    paths = make_figures(a.out, a.only, jobs=a.jobs)  # a progress bar only on a terminal
    for p in paths:
        _written(p)
    print(f"wrote {len(paths)} files to {a.out}")
    return 0


#: seconds an analysis may run from the command line (SUBDIV_TIME_BUDGET overrides; docs/limits.md)
TIME_BUDGET = 120.0


def time_budget() -> float:
    """Seconds an analysis may run (SUBDIV_TIME_BUDGET, a finite positive number, else TIME_BUDGET)."""
    from .environment import positive_seconds

    return positive_seconds("SUBDIV_TIME_BUDGET", TIME_BUDGET)


def _deadline(what: str):
    """A cancel callback that stops an analysis with a clear message once the time budget is spent."""
    import time

    budget = time_budget()
    end = time.monotonic() + budget

    def cancel():
        if time.monotonic() > end:
            raise TimeoutError(
                f"{what} did not finish within the time budget of {budget:g} s "
                "(SUBDIV_TIME_BUDGET); try a shorter scheme"
            )
        return False

    return cancel


def cmd_render(a) -> int:
    from .render import render_session, session_from_state
    from .render_input import render_state

    try:
        w, h = (int(x) for x in a.size.lower().split("x"))
    except ValueError:
        return _fail(f"--size must be WIDTHxHEIGHT, got {a.size!r}")
    state, what = render_state(a)
    _writable(a.output)
    render_session(session_from_state(state), a.output, (w, h))
    _written(a.output)
    print(f"rendered {what} to {a.output}")
    return 0


def _usage(message: str) -> int:
    """A bad argument found after parsing: one line and exit 2, as argparse's own."""
    sys.stderr.write(f"subdiv: error: {message} (see --help)\n")
    return 2


def _unknown_scheme(a) -> str | None:
    name = getattr(a, "scheme", None)
    if name is None or a.command not in ("refine", "render", "analyze"):
        return None
    from subdivstudio import schemes

    if name in schemes.available():
        return None
    return f"unknown scheme {name!r}; valid names: {', '.join(schemes.available())}"


def has_display() -> bool:
    """Whether the studio's window can open here (app.display probes the platform Qt would use)."""
    from .display import problem

    return problem() is None


NO_DISPLAY = 3


def cmd_studio(a) -> int:
    from .display import problem
    from .session_io import read_session

    if a.session is not None:
        read_session(a.session)  # one line and exit 1 instead of a window without a session
    if a.screenshot:
        if Path(a.screenshot).suffix.lower() != ".png":
            raise ValueError(f"the screenshot {a.screenshot!r} must end in .png (it is saved as PNG)")
        _writable(a.screenshot)
    why = problem()
    if why:
        _fail(
            f"no display ({why}): the studio needs a screen. Instead: "
            "`xvfb-run -a subdiv studio --screenshot shot.png` grabs the window under a virtual X "
            "server, `subdiv render SESSION -o view.png` renders offscreen, `subdiv figures --out DIR` "
            "makes the papers' figures"
        )
        return NO_DISPLAY
    from .qt.process import prepare_start

    prepare_start()  # the collector paused until the window is built, pyplot deferred (app/qt/process)
    from .qt.main_window import run

    rc = run(a.session, screenshot=a.screenshot)
    if rc == 0 and a.screenshot:
        _written(a.screenshot)
    return rc


def cmd_atlas(a) -> int:
    from .cli_atlas import cmd_atlas as run

    return run(a)


COMMANDS = {
    "figures": cmd_figures,
    "refine": cmd_refine,
    "analyze": cmd_analyze,
    "render": cmd_render,
    "studio": cmd_studio,
    "atlas": cmd_atlas,
}


def _os_message(exc: OSError) -> str:
    where = f"{exc.filename}: " if exc.filename else ""
    return f"{where}{exc.strerror or exc}"


#: commands whose result is their standard output (refused at once when it is closed)
_PRINTS_RESULT = ("analyze",)


def main(argv=None) -> int:
    """Run one command; every ending is an exit code and at most one line on stderr (docs/limits.md)."""
    problem = check_environment()
    if problem:
        sys.stderr.write(f"subdiv: error: {problem}\n")
        return 2
    text_streams()
    from .cli_analyze import protect_number_lists
    from .cli_atlas import protect_mask_lists

    a = build_parser().parse_args(protect_mask_lists(protect_number_lists(argv)))
    setup_logging(a.verbose)
    matplotlib_folder()
    LOG.debug("subdiv %s from %s", __version__, Path(__file__).parent.parent)
    if a.command in _PRINTS_RESULT and exits.stdout_closed():
        return _fail(
            f"standard output is closed: `subdiv {a.command}` prints its result there (give it a file: > FILE)"
        )
    exits.wait_on_nonblocking_stdout()
    with exits.signals_raised():
        rc = _run(a)
        if rc == 0:
            problem = exits.flush_stdout()
            if problem:
                rc = _fail(problem)
    return rc


def _run(a) -> int:
    t0 = time.perf_counter()
    try:
        bad = _unknown_scheme(a)
        if bad:
            return _usage(bad)
        rc = COMMANDS[a.command](a)
        exits.checkpoint()  # a signal whose raise was swallowed on the way
        LOG.info("%s finished in %.2f s (exit %d)", a.command, time.perf_counter() - t0, rc)
        return rc
    except UsageError as exc:  # arguments that cannot go together: exit 2
        return _usage(str(exc))
    except ValueError as exc:  # bad input, SessionError included
        return _fail(str(exc))
    except BrokenPipeError:  # the reader went away (| head): a quiet end
        exits.silence_stdout()
        return 0
    except OSError as exc:
        return _fail(_os_message(exc))
    except MemoryError:
        return _fail("out of memory (lower the levels, or the memory budget SUBDIV_MEMORY_BUDGET)")
    except OverflowError as exc:  # a number given beyond what the computation holds
        return _fail(f"a number is too large to compute with ({exc})")
    except ImportError as exc:
        msg = missing_extra(exc, f"`subdiv {a.command}`", COMMAND_EXTRA.get(a.command, "app"))
        LOG.debug("import failed", exc_info=True)
        return _fail(msg or f"cannot import {exc.name or exc}: {exc} (a broken installation?)")
    except KeyboardInterrupt as exc:
        code = getattr(exc, "code", 130)
        try:  # after a hang-up the terminal may be gone
            sys.stderr.write("subdiv: interrupted\n" if code == 130 else "subdiv: terminated\n")
        except (OSError, ValueError):
            pass
        return code
    except Exception as exc:  # noqa: BLE001 - still one line; -vv shows the traceback
        LOG.debug("internal error", exc_info=True)
        return _fail(f"internal error: {type(exc).__name__}: {exc} (run with -vv for the traceback)")


if __name__ == "__main__":
    sys.exit(main())
