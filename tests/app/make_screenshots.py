"""Screenshots of the studio's tools for docs/ (run under a display: ``xvfb-run -a python -m
tests.app.make_screenshots [NAME.png ...]``, names: only those); look at them before committing."""

import sys
import time
from pathlib import Path

DOCS = Path(__file__).resolve().parents[2] / "docs"
ONLY = set(sys.argv[1:])


def pump(app, win, seconds=0.6):
    t = time.perf_counter() + seconds
    while time.perf_counter() < t:
        app.processEvents()
        time.sleep(0.01)
    win.runner.wait(20000)
    for p in win.panels.values():
        p.wait()
    for _ in range(30):
        app.processEvents()


def grab(widget):
    """``widget`` as shown on screen: cut from the window's screen grab (``QWidget.grab`` paints widgets
    itself and leaves the native VTK viewport blank)."""
    from qtpy.QtCore import QPoint, QRect

    win = widget.window()
    full = win.grab_window()
    if widget is win:
        return full
    r = full.devicePixelRatio() or 1.0
    top_left = widget.mapTo(win, QPoint(0, 0))
    return full.copy(
        QRect(round(top_left.x() * r), round(top_left.y() * r), round(widget.width() * r), round(widget.height() * r))
    )


def save(widget, name, width, indexed=True):
    from qtpy.QtCore import Qt

    if ONLY and name not in ONLY:
        return
    img = grab(widget).toImage()
    img = img.scaledToWidth(width, Qt.SmoothTransformation)
    if indexed:  # small files for flat widgets; full colour where colour maps show
        img = img.convertToFormat(img.Format_Indexed8, Qt.ThresholdDither | Qt.AvoidDither)
    img.save(str(DOCS / name), quality=0)
    print("wrote", DOCS / name)


def main():
    from qtpy.QtCore import QEvent, QPoint, Qt
    from qtpy.QtGui import QMouseEvent
    from qtpy.QtWidgets import QApplication
    from subdivstudio.app.qt.main_window import MainWindow
    from subdivstudio.app.session_io import DEFAULT_SESSION

    app = QApplication.instance() or QApplication([])
    win = MainWindow(ask_on_close=False)
    win.resize(1400, 900)
    win.load(DEFAULT_SESSION)
    win.show()
    pump(app, win, 1.0)
    # the hover readout and the linked crosshair, the edge-length histogram, the comparison
    win.session.set_scheme("C", {"k": 2})
    win.docks["EdgePanel"].raise_()
    win.docks["ComparePanel"].raise_()
    cp = win.panels["ComparePanel"]
    cp.family.setCurrentIndex([cp.family.itemData(i) for i in range(cp.family.count())].index("kappa"))
    cp.k.setValue(2)
    cp.enabled.setChecked(True)
    pump(app, win, 1.5)
    c = win.results.curve
    pos = win.viewport.world_to_display(c.Q[300:301])[0]
    QApplication.sendEvent(
        win.viewport.plotter.interactor,
        QMouseEvent(QEvent.MouseMove, QPoint(int(pos[0]), int(pos[1])), Qt.NoButton, Qt.NoButton, Qt.NoModifier),
    )
    pump(app, win, 0.5)
    save(win, "tools-readout-compare.png", 1100, indexed=False)
    save(win.docks["EdgePanel"], "tool-edge-histogram.png", 420)
    # the control-point table
    win.docks["PointTable"].raise_()
    pump(app, win, 0.3)
    save(win.docks["PointTable"], "tool-point-table.png", 320)
    # a failure, said plainly over the greyed curve
    win.session.set_points(win.session.points[:2])
    pump(app, win, 1.0)
    save(win.viewport, "failure-banner.png", 600)
    win.session.undo()
    custom_mask(app, win)
    studio_tools(app, win)
    studio_tools_2(app, win)
    win.close()


