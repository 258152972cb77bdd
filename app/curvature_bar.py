"""The viewport's curvature colour bar: a strip of the colour map, its title above, its labels beside it,
made of plain VTK 2-D actors that live as long as the bar (app.scalar_bar places it in the view).

It stands in for ``vtkScalarBarActor``, which rebuilds all of itself (new text actors, new textures)
whenever its lookup table changes: during a drag the curve's κ range changes at every move, and that
rebuild is a sizeable part of a frame in software OpenGL.  Here a new range changes the text of the
labels that differ and nothing else.  The getters app.scalar_bar and the tests read are
named as ``vtkScalarBarActor``'s (``GetLookupTable``, ``GetLabelTextProperty``, ``GetPosition2`` ...)."""

from __future__ import annotations

import numpy as np
from matplotlib import colormaps
from vtkmodules.util.numpy_support import numpy_to_vtk
from vtkmodules.vtkCommonCore import vtkLookupTable, vtkPoints
from vtkmodules.vtkCommonDataModel import vtkCellArray, vtkPolyData
from vtkmodules.vtkRenderingCore import vtkActor2D, vtkCoordinate, vtkPolyDataMapper2D, vtkTextActor, vtkTextProperty

from .colouring import tick_labels
from .scalar_bar import text_box

COLORS = 256  # bands of the colour strip
BAR_RATIO = 0.375  # the strip's share of the bar's box (the labels begin right of it), as VTK's bar
TEXT_PAD = 3  # logical pixels between the strip and its labels
TITLE_GAP = 4  # logical pixels between the strip's top label and the title


