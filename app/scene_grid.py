"""The 2-D viewport's grid, its axes (x = 0 and y = 0) and a corner label with the step (app.grid has
the numbers).  Plain VTK actors in the curve's renderer, behind everything else; rebuilt before a render
only when the visible box or the step changed."""

from __future__ import annotations

import numpy as np
from vtkmodules.util.numpy_support import numpy_to_vtk, numpy_to_vtkIdTypeArray
from vtkmodules.vtkCommonCore import vtkPoints
from vtkmodules.vtkCommonDataModel import vtkCellArray, vtkPolyData
from vtkmodules.vtkRenderingCore import vtkActor, vtkPolyDataMapper, vtkTextActor

from . import grid

GRID_COLOR = (0.9, 0.9, 0.9)
AXES_COLOR = (0.55, 0.55, 0.55)
LABEL_COLOR = (0.4, 0.4, 0.4)


def _lines_actor(color, width):
    poly = vtkPolyData()
    mapper = vtkPolyDataMapper()
    mapper.SetInputData(poly)
    actor = vtkActor()
    actor.SetMapper(mapper)
    actor.GetProperty().SetColor(*color)
    actor.GetProperty().SetLineWidth(width)
    actor.GetProperty().LightingOff()
    actor.SetPickable(False)
    return actor, poly


def _set_segments(poly, seg: np.ndarray, z: float) -> None:
    """``poly`` := the segments ``seg`` (m, 2, 2) at depth ``z``."""
    m = len(seg)
    xyz = np.zeros((2 * m, 3))
    xyz[:, :2] = seg.reshape(-1, 2)
    xyz[:, 2] = z
    pts = vtkPoints()
    pts.SetData(numpy_to_vtk(xyz, deep=True))
    cells = vtkCellArray()
    offsets = numpy_to_vtkIdTypeArray(np.arange(0, 2 * m + 1, 2, dtype=np.int64), deep=True)
    cells.SetData(offsets, numpy_to_vtkIdTypeArray(np.arange(2 * m, dtype=np.int64), deep=True))
    poly.SetPoints(pts)
    poly.SetLines(cells)
    poly.Modified()


class GridLayer:
    """The grid of one renderer: ``update(view, camera, size, dz, scale)`` before each render."""

    def __init__(self, renderer):
        self.renderer = renderer
        self.grid, self._grid_poly = _lines_actor(GRID_COLOR, 1.0)
        self.axes, self._axes_poly = _lines_actor(AXES_COLOR, 1.5)
        self.text = vtkTextActor()
        prop = self.text.GetTextProperty()
        prop.SetColor(*LABEL_COLOR)
        prop.SetFontSize(11)
        self.text.SetPosition(6, 4)
        self.text.SetPickable(False)
        self._added = False
        self._key = None
        self.step = None  # the step drawn (None: no grid shown)

    @property
    def actors(self):
        return [self.grid, self.axes, self.text]

    def _show(self, on: bool) -> None:
        if on != self._added:
            for actor in self.actors:
                (self.renderer.AddActor if on else self.renderer.RemoveActor)(actor)
            self._added = on

    def update(self, view: dict, camera, size, dz: float, scale: float = 1.0) -> bool:
        """Draw the grid for the camera's visible box (``size``: the renderer's pixels) if the view
        asks for it; True when something changed (the clipping range must then be reset)."""
        W, H = size
        if not view.get("show_grid") or W <= 0 or H <= 0:
            changed = self._added
            self._show(False)
            self.step, self._key = None, None
            return changed
        half_h = float(camera.GetParallelScale()) or 1.0
        half_w = half_h * W / H
        fx, fy, _ = camera.GetFocalPoint()
        step = grid.grid_step(view, 2 * half_h)
        # the drawn box: the view rounded out to 8 steps, so that a pan rebuilds it only now and then
        block = 8 * step
        box = (
            np.floor((fx - half_w) / block) * block - block,
            np.ceil((fx + half_w) / block) * block + block,
            np.floor((fy - half_h) / block) * block - block,
            np.ceil((fy + half_h) / block) * block + block,
        )
        key = (box, step, round(dz, 15), scale, bool(view.get("snap_to_grid")))
        self.step = step
        if key == self._key and self._added:
            return False
        self._key = key
        x0, x1, y0, y1 = box
        _set_segments(self._grid_poly, grid.segments(x0, x1, y0, y1, step), -3 * dz)
        axes = np.array([[[x0, 0.0], [x1, 0.0]], [[0.0, y0], [0.0, y1]]])
        _set_segments(self._axes_poly, axes, -2.5 * dz)
        self.grid.GetProperty().SetLineWidth(1.0 * scale)
        self.axes.GetProperty().SetLineWidth(1.5 * scale)
        self.text.GetTextProperty().SetFontSize(round(11 * scale))
        self.text.SetPosition(6 * scale, 4 * scale)
        self.text.SetInput(grid.label(step) + (" · snap" if view.get("snap_to_grid") else ""))
        self._show(True)
        return True
