"""What a referee checks in the exported figures, read back from the figure that was saved and from the
PNG written: legends, unbroken lines, text inside the canvas and clear of other text, fonts a journal's
PDF checker accepts, real sub- and superscripts."""
import re

import numpy as np
import pytest
from matplotlib import rcParams
from PIL import Image

from subdivstudio.app import figures
from subdivstudio.app.pipeline import OVERLAY_COLORS


@pytest.fixture
def saved(monkeypatch, tmp_path):
    """make(name) -> {suffix: (figure, path)}: every matplotlib figure the figure function saved."""
    real = figures.save_figure

    def record(fig, path, **kw):
        log[path.suffix] = (fig, path, kw)
        return real(fig, path, **kw)
    monkeypatch.setattr(figures, "save_figure", record)

    def make(name):
        log.clear()
        figures.FIGURES[name](tmp_path)
        return dict(log)
    log = {}
    return make


def png_mapper(fig, kw, png):
    """display coordinates of ``fig`` at the PNG's dpi -> (column, row) of the PNG saved with ``kw``
    (the tight crop as savefig computes it); checks that the PNG has the predicted size."""
    from matplotlib.backends.backend_agg import FigureCanvasAgg
    dpi = kw["dpi"]
    fig.set_dpi(dpi)
    renderer = FigureCanvasAgg(fig).get_renderer()
    fig.draw(renderer)
    bb = fig.get_tightbbox(renderer).padded(rcParams["savefig.pad_inches"])
    img = np.asarray(Image.open(png).convert("RGB")).astype(int)
    assert abs(img.shape[1] - bb.width * dpi) <= 1 and abs(img.shape[0] - bb.height * dpi) <= 1
    return img, lambda xy: np.c_[xy[:, 0] - bb.x0 * dpi, img.shape[0] - (xy[:, 1] - bb.y0 * dpi)]


def along(display_xy, step=0.5):
    """Points every ``step`` pixels along a polyline in display coordinates."""
    out = [display_xy[:1]]
    for a, b in zip(display_xy[:-1], display_xy[1:]):
        n = max(1, int(np.ceil(np.hypot(*(b - a)) / step)))
        out.append(a + (b - a) * np.arange(1, n + 1)[:, None] / n)
    return np.vstack(out)


@pytest.mark.parametrize("name, family", [("glr-fig2", "L"), ("glr-fig5", "C"), ("glr-fig7", "kappa")])
def test_curve_figure_png_has_the_legend_and_unbroken_lines(saved, name, family):
    """Figures 2, 5, 7: the PNG is drawn from the figure the PDF is, with the legend k = 0, 2, 4, 8 in
    the paper's colours (the PNG had none), and every pixel along every curve is ink (the PNG's lines had
    1-pixel gaps)."""
    log = saved(name)
    assert set(log) == {".png", ".pdf"} and log[".png"][0] is log[".pdf"][0]
    fig, png, kw = log[".png"]
    legend = fig.axes[-1].get_legend()
    assert [t.get_text() for t in legend.get_texts()] == [f"k = {k}" for k in OVERLAY_COLORS]
    assert [h.get_color() for h in legend.legend_handles] == list(OVERLAY_COLORS.values())
    img, to_px = png_mapper(fig, kw, png)
    for h, color in zip(legend.legend_handles, OVERLAY_COLORS.values()):       # the samples are in the PNG
        c, r = to_px(h.get_transform().transform(np.c_[h.get_xdata(), h.get_ydata()]).mean(axis=0)[None])[0]
        want = np.array([int(color[i:i + 2], 16) for i in (1, 3, 5)])
        r, c = int(r), int(c)
        near = img[r - 1:r + 2, c - 1:c + 2].reshape(-1, 3)       # Agg snaps a thin line to whole pixels
        assert np.abs(near - want).max(axis=1).min() < 40, (color, near)
    for ax in fig.axes:
        for line in ax.lines:
            if not line.get_label().startswith("k = "):
                continue
            xy = along(line.get_transform().transform(np.c_[line.get_xdata(), line.get_ydata()]))
            cr = np.floor(to_px(xy)).astype(int)
            px = img[cr[:, 1], cr[:, 0]]
            blank = px.min(axis=1) > 200
            assert not blank.any(), f"{name}: {blank.sum()} blank pixels along {line.get_label()}"
