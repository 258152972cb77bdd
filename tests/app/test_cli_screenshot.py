"""``subdiv studio --screenshot``: when the run counts as failed (exit 1) - the grab not written, the
window in an error state, an internal error - decided by main_window.screenshot_problem (under Xvfb)."""

import sys

import pytest

pytest.importorskip("pytestqt")
from subdivstudio.app.qt.main_window import MainWindow, install_excepthook, screenshot_problem  # noqa: E402
from subdivstudio.app.session_io import DEFAULT_SESSION  # noqa: E402
from tests.app.window_helpers import dispose  # noqa: E402


@pytest.fixture
def win(qtbot):
    w = MainWindow(ask_on_close=False)
    assert w.load(DEFAULT_SESSION)
    with qtbot.waitExposed(w, timeout=30000):
        w.show()
    yield w
    dispose(qtbot, w)


def test_a_good_window_passes_and_an_unsaved_grab_fails(win):
    assert len(win.results.curve.Q) == 8 * 2**6
    assert screenshot_problem(win, True, "s.png") == ""
    assert screenshot_problem(win, False, "s.png") == "could not write the screenshot s.png"


def test_an_error_state_fails(win, qtbot):
    win.session.set_levels(14)
    from subdivstudio import schemes

    schemes.set_memory_budget(100_000)
    try:
        win.update_all("all")
        qtbot.waitUntil(lambda: bool(win.error), timeout=10000)
    finally:
        schemes.set_memory_budget(None)
    assert "memory budget" in screenshot_problem(win, True, "s.png")


def test_an_internal_error_fails_even_after_a_good_update(win, qtbot):
    old = sys.excepthook
    install_excepthook(win)
    try:
        sys.excepthook(ValueError, ValueError("boom"), None)
    finally:
        sys.excepthook = old
    win.update_all("all")
    qtbot.wait(100)
    assert screenshot_problem(win, True, "s.png") == "the window shows an error (ValueError: boom); s.png shows it"
