"""What a referee checks in the exported figures, read back from the figure that was saved and from the
PNG written: legends, unbroken lines, text inside the canvas and clear of other text, fonts a journal's
PDF checker accepts, real sub- and superscripts."""

import re

import numpy as np
import pytest
from PIL import Image

from subdivstudio.app import figures
from subdivstudio.app.pipeline import OVERLAY_COLORS


PNG_ITEMS = [n for n in figures.FIGURES if "table" not in n]


@pytest.fixture(scope="module")
def made(tmp_path_factory):
    """{name: {suffix: (figure, path, savefig keywords)}}: every matplotlib figure each figure function
    saved, made once for the module."""
    out, log = tmp_path_factory.mktemp("figures"), {}
    real = figures.save_figure

    def record(fig, path, **kw):
        log.setdefault(path.name.rsplit(".", 1)[0], {})[path.suffix] = (fig, path, kw)
        return real(fig, path, **kw)

    with pytest.MonkeyPatch.context() as mp:
        mp.setattr(figures, "save_figure", record)
        for name in PNG_ITEMS:
            figures.FIGURES[name](out)
    return log


def drawn_texts(fig):
    """Every text the figure draws: figure texts (the suptitle), each Axes' titles, axis labels, the
    labels of the ticks inside the view, its texts and annotations, its legend's texts."""
    out = list(fig.texts)
    for ax in fig.axes:
        out += [ax.title, ax._left_title, ax._right_title, ax.xaxis.label, ax.yaxis.label] + list(ax.texts)
        if ax.axison:
            for axis in (ax.xaxis, ax.yaxis):
                lo, hi = sorted(axis.get_view_interval())
                eps = 1e-9 * max(abs(lo), abs(hi), 1)
                for tick in axis.get_major_ticks() + axis.get_minor_ticks():
                    if lo - eps <= tick.get_loc() <= hi + eps and tick.get_visible():
                        out += [t for t in (tick.label1, tick.label2) if t.get_visible()]
        if ax.get_legend() is not None:
            out += list(ax.get_legend().get_texts())
    return list({id(t): t for t in out if t.get_visible() and t.get_text().strip()}.values())


def png_mapper(fig, kw, png):
    """display coordinates of ``fig`` at the PNG's dpi -> (column, row) of the PNG saved with ``kw``: the
    figure was saved last as that PNG, whole (no crop), so its layout is the PNG's; checks the PNG's size."""
    from matplotlib.backends.backend_agg import FigureCanvasAgg

    assert "bbox_inches" not in kw
    fig.set_dpi(kw["dpi"])
    FigureCanvasAgg(fig)
    img = np.asarray(Image.open(png).convert("RGB")).astype(int)
    assert img.shape[:2] == (round(fig.bbox.height), round(fig.bbox.width))
    return img, lambda xy: np.c_[xy[:, 0], img.shape[0] - xy[:, 1]]


def along(display_xy, step=0.5):
    """Points every ``step`` pixels along a polyline in display coordinates."""
    out = [display_xy[:1]]
    for a, b in zip(display_xy[:-1], display_xy[1:]):
        n = max(1, int(np.ceil(np.hypot(*(b - a)) / step)))
        out.append(a + (b - a) * np.arange(1, n + 1)[:, None] / n)
    return np.vstack(out)