class CurvatureBar:
    """A vertical colour bar of ``labels`` evenly spaced labels over ``set_range``'s range: in ``fmt``, or
    (``fmt=None``) with the digits the range needs and an offset said in the title (app.colouring); the
    ends marked ≤ / ≥ when the range clips the values, and zero marked by a line across the strip when
    the range holds it (a diverging map)."""

    def __init__(
        self, title: str, cmap, labels: int = 5, fmt: str | None = "%.2f", family: str = "Arial", scale: float = 1.0
    ):
        self.title, self.fmt, self.scale = title, fmt, float(scale)
        self.base_title, self.offset, self.clipped = title, "", (False, False)
        self.cmap = cmap
        self._table = vtkLookupTable()  # holds the range the labels show
        self._table.SetRange(0.0, 1.0)
        self.title_prop, self.label_prop = vtkTextProperty(), vtkTextProperty()
        for prop in (self.title_prop, self.label_prop):
            prop.SetFontFamilyAsString(family)
            prop.SetColor(0.0, 0.0, 0.0)
            prop.SetBold(False)
            prop.SetItalic(False)
            prop.SetShadow(False)
        self.title_prop.SetJustificationToCentered()
        self.title_prop.SetVerticalJustificationToBottom()
        self.label_prop.SetJustificationToLeft()
        self.label_prop.SetVerticalJustificationToCentered()
        self.strip, self._strip_points = _strip(cmap)
        self.zero, self._zero_points = _zero_mark()
        self.title_actor = _text(title, self.title_prop)
        self.label_actors = [_text("", self.label_prop) for _ in range(labels)]
        self._box = vtkCoordinate()  # the box's lower left, normalized viewport
        self._box.SetCoordinateSystemToNormalizedViewport()
        self._box2 = vtkCoordinate()  # its size, relative to the lower left
        self._box2.SetCoordinateSystemToNormalizedViewport()
        self._box2.SetReferenceCoordinate(self._box)
        self._visible = True
        self.set_range(0.0, 1.0, force=True)

    @property
    def actors(self) -> list:
        return [self.strip, self.zero, self.title_actor, *self.label_actors]

    def add_to(self, renderer):
        for actor in self.actors:
            renderer.AddViewProp(actor)

    def remove_from(self, renderer):
        for actor in self.actors:
            renderer.RemoveViewProp(actor)

    # the labels ---------------------------------------------------------------------------------------
    def labels_for(self, lo: float, hi: float, clipped=(False, False)) -> list:
        """The labels of the range ``lo`` .. ``hi`` (bottom to top); ``clipped``: (low end, high end)
        stand for every value beyond them (≤, ≥)."""
        return self._labels_and_offset(lo, hi, clipped)[0]

    def _labels_and_offset(self, lo, hi, clipped=(False, False)):
        n = len(self.label_actors)
        if self.fmt is not None:
            labels, offset = [self.fmt % v for v in np.linspace(lo, hi, n)], ""
        else:
            labels, offset = tick_labels(lo, hi, n)
        if clipped[0]:
            labels[0] = "≤ " + labels[0]
        if clipped[1]:
            labels[-1] = "≥ " + labels[-1]
        return labels, offset

    def set_range(self, lo: float, hi: float, force: bool = False, clipped=(False, False)) -> bool:
        """Label the bar for the values ``lo`` (bottom) .. ``hi`` (top); True when a label changed."""
        new, offset = self._labels_and_offset(lo, hi, clipped)
        title = (
            self.base_title
            if not offset
            else (
                f"{self.base_title} − {offset}" if not offset.startswith("-") else f"{self.base_title} + {offset[1:]}"
            )
        )
        if not force and new == self.labels() and title == self.title:
            return False
        self._table.SetRange(float(lo), float(hi))
        self.offset, self.clipped = offset, tuple(clipped)
        self.set_title(title)
        for actor, text in zip(self.label_actors, new):
            if actor.GetInput() != text:
                actor.SetInput(text)
        self.zero.SetVisibility(self._visible and lo < 0 < hi)
        return True

    def set_title(self, title: str):
        if title != self.title or self.title_actor.GetInput() != title:
            self.title = title
            self.title_actor.SetInput(title)

    def set_base_title(self, title: str):
        """The quantity's name (the title without an offset); the offset follows at the next set_range."""
        self.base_title = title

    def set_colormap(self, cmap) -> bool:
        """Recolour the strip with ``cmap`` (a name or a matplotlib colormap); True when it changed."""
        if cmap is self.cmap or cmap == self.cmap:
            return False
        self.cmap = cmap
        poly = self.strip.GetMapper().GetInput()
        colors = _strip_colors(cmap)
        poly.GetCellData().SetScalars(colors)
        poly.Modified()
        return True

    def labels(self) -> list:
        """The labels as drawn, bottom to top."""
        return [actor.GetInput() or "" for actor in self.label_actors]

    def label_height(self, dpi: int) -> int:
        """Device pixels of the tallest label (the end labels are centred on the strip's ends)."""
        return max(text_box(self.label_prop, text, dpi)[1] for text in self.labels())

    # where it is --------------------------------------------------------------------------------------
    def layout(self, size, dpi: int) -> None:
        """Put the strip, labels and title where the box is in a viewport of ``size`` device pixels."""
        W, H = size
        (x0, y0), (x1, y1) = self._box.GetValue()[:2], self._box2.GetValue()[:2]
        left, bottom = x0 * W, y0 * H
        width, height = x1 * W, y1 * H
        right = left + BAR_RATIO * width
        xy = np.zeros((COLORS + 1, 2, 3))
        xy[:, 0, 0], xy[:, 1, 0] = left, right
        xy[:, :, 1] = (bottom + height * np.arange(COLORS + 1) / COLORS)[:, None]
        self._strip_points.SetData(numpy_to_vtk(xy.reshape(-1, 3), deep=True))
        n = len(self.label_actors)
        for i, actor in enumerate(self.label_actors):
            actor.SetPosition(right + self.GetTextPad(), bottom + height * i / max(n - 1, 1))
        half = 0.5 * self.label_height(dpi)
        self.title_actor.SetPosition(left + width / 2, bottom + height + half + self.GetTitleGap())
        lo, hi = self._table.GetRange()
        y = bottom + height * (0 - lo) / (hi - lo) if hi > lo else bottom
        pad = 0.25 * (right - left)
        self._zero_points.SetPoint(0, left - pad, y, 0)
        self._zero_points.SetPoint(1, right + pad, y, 0)
        self._zero_points.Modified()

    def SetPosition(self, x, y):
        self._box.SetValue(float(x), float(y))

    def SetPosition2(self, w, h):
        self._box2.SetValue(float(w), float(h))

    def GetPosition(self):
        return self._box.GetValue()[:2]

    def GetPosition2(self):
        return self._box2.GetValue()[:2]

    def GetPositionCoordinate(self):
        return self._box

    def GetPosition2Coordinate(self):
        return self._box2

    def SetVisibility(self, on):
        self._visible = bool(on)
        for actor in self.actors:
            actor.SetVisibility(self._visible)
        lo, hi = self._table.GetRange()
        self.zero.SetVisibility(self._visible and lo < 0 < hi)

    def GetVisibility(self) -> bool:
        return self._visible

    # what app.scalar_bar reads, named as vtkScalarBarActor's -------------------------------------------
    def GetLookupTable(self):
        return self._table

    def GetLabelFormat(self) -> str:
        return self.fmt

    def GetNumberOfLabels(self) -> int:
        return len(self.label_actors)

    def GetTitle(self) -> str:
        return self.title

    def GetTitleTextProperty(self):
        return self.title_prop

    def GetLabelTextProperty(self):
        return self.label_prop

    def GetBarRatio(self) -> float:
        return BAR_RATIO

    def GetTextPad(self) -> float:
        return TEXT_PAD * self.scale

    def GetTitleGap(self) -> float:
        """Device pixels between the top label's half height and the title."""
        return TITLE_GAP * self.scale


