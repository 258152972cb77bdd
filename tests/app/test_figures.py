"""`subdiv figures` offscreen (no X server: DISPLAY removed), compared with stored references, plus the
figures' data against the papers' numbers."""

import csv
import os
import subprocess
import sys

import numpy as np
import pytest

from subdivstudio.app import figures
from subdivstudio.app.pipeline import OVERLAY_COLORS
from tests.app.images import assert_matches

PNG_ITEMS = [n for n in figures.FIGURES if "table" not in n]


@pytest.fixture(scope="module")
def figdir(tmp_path_factory):
    out = tmp_path_factory.mktemp("figures")
    env = {k: v for k, v in os.environ.items() if k not in ("DISPLAY", "WAYLAND_DISPLAY")}
    r = subprocess.run(
        [sys.executable, "-m", "subdivstudio", "figures", "--out", str(out)],
        env=env,
        capture_output=True,
        text=True,
        timeout=600,
    )
    assert r.returncode == 0, r.stderr
    return out


@pytest.mark.parametrize("name", PNG_ITEMS)
def test_figure_matches_reference(figdir, name):
    png, pdf = figdir / f"{name}.png", figdir / f"{name}.pdf"
    assert pdf.exists() and pdf.stat().st_size > 1000
    from PIL import Image

    assert Image.open(png).size[0] >= 1200
    assert_matches(png, f"figures/{name}")


def test_table1_csv_holds_the_papers_numbers(figdir):
    rows = list(csv.DictReader(open(figdir / "glr-table1.csv")))
    assert [int(r["k"]) for r in rows] == [0, 1, 2, 3, 4]
    assert [int(r["support"]) for r in rows] == [6, 9, 12, 15, 18]
    assert [float(r["paper_upper"]) for r in rows] == [2, 2.625, 3.239, 3.844, 4.441]
    assert [round(float(r["upper"]), 3) for r in rows] == [2, 2.625, 3.239, 3.844, 4.441]
    assert [float(r["theorem7"]) for r in rows] == [2, 2.541, 3.046, 3.524, 3.983]
    assert all(float(r["lower"]) >= float(r["paper_lower"]) for r in rows)
    assert all(r["certified"] == "True" for r in rows)
    assert "| k |" in (figdir / "glr-table1.md").read_text()
    kob = list(csv.DictReader(open(figdir / "kobbelt-table1.csv")))
    assert [int(r["k"]) for r in kob] == list(range(2, 12))
    assert [int(r["paper_class"]) for r in kob] == [2, 4, 5, 7, 8, 10, 11, 13, 14, 16]  # Kobbelt's Table 1
    assert [int(r["class"]) for r in kob] == [2, 4, 5, 7, 8, 10, 12, 13, 15, 16]
    assert all(r["certificate"] == "verified in exact arithmetic" and float(r["width"]) < 1e-9 for r in kob)
    assert [r["verdict"] for r in kob][:3] == ["holds", "holds", "disproved by the verified interval"]
    assert {r["verdict"] for r in kob[3:]} == {"disproved by the cycle bound"}


def test_figure6_data():
    d = figures.shrinkage_data()
    assert 1 - d["C"][8][1] < 0.01 and d["C"][8][0] == 1
    assert np.all(d["C"][8] > d["L"][8][: len(d["C"][8])] - 1e-15)


def test_figure10_curves_end_at_one():
    d = figures.smoothing_data(stages=200)
    ends = {name: v[-1] for name, v in d.items()}
    assert abs(ends["circle8"] - 1) < 1e-6 and abs(ends["arrow"] - 1) < 1e-2
    assert all(v[-1] <= v[0] for v in d.values())


def test_figure10_16gon_needs_more_than_100_stages():
    """The paper's Fig. 10 behaviour: the 16-gon settles (to 1e-3) only after more than 100 stages, the
    8- and 9-gons within 30."""
    d = figures.smoothing_data(stages=200)
    st = {name: figures.settling_stage(v) for name, v in d.items()}
    assert st["blob16"] > 100 and max(st["blob"], st["arrow"], st["circle8"]) < 30


def test_figure4_data_matches_supports():
    d = figures.effective_support_data(ks=range(4), taus=(0.0, 0.1))
    assert d["L"][0.0] == [2, 3, 4, 5] and d["C"][0.0] == [6, 9, 12, 15]
    assert all(c < l for c, l in zip(d["C"][0.1], d["L"][0.1]))


def test_limit_curves_of_figure7_keep_the_circle():
    (P, curves), *_ = figures.limit_curves("kappa", polygons=("circle8",), levels=5)
    for Q in curves.values():
        assert np.abs(np.linalg.norm(Q, axis=1) - 1).max() < 1e-5  # the example stores 6 digits


def test_panel_plots_for_kappa_and_variational():
    """The plot functions the studio's regularity panel can use: the estimate (any scheme) and the
    conjecture verdict (variational schemes)."""
    from matplotlib.figure import Figure
    from subdivstudio import schemes
    from subdivstudio.analysis import estimate, kobbelt_conjecture
    from subdivstudio.app import plots

    fig = Figure()
    ax1, ax2 = fig.subplots(1, 2)
    e = estimate.estimate(schemes.make("kappa", k=2), levels=9)
    plots.regularity_estimate(ax1, e, title="κ, k = 2")
    assert any("estimate 2.99" in t.get_text() or "estimate 3.00" in t.get_text() for t in ax1.get_legend().get_texts())
    rows = kobbelt_conjecture.conjecture_table(6, verify=False)
    plots.kobbelt_conjecture(ax2, rows, highlight=5)
    assert "disproved by the cycle bound" in ax2.get_title()


