"""``grab_window`` (``--screenshot``, the docs' screenshots) shows the error banner: it is a native window
over the viewport's frame, which Qt's grab of the widgets leaves out and the VTK frame painted over."""

import numpy as np
from qtpy.QtCore import QPoint
from qtpy.QtGui import QImage

from tests.app.window_helpers import settle, win  # noqa: F401


def test_the_banner_is_in_the_window_picture(win, qtbot):
    settle(qtbot, win)
    win.session.set_points(win.session.points[:2])  # a closed C/κ polygon of 2 points: refused, said
    settle(qtbot, win, 200)
    banner = win.viewport.banner
    assert banner.isVisible() and "needs at least 3 points" in banner.text()
    img = win.grab_window().toImage().convertToFormat(QImage.Format_RGB888)
    r = img.devicePixelRatio() or 1.0
    top_left = banner.mapTo(win, QPoint(0, 0))
    ptr = img.constBits()
    ptr.setsize(img.sizeInBytes())
    a = np.frombuffer(ptr, np.uint8).reshape(img.height(), img.bytesPerLine())[:, : 3 * img.width()]
    a = a.reshape(img.height(), img.width(), 3)
    x0, y0 = round(top_left.x() * r), round(top_left.y() * r)
    box = a[y0 : y0 + round(banner.height() * r), x0 : x0 + round(banner.width() * r)].reshape(-1, 3).astype(int)
    fill = np.array([0xFF, 0xF3, 0xCD])  # the banner's background
    assert (np.abs(box - fill).sum(axis=1) < 12).mean() > 0.5
    assert (box.sum(axis=1) < 300).any()  # and its text
