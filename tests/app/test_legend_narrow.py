"""A legend that hides data goes outside its axes; in a studio panel (260-300 px wide) beside them left
the axes 40 px wide with their tick labels overlapping: there it goes below the x label instead."""

from types import SimpleNamespace

import pytest

from subdivstudio.app import plots
from subdivstudio.app.qt.figure_view import render
from subdivstudio.app.qt.panels import PLOT_MIN


def estimate_plot(fig):
    """The regularity panel's plot for a kappa-scheme (its legend has four long entries)."""
    est = SimpleNamespace(
        rates={m: (min(m, 3.0), 0.01) for m in range(1, 10)},
        parametric=2.999,
        parametric_spread=0.0,
        curvature_rate=1.231,
        curvature_spread=0.004,
    )
    ref = SimpleNamespace(parametric=3.239, parametric_spread=0.0)
    plots.regularity_estimate(fig.subplots(), est, title="κ-scheme k=2: estimate", reference=("C-scheme k=2", ref))


def overlaps(a, b) -> bool:
    return a.x0 < b.x1 and b.x0 < a.x1 and a.y0 < b.y1 and b.y0 < a.y1


@pytest.mark.parametrize("size", [(PLOT_MIN[0], 330), (290, 420), (PLOT_MIN[0], 240)])
def test_a_long_legend_in_a_narrow_panel_goes_below_and_leaves_the_axes_their_width(size):
    fig, _, _ = render(estimate_plot, size, 1.0)
    ax = fig.axes[0]
    renderer = fig.canvas.get_renderer()
    legend = ax.get_legend().get_window_extent(renderer)
    assert ax.bbox.width >= 0.6 * fig.bbox.width, ax.bbox.width
    assert fig.bbox.x0 <= legend.x0 and legend.x1 <= fig.bbox.x1 and fig.bbox.y0 <= legend.y0
    assert legend.y1 <= ax.xaxis.get_tightbbox(renderer).y0  # under the x label, not on it
    assert not plots.hidden_points(ax, ax.get_legend())
    boxes = [
        t.get_window_extent(renderer)
        for t in ax.get_xticklabels()
        if t.get_visible()
        and t.get_text()
        and ax.bbox.x0 - 1
        <= t.get_window_extent(renderer).x0 + 0.5 * t.get_window_extent(renderer).width
        <= ax.bbox.x1 + 1
    ]
    assert len(boxes) >= 3
    assert not any(overlaps(a, b) for a, b in zip(boxes, boxes[1:]))  # "2.55.07.5"
    label = ax.yaxis.label.get_window_extent(renderer)
    assert fig.bbox.x0 <= label.x0 and fig.bbox.y0 <= label.y0 and label.y1 <= fig.bbox.y1


def test_a_wide_figure_still_puts_the_legend_beside_its_axes():
    fig, _, _ = render(estimate_plot, (700, 300), 1.0)
    ax = fig.axes[0]
    legend = ax.get_legend().get_window_extent(fig.canvas.get_renderer())
    assert legend.x0 >= ax.bbox.x1 and legend.x1 <= fig.bbox.x1


def test_in_a_plot_too_small_for_the_legend_outside_the_axes_keep_their_size():
    fig, _, _ = render(estimate_plot, (PLOT_MIN[0], PLOT_MIN[1]), 1.0)  # the least panel plot
    ax = fig.axes[0]
    assert ax.bbox.width >= 0.6 * fig.bbox.width and ax.bbox.height >= 0.3 * fig.bbox.height
    legend = ax.get_legend().get_window_extent(fig.canvas.get_renderer())
    assert ax.bbox.x0 <= legend.x0 and legend.x1 <= ax.bbox.x1 + 1  # inside: nowhere else fits