def pdf_content(path):
    """(raw bytes, the operators of every content stream): each stream zlib-decompressed as the PDF
    says (FlateDecode), the tokens counted."""
    import re
    import zlib

    raw = path.read_bytes()
    ops = {}
    for m in re.finditer(rb"<<(.*?)>>\s*stream\r?\n(.*?)\r?\nendstream", raw, re.S):
        body = zlib.decompress(m.group(2)) if b"/FlateDecode" in m.group(1) else m.group(2)
        for tok in body.split():
            ops[tok] = ops.get(tok, 0) + 1
    return raw, ops


@pytest.mark.parametrize("name", ["glr-fig2", "glr-fig5", "glr-fig7"])
def test_curve_figures_are_vector_pdfs(figdir, name):
    """Figures 2, 5, 7 in PDF are vector paths (VTK's export was one full-page raster image)."""
    import re

    raw, ops = pdf_content(figdir / f"{name}.pdf")
    assert re.search(rb"/Subtype\s*/Image", raw) is None  # no image XObject at all
    assert ops.get(b"S", 0) >= 3 * (1 + 4)  # 3 polygons and 4 curves each, stroked
    assert ops.get(b"m", 0) >= 15 and ops.get(b"l", 0) >= 1000  # ... as paths of many segments
    assert (figdir / f"{name}.pdf").stat().st_size < 200_000  # vector paths, not a raster


def test_curve_figure_draws_the_limit_curves():
    data = figures.limit_curves("C")
    fig = figures.curves_figure("C", data)
    for ax, (P, overlays) in zip(fig.axes, data):
        lines = ax.lines
        assert np.allclose(np.c_[lines[0].get_xdata(), lines[0].get_ydata()], np.vstack([P, P[:1]]))
        for line, k in zip(lines[2:], sorted(overlays)):
            Q = overlays[k]
            assert line.get_label() == f"k = {k}" and line.get_color() == OVERLAY_COLORS[k]
            assert np.array_equal(np.c_[line.get_xdata(), line.get_ydata()], np.vstack([Q, Q[:1]]))
        assert ax.get_aspect() == 1.0


def test_a_name_given_twice_is_made_once(tmp_path, monkeypatch):
    calls = []
    monkeypatch.setitem(figures.FIGURES, "glr-table1", lambda out: calls.append(out) or [out / "t.csv"])
    assert figures.make_figures(tmp_path, ["glr-table1", "glr-table1"], progress=False) == [tmp_path / "t.csv"]
    assert len(calls) == 1


@pytest.mark.parametrize("name", PNG_ITEMS)
def test_pdf_fonts_are_embedded_truetype(figdir, name):
    """Journals' PDF checkers reject Type 3 fonts (matplotlib's default): every font of every figure's
    PDF is an embedded TrueType font (Type 42: a /FontFile2 stream)."""
    import re

    raw = (figdir / f"{name}.pdf").read_bytes()
    subtypes = re.findall(rb"/Type\s*/Font\b.*?/Subtype\s*/(\w+)", raw, re.S)
    assert subtypes and b"Type3" not in subtypes, subtypes
    assert b"/FontFile2" in raw


def test_figures_in_a_pool_are_the_serial_files_byte_for_byte(tmp_path):
    """`subdiv figures --jobs 2` makes its items in two worker processes: the same files, the same bytes
    (PNG, PDF without a creation date, CSV, Markdown) and the same index as one process."""
    env = {k: v for k, v in os.environ.items() if k not in ("DISPLAY", "WAYLAND_DISPLAY")}
    items = ["glr-fig5", "glr-table1"]
    outs = {}
    for jobs in (1, 2):
        outs[jobs] = tmp_path / f"jobs{jobs}"
        r = subprocess.run(
            [
                sys.executable,
                "-m",
                "subdivstudio",
                "figures",
                "--out",
                str(outs[jobs]),
                "--only",
                *items,
                "--jobs",
                str(jobs),
            ],
            env=env,
            capture_output=True,
            text=True,
            timeout=300,
        )
        assert r.returncode == 0, r.stderr
    files = sorted(p.name for p in outs[1].iterdir())
    assert files == ["glr-fig5.pdf", "glr-fig5.png", "glr-table1.csv", "glr-table1.md", "index.json"]
    assert sorted(p.name for p in outs[2].iterdir()) == files
    for name in files:
        assert (outs[1] / name).read_bytes() == (outs[2] / name).read_bytes(), name


def test_the_pool_keeps_items_of_one_cache_together_and_refuses_bad_jobs(tmp_path):
    tasks = figures._tasks(list(figures.FIGURES))
    assert ("kobbelt-table1", "kobbelt-conjecture") in tasks and tasks[0] == ("kobbelt-table1", "kobbelt-conjecture")
    assert sorted(n for t in tasks for n in t) == sorted(figures.FIGURES)
    for bad, error in ((0, ValueError), (-1, ValueError), (1.5, TypeError), (True, TypeError)):
        with pytest.raises(error, match="jobs"):
            figures.make_figures(tmp_path, ["glr-fig5"], progress=False, jobs=bad)
