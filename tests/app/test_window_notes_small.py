"""The regularity panel's notes under its plot in a small window: never drawn over the plot, never cut
(at the window's minimum size the variational scheme's notes need more height than the plot leaves
them)."""

import pytest

pytest.importorskip("pytestqt")
from qtpy.QtCore import QEvent, QObject  # noqa: E402
from qtpy.QtWidgets import QApplication  # noqa: E402

from subdivstudio.app.qt.panels import PLOT_MIN  # noqa: E402
from tests.app.window_helpers import select, settle, win  # noqa: E402,F401


def below_the_plot(panel):
    """The panel's child that holds the notes label (the label itself, or what it is in)."""
    w = panel.method
    while w.parentWidget() is not panel:
        w = w.parentWidget()
    return w


def test_the_notes_stay_under_the_plot_and_all_of_them_can_be_read(win, qtbot):
    select(win.scheme_panel.family, "variational")
    win.resize(1, 1)  # the window's least size
    settle(qtbot, win, 300)
    panel = win.panels["RegularityPanel"]
    win.docks["RegularityPanel"].raise_()
    settle(qtbot, win, 300)
    qtbot.waitUntil(lambda: panel.holder is not None, timeout=60000)
    settle(qtbot, win, 300)
    QApplication.processEvents()
    label, view = panel.method, panel.view
    assert "invariant polytope" in label.text().replace("\u200b", "")
    assert view.height() >= PLOT_MIN[1]
    holder = below_the_plot(panel)
    assert holder.geometry().top() > view.geometry().bottom()
    assert holder.geometry().bottom() <= panel.height()
    assert label.height() >= label.heightForWidth(label.width())  # all of the text laid out ...
    if holder is not label and holder.height() < label.height():  # ... and scrolled to when cut
        bar = holder.verticalScrollBar()
        assert bar.isVisible() and bar.maximum() >= label.height() - holder.viewport().height()
    assert holder.height() >= min(label.height(), 3 * label.fontMetrics().lineSpacing())


def test_in_a_roomy_window_the_notes_take_the_height_they_need(win, qtbot):
    select(win.scheme_panel.family, "variational")
    panel = win.panels["RegularityPanel"]
    win.docks["RegularityPanel"].raise_()
    settle(qtbot, win, 300)
    qtbot.waitUntil(lambda: panel.holder is not None, timeout=60000)
    settle(qtbot, win, 300)
    label = panel.method
    holder = below_the_plot(panel)
    assert holder.height() >= label.heightForWidth(label.width())  # no scrolling when there is room
    assert holder.geometry().top() > panel.view.geometry().bottom()


class Resizes(QObject):
    """Counts the resize events a widget receives."""

    def __init__(self, widget):
        super().__init__(widget)
        self.count = 0
        widget.installEventFilter(self)

    def eventFilter(self, obj, event):
        if event.type() == QEvent.Resize:
            self.count += 1
        return False


@pytest.mark.parametrize("size", [None, (1100, 700), (1, 1)])
def test_an_idle_window_lays_the_notes_out_once(win, qtbot, size):
    """The notes' height follows the area's width, not its viewport's (which narrows while the scroll
    bar shows): a hint that followed the viewport made the area grow and shrink by turns, hundreds of
    layouts a second, in a window nobody touched."""
    if size is not None:  # the default session: the kappa-scheme's estimate, notes of five lines
        win.resize(*size)
    panel = win.panels["RegularityPanel"]
    win.docks["RegularityPanel"].raise_()
    qtbot.waitUntil(lambda: "estimated" in panel.method.text() and panel.figure is not None, timeout=60000)
    settle(qtbot, win, 500)
    counter = Resizes(panel.notes_area)
    qtbot.wait(600)
    assert counter.count <= 1, counter.count
