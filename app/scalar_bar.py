"""Where the curvature scalar bar goes in its strip of the window (app.bar_region; the bar itself:
app.curvature_bar): its text has a fixed pixel size beside and above the strip, so the text is measured
(VTK's own FreeType text renderer, the bar's own text properties) to size the strip, and in a short view
the box is lowered and shortened so that the title above it stays inside too, or the bar hidden when even
that leaves no room."""

from __future__ import annotations

import vtkmodules.vtkRenderingFreeType  # noqa: F401  (registers the FreeType text renderer)
from vtkmodules.vtkRenderingCore import vtkTextRenderer

Y, HEIGHT = 0.15, 0.7  # the bar's box in a tall view (normalized viewport height)
WIDTH = 48  # logical pixels: the box's width (the strip is its BAR_RATIO share, the labels right of it)
MARGIN = 6  # logical pixels between the text and the view's edge
TITLE_SIZE, LABEL_SIZE = 14, 12  # font sizes in logical pixels


def labels(bar) -> list:
    """The labels the bar draws: evenly spaced over its lookup table's range, in its format (its clipped
    ends marked)."""
    return bar.labels_for(*bar.GetLookupTable().GetRange(), getattr(bar, "clipped", (False, False)))


def text_box(prop, text: str, dpi: int) -> tuple:
    """(width, height) in pixels of ``text`` drawn with the VTK text property ``prop``."""
    box = [0, 0, 0, 0]
    if not text or not vtkTextRenderer.GetInstance().GetBoundingBox(prop, text, box, dpi):
        return 0, 0
    return box[1] - box[0] + 1, box[3] - box[2] + 1


def text_width(prop, text: str, dpi: int) -> int:
    """Pixel width of ``text`` drawn with the VTK text property ``prop``."""
    return text_box(prop, text, dpi)[0]


def vertical(bar, H: float, scale: float, dpi: int):
    """(bottom, height) of the bar's box, normalized viewport, keeping the title (drawn above the box at
    a fixed pixel gap) and the end labels (centred on the box's ends) inside a view ``H`` device pixels
    high, and the labels apart; None when they cannot all fit."""
    lh = bar.label_height(dpi)
    th = text_box(bar.GetTitleTextProperty(), bar.GetTitle(), dpi)[1]
    margin = MARGIN * scale
    top = min((Y + HEIGHT) * H, H - margin - th - bar.GetTitleGap() - 0.5 * lh)
    bottom = min(Y * H, max(margin + 0.5 * lh, top - HEIGHT * H))
    n = max(bar.GetNumberOfLabels() - 1, 1)
    if top - bottom < n * (lh + 1):
        return None
    return bottom / H, (top - bottom) / H


def extent(bar, width_px: float, dpi: int) -> tuple:
    """(left, right): how far the text reaches left of the box's origin and right of it, in pixels."""
    lw = max(text_width(bar.GetLabelTextProperty(), s, dpi) for s in labels(bar))
    tw = text_width(bar.GetTitleTextProperty(), bar.GetTitle(), dpi)
    right = max(width_px, bar.GetBarRatio() * width_px + bar.GetTextPad() + lw, 0.5 * (width_px + tw))
    return max(0.0, 0.5 * (tw - width_px)), right


def region_width(bar, H: float, scale: float, dpi: int):
    """Device pixels of the strip the bar needs (app.bar_region): its box, the labels right of the strip,
    the title centred above it, a margin either side; None when it cannot fit a view ``H`` pixels high."""
    if vertical(bar, H, scale, dpi) is None:
        return None
    left, right = extent(bar, WIDTH * scale, dpi)
    return 2 * MARGIN * scale + left + right


def place(bar, size, scale: float, dpi: int) -> bool:
    """Lay ``bar`` out in its strip of ``size`` device pixels (app.bar_region), everything it draws
    inside; hide it when that is impossible.  ``scale``: device pixels per logical pixel.  True when it
    is shown."""
    W, H = size
    if W <= 0 or H <= 0:
        return False
    w = WIDTH * scale
    left, right = extent(bar, w, dpi)
    margin = MARGIN * scale
    box = vertical(bar, H, scale, dpi)
    shown = margin + left + right <= W - margin + 0.5 and box is not None
    bar.SetVisibility(shown)
    if shown:
        bar.SetPosition((margin + left) / W, box[0])
        bar.SetPosition2(w / W, box[1])
        bar.layout(size, dpi)
    return shown
