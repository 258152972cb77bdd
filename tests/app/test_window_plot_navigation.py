"""Zoom and pan on every panel, log scales where they make sense (issue 27; app.qt.plot_navigation):
gestures on the panel's picture give the limits they should, to the pixel, the next picture is drawn
with them (shared x axes follow), Home restores the data's limits, and an export draws what is shown."""

import numpy as np
import pytest

pytest.importorskip("pytestqt")
from qtpy.QtCore import QPoint, QPointF, Qt  # noqa: E402
from qtpy.QtGui import QWheelEvent  # noqa: E402
from qtpy.QtWidgets import QApplication  # noqa: E402
from pytestqt.qtbot import QtBot  # noqa: E402,F401

from subdivstudio.app.qt.figure_view import new_figure  # noqa: E402
from tests.app.window_helpers import settle, win  # noqa: E402,F401


def shown(qtbot, win, name):
    win.docks[name].raise_()
    panel = win.panels[name]
    settle(qtbot, win, 100)
    qtbot.waitUntil(lambda: panel.view.image is not None and panel.figure_results is panel.results, timeout=60000)
    return panel


def redrawn(qtbot, panel, before):
    qtbot.waitUntil(lambda: panel.renders > before and panel.figure_results is panel.results, timeout=60000)
    QApplication.processEvents()
    return panel.figure


