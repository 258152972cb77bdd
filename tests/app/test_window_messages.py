"""What the window says about the custom-mask family, files and exports (the failure banner, news in the
status bar) and titles and notes that are never cut off; each test reads back what the window shows
(banner and panel text, the window's size, the session)."""

from subdivstudio import schemes
from subdivstudio.app import numbers
from subdivstudio.app.numbers import format_numbers
from subdivstudio.schemes.mask import exact_mask
from tests.app.window_helpers import select, settle, win  # noqa: F401


def _apply_mask(qtbot, win, text, offset=None):
    sp = win.scheme_panel
    if offset is not None:
        sp.offset.blockSignals(True)
        sp.offset.setValue(offset)
        sp.offset.blockSignals(False)
    sp.mask.setText(text)
    sp.mask.editingFinished.emit()
    settle(qtbot, win)


def test_a_long_mask_is_said_briefly_and_the_window_keeps_its_size(win, qtbot):
    select(win.scheme_panel.family, "mask")
    settle(qtbot, win)
    dd = schemes.make("DD", n=8, k=16).mask()  # 271 coefficients, accepted
    _apply_mask(qtbot, win, format_numbers(dd.coeffs), dd.offset)
    assert len(win.session.scheme_params["coeffs"]) == 271 and not win.viewport.banner.isVisible()
    size = win.size()
    _apply_mask(qtbot, win, "abc")
    banner = win.viewport.banner.text()
    assert banner.startswith("The mask was not applied: entry 1 of the mask ('abc') is not a number")
    assert "(271 numbers) at offset -143." in banner and len(banner) < 400  # not all 271 of them
    assert win.size() == size  # the banner did not grow the window
    # the float mask meets its 32 sum rules to rounding, relative to each coefficient, and is analysed like
    # DD n = 8, k = 16 (tests/schemes/test_float_mask_rules.py): no refusal is waited for here
    used = exact_mask(win.session.scheme_params["coeffs"], win.session.scheme_params["offset"])
    assert used.rules == 32 and used.distance < 1e-16
    select(win.scheme_panel.family, "L")  # supersedes the minutes-long analysis of the 271-coefficient mask
    settle(qtbot, win)


def test_a_huge_exponent_is_refused_without_forming_the_number(win, qtbot, monkeypatch):
    formed = []
    real = numbers.Fraction
    monkeypatch.setattr(numbers, "Fraction", lambda x: (isinstance(x, str) and formed.append(x)) or real(x))
    select(win.scheme_panel.family, "mask")
    settle(qtbot, win)
    _apply_mask(qtbot, win, "1e999999999, 1")  # Fraction would form 10**999999999 (1e10000000: 11 s)
    assert win.viewport.banner.text().startswith(
        "The mask was not applied: entry 1 of the mask (1e999999999) is too large for a float64"
    )
    _apply_mask(qtbot, win, "1/8, 0.5, 3/4, 5e-1, .125")
    assert win.session.scheme_params["coeffs"] == [0.125, 0.5, 0.75, 0.5, 0.125]
    assert formed == ["1/8", "3/4"]  # decimals are read by float, fractions exactly
    assert not win.viewport.banner.isVisible()


def _titles_fit(name, fig):
    """Every axes title of a rendered panel figure lies inside the figure, all of its text drawn."""
    for ax in fig.axes:
        title = ax.title
        if not title.get_text():
            continue
        box, page = title.get_window_extent(fig.canvas.get_renderer()), fig.bbox
        assert page.x0 - 0.5 <= box.x0 and box.x1 <= page.x1 + 0.5, (name, title.get_text(), box, page)
        assert "".join(title._get_wrapped_text().split()) == "".join(title.get_text().split())


