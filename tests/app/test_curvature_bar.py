"""The viewport's curvature colour bar (app.curvature_bar): persistent VTK 2-D actors whose labels follow
the range, with the curve's colours.  vtkScalarBarActor rebuilt all of itself at every range change (3-4
ms of each drag frame in software OpenGL); frame times are measured by bench/studio.py, not here."""

import numpy as np
import pyvista as pv
import pytest

from subdivstudio.app import scalar_bar as bar_layout
from subdivstudio.app.curvature_bar import COLORS, CurvatureBar
from subdivstudio.app.pipeline import Pipeline
from subdivstudio.app.render import session_from_state
from subdivstudio.app import colouring
from subdivstudio.app.scene import CMAP, Scene
from subdivstudio.app.session_io import DEFAULT_SESSION, read_session


def test_labels_are_the_ranges_evenly_spaced_values_and_change_only_when_one_differs():
    bar = CurvatureBar("curvature κ", CMAP, labels=5, fmt="%.2f")
    assert bar.set_range(-2.0, 2.0)
    assert bar.labels() == ["-2.00", "-1.00", "0.00", "1.00", "2.00"]
    times = [a.GetMTime() for a in bar.label_actors]
    assert not bar.set_range(-2.0001, 2.0001)  # the same labels: nothing is touched
    assert [a.GetMTime() for a in bar.label_actors] == times
    assert bar.GetLookupTable().GetRange() == (-2.0, 2.0)
    assert bar.set_range(-2.0, 3.0)
    changed = [a.GetMTime() != t for a, t in zip(bar.label_actors, times)]
    assert bar.labels() == ["-2.00", "-0.75", "0.50", "1.75", "3.00"] and changed == [False] + [True] * 4
    assert bar_layout.labels(bar) == bar.labels()


def scene_with_curve(width=760, height=590):
    s = session_from_state(read_session(DEFAULT_SESSION))
    res = Pipeline().compute(s)
    p = pv.Plotter(off_screen=True, window_size=[width, height])
    scene = Scene(p)
    scene.update(s.view, s.points, s.closed, res, reset_camera=True)
    return p, scene, s, res


def test_the_strip_shows_the_curves_colour_map_bottom_to_top():
    p, scene, s, res = scene_with_curve()
    try:
        p.render()
        img = np.asarray(p.screenshot(return_img=True))[..., :3].astype(int)
        bar = scene.scalar_bar
        W, H = p.window_size
        (_x0, y0), (w, h) = bar.GetPosition(), bar.GetPosition2()
        left, _ = bar.GetPositionCoordinate().GetComputedDisplayValue(scene.bar_renderer)
        x = int(round(left + 0.5 * bar.GetBarRatio() * w * scene.bar_region.width))
        lut = scene.actors["curve"].mapper.lookup_table
        lo, hi = lut.GetRange()
        for f in (0.05, 0.3, 0.45, 0.7, 0.95):  # (at 0.5: the zero mark, below)
            row = H - 1 - int(round((y0 + f * h) * H))  # image rows run top to bottom
            expected = 255 * np.array(lut.map_value(lo + f * (hi - lo)))[:3]
            assert np.abs(img[row, x] - expected).max() <= 3, (f, img[row, x], expected)
        # the default polygon has an inflection: a diverging map, symmetric about zero, zero marked black
        assert lo == -hi and bar.labels()[2] == "0" and bar.zero.GetVisibility()
        row = H - 1 - int(round((y0 + 0.5 * h) * H))
        assert img[row - 1 : row + 2, x].max(axis=1).min() < 20
        assert len(bar.label_actors) == 5 and COLORS >= 256
    finally:
        p.close()


@pytest.mark.parametrize("closed", [True, False])
def test_moving_a_point_keeps_the_actors_and_relabels_to_the_new_range(closed):
    p, scene, s, res = scene_with_curve()
    try:
        if not closed:
            s.set_closed(False)
        pipe = Pipeline()
        bar = scene.scalar_bar
        actors = [id(a) for a in bar.actors]
        for step in range(1, 4):
            s.move_point(1, s.points[1] + [0.05 * step, -0.03 * step])
            res = pipe.compute(s, panels=False)
            scene.update(s.view, s.points, s.closed, res)
            p.render()
            k = res.curve.kappa[np.isfinite(res.curve.kappa)]
            assert scene.scalar_bar is bar and [id(a) for a in bar.actors] == actors
            lo, hi = colouring.limits(colouring.ranges(res.curve.kappa), "kappa")[:2]
            assert (lo, hi) == (-max(-k.min(), k.max()), max(-k.min(), k.max())) or k.min() >= 0
            assert bar.labels() == colouring.tick_labels(lo, hi, 5)[0]
    finally:
        p.close()


def _drawn_boxes(scene, bar):
    """(x0, x1, y0, y1) of the title and of each label as drawn, in display pixels."""
    ren, out = scene.bar_renderer, []
    for actor in [bar.title_actor, *bar.label_actors]:
        bb = [0.0] * 4
        actor.GetBoundingBox(ren, bb)
        x, y = actor.GetPositionCoordinate().GetComputedDisplayValue(ren)
        out.append((bb[0] + x, bb[1] + x, bb[2] + y, bb[3] + y))
    return out


@pytest.mark.parametrize("size", [(1200, 900), (400, 200), (400, 150), (400, 120), (300, 100), (200, 90), (300, 60)])
def test_the_title_and_labels_stay_inside_a_short_view_or_the_bar_is_hidden(size):
    """`subdiv render --size 400x120`: the title sat above the box at a fixed pixel gap and ran off the top
    of a view under about 150 px (vtkScalarBarActor kept it inside its box); labels must not overlap."""
    p, scene, s, res = scene_with_curve(*size)
    try:
        p.render()
        bar = scene.scalar_bar
        if not bar.GetVisibility():
            assert size[1] < 100  # hidden only when there is truly no room
            return
        W, H = size
        boxes = _drawn_boxes(scene, bar)
        for x0, x1, y0, y1 in boxes:
            assert 0 <= x0 and x1 <= W and 0 <= y0 and y1 <= H, (size, boxes)
        title, labels = boxes[0], boxes[1:]
        assert all(lab[3] < title[2] for lab in labels), (size, boxes)  # below the title
        assert all(a[3] < b[2] for a, b in zip(labels, labels[1:])), (size, boxes)  # no two overlap
        lo, hi = colouring.limits(res.drawn.colour_ranges["kappa"], "kappa")[:2]
        assert bar.labels() == colouring.tick_labels(lo, hi, 5)[0]
    finally:
        p.close()
