"""Size and resolution of a panel or viewport export (the PNG is width × DPI pixels wide; SVG and PDF are
vector)."""

from __future__ import annotations

from qtpy.QtWidgets import QDialog, QDialogButtonBox, QDoubleSpinBox, QFormLayout, QLabel, QSpinBox

from ..render import MAX_SIDE, check_size


class SizeDialog(QDialog):
    """Width and height in inches and a resolution, the PNG's pixel size said (and whether it is too
    large); starts at ``size_in``."""

    def __init__(self, title, size_in, parent=None):
        super().__init__(parent)
        self.setWindowTitle(title)
        w, h = size_in
        form = QFormLayout(self)
        self.width = QDoubleSpinBox(minimum=1.0, maximum=40.0, singleStep=0.5, decimals=1, value=round(w, 1))
        self.height = QDoubleSpinBox(minimum=1.0, maximum=40.0, singleStep=0.5, decimals=1, value=round(h, 1))
        self.dpi = QSpinBox(minimum=50, maximum=1200, singleStep=50, value=200)
        self.pixels = QLabel()
        form.addRow("width (inches)", self.width)
        form.addRow("height (inches)", self.height)
        form.addRow("resolution (DPI)", self.dpi)
        form.addRow("PNG size", self.pixels)
        for spin in (self.width, self.height, self.dpi):
            spin.valueChanged.connect(self._pixels)
        buttons = QDialogButtonBox(QDialogButtonBox.Ok | QDialogButtonBox.Cancel)
        buttons.accepted.connect(self.accept)
        buttons.rejected.connect(self.reject)
        form.addRow(buttons)
        self._pixels()

    def _pixels(self):
        w, h = self.choice()[0]
        px = (round(w * self.dpi.value()), round(h * self.dpi.value()))
        try:
            check_size(px)
            note = ""
        except ValueError:
            note = f" — too large for a PNG (at most {MAX_SIDE} px a side); SVG and PDF are fine"
        self.pixels.setText(f"{px[0]} × {px[1]} px{note}")

    def choice(self):
        """((width, height) in inches, dpi)."""
        return (self.width.value(), self.height.value()), self.dpi.value()


class PanelExportDialog(SizeDialog):
    def __init__(self, panel, parent=None):
        super().__init__(f"Export {panel.title}", (panel.view.width() / 100, panel.view.height() / 100), parent)


class ViewportExportDialog(SizeDialog):
    """The viewport's picture: its aspect at 100 px an inch to begin with (PNG, SVG or PDF by the name)."""

    def __init__(self, viewport, parent=None):
        super().__init__("Export viewport", (viewport.width() / 100, viewport.height() / 100), parent)
