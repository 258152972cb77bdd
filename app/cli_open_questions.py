"""``subdiv analyze open-ends | geometric | dd-table``: the papers' other open questions
(docs/open-ends.md, docs/kappa-geometric.md, docs/dd-hypothesis.md).  Registered by app/cli_analyze.py."""

from __future__ import annotations

import math

ANALYSES = {
    "open-ends": "smoothness of open-polygon limits at their ends against the closed exponent (measured)",
    "geometric": "geometric (arc-length) Hölder exponent of the limit curves over the test polygons (measured)",
    "dd-table": "Dubuc-Deslauriers hypothesis: certified exponent intervals for DD n, k and the k -> k+1 verdicts",
}


def add_options(name: str, p) -> None:
    """The options of ``name`` beyond the scheme options (added by cli_analyze for the first two)."""
    if name == "geometric":
        p.add_argument("--last-level", type=int, default=11, help="finest level (default 11)")
    if name == "dd-table":
        p.add_argument("--n-min", type=int, default=2, help="first n (default 2)")
        p.add_argument("--n-max", type=int, default=6, help="last n (default 6)")
        p.add_argument("--k-max", type=int, default=6, help="last k (default 6)")
        p.add_argument(
            "--exact-dimension",
            type=int,
            default=14,
            metavar="N",
            help="attempt the exact-arithmetic certificate up to this matrix dimension (0: none)",
        )


def _fmt(x) -> str:
    if isinstance(x, float):
        return "inf" if math.isinf(x) else f"{x:.6f}"
    return str(x)


def run(a, params, dumps) -> int:
    """Dispatch; ``params(a, k)`` is cli._params, ``dumps`` the strict JSON writer."""
    from subdivstudio import schemes

    if a.what == "dd-table":
        from subdivstudio.analysis import dd_hypothesis as dd

        if not 2 <= a.n_min <= a.n_max <= 8 or not 0 <= a.k_max <= 8:
            raise ValueError("dd-table needs 2 <= --n-min <= --n-max <= 8 and 0 <= --k-max <= 8")
        cells = dd.table(range(a.n_min, a.n_max + 1), range(0, a.k_max + 1), a.exact_dimension)
        verdict = dd.increases(cells)
        if a.json:
            print(dumps({"cells": [c.as_dict() for c in cells], "verdict": verdict}))
        else:
            print("n  k  lower  upper  C^n  certificate")
            for c in cells:
                print(f"{c.n}  {c.k}  {c.lower:.9f}  {c.upper:.9f}  C{c.continuity}  {c.certificate}")
            for n, steps in verdict.items():
                print(f"n = {n}: " + ", ".join(f"{k}->{k + 1} {v}" for k, v in steps.items()))
        return 0
    ks = a.k if a.scheme in ("L", "C", "DD", "kappa") else [None]
    rows = []
    for k in ks:
        s = schemes.make(a.scheme, **params(a, k))
        if a.what == "open-ends":
            from subdivstudio.analysis.open_ends import open_vs_closed

            rows.append(open_vs_closed(s))
        else:
            from subdivstudio.analysis.geometric import geometric_exponent

            rows.append(geometric_exponent(s, last=a.last_level).as_dict())
    if a.json:
        print(dumps(rows if len(rows) > 1 else rows[0]))
        return 0
    for r in rows:
        if a.what == "open-ends":
            print(
                f"{r['scheme']}: interior {_fmt(r['interior_lower'])} (C{r['interior_class']}), end "
                f"{_fmt(r['end_exponent'])} (decay route {_fmt(r['end_exponent_decay'])}), open limit "
                f"C{r['end_class']}: {r['verdict']}"
            )
        else:
            per = ", ".join(f"{k} {v:.4f}" for k, v in r["per_polygon"].items())
            print(
                f"{r['scheme']}: geometric exponent {r['low']:.4f} .. {r['high']:.4f} (trend "
                f"{r['largest_trend']:.4f}; {per}); measured"
            )
    return 0
