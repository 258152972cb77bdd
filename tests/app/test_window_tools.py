"""The expert tools (docs/studio-tools.md): hover readouts with a linked crosshair, the control-point
table, comparing two schemes, and Help."""

import numpy as np
import pytest

pytest.importorskip("pytestqt")
from qtpy.QtCore import QEvent, QPointF, Qt  # noqa: E402
from qtpy.QtGui import QMouseEvent  # noqa: E402
from qtpy.QtWidgets import QApplication  # noqa: E402

from tests.app.window_helpers import WAIT, mouse, settle, win  # noqa: E402,F401


def hover(widget, pos):
    QApplication.sendEvent(
        widget,
        QMouseEvent(QEvent.MouseMove, QPointF(int(pos[0]), int(pos[1])), Qt.NoButton, Qt.NoButton, Qt.NoModifier),
    )


def test_hovering_the_curve_reads_out_s_kappa_and_links_the_crosshair(win, qtbot):
    settle(qtbot, win)
    c = win.results.curve
    i = 137
    pos = win.viewport.world_to_display(c.Q[i : i + 1])[0]
    hover(win.viewport.plotter.interactor, pos)
    qtbot.waitUntil(lambda: win.readout.index is not None)
    j = win.readout.index
    D = win.viewport.world_to_display(c.Q)
    assert np.linalg.norm(D[j] - pos) <= np.linalg.norm(D - pos, axis=1).min() + 1e-9  # nearest point
    P = win.session.points
    near = int(np.argmin(np.linalg.norm(P - c.Q[j], axis=1)))
    text = win.readout.label.text()
    assert f"s = {c.arc[j]:.4g}" in text and f"κ = {c.kappa[j]:.4g}" in text
    assert f"κ′ = {c.kappa_prime[j]:.4g}" in text and f"near control point {near}" in text
    assert np.allclose(win.viewport.scene.meshes["marker"].points[0, :2], c.Q[j])
    assert win.panels["CurvaturePanel"].view.cross["s"] == pytest.approx(c.arc[j])
    assert win.panels["EdgePanel"].view.cross["edge"] == j
    hover(win.viewport.plotter.interactor, (2, 2))  # away from the curve
    qtbot.waitUntil(lambda: win.readout.index is None)
    assert "marker" not in win.viewport.scene.meshes and "s" not in win.panels["CurvaturePanel"].view.cross


def test_hovering_a_plot_moves_the_marker_on_the_curve(win, qtbot):
    settle(qtbot, win)
    panel = win.panels["CurvaturePanel"]
    qtbot.waitUntil(lambda: panel.view.axes != [])
    info = panel.view.axes[0]
    x0, y0, w, h = info.rect
    pos = (int(x0 + 0.3 * w), int(y0 + 0.5 * h))
    hover(panel.view, pos)
    qtbot.waitUntil(lambda: win.readout.index is not None)
    s = info.xlim[0] + (pos[0] - x0) / w * (info.xlim[1] - info.xlim[0])
    c = win.results.curve
    assert win.readout.index == np.searchsorted(c.arc, s)
    assert np.allclose(win.viewport.scene.meshes["marker"].points[0, :2], c.Q[win.readout.index])


def test_control_points_can_be_typed_and_pasted_with_undo(win, qtbot):
    settle(qtbot, win)
    table = win.point_table
    P0 = win.session.points
    assert table.rowCount() == len(P0) and float(table.item(3, 1).text()) == P0[3, 1]
    table.item(3, 0).setText("2.5")
    settle(qtbot, win)
    assert win.session.points[3, 0] == 2.5 and np.array_equal(np.delete(win.session.points, 3, 0), np.delete(P0, 3, 0))
    table.item(2, 1).setText("abc")
    settle(qtbot, win)
    assert "is not a number" in win.viewport.banner.text() and table.item(2, 1).text() == f"{P0[2, 1]:.10g}"
    table.item(2, 1).setText("1e400")  # inf: refused by the model
    settle(qtbot, win)
    assert win.viewport.banner.text().startswith("point 2: coordinates must be finite")  # said once
    assert "point 2: point 2" not in win.viewport.banner.text() and win.session.points[2, 1] == P0[2, 1]
    table.setCurrentCell(6, 0)
    table.paste("1\t2\n3, 4\n5 6\n")  # rows 6, 7 and one more
    settle(qtbot, win)
    P = win.session.points
    assert len(P) == 9 and np.array_equal(P[6:], [[1, 2], [3, 4], [5, 6]])
    assert table.rowCount() == 9 and len(win.results.curve.Q) == 9 * 2**6
    table.paste("1, two")
    assert "line 1" in win.viewport.banner.text() and len(win.session.points) == 9
    win.session.undo()
    win.session.undo()
    settle(qtbot, win)
    assert np.array_equal(win.session.points, P0) and table.item(3, 0).text() == f"{P0[3, 0]:.10g}"


