"""The view and the files: labels inside the panels at 1x and 2x, wheel zoom about the cursor, the view
fitted to a loaded example or import, redo, the overlay legend, the window title and saved window state,
the bundled session as a template, a cancelled regularity run restarted, CSV and panel exports."""

import numpy as np
import pytest

pytest.importorskip("pytestqt")
from qtpy.QtCore import QPoint, QPointF, Qt  # noqa: E402
from qtpy.QtGui import QWheelEvent  # noqa: E402
from qtpy.QtWidgets import QApplication  # noqa: E402

from subdivstudio.app.qt.figure_view import render  # noqa: E402
from subdivstudio.app.qt.main_window import MainWindow, initial_size  # noqa: E402
from subdivstudio.app.session_io import DEFAULT_SESSION, read_points_csv  # noqa: E402
from tests.app.window_helpers import dispose, settle, win  # noqa: E402,F401


def labels_inside(fig):
    """Every drawn label, tick label and title of every Axes lies inside the figure."""
    r = fig.canvas.get_renderer()
    W, H = fig.bbox.width, fig.bbox.height
    for ax in fig.axes:
        b = ax.get_tightbbox(r)
        assert b.x0 >= -0.5 and b.y0 >= -0.5 and b.x1 <= W + 0.5 and b.y1 <= H + 0.5, (
            f"{ax.get_xlabel()!r}/{ax.get_ylabel()!r}: {b} outside {W}x{H}"
        )
        for label in (ax.xaxis.label, ax.yaxis.label):
            if label.get_text():
                e = label.get_window_extent(r)
                assert e.x0 >= -0.5 and e.y0 >= -0.5 and e.x1 <= W + 0.5 and e.y1 <= H + 0.5


@pytest.mark.parametrize("ratio", [1.0, 2.0])  # 2.0: as at QT_SCALE_FACTOR=2
def test_axis_labels_are_inside_the_panels(win, qtbot, ratio):
    settle(qtbot, win)
    win.session.set_scheme("C", {"k": 2})  # every panel has data
    settle(qtbot, win)
    for name in ("CurvaturePanel", "EdgePanel", "RatioPanel", "BasisPanel"):
        panel = win.panels[name]
        for size in ((panel.view.width(), panel.view.height()), (300, 190)):
            fig, img, _ = render(lambda f: panel.build(f, win.results), size, ratio)
            assert img.shape[:2] == (round(size[1] * ratio), round(size[0] * ratio))
            labels_inside(fig)


def wheel(widget, pos, notches):
    ev = QWheelEvent(
        QPointF(*pos),
        QPointF(widget.mapToGlobal(QPoint(*pos))),
        QPoint(0, 0),
        QPoint(0, 120 * notches),
        Qt.NoButton,
        Qt.NoModifier,
        Qt.NoScrollPhase,
        False,
    )
    QApplication.sendEvent(widget, ev)