@pytest.mark.parametrize("name", ["glr-fig2", "glr-fig5", "glr-fig7"])
def test_curve_figure_png_has_the_legend_and_unbroken_lines(made, name):
    """Figures 2, 5, 7: the PNG is drawn from the figure the PDF is, with the legend k = 0, 2, 4, 8 in
    the paper's colours (the PNG had none), and every pixel along every curve is ink (the PNG's lines had
    1-pixel gaps)."""
    log = made[name]
    assert set(log) == {".png", ".pdf"} and log[".png"][0] is log[".pdf"][0]
    fig, png, kw = log[".png"]
    legend = fig.axes[-1].get_legend()
    assert [t.get_text() for t in legend.get_texts()] == [f"k = {k}" for k in OVERLAY_COLORS]
    assert [h.get_color() for h in legend.legend_handles] == list(OVERLAY_COLORS.values())
    img, to_px = png_mapper(fig, kw, png)
    for h, color in zip(legend.legend_handles, OVERLAY_COLORS.values()):  # the samples are in the PNG
        c, r = to_px(h.get_transform().transform(np.c_[h.get_xdata(), h.get_ydata()]).mean(axis=0)[None])[0]
        want = np.array([int(color[i : i + 2], 16) for i in (1, 3, 5)])
        r, c = int(r), int(c)
        near = img[r - 1 : r + 2, c - 1 : c + 2].reshape(-1, 3)  # Agg snaps a thin line to whole pixels
        assert np.abs(near - want).max(axis=1).min() < 40, (color, near)
    assert_unbroken(name, img, to_px, [ln for ax in fig.axes for ln in ax.lines if ln.get_label().startswith("k = ")])


def assert_unbroken(name, img, to_px, lines):
    """Every pixel along each of ``lines`` is ink in the PNG (no gap)."""
    assert lines
    for line in lines:
        xy = along(line.get_transform().transform(np.c_[line.get_xdata(), line.get_ydata()]))
        cr = np.floor(to_px(xy)).astype(int)
        blank = img[cr[:, 1], cr[:, 0]].min(axis=1) > 200
        assert not blank.any(), f"{name}: {blank.sum()} blank pixels along {line.get_label()}"


def test_figure9_combs_are_vector_paths_of_the_comb(made):
    """Figure 9's combs: vector paths in the PDF (they were VTK screenshots: a raster image, with llvmpipe's
    gaps in the wide curve), the envelope through analysis.curves.comb's tips at one scale for the four k,
    a tooth every COMB_EVERY points, and the curve unbroken in the PNG."""
    from matplotlib.collections import LineCollection
    from subdivstudio import schemes
    from subdivstudio.analysis import curves
    from subdivstudio.app.session_io import examples

    fig, png, kw = made["glr-fig9"][".png"]
    raw = made["glr-fig9"][".pdf"][1].read_bytes()
    assert re.search(rb"/Subtype\s*/Image", raw) is None
    P, closed = examples()["blob"]
    combs = [ax for ax in fig.axes if any(ln.get_label() == "comb" for ln in ax.lines)]
    assert len(combs) == 4 and len({(ax.get_xlim(), ax.get_ylim()) for ax in combs}) == 1
    scales = set()
    for k, ax in enumerate(combs):
        Q = schemes.make("kappa", k=k).subdivide(P, levels=6, closed=closed)
        env = next(ln for ln in ax.lines if ln.get_label() == "comb")
        tips = np.c_[env.get_xdata(), env.get_ydata()][:-1]
        base, unit = curves.comb(Q, closed=closed, scale=1.0)
        scale = np.median(np.linalg.norm(tips - base, axis=1) / np.linalg.norm(unit - base, axis=1))
        scales.add(round(scale, 9))
        assert np.allclose(tips, curves.comb(Q, closed=closed, scale=scale)[1], atol=1e-9)
        (teeth,) = [c for c in ax.collections if isinstance(c, LineCollection)]
        segs = np.array(teeth.get_segments())
        assert len(segs) == len(Q) // figures.COMB_EVERY and np.allclose(segs[:, 0], Q[:: figures.COMB_EVERY])
    assert len(scales) == 1
    img, to_px = png_mapper(fig, kw, png)
    assert_unbroken("glr-fig9", img, to_px, [ln for ax in combs for ln in ax.lines if ln.get_label() == "curve"])


@pytest.mark.parametrize("name", PNG_ITEMS)
def test_no_plain_text_markup(made, name):
    """Sub- and superscripts are typeset (mathtext), never printed as '^' or '_' ('|λ₁|^k', 'S_L',
    'C^(2k−2)', 'E_k', 'log₂(1 + 3^k)' were)."""
    for t in drawn_texts(made[name][".png"][0]):
        outside_math = re.sub(r"\$[^$]*\$", "", t.get_text())
        assert not re.search(r"[\^_]", outside_math), f"{name}: {t.get_text()!r}"