def test_the_greyed_panels_note_is_never_cut_off_and_only_on_the_polygons_panels(win, qtbot):
    import numpy as np

    win.resize(1100, 700)  # narrow docks (a 1366 x 768 screen)
    win.docks["RegularityPanel"].raise_()
    settle(qtbot, win)
    win.session.set_polygon(np.array([[0.0, 0.0], [1.0, 0.5]]), True)  # a closed 2-gon: refused
    settle(qtbot, win)
    assert win.viewport.banner.text().startswith("A closed κ-scheme polygon needs at least 3 points")
    for name in ("CurvaturePanel", "RatioPanel", "BasisPanel", "RegularityPanel"):
        panel = win.panels[name]
        qtbot.waitUntil(lambda p=panel: p.figure_results is win.results, timeout=30000)  # its figure, not the last
        _titles_fit(name, panel.figure)
        note = "last good curve" in " ".join(panel.figure.axes[0].get_title().split())
        assert note == (name in ("CurvaturePanel", "RatioPanel")), name  # the scheme's own are not greyed


def test_the_regularity_title_of_an_implicit_scheme_is_never_cut_off(win, qtbot):
    win.resize(1100, 700)
    win.docks["RegularityPanel"].raise_()
    select(win.scheme_panel.family, "implicit")  # β = 1, 0, -9, 16, -9, 0, 1
    settle(qtbot, win)
    panel = win.panels["RegularityPanel"]
    qtbot.waitUntil(
        lambda: (
            panel.figure_results is win.results
            and panel.holder is not None
            and "certified numerically for the truncated mask" in " ".join(panel.figure.axes[0].get_title().split())
        ),
        timeout=30000,
    )
    _titles_fit("RegularityPanel", panel.figure)


def test_the_window_can_take_its_first_size_on_a_1366_x_768_screen(win, qtbot):
    from qtpy.QtCore import QRect
    from subdivstudio.app.qt.main_window import initial_size

    class Screen:
        def availableGeometry(self):
            return QRect(0, 0, 1366, 728)  # a 768 px screen less a 40 px task bar

    w, h = initial_size(Screen())
    win.resize(w, h)
    qtbot.waitUntil(lambda: win.size().height() == h and win.size().width() == w, timeout=5000)
    assert win.minimumSizeHint().height() <= h  # the docks' minimum sizes do not force it taller
    area = win.docks["Scheme"].widget()  # the scheme panel scrolls instead
    assert area.widget() is win.scheme_panel and area.verticalScrollBar().maximum() > 0
    assert area.horizontalScrollBar().maximum() == 0


def test_a_wrapped_title_leaves_the_y_label_inside_the_panel(win, qtbot):
    from subdivstudio.app.qt.figure_view import render

    panel = win.panels["RegularityPanel"]  # the κ-scheme's estimate, a y label
    win.docks["RegularityPanel"].raise_()
    settle(qtbot, win)
    qtbot.waitUntil(lambda: panel.estimate is not None, timeout=30000)
    for size in ((panel.view.width(), panel.view.height()), (260, 150)):
        shown, _, _ = panel.render_figure(win.results, panel.snapshot(), size, 1.0)  # on screen
        exported, _, _ = render(lambda f: panel._build_all(f, win.results, panel.snapshot()), size, 1.0)
        for fig in (shown, exported):
            label = fig.axes[0].yaxis.label
            assert label.get_text() and label.get_window_extent(fig.canvas.get_renderer()).x0 >= -0.5
            _titles_fit("RegularityPanel", fig)


def test_a_session_that_cannot_be_opened_says_so_and_what_stays(win, qtbot, tmp_path):
    import json

    bad = tmp_path / "bad-mask.json"
    bad.write_text(
        json.dumps(
            {
                "format": "subdivision-studio-session",
                "version": 1,
                "closed": True,
                "points": [[0, 0], [1, 0], [1, 1], [0, 1]],
                "levels": 4,
                "scheme": {"name": "mask", "params": {"coeffs": [1, 2, 3], "offset": 0}},
            }
        )
    )
    settle(qtbot, win)
    before = win.session.to_dict()
    assert win.load(bad) is False
    settle(qtbot, win)
    banner = win.viewport.banner.text()
    assert banner.startswith(f"The session was not opened: {bad}: scheme: the mask has no factor (1+z)")
    assert banner.endswith("The window keeps the session it had.") and win.session.to_dict() == before
    assert win.status.text().startswith("⚠ The session was not opened")