def studio_tools(app, win):
    """Issue 27's tools: the level player (all levels, fading), truthful colour (circle8's narrow κ range
    with its offset; a diverging map; a robust range), an empty canvas being drawn."""
    from subdivstudio.app.session_io import DEFAULT_SESSION, examples

    win.panels["ComparePanel"].enabled.setChecked(False)
    win.load(DEFAULT_SESSION)
    win.session.set_levels(4)
    win.session.set_scheme("L", {"k": 2})
    pump(app, win, 1.0)
    player = win.levels_player
    win.docks["LevelPlayer"].raise_()
    player.active.setChecked(True)
    player.all_levels.setChecked(True)
    player.slider.setValue(3)
    pump(app, win, 0.8)
    save(win, "tool-level-player.png", 1100, indexed=False)
    player.active.setChecked(False)
    P, closed = examples()["circle8"]
    win.session.set_polygon(P, closed)
    win.session.set_scheme("kappa", {"k": 2})
    win.session.set_levels(6)
    win._fit_next = True
    pump(app, win, 1.5)
    win.viewport.fit(win.results)
    pump(app, win, 0.5)
    save(win.viewport, "colour-circle8-offset.png", 600, indexed=False)
    win.load(DEFAULT_SESSION)
    pump(app, win, 1.0)
    save(win.viewport, "colour-diverging.png", 600, indexed=False)
    Q = win.session.points.copy()
    Q[2] = Q[1] + 1e-3 * (Q[3] - Q[1])
    win.session.set_points(Q)
    win.session.set_view(colour_range="robust")
    pump(app, win, 1.0)
    save(win.viewport, "colour-robust.png", 600, indexed=False)
    win.new_canvas()
    pump(app, win, 0.8)
    vp = win.viewport
    from qtpy.QtCore import QEvent, QPointF, Qt
    from qtpy.QtGui import QMouseEvent
    from qtpy.QtWidgets import QApplication

    w = vp.plotter.interactor
    for x, y in ((150, 380), (260, 200), (400, 330), (520, 180), (640, 300)):
        for kind, buttons in ((QEvent.MouseButtonPress, Qt.LeftButton), (QEvent.MouseButtonRelease, Qt.NoButton)):
            QApplication.sendEvent(w, QMouseEvent(kind, QPointF(x, y), Qt.LeftButton, buttons, Qt.NoModifier))
        pump(app, win, 0.3)
    QApplication.sendEvent(w, QMouseEvent(QEvent.MouseMove, QPointF(500, 420), Qt.NoButton, Qt.NoButton, Qt.NoModifier))
    pump(app, win, 0.8)
    save(win, "tool-draw-canvas.png", 1100, indexed=False)


