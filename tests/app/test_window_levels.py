"""Watch the levels (issue 27): the level player shows the control polygon and each refined polygon
up to the chosen level in the viewport, plays through them, and exports them as an animated GIF whose
frames are read back, and as PNG frames."""

import numpy as np
from PIL import Image

from subdivstudio import schemes
from subdivstudio.app import level_frames
from tests.app.window_helpers import settle, win  # noqa: F401


def _player(win, qtbot):
    settle(qtbot, win)
    win.session.set_levels(4)
    settle(qtbot, win)
    player = win.levels_player
    win.docks["LevelPlayer"].raise_()
    player.active.setChecked(True)
    return player


def test_the_slider_shows_exactly_the_refined_polygon_of_each_level(win, qtbot):
    player = _player(win, qtbot)
    s = schemes.make(win.session.scheme_name, **win.session.scheme_params)
    assert player.slider.maximum() == 4
    for level in range(5):
        player.slider.setValue(level)
        meshes = win.viewport.scene.meshes
        shown = sorted(n for n in meshes if n.startswith("level"))
        assert shown == ([f"level{level}"] if level else [])
        if level:
            want = s.subdivide(win.session.points, levels=level, closed=True)
            np.testing.assert_allclose(meshes[f"level{level}"].points[:, :2], want, rtol=0, atol=1e-12)
            assert f"level {level} of 4: {8 * 2**level} points" == player.words.text()
    player.all_levels.setChecked(True)  # every level to the chosen one, fading
    player.slider.setValue(3)
    assert sorted(n for n in win.viewport.scene.meshes if n.startswith("level")) == ["level1", "level2", "level3"]
    colours = [level_frames.fade(j, 3) for j in (1, 2, 3)]
    assert len(set(colours)) == 3 and colours[-1] == level_frames.LEVEL_COLOR
    player.forward.click()
    assert player.level == 4
    player.active.setChecked(False)  # off: nothing of it stays in the viewport
    assert not any(n.startswith("level") for n in win.viewport.scene.meshes)


def test_play_steps_through_the_levels_and_an_edit_follows(win, qtbot):
    player = _player(win, qtbot)
    player.fps.setValue(20)
    player.slider.setValue(0)
    seen = set()
    player.slider.valueChanged.connect(seen.add)
    player.play.setChecked(True)
    qtbot.waitUntil(lambda: seen >= {1, 2, 3, 4, 0}, timeout=10000)  # up, then around again
    player.play.setChecked(False)
    assert player.play.text() == "Play" and not player.timer.isActive()
    player.slider.setValue(2)
    P = win.session.points.copy()
    P[0] += 0.3
    win.session.set_points(P)  # the level shown follows the edit
    want = schemes.make(win.session.scheme_name, **win.session.scheme_params).subdivide(P, levels=2)
    np.testing.assert_allclose(win.viewport.scene.meshes["level2"].points[:, :2], want, atol=1e-12)


def test_the_gif_has_one_frame_per_level_and_the_png_frames_match_it(win, qtbot, tmp_path):
    player = _player(win, qtbot)
    player.fps.setValue(2.0)
    out = player.save_gif(tmp_path / "levels.gif")
    assert out is not None and f"exported 5 levels as a GIF to {out}" in win.status.text()
    gif = Image.open(out)
    frames = []
    for i in range(gif.n_frames):
        gif.seek(i)
        frames.append(np.asarray(gif.convert("RGB")).astype(int))
        assert gif.info.get("duration") == 500  # 2 frames a second
    assert len(frames) == 5 and frames[0].shape == (450, 600, 3)
    blue = np.array([0x1F, 0x4F, 0xD6])
    counts = [(np.abs(f - blue).sum(axis=2) < 60).sum() for f in frames]
    assert counts[0] < 20 < counts[1]  # level 0: the control polygon only; then the level
    assert all(np.abs(a - b).sum() > 0 for a, b in zip(frames, frames[1:]))  # each frame a new picture
    pngs = player.save_pngs(tmp_path / "frames")
    assert [p.name for p in pngs] == [f"untitled-levels-{j:02d}.png" for j in range(5)]
    for p, f in zip(pngs, frames):
        png = np.asarray(Image.open(p).convert("RGB")).astype(int)
        assert png.shape == f.shape and np.abs(png - f).mean() < 8  # the GIF's palette, same picture


def test_a_3d_session_plays_and_exports_its_levels_in_3d(win, qtbot, tmp_path):
    from scipy.spatial import cKDTree

    from subdivstudio.app.session_io import examples

    settle(qtbot, win)
    win.toggle_dimension()
    settle(qtbot, win)
    P, closed = examples()["helix"]
    win.session.set_polygon(P, closed)
    win.session.set_scheme("C", {"k": 2})
    win.session.set_levels(3)
    win.session.set_view(perspective=False)
    settle(qtbot, win)
    vp = win.viewport
    vp.view_along("yz")  # along x: the helix is a wave in y and z (its xy projection a circle)
    player = win.levels_player
    win.docks["LevelPlayer"].raise_()
    player.active.setChecked(True)
    player.slider.setValue(3)
    s = schemes.make(win.session.scheme_name, **win.session.scheme_params)
    want = s.subdivide(P, levels=3, closed=closed)
    np.testing.assert_allclose(vp.scene.meshes["level3"].points, want, rtol=0, atol=1e-12)  # x, y and z
    out = player.save_gif(tmp_path / "levels.gif")
    gif = Image.open(out)
    gif.seek(3)
    frame = np.asarray(gif.convert("RGB")).astype(int)
    H, W = frame.shape[:2]
    blue = np.abs(frame - [0x1F, 0x4F, 0xD6]).sum(axis=2) < 90
    # where the viewport's camera puts the level-3 polygon in a W x H picture (parallel projection)
    pos, focal, up, scale = np.array(vp.camera3d_state()[:3]), *np.split(np.array(vp.camera3d_state()[3:]), [3, 6])
    ahead = (focal - pos) / np.linalg.norm(focal - pos)
    up = up / np.linalg.norm(up)
    right = np.cross(ahead, up)
    k = H / (2 * scale[0])
    t = np.linspace(0, 1, 20)[:, None]
    dense = np.vstack([(1 - t) * a + t * b for a, b in zip(want[:-1], want[1:])])
    D = np.c_[W / 2 + (dense - focal) @ right * k, H / 2 - (dense - focal) @ up * k]
    ys, xs = np.nonzero(blue)
    dist = cKDTree(D).query(np.c_[xs, ys])[0]
    assert blue.sum() > 300 and np.percentile(dist, 99) < 3.0  # the blue pixels are the 3-D polygon's ...
    near = cKDTree(np.c_[xs, ys]).query(D)[0]
    spheres = np.c_[W / 2 + (P - focal) @ right * k, H / 2 - (P - focal) @ up * k]
    open_ = cKDTree(spheres).query(D)[0] > 8  # away from the control points' spheres (drawn over it)
    assert np.mean(near[open_] < 3.0) > 0.9  # ... and the polygon is drawn along its whole length
    assert np.ptp(ys) > 1.5 * np.ptp(xs)  # a wave up the z axis, not the circle of x and y
