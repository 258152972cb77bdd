"""Where the curvature scalar bar goes in the view: its bar, labels and title inside the viewport at any
size (the bar itself: app.curvature_bar).  The bar's box is a fraction of the viewport but its text has a
fixed pixel size beside and above the strip, so below about 400 px the labels and the title ran off the
right edge; here the text is measured (VTK's own FreeType text renderer, the bar's own text properties)
and the box moved left until all of it is inside (and, in a short view, the box lowered and shortened so
that the title above it stays inside too), or the bar hidden when even that leaves no room."""

from __future__ import annotations

import vtkmodules.vtkRenderingFreeType  # noqa: F401  (registers the FreeType text renderer)
from vtkmodules.vtkRenderingCore import vtkTextRenderer

X, Y, WIDTH, HEIGHT = 0.88, 0.15, 0.06, 0.7  # the bar's box in a roomy view (normalized viewport)
MIN_WIDTH = 24  # logical pixels: the box never gets narrower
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


def place(bar, size, scale: float, dpi: int) -> bool:
    """Put ``bar`` in a viewport of ``size`` (device pixels) with everything it draws inside; hide it when
    that is impossible.  ``scale``: device pixels per logical pixel.  True when it is shown."""
    W, H = size
    if W <= 0 or H <= 0:
        return False
    w = max(WIDTH * W, MIN_WIDTH * scale)
    left, right = extent(bar, w, dpi)
    margin = MARGIN * scale
    x = min(X * W, W - margin - right)
    box = vertical(bar, H, scale, dpi)
    shown = x - left >= margin and box is not None
    bar.SetVisibility(shown)
    if shown:
        bar.SetPosition(x / W, box[0])
        bar.SetPosition2(w / W, box[1])
        bar.layout(size, dpi)
    return shown


GAP = 0.03  # normalized viewport width between a fitted curve and the bar


def left_edge(bar, size, dpi: int):
    """The normalized viewport x where the shown bar's drawing (box or title) begins; None if hidden."""
    W = size[0]
    if W <= 0 or not bar.GetVisibility():
        return None
    left, _ = extent(bar, bar.GetPosition2()[0] * W, dpi)
    return bar.GetPosition()[0] - left / W


def clear_of_bar(width, scale, aspect, bar_left):
    """A fit's (parallel scale, camera x shift) keeping a curve ``width`` wide, centred in the view by
    ``scale``, left of a bar beginning at ``bar_left``: unchanged when it already is; else the curve moves
    left into [GAP, bar_left - GAP], and shrinks only if it is wider than that (a narrow view)."""
    if bar_left is None or width <= 0:
        return scale, 0.0
    share = width / (2 * scale * aspect)  # the curve's share of the view's width
    room = bar_left - GAP
    if 0.5 + share / 2 <= room:
        return scale, 0.0
    avail = max(room - GAP, 0.25)
    if share > avail:
        scale *= share / avail
    return scale, (0.5 - (GAP + room) / 2) * 2 * scale * aspect