def _text(text, prop) -> vtkTextActor:
    actor = vtkTextActor()
    actor.SetTextProperty(prop)
    actor.SetInput(text)
    actor.SetPickable(False)
    return actor


def _strip(cmap):
    """The colour strip: COLORS bands of ``cmap``, bottom (low) to top; its points are set by ``layout``."""
    pts = vtkPoints()
    pts.SetNumberOfPoints(2 * (COLORS + 1))
    cells = vtkCellArray()
    for j in range(COLORS):
        cells.InsertNextCell(4, [2 * j, 2 * j + 1, 2 * j + 3, 2 * j + 2])
    poly = vtkPolyData()
    poly.SetPoints(pts)
    poly.SetPolys(cells)
    poly.GetCellData().SetScalars(_strip_colors(cmap))
    mapper = vtkPolyDataMapper2D()
    mapper.SetInputData(poly)
    mapper.SetColorModeToDirectScalars()
    mapper.SetScalarModeToUseCellData()
    actor = vtkActor2D()
    actor.SetMapper(mapper)
    actor.SetPickable(False)
    return actor, pts


def _strip_colors(cmap):
    """COLORS bands of ``cmap`` (a name or a matplotlib colormap), low to high, as cell colours."""
    cm = colormaps[cmap] if isinstance(cmap, str) else cmap
    rgb = (cm(np.linspace(0.5 / COLORS, 1 - 0.5 / COLORS, COLORS))[:, :3] * 255).round()
    colors = numpy_to_vtk(rgb.astype(np.uint8), deep=True)
    colors.SetName("colors")
    return colors


def _zero_mark():
    """A black line across the strip where the value is 0 (its end points are set by ``layout``)."""
    pts = vtkPoints()
    pts.SetNumberOfPoints(2)
    cells = vtkCellArray()
    cells.InsertNextCell(2, [0, 1])
    poly = vtkPolyData()
    poly.SetPoints(pts)
    poly.SetLines(cells)
    mapper = vtkPolyDataMapper2D()
    mapper.SetInputData(poly)
    actor = vtkActor2D()
    actor.SetMapper(mapper)
    actor.GetProperty().SetColor(0.0, 0.0, 0.0)
    actor.GetProperty().SetLineWidth(2.0)
    actor.SetPickable(False)
    actor.SetVisibility(False)
    return actor, pts
