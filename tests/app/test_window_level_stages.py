"""The smoothing stages within a step in the level player, and its MP4 export (issue 27).  Each frame's
polygon is checked against the scheme's own operators, applied here one at a time: the refinement
Z(F, S F) (schemes.driver.zipper of F and the smoother's S F), then each smoothing stage S (generalized
LR paper, eq. 4); the last stage of a step is the scheme's ``step``.  The MP4 is read back with imageio:
its frame count, size and pictures."""

import numpy as np
import pytest

from subdivstudio import schemes
from subdivstudio.app import level_frames, level_stages, level_video
from subdivstudio.schemes.driver import zipper
from tests.app.window_helpers import select, settle, win  # noqa: F401

P = np.array([[0, 0], [1, -0.2], [1.6, 0.7], [1.1, 1.5], [0.1, 1.3], [-0.6, 0.6], [-0.3, 0.2]], float)


def by_hand(s, F):
    """[Z(F, S F), S Z, S² Z, ...] of a closed polygon with the smoother's periodic S, one at a time."""
    out = [zipper(F, s.S.periodic(F))]
    for _ in range(s.k):
        out.append(s.S.periodic(out[-1]))
    return out


@pytest.mark.parametrize(
    "name,params", [("L", {"k": 3}), ("C", {"k": 2}), ("DD", {"n": 3, "k": 2}), ("kappa", {"k": 2})]
)
@pytest.mark.parametrize("closed", [True, False])
def test_stage_frames_are_refine_then_each_smoothing_stage(name, params, closed):
    s = schemes.make(name, **params)
    polys = level_frames.level_polygons(s, P, closed, 3)
    frames = level_stages.stage_frames(s, polys, closed)
    assert len(frames) == 1 + 3 * (s.k + 1)
    assert frames[0].stage is None and np.array_equal(frames[0].Q, P)
    for j in (1, 2, 3):
        steps = [f for f in frames if f.level == j]
        assert [f.stage for f in steps] == list(range(s.k + 1))
        assert steps[0].label() == f"level {j}, refine Z(F, SF)"
        assert steps[-1].label() == f"level {j}, smoothing {s.k} of {s.k}"
        F = polys[j - 1]
        # the refinement keeps F at the even places (an open polygon: both ends too) ...
        assert np.array_equal(steps[0].Q[0::2], F)
        if closed:
            for got, want in zip(steps, by_hand(s, F)):
                np.testing.assert_allclose(got.Q, want, rtol=0, atol=1e-13)
        else:
            for a, b in zip(steps, steps[1:]):  # each stage: S on the inside, the anchors kept
                assert np.array_equal(b.Q[0], F[0]) and np.array_equal(b.Q[-1], F[-1])
                if s.linear:
                    mask, off = s.smoothing_mask()
                    half = len(b.Q) == len(a.Q) + 1  # after an odd stage: one more point
                    # an inner point of S a: the smoothing mask over a's points (away from the ghosts)
                    i = len(a.Q) // 2
                    want = sum(m * a.Q[i + off + t] for t, m in enumerate(mask))
                    got = b.Q[i + 1] if half else b.Q[i]
                    np.testing.assert_allclose(got, want, rtol=0, atol=1e-12)
        # ... and the last stage is the scheme's own step
        np.testing.assert_allclose(steps[-1].Q, s.step(F, closed=closed), rtol=0, atol=1e-12)
        np.testing.assert_allclose(steps[-1].Q, polys[j], rtol=0, atol=1e-12)


def test_schemes_without_stages_show_levels():
    plain = (
        schemes.make("L", k=0),
        schemes.make("variational", order=2),
        schemes.from_mask([1, 4, 6, 4, 1], offset=-2),
    )
    assert not any(level_stages.has_stages(s) for s in plain)
    kappa = schemes.make("kappa", k=1)
    assert level_stages.has_stages(kappa) and not level_stages.has_stages(kappa, 3)
    assert level_stages.has_stages(schemes.make("C", k=1), 3)


