"""The basis panel's effective-support labels σ(τ) lie clear of the curve (they were anchored at the
band's edge at height τ, which is on the basis function by the definition of σ, so the curve ran through
their text), at the studio's panel size and in a narrow one."""

import pytest

pytest.importorskip("pytestqt")
from subdivstudio.app.plots import hidden_points  # noqa: E402
from tests.app.window_helpers import settle, win  # noqa: E402,F401


def test_the_support_labels_hide_no_part_of_the_basis_function(win, qtbot):
    panel = win.panels["BasisPanel"]
    settle(qtbot, win)
    qtbot.waitUntil(lambda: panel.figure_results is win.results)
    for size in ((panel.view.width(), panel.view.height()), (260, 150)):
        fig, _, _ = panel.render_figure(win.results, panel.snapshot(), size, 1.0)
        ax = fig.axes[0]
        labels = [t for t in ax.texts if t.get_text().strip().startswith("σ(")]
        assert len(labels) == 2, [t.get_text() for t in ax.texts]  # σ(0.1) and σ(0.01)
        for t in labels:
            assert hidden_points(ax, t) == 0, (size, t.get_text())
            box, frame = t.get_window_extent(), ax.get_window_extent()
            assert frame.x0 <= box.x0 and box.x1 <= frame.x1 and frame.y0 <= box.y0 and box.y1 <= frame.y1
