"""Cancelling (Esc) while a big curve is computed: the viewport keeps the previous curve and says
that it is not of the current settings (e.g. a C-scheme curve at 14 levels after κ was chosen while it
ran), until a curve of the session is shown again; the basis and regularity panels show the scheme
they are of."""

from qtpy.QtWidgets import QApplication

from subdivstudio.app.qt import workers
from .window_helpers import WAIT, settle, win  # noqa: F401 - the fixture


def test_a_cancelled_curve_is_said_until_a_curve_of_the_session_is_shown(win, qtbot):
    settle(qtbot, win)
    shown = len(win.results.curve.Q)
    assert shown == 8 * 2**6 and not win.viewport.banner.isVisible()
    _big_change_cancelled(win, qtbot, lambda: None)
    assert win.session.levels == 14 and len(win.results.curve.Q) == shown  # the old curve stays ...
    banner = win.viewport.banner
    assert banner.isVisible() and "cancelled" in banner.text()  # ... and is said to be old
    assert "not of these settings" in banner.text()
    win.scheme_panel.levels.setValue(6)
    settle(qtbot, win)
    assert len(win.results.curve.Q) == shown and not banner.isVisible()


def test_a_curve_of_earlier_settings_that_finishes_after_the_cancel_is_not_shown(win, qtbot):
    """As found: a big curve computed, the scheme changed meanwhile (its curve waits for the first to
    end), then Esc; the first job, past its last cancel check, finished after the Esc and its curve (the
    previous scheme's) was shown under the new scheme's settings, the note with it gone."""
    from qtpy.QtCore import QThreadPool

    settle(qtbot, win)
    shown = len(win.results.curve.Q)
    win.scheme_panel.levels.setValue(14)
    qtbot.waitUntil(lambda: win._job is not None and "curve" in win.runner.jobs, timeout=WAIT)
    workers.start_deferred()
    assert QThreadPool.globalInstance().waitForDone(60000)  # the κ job is done, its result not delivered
    win.session.set_scheme("C", {"k": 2})
    win._timer.stop()
    win._flush()  # the change, before the κ result arrives
    assert win._queued is not None  # C waits for the κ job
    win.cancel_analysis()
    settle(qtbot, win)
    QApplication.processEvents()
    assert len(win.results.curve.Q) == shown  # not the κ curve of 14 levels under "C"
    assert win.viewport.banner.isVisible() and "cancelled" in win.viewport.banner.text()


def test_the_scheme_panel_shows_a_new_familys_fields_while_its_big_curve_is_computed(win, qtbot):
    """Found with the one above: at 14 levels, choosing Dubuc–Deslauriers left its n disabled and κ's k
    enabled until the curve arrived (seconds), and for good if it was cancelled."""
    from .window_helpers import select

    settle(qtbot, win)
    workers.hold_jobs()  # the curve jobs wait: the fields must not depend on their end
    try:
        win.scheme_panel.levels.setValue(14)
        qtbot.waitUntil(lambda: win._job is not None, timeout=WAIT)
        select(win.scheme_panel.family, "DD")
        qtbot.waitUntil(lambda: not win._pending, timeout=WAIT)
        sp = win.scheme_panel
        assert win.session.scheme_name == "DD" and win._job is not None
        assert sp.n.isEnabled() and not sp.order.isEnabled() and sp.n.value() == win.session.scheme_params["n"]
        win.cancel_analysis()
        assert sp.n.isEnabled() and sp.family.currentData() == "DD"
    finally:
        workers.release_jobs()
    settle(qtbot, win)


def _big_change_cancelled(win, qtbot, change):
    workers.hold_jobs()  # the curve job waits: cancelled before it can finish, every run
    try:
        win.scheme_panel.levels.setValue(14)
        qtbot.waitUntil(lambda: win._job is not None, timeout=WAIT)
        change()
        qtbot.waitUntil(lambda: not win._pending, timeout=WAIT)
        win.cancel_analysis()
    finally:
        workers.release_jobs()
    settle(qtbot, win)
    qtbot.waitUntil(lambda: not win.runner.jobs, timeout=WAIT)
    QApplication.processEvents()


def test_a_cancelled_scheme_change_leaves_no_panel_showing_the_old_scheme_as_current(win, qtbot):
    """At 14 levels, Dubuc–Deslauriers chosen, then Esc: the basis and regularity panels never show the
    κ-scheme's unmarked.  A scheme change that waits for its big curve blanks them at once; Esc says they are
    cancelled, and the curve panels (the last curve's) say so over a veil; the
    next curve of the session replaces all of it."""
    from subdivstudio.app.qt.updates import PANEL_CANCELLED
    from .window_helpers import select

    settle(qtbot, win)
    qtbot.waitUntil(lambda: not win.runner.jobs, timeout=WAIT)
    for name in ("CurvaturePanel", "BasisPanel"):
        qtbot.waitUntil(lambda: win.panels[name].view.image is not None, timeout=WAIT)
    _big_change_cancelled(win, qtbot, lambda: select(win.scheme_panel.family, "DD"))
    assert win.session.scheme_name == "DD" and win.results.curve is not None
    basis, curv = win.panels["BasisPanel"].view, win.panels["CurvaturePanel"].view
    assert basis.image is None and basis.message == PANEL_CANCELLED
    assert curv.image is not None and curv.outdated == PANEL_CANCELLED
    win.scheme_panel.levels.setValue(6)  # a curve of the session again
    settle(qtbot, win)
    qtbot.waitUntil(lambda: not win.runner.jobs, timeout=WAIT)
    qtbot.waitUntil(lambda: basis.image is not None and not curv.outdated, timeout=WAIT)
    assert win.results.curve is not None and win.panels["BasisPanel"].figure_results is win.results


def test_after_a_cancelled_level_change_a_zoom_s_curve_redraws_the_panels(win, qtbot):
    """Levels 6 -> 14, Esc: the curve panels (of 6 levels) are veiled "cancelled"; a zoom then computes the
    14-level curve for the view, and the panels are drawn for it too (a view update redrew none: they kept
    the 6-level curve beside the 14-level one)."""
    from subdivstudio.app.qt.updates import PANEL_CANCELLED

    settle(qtbot, win)
    qtbot.waitUntil(lambda: not win.runner.jobs, timeout=WAIT)
    panel = win.panels["CurvaturePanel"]
    qtbot.waitUntil(lambda: panel.view.image is not None, timeout=WAIT)
    _big_change_cancelled(win, qtbot, lambda: None)
    assert panel.view.outdated == PANEL_CANCELLED and len(win.results.curve.Q) == 8 * 2**6
    win.viewport.zoom_at(200, 200, 1.15)
    qtbot.waitUntil(lambda: len(win.results.curve.Q) == 8 * 2**14, timeout=60000)
    settle(qtbot, win)
    qtbot.waitUntil(lambda: panel.figure_results is win.results and not panel.view.outdated, timeout=60000)
    assert not win.viewport.banner.isVisible()
