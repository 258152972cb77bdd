"""``subdiv``: the command line.  studio · figures · render · refine · analyze."""
from __future__ import annotations

import argparse
import json
import os
import sys
from pathlib import Path


class _Parser(argparse.ArgumentParser):
    def error(self, message):            # one clear line, non-zero exit
        sys.stderr.write(f"{self.prog}: error: {message} (see --help)\n")
        sys.exit(2)


def _scheme_args(p):
    p.add_argument("--scheme", required=True, help="L, C, DD, kappa, variational or implicit")
    p.add_argument("--n", type=int, help="DD: the 2n-point rule")
    p.add_argument("--order", type=int, help="variational: minimize the order-th differences")
    p.add_argument("--window", type=int, help="variational: local scheme over 2r+2 points")
    p.add_argument("--beta", type=float, nargs="+", help="implicit: beta_-k .. beta_k")


def _params(a, k=None):
    params = {}
    if a.scheme in ("L", "C", "DD", "kappa"):
        params["k"] = a.k if k is None else k
    for key in ("n", "order", "window", "beta"):
        v = getattr(a, key, None)
        if v is not None:
            params[key] = v
    return params


def build_parser() -> argparse.ArgumentParser:
    p = _Parser(prog="subdiv", description="Subdivision Studio: a laboratory for univariate subdivision schemes")
    sub = p.add_subparsers(dest="command", required=True, parser_class=_Parser)

    st = sub.add_parser("studio", help="open the desktop app")
    st.add_argument("session", nargs="?", help="a session (.json); default: resources/default_session.json")
    st.add_argument("--screenshot", metavar="PNG", help="render, save a grab of the whole window, exit")

    fg = sub.add_parser("figures", help="regenerate the papers' figures and tables offscreen")
    fg.add_argument("--out", required=True, help="output folder")
    fg.add_argument("--only", nargs="+", metavar="NAME", help="only these (e.g. glr-fig2 glr-table1)")

    rd = sub.add_parser("render", help="render a session's viewport offscreen to PNG")
    rd.add_argument("session")
    rd.add_argument("-o", "--output", required=True)
    rd.add_argument("--size", default="1200x900", help="WIDTHxHEIGHT in pixels (default 1200x900)")

    rf = sub.add_parser("refine", help="subdivide a polygon from CSV; write CSV, VTP or JSON")
    _scheme_args(rf)
    rf.add_argument("--k", type=int, default=0, help="smoothing stages (L, C, DD, kappa)")
    rf.add_argument("--levels", type=int, default=6)
    rf.add_argument("--open", action="store_true", help="treat the polygon as open")
    rf.add_argument("input", help="points CSV: x,y[,z] per line")
    rf.add_argument("-o", "--output", required=True, help=".csv, .vtp or .json")

    an = sub.add_parser("analyze", help="analyses for scripts")
    an.add_argument("what", choices=["holder", "support", "shrinkage", "table1", "kobbelt-table1", "mask",
                                     "estimate", "certify"])
    an.add_argument("--scheme", default="C")
    an.add_argument("--k", type=int, nargs="+", default=[0])
    an.add_argument("--n", type=int)
    an.add_argument("--order", type=int)
    an.add_argument("--window", type=int)
    an.add_argument("--beta", type=float, nargs="+")
    an.add_argument("--polygon", type=int, default=8, help="shrinkage: number of points of the n-gon")
    an.add_argument("--json", action="store_true")
    from .cli_analyze import add_arguments
    add_arguments(an)
    return p


def _fail(msg: str) -> int:
    sys.stderr.write(f"subdiv: error: {msg}\n")
    return 1


