"""Layout (issue 27): the banner overlays the viewport without resizing it, and the curvature comb is
drawn with its envelope in colours of its own (not the comparison's green)."""

import numpy as np
import pyvista as pv

from subdivstudio.app import scene as scene_module
from subdivstudio.app.qt.compare import COMPARE_COLOR
from tests.app.window_helpers import settle, win  # noqa: F401


def test_the_banner_overlays_the_view_and_no_point_moves_under_the_cursor(win, qtbot):
    """In the layout the banner pushed the view down: the points jumped under the cursor (a right-click
    delete missed its point).  Now the view keeps its size and every point its pixel, the banner lies
    over the view's top, and it goes without a trace."""
    settle(qtbot, win)
    view = win.viewport.plotter.interactor
    size = view.size()
    where = win.viewport.world_to_display(win.session.points)
    win.show_error(
        "the mask is refused: its even coefficients must sum to 1 (they sum to 0.75); the curve "
        "keeps the mask 1/8, 1/2, 3/4, 1/2, 1/8"
    )
    qtbot.wait(50)
    banner = win.viewport.banner
    assert banner.isVisible() and "refused" in banner.text()
    assert view.size() == size
    np.testing.assert_array_equal(win.viewport.world_to_display(win.session.points), where)
    box, area = banner.geometry(), view.geometry()
    assert area.contains(box.topLeft()) and area.contains(box.bottomRight())  # over the view, inside it
    assert box.height() >= banner.heightForWidth(box.width())  # all of the text
    win.resize(win.width() - 200, win.height())
    qtbot.wait(100)
    assert banner.geometry().right() <= view.geometry().right()  # follows a resize
    win.show_error("")
    win._status()
    qtbot.wait(50)
    assert not banner.isVisible()


def test_the_comb_has_its_own_colours_and_an_envelope_through_every_tip(win, qtbot):
    settle(qtbot, win)
    win.session.set_view(show_comb=True)
    settle(qtbot, win)
    actors, meshes = win.viewport.scene.actors, win.viewport.scene.meshes
    teeth, env = actors["comb"], actors["comb_envelope"]
    colours = {pv.Color(teeth.prop.color).hex_rgb, pv.Color(env.prop.color).hex_rgb}
    assert pv.Color(COMPARE_COLOR).hex_rgb not in colours and len(colours) == 2
    d = win.results.drawn
    n_teeth = meshes["comb"].n_lines
    assert n_teeth <= scene_module.COMB_TEETH < len(d.Q)
    tips = meshes["comb_envelope"].points[:, :2]
    assert len(tips) == len(d.Q)
    from subdivstudio.analysis import curves

    tooth = np.linalg.norm(tips - d.Q[:, :2], axis=1)  # |tip - point| = scale |κ|
    ratio = tooth[np.abs(d.kappa) > 0.1] / np.abs(d.kappa[np.abs(d.kappa) > 0.1])
    assert np.ptp(ratio) < 1e-9 * ratio.max()
    nrm = curves.normals(d.Q[:, :2], closed=True)
    side = np.sum((tips - d.Q[:, :2]) * nrm, axis=1)
    assert np.all(np.sign(side[np.abs(d.kappa) > 0.1]) == np.sign(d.kappa[np.abs(d.kappa) > 0.1]))
