"""The panels of issue 29 in the main window: the regularity atlas of the current parameter family
(app.qt.atlas_panel) and the circle comparison of the non-stationary schemes with the κ-scheme
(app.qt.circle_panel), docked below the viewport beside the level player.  They keep their own state and
computations (not of the curve's Results): ``win.extra_panels`` holds them, and the window cancels their
jobs when it closes."""

from __future__ import annotations

from qtpy.QtCore import Qt


def install_extra_panels(win) -> None:
    from .atlas_panel import AtlasPanel
    from .circle_panel import CirclePanel

    win.extra_panels = {}
    for cls in (AtlasPanel, CirclePanel):
        panel = cls(win)
        win.extra_panels[cls.__name__] = panel
        win.docks[cls.__name__] = win._dock(panel, cls.title, Qt.BottomDockWidgetArea)
        win.tabifyDockWidget(win.docks["LevelPlayer"], win.docks[cls.__name__])
