"""Small truths of the window (issue 27): no "*" in the title after undoing back to the saved state, and
a refused polygon's status does not count the last good curve's points as its own."""

import numpy as np

from tests.app.window_helpers import settle, win  # noqa: F401


def test_undo_back_to_the_saved_state_is_not_a_change(win, qtbot, tmp_path):
    settle(qtbot, win)
    assert win.save_to(tmp_path / "s.json")
    settle(qtbot, win)
    assert not win.session.dirty and "*" not in win.windowTitle().replace("[*]", "")
    win.session.set_levels(4)
    settle(qtbot, win)
    assert win.session.dirty and win.isWindowModified() and " * · " in win.status.text()
    win.session.undo()
    settle(qtbot, win)
    assert not win.session.dirty and not win.isWindowModified() and " * · " not in win.status.text()
    win.session.redo()
    settle(qtbot, win)
    assert win.session.dirty and win.isWindowModified()
    win.session.set_view(show_comb=True)  # a view change is a change, whatever undo does
    win.session.undo()
    settle(qtbot, win)
    assert win.session.dirty


def test_a_refused_polygon_is_not_said_to_have_the_last_curves_points(win, qtbot):
    """Two control points under the κ-scheme (which needs three): the status said "2 control points →
    192 curve points", the points of the last good curve."""
    settle(qtbot, win)
    win.session.set_closed(False)
    settle(qtbot, win)
    N = len(win.results.curve.Q)
    win.session.set_points(np.array([[0.0, 0.0], [1.0, 0.5]]))
    settle(qtbot, win)
    assert win.results.stale
    text = win.status.text()
    assert f"2 control points → no curve of these (the last good one shown, {N} points)" in text
    assert f"→ {N} curve points" not in text


def test_a_mask_that_is_normalised_is_said_to_be(win, qtbot):
    """1, 4, 6, 4, 1 was silently made 1/8, 1/2, 3/4, 1/2, 1/8 (each parity scaled to sum to 1)."""
    from subdivstudio import schemes
    from tests.app.window_helpers import select

    settle(qtbot, win)
    sp = win.scheme_panel
    select(sp.family, "mask")
    settle(qtbot, win)
    sp.mask.setText("1, 4, 6, 4, 1")
    sp.offset.setValue(-2)
    sp.mask.editingFinished.emit()
    settle(qtbot, win)
    assert (
        "the mask 1, 4, 6, 4, 1 was normalised: its even and its odd coefficients are each scaled to sum "
        "to 1, giving 1/8, 1/2, 3/4, 1/2, 1/8"
    ) in win.status.text()
    cubic = schemes.make("L", k=2).subdivide(win.session.points, levels=win.session.levels, closed=True)
    assert len(win.results.curve.Q) == len(cubic)
    win.say("")  # the word said goes
    sp.mask.setText("1/8, 1/2, 3/4, 1/2, 1/8")  # already normalised: nothing said
    sp.mask.editingFinished.emit()
    settle(qtbot, win)
    assert win.session.scheme_params["coeffs"] == [0.125, 0.5, 0.75, 0.5, 0.125]
    assert "normalised" not in win.status.text()
