"""A session whose polygon gives no curve at all (a closed κ-scheme polygon of two points): the
curvature and c/sqrt(a) panels say "no curve", not "last good curve — not this polygon", and draw no
empty κ' axes; a last good curve, when there is one, is still called so."""

import json

from subdivstudio.app.qt.main_window import MainWindow
from subdivstudio.app.qt.panels import STALE_NOTE
from .window_helpers import WAIT, dispose, settle

TWO_POINTS = {
    "format": "subdivision-studio-session",
    "version": 1,
    "points": [[0, 0], [1, 0]],
    "closed": True,
    "scheme": {"name": "kappa", "params": {"k": 2}},
    "levels": 6,
}


def titles(panel):
    """The axes titles of the panel's last picture, as one line each (a cut title is wrapped)."""
    return [" ".join(ax.get_title().split()) for ax in panel.figure.axes]


def open_window(qtbot, path):
    w = MainWindow(ask_on_close=False)
    w.load(path)
    with qtbot.waitExposed(w, timeout=WAIT):
        w.show()
    settle(qtbot, w, 300)
    return w


def wait_rendered(qtbot, w, names):
    qtbot.waitUntil(
        lambda: all(w.panels[n].figure is not None and w.panels[n].figure_results is w.results for n in names),
        timeout=WAIT,
    )


def test_no_curve_is_not_called_the_last_good_curve(qtbot, tmp_path):
    path = tmp_path / "two.json"
    path.write_text(json.dumps(TWO_POINTS))
    w = open_window(qtbot, path)
    try:
        assert w.results.stale and w.results.curve is None and "at least 3 points" in w.error
        names = [n for n in ("CurvaturePanel", "RatioPanel") if w.panels[n].isVisible()]
        assert names == ["CurvaturePanel", "RatioPanel"], names
        wait_rendered(qtbot, w, names)
        for n in names:
            assert STALE_NOTE not in titles(w.panels[n]), n
        kappa, kappa_prime = w.panels["CurvaturePanel"].figure.axes
        assert not kappa_prime.axison  # no empty κ' axes under "no curve"
    finally:
        dispose(qtbot, w)


def test_a_last_good_curve_is_still_called_so(qtbot, tmp_path):
    """The note stays where it is true: a good curve, then a polygon that gives none."""
    path = tmp_path / "three.json"
    path.write_text(json.dumps({**TWO_POINTS, "points": [[0, 0], [1, 0], [0.5, 1]]}))
    w = open_window(qtbot, path)
    try:
        assert not w.error and w.results.curve is not None
        w.session.delete_point(2)
        settle(qtbot, w, 300)
        assert w.results.stale and w.results.curve is not None and "at least 3 points" in w.error
        wait_rendered(qtbot, w, ["CurvaturePanel"])
        assert STALE_NOTE in titles(w.panels["CurvaturePanel"])
    finally:
        dispose(qtbot, w)
