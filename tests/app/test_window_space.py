"""The studio with a 3-D session: the 3-D viewport replaces the 2-D one, the trackball rotates, points are
dragged in the screen-parallel plane or along one axis, typed in the table, undone; what VTK drew is read
back (the tube's pixels, the scalar bar's range)."""

import numpy as np
from qtpy.QtCore import QEvent, Qt
from qtpy.QtGui import QKeyEvent
from qtpy.QtWidgets import QApplication

from subdivstudio.app.qt.viewport import Viewport
from subdivstudio.app.qt.viewport3d import Viewport3D
from subdivstudio.app.session_io import examples
from tests.app.window_helpers import mouse, move_pressed, press_point, release_at, settle, win  # noqa: F401


def vtk_pixels(vp):
    """The viewport's frame as VTK drew it (RGB, rows top to bottom)."""
    img = vp.frame_image()
    ptr = img.constBits()
    ptr.setsize(img.sizeInBytes() if hasattr(img, "sizeInBytes") else img.byteCount())
    rows = np.frombuffer(ptr, np.uint8).reshape(img.height(), img.bytesPerLine())
    return rows[:, : 3 * img.width()].reshape(img.height(), img.width(), 3).copy()  # img owns the bytes


def coloured(rgb):
    """Pixels that are neither white background nor grey (the tube's colour map, the points' orange)."""
    c = rgb.astype(int)
    return (c.max(axis=2) - c.min(axis=2)) > 60


def to_3d(qtbot, win, example="helix"):
    settle(qtbot, win)
    win.toggle_dimension()
    settle(qtbot, win)
    assert win.session.dim == 3 and isinstance(win.viewport, Viewport3D)
    P, closed = examples()[example]
    win.session.set_polygon(P, closed)
    win.session.set_scheme("C", {"k": 2})
    settle(qtbot, win)
    win.viewport.reset_view()
    qtbot.wait(50)


def key(widget, k, press=True):
    QApplication.sendEvent(widget, QKeyEvent(QEvent.KeyPress if press else QEvent.KeyRelease, k, Qt.NoModifier))


def test_a_3d_session_shows_the_tube_and_rotates_with_the_trackball(win, qtbot):  # noqa: F811
    to_3d(qtbot, win)
    vp = win.viewport
    assert win.results.curve.tau is not None and win.results.curve.Q.shape[1] == 3
    assert win.docks["CurvaturePanel"].windowTitle() == "Curvature |κ|(s), torsion τ(s)"
    before = vtk_pixels(vp)
    assert coloured(before).sum() > 2000  # the tube, drawn in colour
    bar = vp.scene.scalar_bar
    lo, hi = bar.GetLookupTable().GetRange()
    k = np.abs(win.results.curve.kappa)
    assert np.isclose(lo, k.min(), rtol=1e-9) and np.isclose(hi, k.max(), rtol=1e-9)  # the bar's range is κ's
    tube = vp.scene.tube_mesh()
    from subdivstudio.app.scene3d import TUBE_SIDES

    assert tube.n_points >= TUBE_SIDES * len(win.results.drawn.Q)  # a ring of sides per curve point
    from scipy.spatial import cKDTree

    dist = cKDTree(win.results.drawn.Q).query(tube.points)[0]  # each ring around its curve point
    assert np.allclose(dist, vp.scene._radius, rtol=0.02)
    cam0 = np.array(vp.plotter.renderer.camera.position)
    w = vp.plotter.interactor
    h = w.height()
    corner = np.array([15, h - 15])  # empty space: the trackball rotates
    mouse(w, QEvent.MouseButtonPress, corner)
    move_pressed(w, corner, [(20, 0), (60, -10), (120, -20)], qtbot, 20)
    release_at(w, corner + (120, -20))
    qtbot.wait(50)
    assert np.linalg.norm(np.array(vp.plotter.renderer.camera.position) - cam0) > 1e-3 * np.linalg.norm(cam0)
    assert np.array_equal(win.session.points, examples()["helix"][0])  # rotating edits nothing
    after = vtk_pixels(vp)
    assert (coloured(after) != coloured(before)).sum() > 500  # the picture turned


