"""Headless rendering of what the studio's viewport shows, through PyVista offscreen (VTK's EGL or OSMesa
window: no X server needed)."""
from __future__ import annotations

import numpy as np

from .model import Session
from .pipeline import Pipeline


def session_from_state(state: dict) -> Session:
    s = Session()
    s.load_dict(state)
    return s


def offscreen_plotter(size=(1200, 900), shape=(1, 1)):
    import os
    if not (os.environ.get("DISPLAY") or os.environ.get("WAYLAND_DISPLAY")):
        # no X server: go straight to VTK's EGL window (instead of trying X first and warning)
        os.environ.setdefault("VTK_DEFAULT_OPENGL_WINDOW", "vtkEGLRenderWindow")
    import pyvista as pv
    return pv.Plotter(off_screen=True, window_size=list(size), shape=shape, border=False)


def render_session(session: Session, path=None, size=(1200, 900)) -> np.ndarray:
    """Render the session's viewport offscreen; returns the image (and writes a PNG when path is given)."""
    from .scene import Scene
    results = Pipeline().compute(session)
    if results.curve is None:
        raise ValueError(f"nothing to render: {results.error}")
    p = offscreen_plotter(size)
    try:
        scene = Scene(p)
        camera = session.view.get("camera")
        scene.update(session.view, session.points, session.closed, results, reset_camera=camera is None)
        if camera is not None:
            scene.apply_camera(camera)
        return p.screenshot(str(path) if path else None, return_img=True)
    finally:
        p.close()
