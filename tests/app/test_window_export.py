"""Publication export of the viewport (issue 27): PNG at a chosen size and DPI, SVG and PDF as vector
paths, no hover marker; every view into one folder in one action; a confirmation in the status bar;
dialogs that suggest a name."""

import numpy as np
from matplotlib.image import imread

from subdivstudio.app.qt.readout import MARKER_COLOR
from tests.app.window_helpers import settle, win  # noqa: F401


def _marker_on(win):
    """The hover readout's red marker on curve point 40 (as when the pointer is over the curve)."""
    win.readout.show_index(40)
    assert "marker" in win.viewport.scene.meshes


def test_viewport_png_at_a_chosen_size_and_dpi_without_the_hover_marker(win, qtbot, tmp_path, monkeypatch):
    """The export wrote a screen-sized PNG with the red hover marker in it: now the asked size at the
    asked DPI, the scene's colours and no marker; the dialog's choice is used and the status bar says
    where the file went."""
    from subdivstudio.app.qt import export_dialog

    settle(qtbot, win)
    _marker_on(win)

    def accept(self):
        self.width.setValue(4.0)
        self.height.setValue(3.0)
        self.dpi.setValue(150)
        return True

    monkeypatch.setattr(export_dialog.ViewportExportDialog, "exec_", accept)
    monkeypatch.setattr(win, "_ask", lambda *a: tmp_path / "v.png")
    assert win.export_viewport()
    img = (imread(tmp_path / "v.png")[..., :3] * 255).astype(int)
    assert img.shape[:2] == (450, 600)
    red = np.array([int(MARKER_COLOR[i : i + 2], 16) for i in (1, 3, 5)])
    assert np.abs(img - red).sum(axis=2).min() > 60  # no marker pixel
    assert (np.abs(img - np.array([224, 123, 0])).sum(axis=2) < 40).sum() > 50  # the control points
    assert f"exported the viewport to {tmp_path / 'v.png'}" in win.status.text()


def test_viewport_svg_and_pdf_are_vector_paths(win, qtbot, tmp_path):
    settle(qtbot, win)
    _marker_on(win)
    svg = win.save_viewport(tmp_path / "v.svg", (5, 4), 100).read_text()
    assert "<image" not in svg  # no raster anywhere
    assert svg.count("<path") >= len(win.results.drawn.Q)  # a path per curve segment at least
    pdf = win.save_viewport(tmp_path / "v.pdf", (5, 4), 100).read_bytes()
    assert pdf.startswith(b"%PDF") and b"/Subtype /Image" not in pdf


def test_export_all_views_to_a_folder_in_one_action(win, qtbot, tmp_path):
    settle(qtbot, win)
    for panel in win.panels.values():
        qtbot.waitUntil(lambda p=panel: p.results is not None or not p.isVisible(), timeout=30000)
    out = tmp_path / "figures"
    written = win.export_all(out)
    names = {p.name for p in written}
    for view in ("viewport", "curvature", "edge-lengths", "basis-function"):
        assert {f"untitled-{view}.png", f"untitled-{view}.svg"} <= names
    assert all(p.exists() and p.stat().st_size > 1000 for p in written)
    assert f"exported {len(written)} files" in win.status.text() and str(out) in win.status.text()


def test_save_dialogs_suggest_a_name(win, qtbot, monkeypatch, tmp_path):
    from qtpy.QtWidgets import QFileDialog

    settle(qtbot, win)
    asked = []
    monkeypatch.setattr(
        QFileDialog,
        "getSaveFileName",
        staticmethod(lambda parent, title, start, filt: (asked.append(start), ("", ""))[1]),
    )
    win.export_viewport(size_in=(4, 3), dpi=100)
    win.export_curve_csv()
    win.save_as()
    assert asked == ["untitled-viewport.png", "untitled-curve.csv", "untitled.json"]
    win.session.path = tmp_path / "arrow.json"
    win.export_csv()
    assert asked[-1] == str(tmp_path / "arrow-points.csv")


def test_each_panel_exports_exactly_what_it_plots_as_csv(win, qtbot, tmp_path):
    """κ(s), κ′(s) of the whole curve, the edge lengths by index and c/√a by stage, at full precision."""
    settle(qtbot, win)
    assert win.export_panel_csv("CurvaturePanel", tmp_path / "k.csv")
    data = np.loadtxt(tmp_path / "k.csv", delimiter=",", skiprows=1)
    c = win.results.curve
    np.testing.assert_array_equal(data, np.c_[c.arc, c.kappa, c.kappa_prime])
    assert (tmp_path / "k.csv").read_text().splitlines()[0] == "s,kappa,kappa_prime"
    assert f"exported the data of {win.panels['CurvaturePanel'].title} to {tmp_path / 'k.csv'}" in win.status.text()
    assert win.export_panel_csv("EdgePanel", tmp_path / "e.csv")
    e = np.loadtxt(tmp_path / "e.csv", delimiter=",", skiprows=1)
    np.testing.assert_array_equal(e, np.c_[np.arange(len(c.edges)), c.edges])
    assert win.export_panel_csv("RatioPanel", tmp_path / "r.csv")
    r = np.loadtxt(tmp_path / "r.csv", delimiter=",", skiprows=1)
    np.testing.assert_array_equal(r[:, 1], win.results.ratios)
    assert not win.export_panel_csv("ComparePanel", tmp_path / "none.csv")  # compare off: said
    assert "no comparison is shown" in win.viewport.banner.text()