def test_drag_in_the_screen_plane_along_one_axis_and_undo(win, qtbot):  # noqa: F811
    to_3d(qtbot, win)
    vp = win.viewport
    P0 = win.session.points
    # a free drag: the point follows the mouse on screen and keeps its distance along the view direction
    w, start = press_point(win, 4)
    move_pressed(w, start, [(10, 5), (30, 20)], qtbot, 10)
    release_at(w, start + (30, 20))
    settle(qtbot, win)
    P1 = win.session.points
    assert vp.selected == 4  # the point table follows the point pressed
    D = vp.world_to_display(P1[4:5])
    assert np.abs(D[0] - (start + (30, 20))).max() < 1.0 and np.linalg.norm(P1[4] - P0[4]) > 1e-3
    assert np.array_equal(np.delete(P1, 4, 0), np.delete(P0, 4, 0))
    view_dir = np.subtract(vp.plotter.renderer.camera.focal_point, vp.plotter.renderer.camera.position)
    assert abs((P1[4] - P0[4]) @ view_dir) < 1e-9 * np.linalg.norm(view_dir) * np.linalg.norm(P1[4] - P0[4]) + 1e-9
    # an axis-constrained drag: with Z held only z changes
    w, start = press_point(win, 6)
    key(w, Qt.Key_Z)
    move_pressed(w, start, [(0, -10), (5, -40)], qtbot, 10)
    key(w, Qt.Key_Z, press=False)
    release_at(w, start + (5, -40))
    settle(qtbot, win)
    P2 = win.session.points
    assert P2[6, 2] > P1[6, 2] + 1e-3 and np.array_equal(P2[6, :2], P1[6, :2])  # up on screen: +z
    assert np.array_equal(np.delete(P2, 6, 0), np.delete(P1, 6, 0))
    # the drawn curve followed: the tube passes near the moved point
    tube = vp.scene.tube_mesh()
    assert np.linalg.norm(tube.points - P2[6], axis=1).min() < 0.5
    # one undo per drag
    win.session.undo()
    settle(qtbot, win)
    assert np.array_equal(win.session.points, P1)
    win.session.undo()
    settle(qtbot, win)
    assert np.array_equal(win.session.points, P0)


def test_typed_xyz_torsion_colours_and_back_to_2d(win, qtbot):  # noqa: F811
    to_3d(qtbot, win)
    table = win.point_table
    win.docks["PointTable"].raise_()
    model = table.model()
    assert model.columnCount() == 3 and model.headerData(2, Qt.Horizontal) == "z"
    table.item(2, 2).setText("1.25")
    settle(qtbot, win)
    assert win.session.points[2, 2] == 1.25
    win.torsion_action.setChecked(True)
    settle(qtbot, win)
    vp = win.viewport
    lo, hi = vp.scene.scalar_bar.GetLookupTable().GetRange()
    tau, bad = win.results.curve.tau, win.results.curve.tau_bad
    top, p98 = np.abs(tau).max(), np.percentile(np.abs(tau[~bad]), 98)
    expect = top if top <= 1.05 * p98 else p98  # clipped only past 5 % (scene3d.torsion_limits)
    assert vp.scene.colour_by == "torsion" and lo == -hi and np.isclose(hi, expect, rtol=1e-6)
    assert vp.scene.scalar_bar.GetTitle().startswith("torsion")
    # the curve as a plain polyline in the same colours, then the tube again
    n_tube = vtk_pixels(vp)
    win.tube_action.setChecked(False)
    settle(qtbot, win)
    assert vp.scene._tube_mapper.GetInput().GetNumberOfPoints() == len(win.results.drawn.Q)
    line = vtk_pixels(vp)
    assert coloured(line).sum() > 1000 and (coloured(line) != coloured(n_tube)).sum() > 500  # drawn anew
    win.tube_action.setChecked(True)
    settle(qtbot, win)
    assert vp.scene._tube_mapper.GetInput().GetNumberOfPoints() >= 8 * len(win.results.drawn.Q)
    # back to 2-D is refused while z varies, said in the window; in the plane z = 0 it is accepted
    win.toggle_dimension()
    settle(qtbot, win)
    assert win.session.dim == 3 and "not in one plane z = const" in win.viewport.banner.text()
    win.session.set_points(np.c_[win.session.points[:, :2], np.zeros(len(win.session.points))])
    win.toggle_dimension()
    settle(qtbot, win)
    assert win.session.dim == 2 and isinstance(win.viewport, Viewport)
    assert win.results.curve.tau is None and win.results.curve.Q.shape[1] == 2
    assert win.docks["CurvaturePanel"].windowTitle() == "Curvature κ(s), κ′(s)"


def test_hover_reads_out_torsion_and_shows_the_frenet_frame(win, qtbot):  # noqa: F811
    to_3d(qtbot, win, "trefoil knot")
    vp, d = win.viewport, win.results.drawn
    j = len(d.Q) // 3
    x, y = vp.world_to_display(d.Q[j : j + 1])[0]
    vp.hovered.emit(float(x), float(y))
    qtbot.waitUntil(lambda: win.readout.index is not None, timeout=5000)
    i = win.readout.index
    c = win.results.curve
    assert np.linalg.norm(c.Q[i] - d.Q[j]) < 0.2 and f"τ = {c.tau[i]:.4g}" in win.readout.label.text()
    from subdivstudio.analysis import space_curves

    frame = space_curves.frenet_frame(c.Q, closed=c.closed, i=i)  # T, N, B of the full curve there
    for k, pts in enumerate(vp.scene.frame_arrows("hover").drawn()):  # as VTK draws them
        r = np.linalg.norm(pts - c.Q[i], axis=1)
        tip = pts[np.argmax(r)] - c.Q[i]
        assert r.min() < 0.06 * r.max() and tip @ frame[1 + k] > 0.999 * np.linalg.norm(tip)
    assert all(a.GetVisibility() for a in vp.scene.frame_arrows("hover").actors)
    vp.hovered.emit(1.0, 1.0)  # away from the curve: the frame goes
    qtbot.waitUntil(lambda: win.readout.index is None, timeout=5000)
    assert not any(a.GetVisibility() for a in vp.scene.frame_arrows("hover").actors)