def test_wheel_zooms_about_the_cursor(win, qtbot):
    settle(qtbot, win)
    vp = win.viewport
    w = vp.plotter.interactor
    pos = (w.width() // 5, w.height() // 3)
    before, scale = vp.display_to_world(*pos), vp.plotter.camera.parallel_scale
    wheel(w, pos, 2)
    assert np.isclose(vp.plotter.camera.parallel_scale, scale / 1.15**2)
    assert np.allclose(vp.display_to_world(*pos), before, atol=1e-9 * scale)
    wheel(w, pos, -3)
    assert np.allclose(vp.display_to_world(*pos), before, atol=1e-9 * scale)


def curve_on_screen(win):
    D = win.viewport.world_to_display(win.results.drawn.Q[::8])
    w, h = win.viewport.plotter.interactor.width(), win.viewport.plotter.interactor.height()
    inside = (D[:, 0] >= 0) & (D[:, 0] <= w) & (D[:, 1] >= 0) & (D[:, 1] <= h)
    return inside.all(), max(np.ptp(D[:, 0]) / w, np.ptp(D[:, 1]) / h)


def test_the_view_fits_a_loaded_example_and_an_import(win, qtbot, tmp_path):
    from subdivstudio.app.session_io import write_points_csv

    settle(qtbot, win)
    sp = win.scheme_panel
    for name in ("spiral", "zigzag"):
        sp.example.setCurrentText(name)
        sp.load_example.click()
        settle(qtbot, win)
        inside, span = curve_on_screen(win)
        assert inside and span > 0.5, name
    path = tmp_path / "far.csv"
    write_points_csv(path, np.array([[100, 100], [140, 100], [140, 130], [100, 130.0]]))
    win.import_csv(path)
    settle(qtbot, win)
    inside, span = curve_on_screen(win)
    assert inside and span > 0.5
    assert win.session.can_undo
    win.session.undo()  # importing is one undoable step
    settle(qtbot, win)
    assert len(win.session.points) != 4 or not np.allclose(win.session.points[0], [100, 100])


def test_ctrl_y_redoes(win, qtbot):
    from qtpy.QtTest import QTest

    settle(qtbot, win)
    P = win.session.points
    win.session.delete_point(2)
    settle(qtbot, win)
    QApplication.setActiveWindow(win)  # (Xvfb has no window manager to activate it: no wait)
    QTest.keyClick(win, Qt.Key_Z, Qt.ControlModifier)
    settle(qtbot, win)
    assert np.array_equal(win.session.points, P)
    QTest.keyClick(win, Qt.Key_Y, Qt.ControlModifier)
    settle(qtbot, win)
    assert len(win.session.points) == len(P) - 1


def red_pixels(win):
    img = np.asarray(win.viewport.plotter.screenshot(return_img=True))[..., :3].astype(int)
    return int((np.abs(img - [0xD6, 0x27, 0x28]).sum(axis=2) < 60).sum())


def test_overlay_has_a_legend_and_its_red_k2_curve_is_visible(win, qtbot):
    settle(qtbot, win)
    assert win.session.scheme_params["k"] == 2
    assert win.viewport.scene.legend is None
    win.scheme_panel.overlay.setChecked(True)
    settle(qtbot, win)
    legend = win.viewport.scene.legend[0]
    assert [legend.GetEntryString(i) for i in range(legend.GetNumberOfEntries())] == [
        "k = 0",
        "k = 2",
        "k = 4",
        "k = 8",
    ]
    assert red_pixels(win) > 300  # k = 2 coincides with the main curve: on top
    win.scheme_panel.overlay.setChecked(False)
    settle(qtbot, win)
    assert win.viewport.scene.legend is None


def test_title_shows_the_file_and_unsaved_state(win, qtbot, tmp_path):
    settle(qtbot, win)
    assert win.windowTitle().startswith("untitled[*]") and not win.isWindowModified()
    win.session.delete_point(0)
    settle(qtbot, win)
    assert win.isWindowModified()
    assert win.save_to(tmp_path / "mine.json")
    assert win.windowTitle().startswith("mine.json[*]") and not win.isWindowModified()


def test_window_state_is_saved_and_restored(qtbot):
    a = MainWindow(ask_on_close=False, remember_layout=True)
    with qtbot.waitExposed(a, timeout=30000):
        a.show()
    a.docks["BasisPanel"].hide()
    dispose(qtbot, a)
    b = MainWindow(ask_on_close=False, remember_layout=True)
    with qtbot.waitExposed(b, timeout=30000):
        b.show()
    try:
        assert not b.docks["BasisPanel"].isVisible() and b.docks["CurvaturePanel"].isVisible()
        b.docks["BasisPanel"].show()
    finally:
        dispose(qtbot, b)


def test_the_first_size_fits_the_screen(win):
    class Screen:
        def availableGeometry(self):
            from qtpy.QtCore import QRect

            return QRect(0, 0, 1366, 728)

    w, h = initial_size(Screen())
    assert w <= 1366 and h <= 728 and (w, h) != (1500, 950)
    avail = QApplication.primaryScreen().availableGeometry()
    assert win.width() <= avail.width() and win.height() <= avail.height()


def test_the_bundled_session_is_a_template(win, qtbot, monkeypatch):
    asked = []
    monkeypatch.setattr(win, "_ask", lambda kind, title, filt, name="": asked.append((kind, title)) or None)
    before = DEFAULT_SESSION.read_bytes()
    from qtpy.QtCore import QSettings

    stored = QSettings("SubdivisionStudio", "studio").value("recent", []) or []
    assert win.session.path is None and str(DEFAULT_SESSION.resolve()) not in stored
    win.session.delete_point(0)
    assert win.save() is False  # Ctrl+S: asks where, never overwrites
    assert asked == [("save", "Save session")] and DEFAULT_SESSION.read_bytes() == before
    assert win.save_to(DEFAULT_SESSION) is False and DEFAULT_SESSION.read_bytes() == before


def test_a_cancelled_regularity_run_can_be_restarted(win, qtbot, monkeypatch):
    import time as _time
    from subdivstudio.analysis import regularity
    from subdivstudio.analysis.progress import Cancelled

    real = regularity.holder

    def endless(s, progress=None, cancel=None, **kw):
        while not cancel():
            _time.sleep(0.01)
        raise Cancelled("cancelled")

    monkeypatch.setattr(regularity, "holder", endless)
    win.session.set_scheme("C", {"k": 3})
    qtbot.waitUntil(lambda: win.runner.running("holder"))
    win.cancel_analysis()
    panel = win.panels["RegularityPanel"]
    qtbot.waitUntil(lambda: not win.runner.running("holder"))
    assert panel.holder is None and "cancelled" in panel.message and panel.restart_button.isVisible()
    monkeypatch.setattr(regularity, "holder", real)
    panel.restart_button.click()
    qtbot.waitUntil(lambda: panel.holder is not None, timeout=30000)
    assert panel.holder.exact and round(panel.holder.upper, 3) == 3.844
    assert not panel.restart_button.isVisible()


def test_export_the_refined_curve_as_csv(win, qtbot, tmp_path):
    settle(qtbot, win)
    assert win.export_curve_csv(tmp_path / "curve")
    Q = read_points_csv(tmp_path / "curve.csv")
    assert np.array_equal(Q, win.results.curve.Q) and len(Q) == 8 * 2**6


def test_panel_export_with_size_and_dpi(win, qtbot, tmp_path, monkeypatch):
    from matplotlib.image import imread
    from subdivstudio.app.qt import export_dialog

    settle(qtbot, win)

    def accept(self):
        self.width.setValue(3.0)
        self.height.setValue(2.0)
        self.dpi.setValue(150)
        return True

    monkeypatch.setattr(export_dialog.PanelExportDialog, "exec_", accept)
    monkeypatch.setattr(win, "_ask", lambda *a: tmp_path / "k.png")
    win.export_panel(win.panels["CurvaturePanel"])
    assert imread(tmp_path / "k.png").shape[:2] == (300, 450)


def test_lines_and_points_keep_their_size_on_a_scaled_screen(qtbot):
    import pyvista as pv
    from subdivstudio.app.model import Session
    from subdivstudio.app.pipeline import Pipeline
    from subdivstudio.app.render import session_from_state
    from subdivstudio.app.scene import Scene
    from subdivstudio.app.session_io import read_session

    s = session_from_state(read_session(DEFAULT_SESSION))
    assert isinstance(s, Session)
    res = Pipeline().compute(s)
    widths = {}
    for scale in (1.0, 2.0):
        p = pv.Plotter(off_screen=True, window_size=[300, 200])
        try:
            scene = Scene(p, scale=scale)
            scene.update(s.view, s.points, s.closed, res)
            widths[scale] = (
                scene.actors["curve"].prop.line_width,
                scene.actors["points"].prop.point_size,
                scene.scalar_bar.GetLabelTextProperty().GetFontSize(),
            )
        finally:
            p.close()
    assert widths[2.0] == tuple(2 * w for w in widths[1.0])
