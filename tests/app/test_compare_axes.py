"""The Compare schemes panel: before "compare with" is ticked (as it opens) the current scheme's κ(s)
has its own numbered κ axis (the message axes beside it do not share it); with a second curve the two
plots share one κ scale."""

from .window_helpers import WAIT, settle, win  # noqa: F401 - the fixture


def visible_tick_labels(ax):
    ax.figure.canvas.draw()
    return [t.get_text() for t in ax.get_yticklabels() if t.get_visible() and t.get_text()]


def test_this_scheme_has_its_kappa_values_before_and_with_a_comparison(win, qtbot):
    settle(qtbot, win)
    panel = win.panels["ComparePanel"]
    win.docks["ComparePanel"].raise_()
    qtbot.waitUntil(lambda: panel.figure is not None and panel.figure_results is win.results, timeout=WAIT)
    a, b = panel.figure.axes
    assert a.get_title() == "this scheme" and len(a.lines) > 0 and len(b.lines) == 0
    assert len(visible_tick_labels(a)) >= 2  # κ values to read
    panel.enabled.setChecked(True)
    qtbot.waitUntil(
        lambda: panel.figure is not None and len(panel.figure.axes) == 2 and len(panel.figure.axes[1].lines) > 0,
        timeout=WAIT,
    )
    a, b = panel.figure.axes
    assert a.get_shared_y_axes().joined(a, b)  # one κ scale for both curves
    assert len(visible_tick_labels(a)) >= 2 and visible_tick_labels(b) == []
