"""The colour bar keeps clear of the curve at every size (issue 27): the bar has a strip of the window
of its own (app.bar_region), the curve's renderer ends where the strip begins.  Read back from the
window's pixels at several window sizes, after a fit and after a point is dragged to the right edge:
the strip's pixels are exactly those of the bar alone, whatever the curve does."""

import numpy as np
import pytest

pytest.importorskip("pytestqt")
from qtpy.QtCore import QEvent  # noqa: E402
from qtpy.QtWidgets import QApplication  # noqa: E402

from tests.app.window_helpers import mouse, move_pressed, release_at, settle, win  # noqa: E402,F401


def frame(win) -> np.ndarray:
    """The viewport's current frame as an (H, W, 3) array of device pixels."""
    img = win.viewport.frame_image()
    if img is None:
        return np.asarray(win.viewport.capture())[..., :3]
    img = img.convertToFormat(img.Format_RGB888)
    ptr = img.constBits()
    ptr.setsize(img.sizeInBytes())
    return (
        np.frombuffer(ptr, np.uint8)
        .reshape(img.height(), img.bytesPerLine())[:, : 3 * img.width()]
        .reshape(img.height(), img.width(), 3)
        .copy()
    )


def strip_column(win, img) -> int:
    """The first device column of the bar's strip, checked against the two renderers' viewports."""
    scene = win.viewport.scene
    x = scene.view_fraction()
    assert tuple(scene.bar_renderer.GetViewport()) == pytest.approx((x, 0.0, 1.0, 1.0))
    assert tuple(win.viewport.plotter.renderer.GetViewport()) == pytest.approx((0.0, 0.0, x, 1.0))
    W = img.shape[1]
    assert scene.bar_region.width == pytest.approx((1 - x) * W, abs=0.5)
    return int(round(x * W))


def bar_alone(win) -> np.ndarray:
    """The frame with the camera turned away from everything (the same bar, no curve in sight)."""
    scene = win.viewport.scene
    state = scene.camera_state()
    scene.apply_camera([1e6, 1e6, 1.0])
    try:
        return frame(win)
    finally:
        scene.apply_camera(state)
        win.viewport.render()


def drag_rightmost_point_to_the_edge(win, qtbot):
    vp = win.viewport
    w = vp.plotter.interactor
    D = vp.world_to_display(win.session.points)
    i = int(np.argmax(D[:, 0]))
    start = np.round(D[i])
    edge = w.width() * vp.scene.view_fraction() - 3  # 3 logical px inside the curve's view
    mouse(w, QEvent.MouseButtonPress, start)
    steps = np.linspace(0, 1, 6)[1:]
    move_pressed(w, start, [((edge - start[0]) * t, 0) for t in steps], qtbot=qtbot, wait_ms=30)
    release_at(w, (edge, start[1]))
    settle(qtbot, win, 200)
    return i, edge


@pytest.mark.parametrize("size", [(900, 600), (1500, 900), (640, 460)])
def test_the_colour_bar_has_its_own_strip_and_never_covers_the_curve(win, qtbot, size):
    win.resize(*size)
    settle(qtbot, win, 300)
    win.viewport.fit(win.results)
    QApplication.processEvents()
    scene, vp = win.viewport.scene, win.viewport
    img = frame(win)
    x0 = strip_column(win, img)
    assert scene.scalar_bar.GetVisibility()
    # the bar and all its text are inside the strip (the bar's actors are in the strip's renderer)
    props = scene.bar_renderer.GetViewProps()
    assert all(props.IsItemPresent(a) for a in scene.scalar_bar.actors)
    assert not any(vp.plotter.renderer.GetViewProps().IsItemPresent(a) for a in scene.scalar_bar.actors)
    strip = img[:, x0:]
    assert (strip.sum(axis=2) < 200).any(), "no bar text drawn in the strip"
    # a fit leaves every point and the whole curve left of the strip
    ratio = vp.plotter.interactor.devicePixelRatioF()
    xs = vp.world_to_display(np.vstack([win.results.drawn.Q[::50, :2], win.session.points[:, :2]]))[:, 0]
    assert xs.max() * ratio < x0 and xs.min() > 0
    assert np.array_equal(strip, bar_alone(win)[:, x0:])  # nothing of the curve in the strip

    i, edge = drag_rightmost_point_to_the_edge(win, qtbot)
    img = frame(win)
    x0 = strip_column(win, img)
    p = vp.world_to_display(win.session.points[i : i + 1])[0]
    assert abs(p[0] - edge) <= 1.5, (p, edge)  # the point followed the pointer to the strip's edge
    # the curve's view is drawn up to the strip (the point and the polygon are there) ...
    near = img[:, max(x0 - int(8 * ratio), 0) : x0]
    assert (np.abs(near.astype(int) - 255).sum(axis=2) > 60).any()
    # ... and the strip holds the bar alone, pixel for pixel
    assert np.array_equal(img[:, x0:], bar_alone(win)[:, x0:])