@pytest.mark.parametrize("name", ["glr-fig4", "glr-fig6"])
def test_smoothing_stage_axes_have_whole_number_ticks(made, name):
    """k counts smoothing stages: its tick labels are whole numbers (Figure 6 had 2.5, 7.5, ...)."""
    fig = made[name][".png"][0]
    for ax in fig.axes:
        labels = [t.get_text() for t in drawn_texts(fig) if t in ax.xaxis.get_ticklabels()]
        assert labels and all(re.fullmatch(r"[0-9]+", s) for s in labels), labels


@pytest.mark.parametrize("name", PNG_ITEMS)
def test_made_at_print_size_with_readable_text(made, name):
    """Each figure is at most a two-column page's text width (7 in) as saved, PNG and PDF, so it is never
    scaled down on the page, and no text is under MIN_PT."""
    fig, png, kw = made[name][".png"]
    assert kw["dpi"] >= 300 and Image.open(png).width <= figures.TEXT_WIDTH * kw["dpi"]
    box = re.search(rb"/MediaBox\s*\[\s*([\d.]+)\s+([\d.]+)\s+([\d.]+)", made[name][".pdf"][1].read_bytes())
    assert float(box.group(3)) - float(box.group(1)) <= figures.TEXT_WIDTH * 72
    sizes = {t.get_text(): t.get_fontsize() for t in drawn_texts(fig)}
    assert min(sizes.values()) >= figures.MIN_PT, sorted(sizes.items(), key=lambda kv: kv[1])[:3]


@pytest.mark.parametrize("name", PNG_ITEMS)
def test_text_inside_the_figure_and_clear_of_text_and_data(made, name):
    """As saved: every text inside the figure's own canvas (Figure 10's last title ran past it), no two
    texts overlapping, each Axes' texts inside its Axes and over none of its lines, and no legend over
    data (Figure 6's legend was placed before the layout changed and sat on the n = 16 curve)."""
    from subdivstudio.app import plots

    fig, png, kw = made[name][".png"]
    img, to_px = png_mapper(fig, kw, png)  # lays the figure out as saved
    renderer = fig.canvas.get_renderer()
    texts = drawn_texts(fig)
    boxes = [t.get_window_extent(renderer) for t in texts]
    W, H = fig.bbox.width, fig.bbox.height
    for t, b in zip(texts, boxes):
        assert b.x0 >= -0.5 and b.y0 >= -0.5 and b.x1 <= W + 0.5 and b.y1 <= H + 0.5, (t.get_text(), b, W, H)
    for i in range(len(texts)):
        for j in range(i + 1, len(texts)):
            assert not boxes[i].overlaps(boxes[j]), (texts[i].get_text(), texts[j].get_text())
    for ax in fig.axes:
        frame = ax.get_window_extent(renderer)
        for t in ax.texts:
            b = t.get_window_extent(renderer)
            assert frame.x0 <= b.x0 and b.x1 <= frame.x1 and frame.y0 <= b.y0 and b.y1 <= frame.y1, t.get_text()
            under = [ln.get_label() for ln in ax.lines if plots.points_in(b, plots.line_points(ln))]
            assert not under, (t.get_text(), under)
        if ax.get_legend() is not None:
            assert plots.hidden_points(ax, ax.get_legend()) == 0, (name, ax.get_title())


@pytest.mark.parametrize("name, family", [("glr-fig1", "L"), ("glr-fig3", "C")])
def test_basis_functions_on_one_axis_covering_every_support(made, name, family):
    """Figures 1 and 3 compare the basis functions of k = 0..3: one u range for the four panels (it was
    each panel's own, so a wider function was drawn narrower), and it shows each function wherever it is
    not zero."""
    from subdivstudio import schemes
    from subdivstudio.analysis import basis

    axs = made[name][".png"][0].axes
    assert len(axs) == 4 and len({ax.get_xlim() for ax in axs}) == 1
    lo, hi = axs[0].get_xlim()
    for k in range(4):
        u, phi = basis.basis_function(schemes.make(family, k=k), levels=10)
        assert lo < u[phi != 0].min() and u[phi != 0].max() < hi