def test_the_player_steps_through_the_stages_and_exports_them(win, qtbot, tmp_path):
    settle(qtbot, win)
    win.session.set_scheme("C", {"k": 2})
    win.session.set_levels(3)
    settle(qtbot, win)
    player = win.levels_player
    win.docks["LevelPlayer"].raise_()
    player.active.setChecked(True)
    player.slider.setValue(2)
    player.stages.setChecked(True)
    s = schemes.make("C", k=2)
    polys = level_frames.level_polygons(s, win.session.points, True, 3)
    frames = level_stages.stage_frames(s, polys, True)
    assert player.slider.maximum() == len(frames) - 1 == 9
    assert player.frame.level == 2 and player.frame.stage == 2  # the same level, as its last stage
    meshes = win.viewport.scene.meshes
    for index, f in enumerate(frames):
        player.slider.setValue(index)
        shown = sorted(n for n in meshes if n.startswith("level"))
        if f.level == 0:
            assert shown == []
            continue
        np.testing.assert_allclose(meshes[f"level{f.level}"].points[:, :2], f.Q, rtol=0, atol=1e-12)
        assert shown == ([f"level{f.level - 1}", f"level{f.level}"] if f.level > 1 else ["level1"])  # F, faded
        assert player.words.text() == f"{f.label()} (level {f.level} of 3): {len(f.Q)} points"
    # the GIF: one frame per stage; each frame's blue is that stage's polygon
    out = player.save_gif(tmp_path / "stages.gif")
    assert out is not None and "exported 10 frames (levels and smoothing stages)" in win.status.text()
    from PIL import Image

    gif = Image.open(out)
    assert gif.n_frames == 10
    pics = player.pictures()
    assert len(pics) == 10 and all(not np.array_equal(a, b) for a, b in zip(pics, pics[1:]))
    # the MP4: the same frames, read back with imageio
    import imageio.v3 as iio

    player.fps.setValue(4.0)
    mp4 = player.save_mp4(tmp_path / "stages.mp4")
    assert mp4 is not None and "as an MP4 to" in win.status.text()
    video = iio.imread(mp4, plugin="FFMPEG", index=None)
    assert video.shape == (10, 450, 600, 3)
    assert iio.immeta(mp4, plugin="FFMPEG")["fps"] == 4.0
    err = [np.abs(v.astype(int) - p.astype(int)).mean() for v, p in zip(video, pics)]
    assert max(err) < 3.0, err  # each video frame is its picture (H.264 is lossy: a few levels)
    assert all(np.abs(video[i].astype(int) - pics[i + 1].astype(int)).mean() > max(err) for i in range(9) if i != 0)
    # stages off: the levels again, at the same level
    player.slider.setValue(5)  # level 2, refine
    player.stages.setChecked(False)
    assert player.slider.maximum() == 3 and player.level == 2


def test_an_mp4_of_odd_sized_frames_and_a_missing_ffmpeg(tmp_path, monkeypatch):
    import imageio.v3 as iio

    pics = [np.full((45, 61, 3), 30 * i, np.uint8) for i in range(5)]
    out = level_video.write_mp4(tmp_path / "a.mp4", pics, fps=2)
    video = iio.imread(out, plugin="FFMPEG", index=None)
    assert video.shape == (5, 46, 62, 3)  # padded to even sizes (H.264, yuv420p), white
    assert [int(round(v[10, 10].mean())) for v in video] == pytest.approx([30 * i for i in range(5)], abs=3)
    assert video[-1][45, 61].min() > 240
    with pytest.raises(ValueError, match="every frame must be 62 x 46"):
        level_video.write_mp4(tmp_path / "b.mp4", pics + [np.zeros((10, 10, 3), np.uint8)])
    assert not (tmp_path / "b.mp4").exists()
    monkeypatch.setitem(__import__("sys").modules, "imageio_ffmpeg", None)
    with pytest.raises(ValueError, match=r"subdivision-studio\[video\]"):
        level_video.write_mp4(tmp_path / "c.mp4", pics)
