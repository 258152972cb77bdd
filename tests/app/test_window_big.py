"""Big curves never freeze the window: the full curve stays the data, the views draw a decimated copy,
and the heavy work runs off the GUI thread, latest request wins.  The stall and drag-frame times
themselves are measured by bench/studio.py (`make bench`), not asserted here."""

import threading

import numpy as np
import pytest

pytest.importorskip("pytestqt")
import pyvista as pv  # noqa: E402

from subdivstudio.app import pipeline as pipeline_module  # noqa: E402
from subdivstudio.app.qt import panels as panels_module  # noqa: E402
from tests.app.window_helpers import settle, win  # noqa: E402,F401


def ring(n):
    t = np.linspace(0, 2 * np.pi, n, endpoint=False)
    r = 1 + 0.25 * np.sin(5 * t)
    return np.c_[r * np.cos(t), r * np.sin(t)]


def test_a_million_points_are_data_a_few_thousand_are_drawn(win, qtbot, monkeypatch):
    threads = {"measure": set(), "panel": set()}
    real_measure, real_build = pipeline_module.measure, panels_module.PlotPanel.build

    def measure(Q, closed, *args, **kwargs):
        threads["measure"].add(threading.current_thread() is threading.main_thread())
        return real_measure(Q, closed, *args, **kwargs)

    def build(self, fig, results):
        threads["panel"].add(threading.current_thread() is threading.main_thread())
        return real_build(self, fig, results)

    monkeypatch.setattr(pipeline_module, "measure", measure)
    monkeypatch.setattr(panels_module.PlotPanel, "build", build)
    win.session.set_points(ring(64))
    win.session.set_levels(14)
    settle(qtbot, win)
    c, d = win.results.curve, win.results.drawn
    assert len(c.Q) == 64 * 2**14 and not win.results.stale
    assert threads["measure"] == {False}  # the curve was measured off the GUI thread
    mesh = pv.wrap(win.viewport.scene.actors["curve"].mapper.GetInput())
    assert mesh.n_points == len(d.Q) <= 60000  # what VTK draws
    assert np.array_equal(d.Q, c.Q[d.index])  # a subset of the true curve ...
    keep = {0, len(c.Q) - 1, int(np.nanargmax(c.kappa)), int(np.nanargmin(c.kappa))}
    assert keep <= set(d.index.tolist())  # ... with its ends and curvature extremes
    assert d.kappa_range == (float(np.nanmin(c.kappa)), float(np.nanmax(c.kappa)))
    p = win.results.plotted
    assert len(p.arc) <= 4002 and {int(np.nanargmax(c.kappa_prime)), int(np.nanargmin(c.kappa_prime))} <= set(
        p.index.tolist()
    )
    panel = win.panels["CurvaturePanel"]
    qtbot.waitUntil(
        lambda: panel.figure is not None and len(panel.figure.axes[0].lines[0].get_xdata()) == len(p.arc), timeout=20000
    )  # the panel plots the decimated copy
    assert threads["panel"] == {False}  # panels are rendered off the GUI thread


def test_latest_request_wins(win, qtbot):
    win.session.set_points(ring(16))
    for levels in (14, 13, 12, 11):  # 262k, 131k, 65k, 32k: each off the GUI thread
        win.session.set_levels(levels)
        qtbot.wait(5)
    settle(qtbot, win)
    assert len(win.results.curve.Q) == 16 * 2**11
    assert win._shown_generation == win._generation
    win.session.set_levels(14)
    qtbot.waitUntil(lambda: win._job is not None)
    win.session.set_levels(3)  # small: computed here, the big job dropped
    settle(qtbot, win)
    assert len(win.results.curve.Q) == 16 * 2**3
    qtbot.wait(200)
    assert len(win.results.curve.Q) == 16 * 2**3


def test_switching_to_a_costly_scheme_analyses_it_off_the_gui_thread(win, qtbot, monkeypatch):
    from subdivstudio.app.qt import updates

    seen = []
    real = updates.scheme_analysis

    def analysis(s):
        seen.append(threading.current_thread() is threading.main_thread())
        return real(s)

    monkeypatch.setattr(updates, "scheme_analysis", analysis)
    win.session.set_scheme("DD", {"n": 8, "k": 1})
    settle(qtbot, win)
    qtbot.waitUntil(lambda: not win.results.scheme.pending, timeout=30000)
    assert seen == [False] and win.results.scheme.basis is not None
