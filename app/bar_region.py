"""The colour bar's own region of the render window: a strip at the right edge with a renderer of its
own, the curve's renderer confined to the rest.

Drawn inside the curve's renderer, the bar covered whatever lay under it (a point dragged to the right,
a small window), and a fit that kept the curve left of it could not stop a later edit from going there.
Here the bar lives in a second, non-interactive renderer whose viewport is the strip; the curve's
renderer ends where the strip begins, so nothing of the curve can be drawn under the bar at any size.
The strip is as wide as the bar's box and text need (app.scalar_bar measures them), rounded up and kept
while the labels change a little, so a drag does not make it flutter; when it changes the camera is
moved by half the change, so that nothing left of the strip moves on screen."""

from __future__ import annotations

import math

from vtkmodules.vtkRenderingCore import vtkRenderer

from . import scalar_bar as bar_layout

QUANTUM = 8  # logical pixels: the strip's width is a multiple of this
SLACK = 32  # logical pixels: a strip wider than needed by less than this is kept (no flutter)
MAX_SHARE = 0.4  # the strip never takes more of the window's width than this (else the bar is hidden)


class BarRegion:
    """The strip's renderer and the split of the window between it and the curve's renderer."""

    def __init__(self, plotter):
        self.p = plotter
        self.renderer = vtkRenderer()
        self.renderer.SetBackground(1.0, 1.0, 1.0)
        self.renderer.InteractiveOff()  # the mouse goes to the curve's renderer, never to the strip
        self.renderer.SetViewport(1.0, 0.0, 1.0, 1.0)
        plotter.ren_win.AddRenderer(self.renderer)
        self.width = 0  # device pixels the strip takes

    def view_fraction(self) -> float:
        """The share of the window's width the curve's renderer has."""
        return float(self.p.renderer.GetViewport()[2])

    def release(self, camera) -> None:
        """No bar: the curve's renderer takes the whole window."""
        self._set_width(0, camera)

    def place(self, bar, size, scale: float, dpi: int, camera) -> bool:
        """Reserve the strip ``bar`` needs in a window of ``size`` device pixels and lay the bar out in it;
        hide it (and give the window back to the curve) when it does not fit.  True when it is shown."""
        W, H = size
        need = bar_layout.region_width(bar, H, scale, dpi) if W > 0 and H > 0 else None
        if need is None or need > MAX_SHARE * W:
            bar.SetVisibility(False)
            self._set_width(0, camera)
            return False
        q = QUANTUM * scale
        width = q * math.ceil(need / q)
        if need <= self.width <= width + SLACK * scale and self.width <= MAX_SHARE * W:
            width = self.width
        self._set_width(width, camera)
        bar.SetVisibility(True)
        return bar_layout.place(bar, (width, H), scale, dpi)

    def _set_width(self, width: float, camera) -> None:
        """Split the window at ``width`` device pixels from its right edge; the camera follows by half the
        change, so that the world stays where it was on screen left of the strip."""
        W, H = self.p.ren_win.GetSize()
        if W <= 0 or H <= 0:
            return
        width = min(float(width), float(W))
        x = 1.0 - width / W
        old = self.p.renderer.GetViewport()
        if abs(old[2] - x) * W < 0.5 and abs(self.width - width) < 0.5:
            return
        delta = width - self.width  # device pixels the curve's view lost (a resize of the window: none)
        self.width = width
        self.p.renderer.SetViewport(0.0, 0.0, x, 1.0)
        self.renderer.SetViewport(x, 0.0, 1.0, 1.0)
        if camera is not None and delta and camera.GetParallelProjection():
            ppu = H / (2.0 * (camera.GetParallelScale() or 1.0))
            fx, fy, fz = camera.GetFocalPoint()
            px, py, pz = camera.GetPosition()
            d = delta / (2.0 * ppu)
            camera.SetFocalPoint(fx - d, fy, fz)
            camera.SetPosition(px - d, py, pz)