def studio_tools_2(app, win):
    """Issue 27's second round: the colour bar's strip after a point was dragged to the right edge, a
    zoomed panel and a log scale, the smoothing stages in the level player, the grid with snapping."""
    from qtpy.QtCore import QEvent, QPoint, QPointF, Qt
    from qtpy.QtGui import QMouseEvent
    from qtpy.QtWidgets import QApplication
    from subdivstudio.app.session_io import DEFAULT_SESSION

    win.load(DEFAULT_SESSION)
    win.resize(1400, 900)
    pump(app, win, 1.0)
    vp = win.viewport
    w = vp.plotter.interactor
    D = vp.world_to_display(win.session.points)
    i = int(D[:, 0].argmax())
    start, edge = D[i], w.width() * vp.scene.view_fraction() - 4
    send = lambda kind, pos, b, bs: QApplication.sendEvent(  # noqa: E731
        w, QMouseEvent(kind, QPointF(*pos), b, bs, Qt.NoModifier)
    )
    send(QEvent.MouseButtonPress, start, Qt.LeftButton, Qt.LeftButton)
    for t in (0.25, 0.5, 0.75, 1.0):
        send(QEvent.MouseMove, (start[0] + t * (edge - start[0]), start[1]), Qt.NoButton, Qt.LeftButton)
        pump(app, win, 0.1)
    send(QEvent.MouseButtonRelease, (edge, start[1]), Qt.LeftButton, Qt.NoButton)
    pump(app, win, 1.0)
    save(vp, "tool-bar-strip.png", 600, indexed=False)
    win.session.undo()
    pump(app, win, 0.5)
    # a zoomed curvature panel (Zoom, a rectangle dragged) beside the edge lengths on a log scale
    panel = win.panels["CurvaturePanel"]
    panel.navbar.zoom_action.trigger()
    info = panel.view.axes[0]
    x0, y0, bw, bh = info.rect
    a, b = QPoint(int(x0 + 0.5 * bw), int(y0 + 0.02 * bh)), QPoint(int(x0 + 0.72 * bw), int(y0 + 0.98 * bh))
    for kind, pos, button, bs in (
        (QEvent.MouseButtonPress, a, Qt.LeftButton, Qt.LeftButton),
        (QEvent.MouseMove, b, Qt.NoButton, Qt.LeftButton),
        (QEvent.MouseButtonRelease, b, Qt.LeftButton, Qt.NoButton),
    ):
        QApplication.sendEvent(panel.view, QMouseEvent(kind, QPointF(pos), button, bs, Qt.NoModifier))
    pump(app, win, 1.0)
    save(win.docks["CurvaturePanel"], "tool-plot-zoom.png", 420)
    panel.navbar.zoom_action.trigger()
    panel.navbar.home_action.trigger()
    win.docks["EdgePanel"].raise_()
    win.panels["EdgePanel"].navbar.log_action.trigger()
    pump(app, win, 1.0)
    save(win.docks["EdgePanel"], "tool-plot-log.png", 420)
    win.panels["EdgePanel"].navbar.log_action.trigger()
    # the smoothing stages of C, k = 2: level 2, after the first smoothing stage, over level 1 (faded)
    win.session.set_scheme("C", {"k": 2})
    win.session.set_levels(3)
    pump(app, win, 1.0)
    player = win.levels_player
    win.docks["LevelPlayer"].raise_()
    player.active.setChecked(True)
    player.stages.setChecked(True)
    player.slider.setValue(5)  # level 2, smoothing 1 of 2
    pump(app, win, 0.8)
    save(win, "tool-level-stages.png", 1100, indexed=False)
    player.stages.setChecked(False)
    player.active.setChecked(False)
    # drawing on the grid with snapping
    win.new_canvas()
    win.scheme_panel.snap.setChecked(True)
    win.docks["Scheme"].raise_()
    pump(app, win, 0.8)
    for x, y in ((150, 380), (260, 200), (400, 330), (520, 180), (640, 300)):
        for kind, bs in ((QEvent.MouseButtonPress, Qt.LeftButton), (QEvent.MouseButtonRelease, Qt.NoButton)):
            send(kind, (x, y), Qt.LeftButton, bs)
        pump(app, win, 0.3)
    pump(app, win, 0.8)
    save(win, "tool-grid-snap.png", 1100, indexed=False)
    win.scheme_panel.snap.setChecked(False)


def custom_mask(app, win):
    """The custom-mask family (the four-point scheme by its mask), then a mask the engine refuses."""
    sp = win.scheme_panel
    win.docks["Scheme"].raise_()
    sp.family.setCurrentIndex(sp.family.findData("mask"))
    pump(app, win, 0.5)
    sp.mask.setText("-1/16, 0, 9/16, 1, 9/16, 0, -1/16")
    sp.offset.setValue(-3)
    sp.mask.editingFinished.emit()
    pump(app, win, 1.5)
    save(win.docks["Scheme"], "tool-custom-mask.png", 420)
    sp.mask.setText("1, 2, 3")
    sp.mask.editingFinished.emit()
    pump(app, win, 0.8)
    save(win, "mask-refused.png", 1100, indexed=False)


if __name__ == "__main__":
    main()
