"""bench/report.py writes docs/performance.md's and the README's numbers from the benches' results files
(bench/results.py), each with the conditions it was measured under; text outside the markers is kept,
a part without results is left as it is, and a second run changes nothing."""

import json

from bench import report, results
from tests.layout import ROOT

STARTED = {
    "commit": "abc1234",
    "date": "2026-12-18 19:00 UTC",
    "load_before": 0.42,
    "load_after": 0.9,
    "cores": 2,
    "cpu": "AMD EPYC",
    "python": "3.11.7",
    "libraries": {"numpy": "2.4.6", "vtk": "9.7.2"},
    "quiet": True,
}
STARTS = {
    **STARTED,
    "hogs": 2,
    "blocks": {
        "quiet warm": {
            "starts": 5,
            "load": 0.42,
            "first_frame_s": 1.31,
            "first_frame_cpu_s": 1.28,
            "panels_s": 2.41,
            "switch_stall_ms": 520.0,
            "switch_longest_ms": 131.0,
        },
        "quiet cold": {
            "starts": 3,
            "load": 0.5,
            "first_frame_s": 1.36,
            "first_frame_cpu_s": 1.3,
            "panels_s": 2.6,
            "switch_stall_ms": None,
            "switch_longest_ms": None,
        },
    },
    "goals": [
        {
            "what": "first frame, quiet, warm cache",
            "block": "quiet warm",
            "limit_s": 1.5,
            "median_s": 1.31,
            "cpu_s": 1.28,
            "met": True,
        },
        {
            "what": "every panel drawn beside them (warm)",
            "block": "busy warm",
            "limit_s": 8.0,
            "median_s": 8.5,
            "cpu_s": None,
            "met": False,
        },
    ],
    "under_load": {"starts": 20, "within_limit": 20, "limit_s": 30.0},
}
ANALYZE = {
    **STARTED,
    "load_before": 3.1,
    "quiet": False,
    "command": "subdiv analyze holder --scheme C --k 2 --json",
    "runs": 7,
    "load": 3.1,
    "wall_s": 0.71,
    "cpu_s": 0.66,
    "limit_s": 0.6,
    "met": False,
}

PAGE = """# A page
kept before
<!-- bench:starts -->
old numbers
<!-- /bench:starts -->
kept between
<!-- bench:figures -->
no figures run yet
<!-- /bench:figures -->
<!-- bench:analyze -->
x
<!-- /bench:analyze -->
<!-- bench:summary -->
y
<!-- /bench:summary -->
kept after
"""


def test_the_report_writes_each_part_from_its_results_with_their_conditions(tmp_path, monkeypatch):
    monkeypatch.setenv("SUBDIV_BENCH_RESULTS", str(tmp_path))
    for name, data in (("starts", STARTS), ("analyze", ANALYZE)):
        (tmp_path / f"{name}.json").write_text(json.dumps(data))
    res = report.results()
    assert set(res) == {"starts", "analyze"}
    text, left = report.render(PAGE, res)
    assert left == ["figures"] and "no figures run yet" in text  # no results: as it was
    for kept in ("# A page\nkept before\n", "kept between", "kept after\n"):
        assert kept in text
    assert "old numbers" not in text
    starts = text.split("<!-- bench:starts -->")[1].split("<!-- /bench:starts -->")[0]
    assert "`make bench-starts` at commit `abc1234`, 2026-12-18 19:00 UTC: 2 cores (AMD EPYC)" in starts
    assert "load average 0.42 as it started (a quiet machine) and 0.90 at its end" in starts
    assert "| quiet, warm kernel cache | 5 | 0.42 | 1.31 s | 1.28 s | 2.41 s | 131 ms, 520 ms |" in starts
    assert "first frame, quiet, warm cache ≤ 1.5 s: 1.31 s, **met**" in starts
    assert "every panel drawn beside them (warm) ≤ 8 s: 8.50 s, **not met**" in starts
    assert "20 of 20 starts beside 2 CPU-bound processes within 30 s" in starts
    analyze = text.split("<!-- bench:analyze -->")[1]
    assert "(**not a quiet machine**)" in analyze and "0.71 s wall, 0.66 s CPU" in analyze and "**not met**" in analyze
    summary = text.split("<!-- bench:summary -->")[1].split("<!-- /bench:summary -->")[0]
    assert "commit `abc1234`" in summary and "first interactive frame 1.31 s" in summary and "1.36 s" in summary
    assert "answers in 0.71 s" in summary
    assert report.render(text, res) == (text, ["figures"])  # a second run changes nothing


def test_the_pages_have_every_part_and_a_recorded_file_carries_its_conditions(tmp_path, monkeypatch):
    for page in report.PAGES:
        text = page.read_text()
        names = ("summary",) if page.name == "README.md" else tuple(report.MAKERS)
        for name in names:
            assert f"<!-- bench:{name} -->\n" in text and f"<!-- /bench:{name} -->" in text, (page, name)
    assert report.PAGES[0] == ROOT / "docs" / "performance.md"
    monkeypatch.setenv("SUBDIV_BENCH_RESULTS", str(tmp_path))
    path = results.record("analyze", {"wall_s": 0.5}, results.conditions())
    got = json.loads(path.read_text())
    assert got["wall_s"] == 0.5 and got["cores"] >= 1 and len(got["commit"]) >= 7
    assert {"date", "load_before", "load_after", "cpu", "python", "libraries", "quiet"} <= set(got)
    assert "numpy" in got["libraries"]