def test_a_new_scheme_never_shows_the_old_schemes_basis_or_regularity(win, qtbot):
    settle(qtbot, win)
    basis, reg = win.panels["BasisPanel"], win.panels["RegularityPanel"]
    win.docks["RegularityPanel"].raise_()
    qtbot.waitUntil(
        lambda: (
            basis.figure is not None
            and reg.figure is not None
            and reg.estimate is not None
            and "κ-scheme" in reg.figure.axes[0].get_title()
        ),
        timeout=30000,
    )
    select(win.scheme_panel.family, "C")
    win._timer.stop()
    win._flush()  # the update, before any picture has been rendered
    for panel in (basis, reg):
        assert panel.figure is None and panel.view.image is None  # "updating…", not the κ pictures
    qtbot.waitUntil(
        lambda: (
            reg.figure is not None
            and reg.holder is not None
            and reg.figure.axes[0].get_title().startswith("Hölder 3.2391")
        ),
        timeout=30000,
    )
    qtbot.waitUntil(lambda: basis.figure is not None, timeout=30000)
    assert "S_κ" not in basis.figure.axes[0].get_title()


def test_a_restore_is_news_not_a_failure(win, qtbot, tmp_path, monkeypatch):
    import numpy as np
    from subdivstudio.app import autosave
    from subdivstudio.app.model import Session

    monkeypatch.setenv("SUBDIV_AUTOSAVE_DIR", str(tmp_path))
    settle(qtbot, win)
    square = np.array([[0.0, 0.0], [1.0, 0.0], [1.0, 1.0], [0.0, 1.0]])
    autosave.write(Session(points=square, closed=True, scheme=("C", {"k": 1}), levels=4).to_dict(), None)
    assert win.offer_restore(ask=False)
    assert win.error == "" and not win.viewport.banner.isVisible()  # a screenshot run would exit 0
    assert "· restored the work autosaved at " in win.status.text() and "⚠" not in win.status.text()
    assert np.array_equal(win.session.points, square) and win.session.dirty


def test_an_export_that_cannot_be_written_is_said_and_a_written_one_is_news(win, qtbot, tmp_path):
    from subdivstudio.app.qt.main_window import install_excepthook

    settle(qtbot, win)
    win.internal_error = ""
    install_excepthook(win)
    missing = tmp_path / "no such folder"
    for export, name, what in (
        (win.export_csv, "p.csv", "the control points"),
        (win.export_curve_csv, "c.csv", "the refined curve"),
        (win.export_vtp, "c.vtp", "the curve"),
        (lambda: win.export_viewport(size_in=(4, 3), dpi=100), "v.png", "the viewport"),
    ):
        win._ask = lambda *a, n=name: missing / n
        export()  # a slot: what escapes it would be an internal error
        assert win.viewport.banner.text() == (
            f"Could not export {what}: cannot write {missing / name}: the folder {missing} does not exist."
        )
    assert not win.internal_error
    assert win.export_curve_csv(tmp_path / "curve")
    assert win.error == "" and "· wrote 512 curve points to curve.csv" in win.status.text()
    assert not win.viewport.banner.isVisible()


def test_the_scalar_bar_title_is_drawn_in_a_font_that_has_kappa(win, qtbot):
    from vtkmodules.vtkCommonCore import VTK_FONT_FILE
    from tests.app.window_helpers import scalar_bar

    settle(qtbot, win)
    bar = scalar_bar(win)
    assert bar.GetTitle() == "curvature κ"
    prop = bar.GetTitleTextProperty()  # VTK's built-in Arial has no κ: it drew "curvature"
    assert prop.GetFontFamily() == VTK_FONT_FILE and prop.GetFontFile().endswith("DejaVuSans.ttf")
