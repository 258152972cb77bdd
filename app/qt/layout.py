"""The main window's size and dock arrangement for the screen it opens on: the whole window inside the
screen's available area, and the viewport never squeezed below ``VIEWPORT_MIN`` by the docks."""
from __future__ import annotations

from qtpy.QtCore import Qt
from qtpy.QtWidgets import QFrame, QScrollArea

RIGHT_DOCKS = ("CurvaturePanel", "EdgePanel", "RegularityPanel")
#: the analysis docks, in the order of their tabs when they all share the right column (compact layout)
TAB_ORDER = ("CurvaturePanel", "EdgePanel", "RegularityPanel", "RatioPanel", "BasisPanel", "ComparePanel")
VIEWPORT_MIN = (320, 240)          # logical pixels: room to see and drag the curve


def initial_size(screen, want=(1500, 950)):
    """The window's first size: as wanted, but inside the screen's available area."""
    if screen is None:
        return want
    g = screen.availableGeometry()
    return min(want[0], int(0.94 * g.width())), min(want[1], int(0.9 * g.height()))


def scrollable(widget):
    """``widget`` in a scroll area that scrolls only vertically: the scheme panel (574 px tall) made the
    window at least 908 px tall, beyond a 1366 x 768 screen."""
    area = QScrollArea(widgetResizable=True, frameShape=QFrame.NoFrame)
    area.setHorizontalScrollBarPolicy(Qt.ScrollBarAlwaysOff)
    area.setWidget(widget)
    area.setMinimumWidth(widget.minimumSizeHint().width() + area.verticalScrollBar().sizeHint().width())
    return area


def fits(win, size) -> bool:
    """Whether the window's present dock arrangement fits in ``size`` (w, h) with the viewport's minimum."""
    hint = win.minimumSizeHint()
    return hint.width() <= size[0] and hint.height() <= size[1]


def arrange(win, size) -> bool:
    """Keep the viewport at least ``VIEWPORT_MIN``; when the usual arrangement (panels right and below)
    then does not fit in a window of ``size``, all analysis panels become tabs of the right column
    (a 960 x 540 screen, e.g. 1920 x 1080 at QT_SCALE_FACTOR=2, left the viewport 142 px wide and the
    window taller than the screen).  True when the compact arrangement was chosen."""
    win.viewport.setMinimumSize(*VIEWPORT_MIN)
    if fits(win, size):
        return False
    docks = [win.docks[name] for name in TAB_ORDER]
    for dock in docks[1:]:
        win.addDockWidget(Qt.RightDockWidgetArea, dock)
        win.tabifyDockWidget(docks[0], dock)
    docks[0].raise_()
    left = win.docks["Scheme"]
    win.resizeDocks([left, docks[0]], [left.minimumSizeHint().width(), docks[0].minimumSizeHint().width()],
                    Qt.Horizontal)
    return True
