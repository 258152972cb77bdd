"""Qt images saved through the one atomic writer (app/fileio.py): encoded to PNG in memory, then
written beside the target and renamed, so that a full disk or a kill never replaces a good picture with
a truncated one (``QPixmap.save`` wrote the file in place)."""

from __future__ import annotations

from qtpy.QtCore import QBuffer, QByteArray, QIODevice

from ..fileio import atomic_write, magic_check


def png_bytes(image) -> bytes:
    """A QPixmap or QImage encoded as PNG (ValueError if Qt cannot encode it)."""
    data = QByteArray()
    buf = QBuffer(data)
    buf.open(QIODevice.WriteOnly)
    ok = image.save(buf, "PNG")
    buf.close()
    if not ok or data.isEmpty():
        raise ValueError("Qt could not encode the picture as PNG")
    return bytes(data)


def save_png(image, path) -> None:
    """``image`` as a PNG file at ``path``, atomically and decoded back (OSError, ValueError)."""
    atomic_write(path, png_bytes(image), verify=magic_check(".png"))
