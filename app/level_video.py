"""The level player's pictures as an MP4 video (H.264), through imageio-ffmpeg's ffmpeg binary (the
``video`` extra).  No Qt."""

from __future__ import annotations

import tempfile
from pathlib import Path

import numpy as np

from .fileio import atomic_write, check_target

FFMPEG_MISSING = (
    "MP4 export needs ffmpeg, which imageio-ffmpeg brings: pip install 'subdivision-studio[video]' "
    "(or set IMAGEIO_FFMPEG_EXE to an ffmpeg program); GIF and PNG frames need no ffmpeg"
)


def ffmpeg():
    """The imageio_ffmpeg module with a usable ffmpeg program; ValueError saying how to get one."""
    try:
        import imageio_ffmpeg
    except ImportError:
        raise ValueError(FFMPEG_MISSING) from None
    try:
        exe = imageio_ffmpeg.get_ffmpeg_exe()
    except RuntimeError:  # no bundled binary and none on the system
        raise ValueError(FFMPEG_MISSING) from None
    if not exe or not Path(exe).exists() and "/" in str(exe):
        raise ValueError(f"{FFMPEG_MISSING} (the ffmpeg program {exe!r} does not exist)")
    return imageio_ffmpeg


def even(picture: np.ndarray) -> np.ndarray:
    """``picture`` padded with white to an even width and height (H.264 in yuv420p needs them)."""
    h, w = picture.shape[:2]
    return np.pad(picture[..., :3], ((0, h % 2), (0, w % 2), (0, 0)), constant_values=255)


def write_mp4(path, pictures, fps: float = 1.5) -> Path:
    """An MP4 of ``pictures`` (RGB arrays of one size) at ``fps`` frames a second, written atomically
    (ffmpeg writes a temporary in a private folder, its bytes then replace the target)."""
    if not len(pictures):
        raise ValueError("no frames to write")
    fps = float(fps)
    if not np.isfinite(fps) or fps <= 0:
        raise ValueError(f"fps must be a positive number, not {fps!r}")
    io = ffmpeg()
    target = check_target(path)
    first = even(np.asarray(pictures[0], np.uint8))
    h, w = first.shape[:2]
    with tempfile.TemporaryDirectory(prefix=".subdiv-") as d:
        tmp = str(Path(d) / "out.mp4")
        writer = io.write_frames(
            tmp, (w, h), fps=fps, codec="libx264", pix_fmt_out="yuv420p", macro_block_size=1, quality=8
        )
        writer.send(None)
        try:
            for pic in pictures:
                pic = even(np.asarray(pic, np.uint8))
                if pic.shape[:2] != (h, w):
                    raise ValueError(f"every frame must be {w} x {h} pixels, not {pic.shape[1]} x {pic.shape[0]}")
                writer.send(np.ascontiguousarray(pic))
        finally:
            writer.close()
        data = Path(tmp).read_bytes()
    return atomic_write(target, data, verify=_mp4_check)


def _mp4_check(data: bytes) -> None:
    """An MP4 file begins with its ``ftyp`` box."""
    if data[4:8] != b"ftyp":
        raise ValueError("not an MP4 file (no ftyp box)")
