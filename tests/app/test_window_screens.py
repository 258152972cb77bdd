"""The studio on small and scaled screens (1366 x 768, 1280 x 720, 960 x 540 as 1920 x 1080 at
QT_SCALE_FACTOR=2): every plot readable, the viewport never squeezed, the window inside the screen, the
scalar bar's text inside the view, lines and points at their size on a scaled screen."""

import json
import os
import subprocess
import sys
from pathlib import Path

import numpy as np
import pytest

pytest.importorskip("pytestqt")
from qtpy.QtCore import QRect, Qt  # noqa: E402
from qtpy.QtWidgets import QTabBar  # noqa: E402

from subdivstudio.app import scalar_bar as bar_layout  # noqa: E402
from subdivstudio.app.qt import main_window  # noqa: E402
from subdivstudio.app.qt.layout import TAB_ORDER, VIEWPORT_MIN, initial_size  # noqa: E402
from subdivstudio.app.qt.panels import PLOT_MIN  # noqa: E402
from subdivstudio.app.session_io import DEFAULT_SESSION  # noqa: E402
from tests.app.window_helpers import dispose, settle  # noqa: E402

ROOT = Path(__file__).resolve().parents[2]


class Screen:
    """A stand-in for the primary screen: only its available area matters to the window's first size."""

    def __init__(self, w, h):
        self.rect = QRect(0, 0, w, h)

    def availableGeometry(self):
        return self.rect


def studio_on(qtbot, monkeypatch, w, h):
    """A studio window opened as on a screen whose available area is w x h logical pixels."""
    monkeypatch.setattr(main_window.QApplication, "primaryScreen", staticmethod(lambda: Screen(w, h)))
    win = main_window.MainWindow(ask_on_close=False)
    monkeypatch.undo()
    win.load(DEFAULT_SESSION)
    with qtbot.waitExposed(win, timeout=30000):
        win.show()
    settle(qtbot, win, 300)
    return win


def shown_plots(win):
    return {
        name: p.view.height() for name, p in win.panels.items() if p.isVisible() and not p.visibleRegion().isEmpty()
    }


@pytest.mark.parametrize("screen", [(1366, 728), (1280, 680), (960, 540)])
def test_every_plot_readable_and_the_window_inside_the_screen(qtbot, monkeypatch, screen):
    win = studio_on(qtbot, monkeypatch, *screen)
    try:
        want = initial_size(Screen(*screen))
        assert want[0] <= win.width() <= screen[0] and want[1] <= win.height() <= screen[1]
        plots = shown_plots(win)
        assert "CurvaturePanel" in plots and ("RegularityPanel" in plots or win.compact)  # compact: a tab
        for name, height in plots.items():
            assert height >= PLOT_MIN[1], (name, height)
        w, h = win.viewport.width(), win.viewport.height()
        assert w >= VIEWPORT_MIN[0] and h >= VIEWPORT_MIN[1]
        assert win.compact == (screen == (960, 540))
    finally:
        dispose(qtbot, win)


def test_the_compact_layout_keeps_every_panel_as_a_tab(qtbot, monkeypatch):
    win = studio_on(qtbot, monkeypatch, 960, 540)
    try:
        for name in TAB_ORDER:
            assert win.dockWidgetArea(win.docks[name]) == Qt.RightDockWidgetArea, name
        win.docks["RegularityPanel"].raise_()
        settle(qtbot, win, 100)
        assert win.panels["RegularityPanel"].view.height() >= PLOT_MIN[1]
        assert win.docks["Scheme"].width() + win.viewport.width() + win.docks["CurvaturePanel"].width() <= win.width()
        bars = [b for b in win.findChildren(QTabBar) if b.isVisible() and b.count() == len(TAB_ORDER)]
        assert len(bars) == 1
        bar = bars[0]
        titles = [win.docks[name].windowTitle() for name in TAB_ORDER]
        assert sorted(bar.tabText(i) for i in range(len(TAB_ORDER))) == sorted(titles)
        for i in range(len(TAB_ORDER)):  # whole names (were elided to "Cu…", "Ed…"), the bar scrolls
            assert bar.tabRect(i).width() >= bar.fontMetrics().horizontalAdvance(bar.tabText(i)), bar.tabText(i)
        assert bar.usesScrollButtons()
    finally:
        dispose(qtbot, win)


