"""Headless rendering of what the studio's viewport shows, through PyVista offscreen (VTK's EGL or OSMesa
window: no X server needed)."""

from __future__ import annotations

from pathlib import Path

import numpy as np

from .model import Session
from .pipeline import DRAWABLE, Pipeline, check_drawable  # noqa: F401 - DRAWABLE: re-exported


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


#: largest offscreen render, pixels per side and in all (docs/limits.md); VTK aborts the process when
#: it cannot allocate a frame buffer, so the size is checked before any work
MAX_SIDE = 8192
MAX_PIXELS = 8192 * 8192
BYTES_PER_PIXEL = 24  # frame buffers, the read-back RGB image and the PNG encoder's copy


def check_size(size) -> tuple[int, int]:
    """(width, height) in pixels, each 1..MAX_SIDE, within MAX_PIXELS and the memory budget."""
    from subdivstudio.schemes import memory_budget

    try:
        w, h = (int(x) for x in size)
    except (TypeError, ValueError, OverflowError):
        raise ValueError(f"the image size must be two whole numbers of pixels, got {size!r}") from None
    if not (1 <= w <= MAX_SIDE and 1 <= h <= MAX_SIDE):
        raise ValueError(f"the image size {w}x{h} must be between 1x1 and {MAX_SIDE}x{MAX_SIDE} pixels")
    if w * h > MAX_PIXELS or w * h * BYTES_PER_PIXEL > memory_budget():
        raise ValueError(
            f"the image size {w}x{h} needs about {w * h * BYTES_PER_PIXEL / 2**20:.0f} MiB, over "
            f"the limit ({MAX_PIXELS:,} pixels, memory budget {memory_budget() / 2**20:.0f} MiB)"
        )
    return w, h


def prepare(session: Session, path, size):
    """What a render of ``session`` needs before any drawing, for 2-D and 3-D alike: the checked image
    size, the output checked (a .png file or a stream, its folder writable) and the session's curve;
    ``(size, results)``, ValueError where any of them fails."""
    from .fileio import check_target
    from .streams import stream_kind

    size = check_size(size)
    if path is not None:
        if Path(path).suffix.lower() != ".png" and stream_kind(path) is None:
            raise ValueError(f"the output {str(path)!r} must end in .png")
        check_target(path)
    check_drawable(session.points)
    results = Pipeline().compute(session)
    if results.curve is None:
        raise ValueError(f"nothing to render: {results.error}")
    return size, results


def render_session(session: Session, path=None, size=(1200, 900)) -> np.ndarray:
    """Render the session's viewport offscreen; returns the image (and writes a PNG when path is given,
    atomically: a failure leaves the previous file as it was)."""
    from .fileio import save_png
    from .scene import Scene

    if session.dim == 3:
        from .render3d import render_session3d

        return render_session3d(session, path, size)
    size, results = prepare(session, path, size)
    p = offscreen_plotter(size)
    try:
        scene = Scene(p)
        camera = session.view.get("camera")
        scene.update(session.view, session.points, session.closed, results, reset_camera=camera is None)
        if camera is not None:
            scene.apply_camera(camera)
        img = p.screenshot(None, return_img=True)
    finally:
        p.close()
    if path is not None:
        save_png(img, path)
    return img