def drag(qtbot, view, a, b):
    qtbot.mousePress(view, Qt.LeftButton, pos=QPoint(*a))
    qtbot.mouseMove(view, QPoint((a[0] + b[0]) // 2, (a[1] + b[1]) // 2))
    qtbot.mouseMove(view, QPoint(*b))
    qtbot.mouseRelease(view, Qt.LeftButton, pos=QPoint(*b))


def inside(info, fx, fy):
    x0, y0, w, h = info.rect
    return int(round(x0 + fx * w)), int(round(y0 + fy * h))


def frac(info, p):
    x0, y0, w, h = info.rect
    return (p[0] - x0) / w, 1 - (p[1] - y0) / h


def test_zoom_pan_wheel_and_home_on_the_curvature_panel(win, qtbot):
    panel = shown(qtbot, win, "CurvaturePanel")
    view = panel.view
    info = view.axes[0]
    home_x, home_y = info.xlim, info.ylim
    # zoom to a rectangle: the new limits are the rectangle's, in data units, and κ′ (shared s) follows
    panel.navbar.zoom_action.trigger()
    assert view.mode == "zoom"
    a, b = inside(info, 0.25, 0.2), inside(info, 0.55, 0.7)
    n = panel.renders
    drag(qtbot, view, a, b)
    fig = redrawn(qtbot, panel, n)
    (fa, ga), (fb, gb) = frac(info, a), frac(info, b)
    dx, dy = home_x[1] - home_x[0], home_y[1] - home_y[0]
    want_x = (home_x[0] + fa * dx, home_x[0] + fb * dx)
    want_y = (home_y[0] + gb * dy, home_y[0] + ga * dy)
    assert fig.axes[0].get_xlim() == pytest.approx(want_x, rel=1e-12)
    assert fig.axes[0].get_ylim() == pytest.approx(want_y, rel=1e-12)
    assert fig.axes[1].get_xlim() == pytest.approx(want_x, rel=1e-12)  # κ′(s): the same s
    assert view.axes[0].xlim == pytest.approx(want_x, rel=1e-12)  # the view knows the new limits
    # pan: the data follow the pointer by 40 px right and 10 px down
    panel.navbar.pan_action.trigger()
    assert view.mode == "pan" and not panel.navbar.zoom_action.isChecked()
    info = view.axes[0]
    a = inside(info, 0.5, 0.5)
    n = panel.renders
    drag(qtbot, view, a, (a[0] + 40, a[1] + 10))
    fig = redrawn(qtbot, panel, n)
    w, h = info.rect[2:]
    sx, sy = info.xlim[1] - info.xlim[0], info.ylim[1] - info.ylim[0]
    assert fig.axes[0].get_xlim() == pytest.approx(np.subtract(info.xlim, 40 / w * sx), rel=1e-12)
    assert fig.axes[0].get_ylim() == pytest.approx(np.add(info.ylim, 10 / h * sy), rel=1e-12)
    # the wheel zooms in by 1.2 per notch about the pointer: the limits close in on the data under it
    info = view.axes[0]
    p = inside(info, 0.3, 0.6)
    _, cx, cy = view.data_at(*p)
    n = panel.renders
    glob = QPointF(view.mapToGlobal(QPoint(*p)))
    ev = QWheelEvent(
        QPointF(*p), glob, QPoint(0, 0), QPoint(0, 120), Qt.NoButton, Qt.NoModifier, Qt.NoScrollPhase, False
    )
    QApplication.sendEvent(view, ev)
    fig = redrawn(qtbot, panel, n)
    new = fig.axes[0].get_xlim()
    (lo, hi), (ylo, yhi) = info.xlim, info.ylim
    assert new == pytest.approx((cx - (cx - lo) / 1.2, cx + (hi - cx) / 1.2), rel=1e-12)
    assert fig.axes[0].get_ylim() == pytest.approx((cy - (cy - ylo) / 1.2, cy + (yhi - cy) / 1.2), rel=1e-12)
    # an export draws what is shown (the zoomed limits), Home gives the data's limits back
    out = new_figure((5, 3.5), 100)
    panel._build_all(out, panel.results, panel.snapshot())
    assert out.axes[0].get_xlim() == pytest.approx(new, rel=1e-12)
    n = panel.renders
    panel.navbar.home_action.trigger()
    fig = redrawn(qtbot, panel, n)
    assert fig.axes[0].get_xlim() == pytest.approx(home_x) and fig.axes[0].get_ylim() == pytest.approx(home_y)
    assert panel.nav.limits == {}


def test_log_scales_of_the_edge_ratio_and_shrinkage_panels(win, qtbot):
    panel = shown(qtbot, win, "EdgePanel")
    assert panel.navbar.log_action is not None
    n = panel.renders
    panel.navbar.log_action.trigger()
    fig = redrawn(qtbot, panel, n)
    ax = fig.axes[0]
    L = panel.results.plotted.edges
    assert ax.get_yscale() == "log" and panel.view.axes[0].yscale == "log"
    lo, hi = ax.get_ylim()
    assert lo == pytest.approx(L.min() / 1.2) and hi == pytest.approx(L.max() * 1.2)
    # the hover readout reads a log axis in log space: the middle row is the geometric mean
    info = panel.view.axes[0]
    x0, y0, w, h = info.rect
    assert panel.view.data_at(x0 + w / 2, y0 + h / 2)[2] == pytest.approx(np.sqrt(lo * hi), rel=1e-12)

    panel = shown(qtbot, win, "RatioPanel")
    n = panel.renders
    panel.navbar.log_action.trigger()
    fig = redrawn(qtbot, panel, n)
    ax = fig.axes[0]
    r = np.asarray(panel.results.ratios, float)
    y = np.asarray(ax.lines[0].get_ydata(), float)
    ok = r > 1
    assert ax.get_yscale() == "log" and ax.get_ylabel() == "c/√a − 1 (normalized)"
    assert np.array_equal(y[ok], r[ok] - 1) and np.isnan(y[~ok]).all() and ok.sum() >= 3

    win.session.set_scheme("C", {"k": 2})  # a linear scheme: the shrinkage |λ1|^k is plotted
    panel = shown(qtbot, win, "RegularityPanel")
    qtbot.waitUntil(lambda: not panel.results.scheme.pending, timeout=60000)
    panel = shown(qtbot, win, "RegularityPanel")
    assert len(panel.figure.axes) == 2
    n = panel.renders
    panel.navbar.log_action.trigger()
    fig = redrawn(qtbot, panel, n)
    assert fig.axes[1].get_yscale() == "log" and fig.axes[0].get_yscale() == "linear"
    lam = np.concatenate([np.asarray(v, float) for v in panel.results.scheme.shrinkage.values()])
    lam = lam[lam > 0]
    assert fig.axes[1].get_ylim() == pytest.approx((lam.min() / 1.2, lam.max() * 1.2))


@pytest.mark.parametrize(
    "name", ["CurvaturePanel", "EdgePanel", "RatioPanel", "BasisPanel", "RegularityPanel", "ComparePanel"]
)
def test_every_panel_has_the_toolbar(win, qtbot, name):
    """Over the picture's top left corner while the pointer is over the panel (or a mode is on): it takes
    no height from the plot."""
    from qtpy.QtCore import QEvent

    panel = win.panels[name]
    bar = panel.navbar
    assert [a.text() for a in bar.actions()][:3] == ["⌂ Home", "Pan", "Zoom"]
    assert (bar.log_action is not None) == (name in ("EdgePanel", "RatioPanel", "RegularityPanel"))
    win.docks[name].raise_()
    qtbot.wait(50)
    QApplication.sendEvent(panel, QEvent(QEvent.Leave))  # (the X server's pointer may rest over it)
    assert bar.parent() is panel.view and not bar.isVisible()
    assert panel.layout().indexOf(bar) == -1  # not in the layout: the view keeps its height
    QApplication.sendEvent(panel, QEvent(QEvent.Enter))
    assert bar.isVisible() and bar.pos() == QPoint(2, 2)
    QApplication.sendEvent(panel, QEvent(QEvent.Leave))
    assert not bar.isVisible()
    bar.pan_action.trigger()  # a mode on: it stays, so the user sees the mode
    QApplication.sendEvent(panel, QEvent(QEvent.Leave))
    assert bar.isVisible() and panel.view.mode == "pan"
    bar.pan_action.trigger()
    assert panel.view.mode == "" and not bar.isVisible()