def test_compare_two_schemes(win, qtbot):
    from scipy.spatial.distance import directed_hausdorff
    from subdivstudio import schemes

    settle(qtbot, win)
    panel = win.panels["ComparePanel"]
    win.docks["ComparePanel"].raise_()
    panel.family.setCurrentIndex([panel.family.itemData(i) for i in range(panel.family.count())].index("L"))
    panel.k.setValue(3)
    panel.enabled.setChecked(True)
    qtbot.waitUntil(lambda: panel.comparison is not None, timeout=20000)
    comp = panel.comparison
    A = win.results.curve.Q
    B = schemes.make("L", k=3).subdivide(win.session.points, levels=6, closed=True)
    # the compiled kernels and the numpy forms agree to 1e-12 (schemes.kernels), and which of them a
    # thread uses depends on whether the kernels were warm when it ran: equal to rounding, not bit for bit
    # the comparison starts at the limit point of control point 0 (docs/conventions.md): B rolled to there
    from subdivstudio.app.origin import origin_index

    B = np.roll(B, -int(origin_index("L", {"k": 3}, 6, True, len(B))), axis=0)
    np.testing.assert_allclose(win.viewport.scene.meshes["compare"].points[:, :2], B, rtol=0, atol=1e-12)
    want = max(directed_hausdorff(A, B)[0], directed_hausdorff(B, A)[0])
    assert comp.hausdorff == pytest.approx(want, rel=1e-12) and comp.hausdorff > 0
    assert f"Hausdorff {want:.4g}" in panel.distance.text()
    qtbot.waitUntil(
        lambda: panel.figure is not None and len(panel.figure.axes) == 2 and len(panel.figure.axes[1].lines) > 0,
        timeout=20000,
    )
    assert panel.figure.axes[1].get_title() == "L-scheme"
    panel.enabled.setChecked(False)
    settle(qtbot, win)
    assert "compare" not in win.viewport.scene.meshes


def test_help_about_shortcuts_and_what_am_i_looking_at(win, qtbot):
    import numpy
    import vtk

    about = win.about_text()
    assert f"<td>numpy</td><td>{numpy.__version__}</td>" in about
    assert f"<td>vtk</td><td>{vtk.vtkVersion.GetVTKVersion()}</td>" in about
    from subdivstudio.app.qt.help import opengl_renderer

    gl = opengl_renderer(win.viewport.plotter)
    assert gl != "unknown" and gl in about
    assert "<td>Viewport</td><td>native window (VTK)</td>" in about  # under Xvfb: X11, native
    assert "Ctrl+Y" in win.shortcuts_text() and "zoom about the cursor" in win.shortcuts_text()
    text = win.explanations_text()
    for title, fig in (
        ("Curvature", "Figure 9"),
        ("Edge lengths", "Figure 8"),
        ("c/√a", "Figure 10"),
        ("Regularity", "Table 1"),
    ):
        assert title in text and fig in text
    assert "Figure 9" in win.panels["CurvaturePanel"].toolTip()


def test_a_view_update_while_the_comparison_runs_keeps_its_result(win, qtbot):
    """Tick "compare with", then a view-only update before the comparison is done (the zoom timer after a
    wheel turn, a display option): the comparison is still shown (it was dropped as outdated, and the
    view update starts none, so the panel stayed empty until the next edit)."""
    settle(qtbot, win, 300)
    panel = win.panels["ComparePanel"]
    win.docks["ComparePanel"].raise_()
    panel.enabled.setChecked(True)  # starts the comparison; its result arrives after this turn
    win.update_all("view")  # new results, the same curve
    qtbot.waitUntil(lambda: panel.comparison is not None, timeout=WAIT)
    assert "Hausdorff" in panel.distance.text()


def test_a_panel_png_export_over_the_image_limit_is_refused_at_once(win, qtbot, tmp_path):
    """The export dialog allows 40 x 40 in at up to 1200 DPI (48000 px a side, 9 GB, drawn on the GUI
    thread): a PNG over the offscreen limit (docs/limits.md) is refused with the size
    named, the dialog says so beforehand, and vector formats are not limited."""
    import time

    from subdivstudio.app.qt.export_dialog import PanelExportDialog

    settle(qtbot, win, 300)
    panel = win.panels["CurvaturePanel"]
    dialog = PanelExportDialog(panel, win)
    dialog.width.setValue(40)
    dialog.height.setValue(40)
    dialog.dpi.setValue(300)
    assert "12000 × 12000 px" in dialog.pixels.text() and "too large for a PNG" in dialog.pixels.text()
    t0 = time.perf_counter()
    assert not win._export("the panel", lambda: panel.save(tmp_path / "big.png", size=(40, 40), dpi=300))
    assert time.perf_counter() - t0 < 2.0 and not (tmp_path / "big.png").exists()
    assert "12000x12000" in win.status.toolTip() or "12000x12000" in win.status.text()
    assert win._export("the panel", lambda: panel.save(tmp_path / "big.svg", size=(40, 40), dpi=300))
    dialog.dpi.setValue(200)
    assert "too large" not in dialog.pixels.text()


def test_what_am_i_looking_at_says_every_paragraph_in_full(win, qtbot):
    """Help > What am I looking at: the basis entry's "|φ| < τ. Generalized LR paper, Figures 1, 3, 4 ..."
    was cut after "|φ|" (the "<" read as a tag); the box's text, as Qt renders it, holds every entry."""
    from qtpy.QtGui import QTextDocument

    from subdivstudio.app.qt.help import EXPLAIN

    doc = QTextDocument()
    doc.setHtml(win.explanations_text())
    shown = " ".join(doc.toPlainText().split())
    for text in EXPLAIN.values():
        assert " ".join(text.split()) in shown