def test_below_the_compact_size_all_docks_are_tabs_of_one_column(qtbot, monkeypatch):
    """800 x 500 logical pixels (1600 x 1000 at QT_SCALE_FACTOR=2), narrower than the compact
    arrangement's least width: the scheme, the control points and the analyses are tabs of one column
    beside the viewport, the scheme shown first, and the window fits the screen."""
    win = studio_on(qtbot, monkeypatch, 800, 500)
    try:
        assert win.compact and win.width() <= 800 and win.height() <= 500
        assert win.viewport.width() >= VIEWPORT_MIN[0] and win.viewport.height() >= VIEWPORT_MIN[1]
        names = (
            "Scheme",
            "PointTable",
            "CurvaturePanel",
            "EdgePanel",
            "RegularityPanel",
            "RatioPanel",
            "BasisPanel",
            "ComparePanel",
            "AtlasPanel",
            "CirclePanel",
        )
        bars = [b for b in win.findChildren(QTabBar) if b.isVisible() and b.count() == len(names)]
        assert len(bars) == 1
        bar = bars[0]
        assert [bar.tabText(i) for i in range(bar.count())] == [win.docks[n].windowTitle() for n in names]
        assert bar.currentIndex() == 0 and not win.docks["Scheme"].visibleRegion().isEmpty()
        win.docks["CurvaturePanel"].raise_()
        settle(qtbot, win, 100)
        assert win.panels["CurvaturePanel"].view.height() >= PLOT_MIN[1]
        assert win.docks["CurvaturePanel"].width() + win.viewport.width() <= win.width()
    finally:
        dispose(qtbot, win)


def test_docks_left_on_a_big_screen_are_not_restored_where_they_do_not_fit(qtbot, monkeypatch):
    """The window state saved on a 1366 x 728 screen (docks right and below) restored on an 800 x 500
    one made the window 904 px wide again; there the arrangement for the small screen stays."""
    big = main_window.MainWindow(ask_on_close=False, remember_layout=True)
    with qtbot.waitExposed(big, timeout=30000):
        big.show()
    assert not big.compact
    dispose(qtbot, big)  # saves its state
    monkeypatch.setattr(main_window.QApplication, "primaryScreen", staticmethod(lambda: Screen(800, 500)))
    small = main_window.MainWindow(ask_on_close=False, remember_layout=True)
    monkeypatch.undo()
    try:
        with qtbot.waitExposed(small, timeout=30000):
            small.show()
        settle(qtbot, small, 100)
        assert small.compact and small.width() <= 800 and small.height() <= 500
        assert small.viewport.width() >= VIEWPORT_MIN[0]
    finally:
        dispose(qtbot, small)


def dark_columns(img):
    """Columns of an RGB image holding text-dark pixels."""
    return np.where((img[..., :3].astype(int).sum(axis=2) < 200).any(axis=0))[0]


@pytest.mark.parametrize("width", [260, 300, 380, 520, 800])
@pytest.mark.parametrize("scale", [1.0, 2.0])
def test_scalar_bar_text_inside_the_view(width, scale):
    import pyvista as pv
    from subdivstudio.app.pipeline import Pipeline
    from subdivstudio.app.render import session_from_state
    from subdivstudio.app.scene import Scene
    from subdivstudio.app.session_io import read_session

    s = session_from_state(read_session(DEFAULT_SESSION))
    res = Pipeline().compute(s)
    W, H = round(width * scale), round(360 * scale)
    p = pv.Plotter(off_screen=True, window_size=[W, H])
    try:
        scene = Scene(p, scale=scale)
        scene.update(s.view, s.points, s.closed, res)
        scene.apply_camera([1e3, 1e3, 1.0])  # the curve out of sight: only the bar is dark
        img = np.asarray(p.screenshot(return_img=True))
        bar = scene.scalar_bar
        assert bar.GetVisibility()
        x0, _ = bar.GetPositionCoordinate().GetComputedDisplayValue(scene.bar_renderer)
        x1, _ = bar.GetPosition2Coordinate().GetComputedDisplayValue(scene.bar_renderer)
        cols = dark_columns(img)
        assert len(cols), "no text drawn"
        margin = bar_layout.MARGIN * scale
        assert cols.max() <= W - margin and cols.min() >= margin  # was cut by the right edge < 400 px
        label_px = max(
            bar_layout.text_width(bar.GetLabelTextProperty(), t, p.ren_win.GetDPI()) for t in scene.scalar_bar_labels()
        )
        assert cols.max() >= x0 + bar.GetBarRatio() * (x1 - x0) + label_px - 2  # the labels are all there
    finally:
        p.close()


