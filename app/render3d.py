"""Headless rendering of a 3-D session's viewport (the tube coloured by curvature or torsion, the control
polygon, the comb), through PyVista offscreen as app.render does for 2-D sessions."""

from __future__ import annotations

import numpy as np


def render_session3d(session, path=None, size=(1200, 900)) -> np.ndarray:
    """Render a 3-D session offscreen from its stored camera (``view3d.camera3d``), else from an isometric
    view fitted to the curve; returns the image and writes a PNG when ``path`` is given (atomically)."""
    from .fileio import save_png
    from .render import offscreen_plotter, prepare
    from .scene3d import Scene3D

    size, results = prepare(session, path, size)
    p = offscreen_plotter(size)
    try:
        p.enable_anti_aliasing("ssaa")
        view = session.view
        scene = Scene3D(p)
        scene.set_perspective(view.get("perspective", True))
        scene.update(view, session.points, session.closed, results)
        camera = view.get("camera3d")
        if camera is not None:
            scene.apply_camera3d(camera)
        else:
            P = session.points  # as the viewport: along z when z is constant
            p.view_xy() if np.ptp(P[:, 2]) == 0 else p.view_isometric()
            scene.fit(session.points, results.drawn.Q)
        img = p.screenshot(None, return_img=True)
    finally:
        p.close()
    if path is not None:
        save_png(img, path)
    return img
