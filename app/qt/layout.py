"""The main window's size and dock arrangement for the screen it opens on: the whole window inside the
screen's available area, and the viewport never squeezed below ``VIEWPORT_MIN`` by the docks."""

from __future__ import annotations

from qtpy.QtCore import Qt
from qtpy.QtWidgets import QFrame, QScrollArea

RIGHT_DOCKS = ("CurvaturePanel", "EdgePanel", "RegularityPanel")
#: the analysis docks, in the order of their tabs when they all share the right column (compact layout)
TAB_ORDER = (
    "CurvaturePanel",
    "EdgePanel",
    "RegularityPanel",
    "RatioPanel",
    "BasisPanel",
    "ComparePanel",
    "AtlasPanel",
    "CirclePanel",
)
#: the left column's docks, which join the tabs when even the compact arrangement is too wide
LEFT_TABS = ("Scheme", "PointTable")
VIEWPORT_MIN = (320, 240)  # logical pixels: room to see and drag the curve


def initial_size(screen, want=(1500, 950)):
    """The window's first size: as wanted, but inside the screen's available area."""
    area = available(screen)
    if area is None:
        return want
    return min(want[0], int(0.94 * area[0])), min(want[1], int(0.9 * area[1]))


def scrollable(widget):
    """``widget`` in a scroll area that scrolls only vertically: the scheme panel (574 px tall) made the
    window at least 908 px tall, beyond a 1366 x 768 screen."""
    area = QScrollArea(widgetResizable=True, frameShape=QFrame.NoFrame)
    area.setHorizontalScrollBarPolicy(Qt.ScrollBarAlwaysOff)
    area.setWidget(widget)
    area.setMinimumWidth(widget.minimumSizeHint().width() + area.verticalScrollBar().sizeHint().width())
    return area


def sideways(widget, least: int = 240):
    """``widget`` in a scroll area that scrolls horizontally when narrower than the widget: a dock of
    one wide row of controls (the level player, 712 px) then does not set the window's least width."""
    area = QScrollArea(widgetResizable=True, frameShape=QFrame.NoFrame)
    area.setVerticalScrollBarPolicy(Qt.ScrollBarAlwaysOff)
    area.setWidget(widget)
    area.setMinimumWidth(least)
    area.setMinimumHeight(widget.minimumSizeHint().height() + area.horizontalScrollBar().sizeHint().height())
    return area


def fits(win, size) -> bool:
    """Whether the window's present dock arrangement fits in ``size`` (w, h) with the viewport's minimum."""
    hint = win.minimumSizeHint()
    return hint.width() <= size[0] and hint.height() <= size[1]


def available(screen):
    """The screen's available area (w, h), None when there is no screen."""
    if screen is None:
        return None
    g = screen.availableGeometry()
    return g.width(), g.height()


def arrange(win, size, screen=None) -> bool:
    """Keep the viewport at least ``VIEWPORT_MIN``; when the usual arrangement (panels right and below)
    then does not fit in a window of ``size``, all analysis panels become tabs of the right column
    (a 960 x 540 screen, e.g. 1920 x 1080 at QT_SCALE_FACTOR=2, left the viewport 142 px wide and the
    window taller than the screen); when even that is wider than the ``screen`` (its available w, h), the
    scheme and the control points join the tabs.  True when a compact arrangement was chosen."""
    win.viewport.setMinimumSize(*VIEWPORT_MIN)
    if fits(win, size):
        return False
    docks = [win.docks[name] for name in TAB_ORDER]
    _tabs(win, docks)
    left = win.docks["Scheme"]
    win.resizeDocks(
        [left, docks[0]], [left.minimumSizeHint().width(), docks[0].minimumSizeHint().width()], Qt.Horizontal
    )
    if not fits(win, screen or size):
        # still too wide (800 x 500, e.g. 1600 x 1000 at QT_SCALE_FACTOR=2: the window's least width was
        # 904 px, its right 104 px off the screen): one column of tabs beside the viewport, the scheme first
        column = [win.docks[name] for name in LEFT_TABS] + docks
        _tabs(win, column)
        win.resizeDocks([column[0]], [max(d.minimumSizeHint().width() for d in column)], Qt.Horizontal)
    win.layout().activate()  # the window's least size follows now (a resize before kept the old one)
    return True


def _tabs(win, docks):
    """``docks`` as tabs of one column (the first one's: tabifying moves a dock beside it), in this order,
    the first one shown."""
    for dock in docks[1:]:
        win.addDockWidget(Qt.RightDockWidgetArea, dock)
        win.tabifyDockWidget(docks[0], dock)
    docks[0].raise_()