PROBE = """
import json, sys
from qtpy.QtWidgets import QApplication
app = QApplication(sys.argv[:1])
from subdivstudio.app.qt.main_window import MainWindow
from subdivstudio.app.session_io import DEFAULT_SESSION
w = MainWindow(ask_on_close=False)
w.load(DEFAULT_SESSION)
w.show()
for _ in range(200):
    app.processEvents()
w.viewport.render()
sc, bar = w.viewport.scene, w.viewport.scene.scalar_bar
print(json.dumps({"ratio": w.viewport.plotter.interactor.devicePixelRatioF(), "scale": sc.scale,
                  "line": sc.actors["curve"].prop.line_width, "point": sc.actors["points"].prop.point_size,
                  "font": bar.GetLabelTextProperty().GetFontSize(), "dpi": w.viewport.plotter.ren_win.GetDPI()}))
w.close()
"""


def probe(factor):
    env = dict(os.environ, QT_SCALE_FACTOR=str(factor), PYTHONPATH=str(ROOT))
    out = subprocess.run([sys.executable, "-c", PROBE], env=env, capture_output=True, text=True, timeout=180)
    assert out.returncode == 0, out.stderr
    return json.loads(out.stdout.strip().splitlines()[-1])


def test_lines_points_and_labels_on_a_scaled_screen():
    one, two = probe(1), probe(2)
    assert two["ratio"] == 2.0 and two["scale"] == 2.0  # read after the show
    assert (two["line"], two["point"]) == (2 * one["line"], 2 * one["point"])
    # VTK scales text by the window's DPI (pyvistaqt: 144 at ratio 2): the labels' size is the same
    assert two["dpi"] == 2 * one["dpi"] and two["font"] == one["font"]


def test_a_window_shown_before_a_session_is_loaded(qtbot):
    win = main_window.MainWindow(ask_on_close=False)
    with qtbot.waitExposed(win, timeout=30000):
        win.show()
    qtbot.wait(300)  # its first fit ran (it raised on no points)
    dispose(qtbot, win)


@pytest.mark.parametrize("width", [300, 380, 520, 1200])
def test_a_fitted_curve_stays_clear_of_the_scalar_bar(width):
    """Fitting leaves the curve and its polygon left of the scalar bar's strip (in views narrower than
    about 600 px the centred curve ran under the bar once the bar had moved left to keep its labels
    inside), centred in the curve's view."""
    import pyvista as pv
    from vtkmodules.vtkRenderingCore import vtkCoordinate
    from subdivstudio.app.pipeline import Pipeline
    from subdivstudio.app.render import session_from_state
    from subdivstudio.app.scene import Scene
    from subdivstudio.app.session_io import read_session

    s = session_from_state(read_session(DEFAULT_SESSION))
    res = Pipeline().compute(s)
    p = pv.Plotter(off_screen=True, window_size=[width, 500])
    try:
        scene = Scene(p)
        scene.update(s.view, s.points, s.closed, res, reset_camera=True)
        p.render()
        left = scene.view_fraction() * width  # the bar's strip begins here (app.bar_region)
        assert scene.scalar_bar.GetVisibility() and scene.bar_region.width == pytest.approx(width - left)
        coord = vtkCoordinate()
        coord.SetCoordinateSystemToWorld()
        pts = np.vstack([res.drawn.Q[:, :2], s.points[:, :2]])

        def display_x(x, y):
            coord.SetValue(float(x), float(y), 0.0)
            return coord.GetComputedDoubleDisplayValue(p.renderer)[0]

        xs = np.array([display_x(x, y) for x, y in pts])
        assert xs.max() < left and xs.min() > 0, (xs.min(), xs.max(), left)
        lo, hi = pts.min(axis=0), pts.max(axis=0)
        assert p.camera.focal_point[0] == pytest.approx((lo[0] + hi[0]) / 2)
    finally:
        p.close()