def cmd_refine(a) -> int:
    import numpy as np
    from subdivstudio import schemes
    from .session_io import read_points_csv, write_points_csv, write_vtp, atomic_write
    from subdivstudio.analysis import curves
    P = read_points_csv(a.input)
    s = schemes.make(a.scheme, **_params(a))
    closed = not a.open
    Q = s.subdivide(P, levels=a.levels, closed=closed)
    out = Path(a.output)
    if out.suffix == ".csv":
        write_points_csv(out, Q)
    elif out.suffix == ".vtp":
        scal = {"curvature": curves.curvature(Q, closed)} if Q.shape[1] in (2, 3) else {}
        write_vtp(out, Q, closed, scal)
    elif out.suffix == ".json":
        atomic_write(out, json.dumps({"scheme": {"name": s.name, "params": s.params}, "levels": a.levels,
                                      "closed": closed, "points": np.asarray(Q).tolist()}))
    else:
        return _fail(f"output must end in .csv, .vtp or .json, got {out.name!r}")
    print(f"{len(P)} -> {len(Q)} points, written to {out}")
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
            print(json.dumps(rows, indent=1))
        else:
            cols = list(rows[0])
            print("\t".join(cols))
            for r in rows:
                print("\t".join(f"{r[c]:.4f}" if isinstance(r[c], float) else str(r[c]) for c in cols))
        return 0
    ks = a.k if a.scheme in ("L", "C", "DD", "kappa") else [None]
    rows = []
    from tqdm import tqdm
    for k in tqdm(ks, desc=a.what, disable=a.json or len(ks) < 2, file=sys.stderr):
        s = schemes.make(a.scheme, **_params(a, k))
        row = {"scheme": s.name, "params": s.params}
        if a.what == "holder":
            row.update(regularity.holder(s).as_dict())
        elif a.what == "support":
            row.update({"support": basis.support_width(s),
                        **{f"sigma({t})": basis.effective_support(s, t) for t in (0.001, 0.01, 0.1)}})
        else:
            row.update({"n": a.polygon, "lambda1": shrinkage.subdominant(s, a.polygon),
                        "lambda1^k": shrinkage.stage_shrinkage(s, a.polygon)})
        rows.append(row)
    if a.json:
        print(json.dumps(rows, indent=1))
    else:
        for r in rows:
            extra = {k: v for k, v in r.items() if k not in ("scheme", "params", "notes", "smp")}
            text = "  ".join(f"{k}={v:.6g}" if isinstance(v, float) else f"{k}={v}" for k, v in extra.items())
            print(f"{r['scheme']} {r['params']}: {text}")
    return 0


def cmd_render(a) -> int:
    from .render import render_session, session_from_state
    from .session_io import read_session
    try:
        w, h = (int(x) for x in a.size.lower().split("x"))
    except ValueError:
        return _fail(f"--size must be WIDTHxHEIGHT, got {a.size!r}")
    render_session(session_from_state(read_session(a.session)), a.output, (w, h))
    print(f"rendered {a.session} to {a.output}")
    return 0


def has_display() -> bool:
    return bool(os.environ.get("DISPLAY") or os.environ.get("WAYLAND_DISPLAY")) or sys.platform in ("win32", "darwin")


NO_DISPLAY = 3


def cmd_studio(a) -> int:
    if not has_display():
        _fail("no display (DISPLAY is not set): the studio needs a screen. Instead: "
                     "`xvfb-run -a subdiv studio --screenshot shot.png` grabs the window under a virtual X "
                     "server, `subdiv render SESSION -o view.png` renders offscreen, `subdiv figures --out DIR` "
                     "makes the papers' figures")
        return NO_DISPLAY
    from .qt.main_window import run
    return run(a.session, screenshot=a.screenshot)


def main(argv=None) -> int:
    a = build_parser().parse_args(argv)
    from .session_io import SessionError
    try:
        if a.command == "figures":
            from .figures import make_figures
            paths = make_figures(a.out, a.only)
            print(f"wrote {len(paths)} files to {a.out}")
            return 0
        return {"refine": cmd_refine, "analyze": cmd_analyze, "render": cmd_render,
                "studio": cmd_studio}[a.command](a)
    except (ValueError, SessionError) as exc:
        return _fail(str(exc))


if __name__ == "__main__":
    sys.exit(main())
