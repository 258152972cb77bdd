"""A session whose points the viewport cannot draw (beyond 1e+-150): the studio says so as
``subdiv render`` does, the panels say what they can and cannot show (no panel stuck at "updating...",
no claim of non-finite coordinates for finite ones), and a ``--screenshot`` run fails."""

import numpy as np
import pytest

from subdivstudio import schemes
from subdivstudio.analysis import curves
from subdivstudio.app.model import Session
from subdivstudio.app.pipeline import Pipeline


def ngon(scale, n=8):
    t = np.linspace(0, 2 * np.pi, n, endpoint=False) + 0.2 * np.sin(np.arange(n))
    return scale * np.c_[np.cos(t), 1.3 * np.sin(t)]


@pytest.mark.parametrize("scale", [1e160, 1e200, 1e-200])
def test_pipeline_says_what_the_viewport_cannot_draw(scale):
    res = Pipeline().compute(Session(points=ngon(scale), scheme=("kappa", {"k": 2}), levels=4))
    assert res.stale and res.curve is None
    assert "viewport cannot draw" in res.error


def test_pipeline_still_draws_the_largest_drawable_scale():
    res = Pipeline().compute(Session(points=ngon(1e149), scheme=("kappa", {"k": 2}), levels=4))
    assert not res.error and res.curve is not None


@pytest.mark.parametrize("scale", [1e160, 1e300, 1e-300])
def test_smoothing_ratios_are_scale_free(scale):
    """c/sqrt(a) under S_kappa: the smoothing squared distances and overflowed from about 1e155."""
    s = schemes.make("kappa", k=2)
    ref = curves.smoothing_ratios(ngon(1.0), s, 20)
    assert np.allclose(curves.smoothing_ratios(ngon(scale), s, 20), ref, rtol=1e-12, atol=0)


def test_studio_window_is_in_error_state_for_undrawable_points(qtbot):
    pytest.importorskip("pytestqt")
    from subdivstudio.app.qt.main_window import MainWindow
    from subdivstudio.app.session_io import DEFAULT_SESSION
    from tests.app.window_helpers import dispose, settle

    w = MainWindow(ask_on_close=False)
    w.load(DEFAULT_SESSION)
    with qtbot.waitExposed(w, timeout=30000):
        w.show()
    settle(qtbot, w, 300)
    assert not w.error
    w.session.set_points(ngon(1e160))
    settle(qtbot, w, 300)
    assert "viewport cannot draw" in w.error
    dispose(qtbot, w)
