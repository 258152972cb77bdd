"""``python -m bench.report`` (``make perf-doc`` runs the benches first): the numbers of docs/performance.md
and of the README's performance line, written from the benches' results files (bench/results.py,
``build/bench/*.json``), each with the conditions it was measured under.

Each generated part sits between ``<!-- bench:NAME -->`` and ``<!-- /bench:NAME -->``; the text around
them is the page's own.  A part whose results file is missing is left as it is (and said so).
``--check`` writes nothing and exits 1 if a page is not what its results files would make."""

from __future__ import annotations

import json
import re
import sys

from bench.results import ROOT, folder

PAGES = (ROOT / "docs" / "performance.md", ROOT / "README.md")


def _s(x, digits=2) -> str:
    return "–" if x is None else f"{x:.{digits}f}"


def conditions(r: dict, command: str) -> str:
    libs = ", ".join(f"{k} {v}" for k, v in sorted(r.get("libraries", {}).items()))
    quiet = "a quiet machine" if r.get("quiet") else "**not a quiet machine**"
    return (
        f"`{command}` at commit `{r['commit']}`, {r['date']}: {r['cores']} cores ({r['cpu']}), 1-minute load "
        f"average {r['load_before']:.2f} as it started ({quiet}) and {r['load_after']:.2f} at its end; "
        f"Python {r['python']}, {libs}."
    )


BLOCKS = (
    ("quiet warm", "quiet, warm kernel cache"),
    ("quiet cold", "quiet, empty kernel cache"),
    ("busy warm", "beside {hogs} CPU-bound processes, warm"),
    ("busy cold", "beside {hogs} CPU-bound processes, empty cache"),
)


def starts(r: dict) -> str:
    rows = [
        "| starts | n | load | first interactive frame | CPU to it | every panel drawn "
        "| kernel switch: longest hold, all |",
        "|---|---|---|---|---|---|---|",
    ]
    for key, label in BLOCKS:
        b = r["blocks"].get(key)
        if b:
            rows.append(
                f"| {label.format(hogs=r['hogs'])} | {b['starts']} | {_s(b['load'])} | {_s(b['first_frame_s'])} s "
                f"| {_s(b['first_frame_cpu_s'])} s | {_s(b['panels_s'])} s "
                f"| {_s(b.get('switch_longest_ms'), 0)} ms, {_s(b['switch_stall_ms'], 0)} ms |"
            )
    goals = [
        f"- {g['what']} ≤ {g['limit_s']:g} s: {_s(g['median_s'])} s, **{'met' if g['met'] else 'not met'}**"
        for g in r["goals"]
    ]
    u = r["under_load"]
    goals.append(
        f"- {u['starts']} of {u['starts']} starts beside {r['hogs']} CPU-bound processes within {u['limit_s']:g} s, "
        f"the first on an empty cache: {u['within_limit']} of {u['starts']}, "
        f"**{'met' if u['within_limit'] == u['starts'] else 'not met'}**"
    )
    return "\n".join(
        [
            conditions(r, "make bench-starts"),
            "Medians, seconds from launch; the kernel switch holds the GUI thread at idle moments after every panel "
            "is drawn (its longest hold, and all of them summed).",
            "",
            *rows,
            "",
            *goals,
        ]
    )


def analyze(r: dict) -> str:
    return "\n".join(
        [
            conditions(r, "python -m bench.commands"),
            "",
            f"`{r['command']}`: median of {r['runs']} runs {_s(r['wall_s'])} s wall, {_s(r['cpu_s'])} s CPU "
            f"(load {_s(r['load'])}); goal ≤ {r['limit_s']:g} s on a quiet machine: "
            f"**{'met' if r['met'] else 'not met'}**.",
        ]
    )


def figures(r: dict) -> str:
    return "\n".join(
        [
            conditions(r, "python -m bench.commands"),
            "",
            f"`subdiv figures`, `--jobs 1` and `--jobs 2` alternated, {r['runs']} runs each (load {_s(r['load'])}):"
            f" serial {_s(r['serial_s'], 1)} s, two workers {_s(r['pool_s'], 1)} s, ratio **{_s(r['ratio'])}**; "
            f"goal ≤ {r['limit']:g} on 2 cores: **{'met' if r['met'] else 'not met'}**.",
        ]
    )


def summary(res: dict) -> str:
    """The README's one line."""
    parts = []
    s = res.get("starts")
    if s:
        warm, cold = s["blocks"].get("quiet warm", {}), s["blocks"].get("quiet cold", {})
        parts.append(
            f"the studio shows its first interactive frame {_s(warm.get('first_frame_s'))} s after launch "
            f"({_s(cold.get('first_frame_s'))} s on an empty kernel cache) and every panel after "
            f"{_s(warm.get('panels_s'))} s"
        )
    a = res.get("analyze")
    if a:
        parts.append(f"`subdiv analyze holder --scheme C --k 2 --json` answers in {_s(a['wall_s'])} s")
    f = res.get("figures")
    if f:
        parts.append(f"`subdiv figures` takes {_s(f['ratio'])} of its serial time on two cores")
    if not parts:
        return ""
    where = s or a or f
    return (
        "Measured by `make perf-doc` "
        f"(commit `{where['commit']}`, {where['date']}, {where['cores']} cores, load {where['load_before']:.2f}"
        f"{'' if where.get('quiet') else ', not quiet'}): "
        + "; ".join(parts)
        + " ([performance](docs/performance.md))."
    )


MAKERS = {"starts": starts, "analyze": analyze, "figures": figures}


def results() -> dict:
    out = {}
    for name in MAKERS:
        path = folder() / f"{name}.json"
        if path.exists():
            out[name] = json.loads(path.read_text())
    return out


def render(text: str, res: dict) -> tuple[str, list]:
    """``text`` with every generated part whose results exist rewritten; and the parts left as they were."""
    left = []

    def part(m):
        name = m.group(1)
        if name == "summary":
            body = summary(res)
        elif name in res:
            body = MAKERS[name](res[name])
        else:
            body = ""
        if not body:
            left.append(name)
            return m.group(0)
        return f"<!-- bench:{name} -->\n{body}\n<!-- /bench:{name} -->"

    return re.sub(r"<!-- bench:(\w+) -->\n.*?<!-- /bench:\1 -->", part, text, flags=re.S), left


def main(argv=None) -> int:
    argv = sys.argv[1:] if argv is None else argv
    res = results()
    stale = False
    for page in PAGES:
        old = page.read_text()
        new, left = render(old, res)
        for name in left:
            print(f"{page.name}: {name}: no results in {folder()} (left as it was)", file=sys.stderr)
        if new != old:
            stale = True
            if "--check" not in argv:
                page.write_text(new)
                print(f"wrote {page.relative_to(ROOT)}")
    return 1 if stale and "--check" in argv else 0


if __name__ == "__main__":
    sys.exit(main())
