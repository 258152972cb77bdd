"""Watch the levels of a 3-D session: the frames of the level player's GIF and PNG exports drawn in 3-D
(VTK offscreen, the 3-D viewport's scene, app/scene3d.py) from the viewport's camera, as the player shows
them in the viewport, instead of app.level_frames's matplotlib picture of the x, y coordinates.  No Qt."""

from __future__ import annotations

import numpy as np

from .level_frames import LEVEL_COLOR, fade

LEVEL_WIDTH, EARLIER_WIDTH = 2.0, 1.2  # line widths of the level shown and of the earlier ones (pixels)
TITLE_SIZE = 12


def frames3d(
    polys,
    closed: bool,
    all_levels: bool = False,
    size=(600, 450),
    camera3d=None,
    perspective: bool = True,
    title: str = "",
) -> list:
    """One RGB picture per level, 0 .. the last of ``polys`` (each an (n, 3) polygon): the control
    polygon with its points and level j (with the levels before it, fading, if ``all_levels``), from
    ``camera3d`` ([position, focal point, view up, parallel scale], ``Scene3D.camera3d``) or, without
    one, the isometric view fitted to all the polygons; titled with the level and its point count."""
    from .fonts import unicode_title
    from .render import check_size, offscreen_plotter
    from .scene3d import Scene3D

    polys = [np.asarray(P, dtype=float) for P in polys]
    if not polys or any(P.ndim != 2 or P.shape[1] != 3 for P in polys):
        raise ValueError("the 3-D level frames need (n, 3) polygons")
    size = check_size(size)
    p = offscreen_plotter(size)
    try:
        scene = Scene3D(p)
        scene.set_perspective(perspective)
        scene.update_polygon({"show_polygon": True}, polys[0], closed)
        if camera3d is not None:
            scene.apply_camera3d(camera3d)
        else:
            p.view_isometric(render=False)
            scene.fit(np.vstack(polys))
        head = _title(p.renderer, unicode_title)
        out, shown = [], set()
        for level in range(len(polys)):
            want = {j for j in range(1, level + 1) if j == level or all_levels}
            for j in shown - want:
                scene.set_extra(f"level{j}", None, closed, LEVEL_COLOR)
            for j in sorted(want):
                width = LEVEL_WIDTH if j == level else EARLIER_WIDTH
                scene.set_extra(f"level{j}", polys[j], closed, fade(j, level), width=width)
            shown = want
            words = f"level {level}: {len(polys[level])} points"
            head.SetInput(f"{title} — {words}" if title else words)
            p.renderer.ResetCameraClippingRange()
            p.render()
            out.append(p.screenshot(None, return_img=True))
        return out
    finally:
        p.close()


def _title(renderer, unicode_title):
    """A text actor centred at the top of the picture."""
    from vtkmodules.vtkRenderingCore import vtkTextActor

    head = vtkTextActor()
    prop = head.GetTextProperty()
    prop.SetFontSize(TITLE_SIZE)
    prop.SetColor(0.0, 0.0, 0.0)
    prop.SetJustificationToCentered()
    prop.SetVerticalJustificationToTop()
    unicode_title(prop)  # κ, —
    head.GetPositionCoordinate().SetCoordinateSystemToNormalizedViewport()
    head.SetPosition(0.5, 0.97)
    renderer.AddViewProp(head)
    return head
