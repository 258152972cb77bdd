"""Fonts for VTK text: its built-in ones (Arial, Courier, Times) have no Greek letters."""

from __future__ import annotations

import functools
from pathlib import Path


@functools.cache
def unicode_font() -> str | None:
    """A font file with Greek letters (matplotlib's DejaVu Sans, found without importing matplotlib):
    VTK's built-in fonts have no κ, so the scalar bar's title 'curvature κ' was drawn 'curvature'."""
    import importlib.util

    spec = importlib.util.find_spec("matplotlib")
    path = Path(spec.origin).parent / "mpl-data" / "fonts" / "ttf" / "DejaVuSans.ttf" if spec and spec.origin else None
    return str(path) if path is not None and path.is_file() else None


def unicode_title(prop) -> None:
    """Draw the text of the VTK text property ``prop`` in that font (when there is one)."""
    font = unicode_font()
    if font:
        from vtkmodules.vtkCommonCore import VTK_FONT_FILE

        prop.SetFontFamily(VTK_FONT_FILE)
        prop.SetFontFile(font)
