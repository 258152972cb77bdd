"""``subdiv analyze`` subcommands beyond the papers: ``kobbelt-table1`` (k = 2..k_max, exact-arithmetic
intervals, cycle bounds, verdicts on Kobbelt's conjecture), ``mask`` (any linear binary scheme) and
``estimate`` (numerical regularity of any scheme, kappa included).  Registered by app/cli.py.

JSON output is strict (``allow_nan=False``): non-finite numbers are written as null."""

from __future__ import annotations

import csv
import io
import json
import math
import re
import signal
import sys
import threading
from contextlib import contextmanager
from fractions import Fraction

HANDLED = ("kobbelt-table1", "mask", "estimate", "certify", "open-ends", "geometric", "dd-table")

#: every attribute an analysis reads, with its default (each subparser adds only its own options)
DEFAULTS = {
    "scheme": "C",
    "k": [0],
    "n": None,
    "order": None,
    "window": None,
    "beta": None,
    "polygon": 8,
    "json": False,
    "coeffs": None,
    "offset": 0,
    "sum_rule_tol": None,
    "k_max": 11,
    "crosscheck": 0,
    "no_verify": False,
    "csv": False,
    "levels": None,
    "engine": None,
    "polygons": False,
}

ANALYSES = {
    "holder": "Hölder regularity interval of a linear scheme (invariant polytope, LP tolerance 1e-10)",
    "support": "support width and effective supports sigma(tau)",
    "shrinkage": "the subdominant eigenvalue modulus lambda1 of one smoothing stage on a closed n-gon",
    "table1": "the generalized LR paper's Table 1 (C-schemes)",
    "kobbelt-table1": "Kobbelt's Table 1: E_k exponents verified in exact arithmetic, cycle bounds, verdicts",
    "mask": "every analysis of any linear binary scheme given by its mask",
    "estimate": "numerical regularity estimate of any scheme, kappa included",
    "certify": "Hölder interval verified in exact arithmetic (python-flint or Fractions)",
}
from .cli_open_questions import ANALYSES as _OPEN_QUESTIONS  # noqa: E402

ANALYSES.update(_OPEN_QUESTIONS)

_NUMBER_START = re.compile(r"-[0-9.]")


def protect_number_lists(argv):
    """Arguments that start with a minus sign and a digit (``-1,0,9,16,9,0,-1``, ``-1/16``, ``-3``) reach
    argparse as values, not options: a leading space (every number reader strips it).  A ``--`` right
    before such a list is dropped, so that options after it still count."""
    argv = list(sys.argv[1:] if argv is None else argv)
    out = []
    for i, t in enumerate(argv):
        if t == "--" and i + 1 < len(argv) and _NUMBER_START.match(argv[i + 1]):
            continue
        out.append(" " + t if _NUMBER_START.match(t) else t)
    return out


def _scheme_options(p, many_k: bool = True):
    p.add_argument("--scheme", default="C", help="L, C, DD, kappa, variational or implicit (default C)")
    p.add_argument(
        "--k",
        type=int,
        nargs="+" if many_k else None,
        default=[0],
        help="smoothing stages (L, C, DD, kappa); several give one row each",
    )
    p.add_argument("--n", type=int, help="DD: the 2n-point rule")
    p.add_argument("--order", type=int, help="variational: minimize the order-th differences")
    p.add_argument("--window", type=int, help="variational: local scheme over 2r+2 points")
    p.add_argument("--beta", type=float, nargs="+", help="implicit: the symmetric coefficients beta(-k) .. beta(k)")


def add_analyze_parser(sub, parser_class):
    """``subdiv analyze WHAT``: one subparser per analysis, each with its own options and help."""
    an = sub.add_parser("analyze", help="analyses for scripts (subdiv analyze WHAT --help)")
    what = an.add_subparsers(dest="what", required=True, parser_class=parser_class, metavar="WHAT")
    for name, help_text in ANALYSES.items():
        p = what.add_parser(name, help=help_text, description=help_text)
        if name in ("holder", "support", "shrinkage", "estimate", "certify", "open-ends", "geometric"):
            _scheme_options(p)
        if name in _OPEN_QUESTIONS:
            from .cli_open_questions import add_options

            add_options(name, p)
        if name == "shrinkage":
            p.add_argument("--polygon", type=int, default=8, help="number of points of the n-gon")
        if name == "mask":
            p.add_argument(
                "coeffs",
                nargs="?",
                help="coefficients a_offset.., e.g. 1,4,6,4,1 or "
                "-1,0,9,16,9,0,-1 (integers, decimals, fractions p/q; read exactly)",
            )
            p.add_argument("--offset", type=int, default=0, help="power of the first coefficient")
            from .cli import _family_args

            _family_args(p)
            p.add_argument(
                "--sum-rule-tol",
                type=float,
                default=None,
                metavar="TOL",
                help="sum rules met to this relative tolerance count (default 1e-10; 0: exactly as given)",
            )
        if name == "kobbelt-table1":
            p.add_argument("--k-max", type=int, default=11, help="last order k (default 11)")
            p.add_argument(
                "--crosscheck",
                type=int,
                default=0,
                metavar="K",
                help="also the invariant polytope of the truncated mask for k <= K",
            )
            p.add_argument("--no-verify", action="store_true", help="skip the exact-arithmetic proof")
            p.add_argument("--csv", action="store_true", help="CSV on stdout")
        if name == "estimate":
            p.add_argument("--levels", type=int, default=None, help="finest level (default 11)")
            p.add_argument(
                "--polygons",
                action="store_true",
                help="also the range over the 8 documented test polygons (analysis.estimate.RANGE_SEEDS)",
            )
        if name == "certify":
            p.add_argument(
                "--engine",
                choices=["flint", "fractions"],
                default=None,
                help="exact arithmetic: python-flint (the 'exact' extra) or Fractions (default: the fastest installed)",
            )
        p.add_argument("--json", action="store_true", help="JSON on stdout")
        given = {a.dest for a in p._actions}
        p.set_defaults(**{k: v for k, v in DEFAULTS.items() if k not in given})
    return an


