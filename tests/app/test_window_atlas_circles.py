"""The atlas panel (the current parameter family's Hölder exponent over a parameter, off the GUI thread,
cached; a click sets the parameter) and the circle panel (the non-stationary schemes against the
κ-scheme on uniform and uneven circle samples).  Each test reads back what the panel shows and compares
it with an independent computation."""

from fractions import Fraction

import numpy as np
import pytest
from qtpy.QtCore import QEvent, QPointF, Qt
from qtpy.QtGui import QMouseEvent
from qtpy.QtWidgets import QApplication

from subdivstudio import schemes
from subdivstudio.analysis import mary
from subdivstudio.analysis.circles import circle_errors, circle_samples
from tests.app.window_helpers import select, settle, win  # noqa: F401

FOUR = "-w, 0, 1/2+w, 1, 1/2+w, 0, -w"


def _atlas(qtbot, win, tmp_path, lo="0", hi="1/8", count=9):
    panel = win.extra_panels["AtlasPanel"]
    panel.cache_dir = tmp_path / "cache"
    win.docks["AtlasPanel"].raise_()
    select(win.scheme_panel.family, "family")
    settle(qtbot, win)
    panel.lo.setText(lo)
    panel.hi.setText(hi)
    panel.count.setValue(count)
    panel.start(force=True)
    qtbot.waitUntil(lambda: panel.atlas is not None and panel.atlas_spec == panel.spec(), timeout=60000)
    qtbot.waitUntil(lambda: panel.figure is not None and not panel.runner.jobs, timeout=30000)
    return panel


def test_the_atlas_panel_shows_the_family_and_a_click_sets_the_slider(win, qtbot, tmp_path):
    panel = _atlas(qtbot, win, tmp_path)
    atlas = panel.atlas
    assert [str(v) for v in atlas.axes[0]] == [str(Fraction(i, 64)) for i in range(9)]
    for v, cell in zip(atlas.axes[0], atlas.cells):  # each cell is the member's exponent (independently)
        ref = mary.holder(schemes.family(FOUR, offset=-3).exact_member(w=v))
        # dyadic w: verified in exact arithmetic, an interval of width < 1e-9 holding the float value
        assert cell["label"] == "verified in exact arithmetic"
        assert cell["lower"] <= ref.lower <= cell["upper"] and cell["upper"] - cell["lower"] < 1e-9
    line = [ln for ln in panel.figure.axes[0].lines if len(ln.get_xdata()) == 9][0]
    assert np.allclose(line.get_xdata(), [float(v) for v in atlas.axes[0]])
    assert np.allclose(line.get_ydata(), [c["upper"] for c in atlas.cells])
    # a click at w ~ 3/64 (in the axes' data coordinates) sets the slider and the session to 3/64
    info = [i for i in panel.view.axes if i.key == "atlas"][0]
    x0, y0, w, h = info.rect
    px = x0 + (3 / 64 + 0.002 - info.xlim[0]) / (info.xlim[1] - info.xlim[0]) * w
    ev = QMouseEvent(QEvent.MouseButtonPress, QPointF(px, y0 + h / 2), Qt.LeftButton, Qt.LeftButton, Qt.NoModifier)
    QApplication.sendEvent(panel.view, ev)
    settle(qtbot, win)
    assert win.session.scheme_params["values"] == {"w": "3/64"}
    assert win.scheme_panel.params_box.sliders["w"].value.text() == "3/64"
    # the same atlas stays (only its marked value moved): no recomputation
    assert panel.atlas is atlas and panel.atlas_spec == panel.spec()


def test_a_rerun_reads_every_cell_from_the_cache(win, qtbot, tmp_path):
    panel = _atlas(qtbot, win, tmp_path)
    first = [c["upper"] for c in panel.atlas.cells]
    panel.atlas = panel.atlas_spec = None
    panel.start(force=True)
    qtbot.waitUntil(lambda: panel.atlas is not None, timeout=60000)
    assert panel.atlas.stats["cache_hits"] == 9 and [c["upper"] for c in panel.atlas.cells] == first
    assert "9 from the cache" in panel.status.text()


def test_a_scheme_without_a_parameter_says_so(win, qtbot):
    panel = win.extra_panels["AtlasPanel"]
    select(win.scheme_panel.family, "L")
    settle(qtbot, win)
    assert panel.family() is None and not panel.compute.isEnabled()
    select(win.scheme_panel.family, "ternary-4point")
    settle(qtbot, win)
    assert panel.param.currentText() == "mu" and panel.compute.isEnabled()


def test_the_circle_panel_shows_the_comparison(win, qtbot):
    panel = win.extra_panels["CirclePanel"]
    win.docks["CirclePanel"].raise_()
    panel.n.setValue(6)
    qtbot.waitUntil(
        lambda: panel.figure is not None and not panel.runner.jobs and bool(panel.numbers.text()), timeout=30000
    )
    assert panel.settings() == (6, 6, 0.3, 2)
    ax = panel.figure.axes[0]  # uniform samples, radius error
    labels = [ln.get_label() for ln in ax.lines]
    assert labels == [
        "exp-4point (non-stationary)",
        "exp-bspline, prescaled",
        "kappa, k=2",
        "four-point (DD, stationary)",
    ]
    P, _ = circle_samples(6)
    ref = circle_errors(schemes.make("exp-4point", n=6), P, levels=6)
    assert np.max(ax.lines[0].get_ydata()) == pytest.approx(ref["radius"] + 1e-17, rel=1e-9)
    assert ref["radius"] < 1e-12  # uniform samples: on the circle
    assert f"{ref['radius']:.1e} / {ref['curvature']:.1e}" in panel.numbers.text()
    Pu, _ = circle_samples(6, 0.3)  # uneven: the stationary four-point scheme leaves the circle
    dd = circle_errors(schemes.make("DD", n=2, k=0), Pu, levels=6)
    shown = panel.figure.axes[2].lines[3].get_ydata()  # uneven samples, radius error, DD four-point
    assert np.max(shown) == pytest.approx(dd["radius"] + 1e-17, rel=1e-12) and dd["radius"] > 1e-2
    kappa = circle_errors(schemes.make("kappa", k=2), Pu, levels=6)
    assert kappa["radius"] < 1e-13  # the κ-scheme keeps uneven samples on the circle