def helix_frame(t, a=1.0, b=0.3):
    """The analytic Frenet frame of the helix (a cos t, a sin t, b t) at parameter t."""
    c = np.hypot(a, b)
    T = np.array([-a * np.sin(t), a * np.cos(t), b]) / c
    N = np.array([-np.cos(t), -np.sin(t), 0.0])
    B = np.array([b * np.sin(t), -b * np.cos(t), a]) / c
    return T, N, B


def test_the_frenet_frame_at_a_chosen_arc_length_is_the_helix_frame(win, qtbot):  # noqa: F811
    a, b = 1.0, 0.3
    c = np.hypot(a, b)
    t = np.linspace(0, 4 * np.pi, 41)
    settle(qtbot, win)
    win.toggle_dimension()
    settle(qtbot, win)
    win.session.set_polygon(np.c_[a * np.cos(t), a * np.sin(t), b * t], False)
    win.session.set_scheme("DD", {"n": 3, "k": 1})  # interpolating: the curve is the helix to 3e-6
    win.session.set_levels(4)
    settle(qtbot, win)
    vp = win.viewport
    qtbot.wait(50)
    vp.reset_view()
    settle(qtbot, win)
    assert vp.scene.frame_arrows() is None or not vp.scene.frame_arrows().visible  # off by default
    before = vtk_pixels(vp)
    cam = vp.scene.camera3d()
    control = vp.frenet
    control.slider.setValue(300)
    control.check.setChecked(True)  # the user's control: on, at 0.3 of the length
    settle(qtbot, win)
    assert win.session.view["frenet_at"] == 0.3 and win.frenet_action.isChecked()
    curve = win.results.curve
    length = float(np.sum(curve.edges))
    for f in (0.3, 0.71):
        control.slider.setValue(round(f * 1000))
        settle(qtbot, win)
        i = vp.scene.frame_index
        p = curve.Q[i]
        assert abs(curve.arc[i] - f * length) <= curve.edges.max()  # the vertex nearest to s = f L
        assert abs(p[2] / b - f * length / c) <= curve.edges.max() / c  # the helix point at that s
        assert f"s = {curve.arc[i]:.4g} of {length:.4g}" == control.label.text()
        arrows = vp.scene.frame_arrows().drawn()  # the meshes VTK draws, through their actors' matrices
        for pts, want in zip(arrows, helix_frame(p[2] / b, a, b)):
            r = np.linalg.norm(pts - p, axis=1)
            tip = pts[np.argmax(r)]  # on the arrow's axis; its shaft begins around p
            assert r.min() < 0.06 * r.max() and np.isclose(r.max(), vp.scene.frame_length(curve), rtol=1e-12)
            d = (tip - p) / r.max()
            assert np.degrees(np.arccos(min(1.0, d @ want))) < 0.01  # the analytic T, N, B to 0.01 degree
    # what the window shows: the arrows' colours at the frame's point
    after = vtk_pixels(vp)
    x, y = np.round(vp.world_to_display(p[None])[0] * vp._ratio()).astype(int)
    win_px = after[max(y - 40, 0) : y + 40, max(x - 40, 0) : x + 40].astype(int)
    for rgb in ((0xD6, 0x27, 0x28), (0x2C, 0xA0, 0x2C), (0x1F, 0x4F, 0xD6)):  # T, N, B
        hue = win_px / np.maximum(win_px.sum(axis=2, keepdims=True), 1) - np.array(rgb) / sum(rgb)
        assert (np.abs(hue).max(axis=2) < 0.06).sum() > 15  # lit and shaded, the arrow's own hue
    assert (np.abs(after.astype(int) - before).max(axis=2) > 60).sum() > 100
    control.check.setChecked(False)
    settle(qtbot, win)
    assert win.session.view["frenet_at"] is None and not vp.scene.frame_arrows().visible
    assert vp.scene.camera3d() == cam  # view changes keep the camera (PyVista's first-use reset did not)
    gone = (np.abs(vtk_pixels(vp).astype(int) - before).max(axis=2) > 60).sum()
    assert gone == 0  # the frame gone, the picture as before