def add_arguments(an) -> None:
    """Kept for callers that build their own ``analyze`` parser: the options of the subcommands above."""
    an.add_argument("coeffs", nargs="?", help="mask: coefficients a_offset.., e.g. 1,4,6,4,1")
    an.add_argument("--offset", type=int, default=0, help="mask: power of the first coefficient")
    an.add_argument("--k-max", type=int, default=11, help="kobbelt-table1: last order k (default 11)")
    an.add_argument(
        "--crosscheck",
        type=int,
        default=0,
        metavar="K",
        help="kobbelt-table1: also the invariant polytope of the truncated mask for k <= K",
    )
    an.add_argument("--no-verify", action="store_true", help="kobbelt-table1: skip the exact-arithmetic proof")
    an.add_argument("--csv", action="store_true", help="kobbelt-table1: CSV on stdout")
    an.add_argument("--levels", type=int, default=None, help="estimate: finest level (default 11)")


def clean(obj):
    """JSON-ready: non-finite floats -> None, Fractions/numpy scalars -> float, tuples -> lists."""
    if isinstance(obj, dict):
        return {str(k): clean(v) for k, v in obj.items()}
    if isinstance(obj, (list, tuple)):
        return [clean(v) for v in obj]
    if isinstance(obj, bool) or obj is None or isinstance(obj, str):
        return obj
    if isinstance(obj, int):
        return obj
    if hasattr(obj, "tolist"):
        return clean(obj.tolist())
    if isinstance(obj, (float, Fraction)):
        x = float(obj)
        return x if math.isfinite(x) else None
    return str(obj)


def dumps(obj) -> str:
    return json.dumps(clean(obj), indent=1, allow_nan=False)


def _table_text(rows, cols, fmt=None) -> str:
    fmt = fmt or {}
    out = ["  ".join(cols)]
    for r in rows:
        cells = []
        for c in cols:
            v = r.get(c)
            cells.append(
                fmt[c](v)
                if c in fmt and v is not None
                else (f"{v:.4f}" if isinstance(v, float) else ("" if v is None else str(v)))
            )
        out.append("  ".join(cells))
    return "\n".join(out)


KOBBELT_COLUMNS = [
    "k",
    "conjectured",
    "lower",
    "upper",
    "width",
    "class",
    "paper_class",
    "paper_sharp",
    "cycle_bound",
    "verdict",
    "certificate",
    "seconds",
]


def kobbelt_table(a) -> int:
    from subdivstudio.analysis import kobbelt_conjecture as kc

    rows = kc.conjecture_table(a.k_max, verify=not a.no_verify, crosscheck_max=a.crosscheck)
    cols = KOBBELT_COLUMNS + (["polytope_lower", "polytope_upper"] if a.crosscheck else [])
    if a.json:
        print(dumps({"rows": rows, "summary": kc.summary(rows)}))
    elif a.csv:
        buf = io.StringIO()
        w = csv.DictWriter(buf, fieldnames=cols, extrasaction="ignore")
        w.writeheader()
        w.writerows(clean(rows))
        sys.stdout.write(buf.getvalue())
    else:
        f12 = lambda v: f"{v:.12f}"  # noqa: E731
        print(
            _table_text(
                rows,
                cols,
                {
                    "lower": f12,
                    "upper": f12,
                    "width": lambda v: f"{v:.1e}",
                    "polytope_lower": f12,
                    "polytope_upper": f12,
                    "cycle_bound": lambda v: f"{v:.6f}",
                    "seconds": lambda v: f"{v:.2f}",
                },
            )
        )
        print()
        print("\n".join(kc.summary(rows)))
    return 0


def mask_report(a) -> int:
    from subdivstudio.analysis import mask_analysis

    if not a.coeffs:
        raise ValueError("analyze mask needs the coefficients, e.g. `subdiv analyze mask 1,4,6,4,1 --offset -2`")
    from .cli import mask_scheme, param_values

    tol = {} if getattr(a, "sum_rule_tol", None) is None else {"tol": a.sum_rule_tol}
    s = mask_scheme(a.coeffs.strip(), a.offset, a.arity, param_values(a.param), **tol)
    if getattr(s, "arity", 2) != 2:
        from subdivstudio.analysis import mary_report

        rep = mary_report.report(s)
    else:
        rep = mask_analysis.report(s)
    if a.json:
        print(dumps(rep))
    else:
        for key, v in rep.items():
            if key != "basis_function":
                print(f"{key}: {clean(v)}")
    return 0


def estimate_report(a, params) -> int:
    from subdivstudio import schemes
    from subdivstudio.analysis import estimate

    rows = []
    ks = a.k if a.scheme in ("L", "C", "DD", "kappa") else [None]
    for k in ks:
        s = schemes.make(a.scheme, **params(a, k))
        e = estimate.estimate(s, levels=a.levels)
        row = {"scheme": s.name, "params": s.params, **e.as_dict()}
        if getattr(a, "polygons", False):
            row["over_polygons"] = estimate.estimate_range(s, levels=a.levels)
        if a.scheme == "kappa":  # kappa beside C, as the issue asks
            c = estimate.estimate(schemes.make("C", k=k), levels=a.levels)
            row["C_for_comparison"] = c.as_dict()
        rows.append(row)
    if a.json:
        print(dumps(rows))
    else:
        for r in rows:
            line = (
                f"{r['scheme']} {r['params']}: parametric {r['text']}"
                f", curvature rate {r['curvature_rate']:.3f} (spread {r['curvature_spread']:.3f})"
            )
            if "over_polygons" in r:
                g = r["over_polygons"]
                line += (
                    f"; over {len(g['seeds'])} test polygons: parametric {g['parametric_min']:.3f}.."
                    f"{g['parametric_max']:.3f}, curvature rate {g['curvature_rate_min']:.3f}.."
                    f"{g['curvature_rate_max']:.3f}"
                )
            if "C_for_comparison" in r:
                c = r["C_for_comparison"]
                line += f"   | C: parametric {c['text']}, curvature rate {c['curvature_rate']:.3f}"
            print(line)
    return 0


@contextmanager
def _alarm(what: str):
    """The time budget for analyses without cancel points (certify's exact arithmetic ran for minutes,
    C k = 8: 160 s, whatever SUBDIV_TIME_BUDGET said): SIGALRM raises TimeoutError in the main thread."""
    from .cli import time_budget

    budget = time_budget()
    if (
        not hasattr(signal, "setitimer")
        or threading.current_thread() is not threading.main_thread()
        or not 0 < budget < 1e9
    ):
        yield
        return

    def expired(signum, frame):
        raise TimeoutError(
            f"{what} did not finish within the time budget of {budget:g} s (SUBDIV_TIME_BUDGET); try a shorter scheme"
        )

    old = signal.signal(signal.SIGALRM, expired)
    signal.setitimer(signal.ITIMER_REAL, budget)
    try:
        yield
    finally:
        signal.setitimer(signal.ITIMER_REAL, 0)
        signal.signal(signal.SIGALRM, old)


def certify_report(a, params) -> int:
    """Exact-arithmetic Hölder intervals (analysis.certificates), e.g. --scheme C --k 0 1 2 3 4."""
    from subdivstudio import schemes
    from subdivstudio.analysis import certificates

    rows = []
    for k in a.k:
        s = schemes.make(a.scheme, **params(a, k))
        with _alarm(f"certify of {s!r}"):
            rows.append(
                {
                    "scheme": s.name,
                    "params": s.params,
                    **certificates.certify(s, engine=getattr(a, "engine", None)).as_dict(),
                }
            )
    if a.json:
        print(dumps(rows))
    else:
        for r in rows:
            print(
                f"{r['scheme']} {r['params']}: [{r['lower']:.12f}, {r['upper']:.12f}]  width "
                f"{r['width']:.1e}  {r['certificate']}  ({r['note']})"
            )
    return 0


def run(a, params) -> int:
    """Dispatch for the subcommands in HANDLED; ``params(a, k)`` is cli._params."""
    if a.what == "kobbelt-table1":
        return kobbelt_table(a)
    if a.what == "mask":
        return mask_report(a)
    if a.what == "certify":
        return certify_report(a, params)
    if a.what in _OPEN_QUESTIONS:
        from .cli_open_questions import run as open_questions

        return open_questions(a, params, dumps)
    return estimate_report(a, params)
