"""Watch the levels: a dock with a level slider, step buttons and play/pause that shows, in the
viewport, the control polygon and the refined polygon of the chosen level (optionally every level up
to it, fading; for the Lane–Riesenfeld families in 2-D sessions optionally each smoothing stage within a
step, app.level_stages), and exports the sequence as an animated GIF, an MP4 (app.level_video) or PNG
frames (app.level_frames; a 3-D session's in 3-D from the viewport's camera, app.level_frames3d)."""

from __future__ import annotations

from pathlib import Path

from qtpy.QtCore import Qt, QTimer
from qtpy.QtWidgets import (
    QCheckBox,
    QDoubleSpinBox,
    QFileDialog,
    QHBoxLayout,
    QLabel,
    QPushButton,
    QSlider,
    QVBoxLayout,
    QWidget,
)

from subdivstudio import schemes
from .. import level_frames, level_stages, level_video
from ..messages import scheme_words

FRAME_SIZE_IN, FRAME_DPI = (6.0, 4.5), 100


class LevelPlayer(QWidget):
    """The level player (part of the window): ``level`` is the level shown, ``polygons`` the polygons of
    the session's polygon and scheme, level 0 (the control polygon) to the session's levels."""

    title = "Watch the levels"

    def __init__(self, win, parent=None):
        super().__init__(parent)
        self.win = win
        self.polygons = None
        self._key = None
        self.shown = []  # names of the scene's level curves on screen
        layout = QVBoxLayout(self)
        row = QHBoxLayout()
        self.active = QCheckBox("show in the viewport")
        self.back = QPushButton("◀")
        self.forward = QPushButton("▶")
        self.play = QPushButton("Play")
        self.play.setCheckable(True)
        for b in (self.back, self.forward):
            b.setMaximumWidth(36)
        self.slider = QSlider(Qt.Horizontal, minimum=0, maximum=0)
        self.slider.setMinimumWidth(100)
        self.slider.setTickPosition(QSlider.TicksBelow)
        self.slider.setTickInterval(1)
        self.fps = QDoubleSpinBox(minimum=0.2, maximum=20.0, value=1.5, singleStep=0.5, decimals=1, suffix=" /s")
        self.all_levels = QCheckBox("all levels, fading")
        self.stages = QCheckBox("smoothing stages")
        self.frames = None  # app.level_stages.Frame of each slider position
        for w in (self.active, self.back, self.slider, self.forward, self.play, self.fps):
            row.addWidget(w, 1 if w is self.slider else 0)
        layout.addLayout(row)
        options = QHBoxLayout()  # a row of its own: beside the slider they pushed the exports out of a narrow dock
        options.addWidget(self.all_levels)
        options.addWidget(self.stages)
        options.addStretch(1)
        layout.addLayout(options)
        out = QHBoxLayout()
        self.words = QLabel()
        self.export_gif = QPushButton("Export GIF…")
        self.export_pngs = QPushButton("Export PNG frames…")
        self.export_mp4 = QPushButton("Export MP4…")
        layout.addWidget(self.words)  # the words on a line of their own, the exports below them
        out.addWidget(self.export_gif)
        out.addWidget(self.export_mp4)
        out.addWidget(self.export_pngs)
        out.addStretch(1)
        layout.addLayout(out)
        layout.addStretch(1)
        self.timer = QTimer(self)
        self.timer.timeout.connect(self._tick)
        self.active.toggled.connect(lambda _: self.refresh())
        self.slider.valueChanged.connect(lambda _: self.refresh())
        self.all_levels.toggled.connect(lambda _: self.refresh())
        self.stages.toggled.connect(self._stages_toggled)
        self.back.clicked.connect(lambda: self.slider.setValue(self.slider.value() - 1))
        self.forward.clicked.connect(lambda: self.slider.setValue(self.slider.value() + 1))
        self.play.toggled.connect(self._play)
        self.fps.valueChanged.connect(lambda v: self.timer.setInterval(int(1000 / v)))
        self.export_gif.clicked.connect(lambda: self.save_gif())
        self.export_pngs.clicked.connect(lambda: self.save_pngs())
        self.export_mp4.clicked.connect(lambda: self.save_mp4())
        tips = {
            self.slider: "the level shown: 0 is the control polygon, each level one step T of the scheme",
            self.all_levels: "every level up to the one chosen, the earlier ones paler",
            self.play: "step through the levels, then start again",
            self.fps: "levels a second",
            self.stages: "within each step T F = S^k Z(F, SF): the refined polygon, then each smoothing stage "
            "(the Lane–Riesenfeld families L, C, DD, κ with k ≥ 1)",
        }
        for w, tip in tips.items():
            w.setToolTip(tip)

    @property
    def level(self) -> int:
        """The level shown (with the smoothing stages on: the level the stage shown leads to)."""
        frames = self.frames
        if self.stages.isChecked() and frames and self.slider.value() < len(frames):
            return frames[self.slider.value()].level
        return self.slider.value()

    @property
    def frame(self):
        """The app.level_stages.Frame shown."""
        self.compute()
        return self.frames[min(self.slider.value(), len(self.frames) - 1)]

    def _stages_toggled(self, on):
        """The slider steps through stages (on) or levels (off), staying at the same level."""
        old, value = self.frames, self.slider.value()
        level = old[value].level if old and value < len(old) else value
        self._key = None
        self.compute()
        index = next((i for i, f in enumerate(self.frames) if f.level == level and (f.stage in (None, f.stages))), 0)
        self.slider.setValue(index)
        self.refresh()

    # the polygons ------------------------------------------------------------------------------------
    def compute(self) -> list:
        """The polygons of the session now (cached until its points, scheme or levels change)."""
        s = self.win.session
        key = (s.points.tobytes(), s.points.shape, s.closed, s.scheme_name, repr(s.scheme_params), s.levels)
        key += (self.stages.isChecked(),)
        if key != self._key:
            self._key = key
            self.polygons = None
            scheme = schemes.make(s.scheme_name, **s.scheme_params)
            staged = s.points.shape[1] == 2 and level_stages.has_stages(scheme)  # 3-D: the levels only
            self.stages.setEnabled(staged)
            self.polygons = level_frames.level_polygons(scheme, s.points, s.closed, s.levels)
            if staged and self.stages.isChecked():
                self.frames = level_stages.stage_frames(scheme, self.polygons, s.closed)
            else:
                self.frames = level_stages.level_frames(self.polygons)
            self.slider.setMaximum(len(self.frames) - 1)
        return self.polygons

    def inputs_changed(self, kind="all"):
        if kind != "view":
            self._key = None
            if self.active.isChecked():
                self.refresh()

    # the viewport ------------------------------------------------------------------------------------
    def refresh(self):
        """Draw the chosen level (and, fading, those before it) over the viewport, or take it away."""
        scene = self.win.viewport.scene
        want = {}
        if self.active.isChecked():
            try:
                polys = self.compute()
            except ValueError as exc:
                self.words.setText(f"⚠ {exc}")
                polys = None
            if polys:
                frame = self.frame
                level, staged = frame.level, frame.stage is not None and frame.level > 0
                for j in range(1, level + 1):
                    if j == level:
                        want[f"level{j}"] = (frame.Q, level_frames.fade(j, level), 2.0)
                    elif self.all_levels.isChecked() or (staged and j == level - 1):
                        want[f"level{j}"] = (polys[j], level_frames.fade(j, level), 1.2)
                of = f"level {level} of {len(polys) - 1}"
                head = f"{frame.label()} ({of})" if staged else of
                self.words.setText(f"{head}: {len(frame.Q)} points")
        else:
            self.words.setText("")
        changed = False
        for name in self.shown:
            if name not in want:
                changed |= scene.set_extra(name, None, True, "#000000")
        for name, (Q, color, width) in want.items():
            changed |= scene.set_extra(name, Q, self.win.session.closed, color, width=width)
        self.shown = list(want)
        if changed:
            self.win.viewport.render()

    def _play(self, on):
        self.play.setText("Pause" if on else "Play")
        if on:
            if not self.active.isChecked():
                self.active.setChecked(True)
            self.timer.start(int(1000 / self.fps.value()))
        else:
            self.timer.stop()

    def _tick(self):
        value = self.slider.value()
        self.slider.setValue(0 if value >= self.slider.maximum() else value + 1)

    # exports -----------------------------------------------------------------------------------------
    def pictures(self, size_in=FRAME_SIZE_IN, dpi=FRAME_DPI) -> list:
        """The exported frames: of a 3-D session in 3-D, from the viewport's camera (app.level_frames3d)."""
        s = self.win.session
        if s.dim == 3:
            from ..level_frames3d import frames3d

            camera = getattr(self.win.viewport, "camera3d_state", lambda: None)()
            return frames3d(
                self.compute(),
                s.closed,
                self.all_levels.isChecked(),
                size=(round(size_in[0] * dpi), round(size_in[1] * dpi)),
                camera3d=camera,
                perspective=bool(s.view.get("perspective", True)),
                title=scheme_words(s.scheme_name, s.scheme_params),
            )
        polys = self.compute()
        return level_frames.frames(
            polys,
            s.closed,
            self.all_levels.isChecked(),
            size_in,
            dpi,
            title=scheme_words(s.scheme_name, s.scheme_params),
            stages=self.frames if self.stages.isChecked() and self.stages.isEnabled() else None,
        )

    def save_gif(self, path=None):
        """Every level as one frame of an animated GIF at the player's speed; the path written or None."""
        p = path or self.win._ask(
            "save", "Export the levels as a GIF", "GIF (*.gif)", self.win.suggested("levels", ".gif")
        )
        if not p:
            return None
        out = Path(p).with_suffix(".gif")
        if self.win._export("the levels", lambda: level_frames.write_gif(out, self.pictures(), self.fps.value())):
            self.win.say(f"exported {self._what()} as a GIF to {out}")
            return out
        return None

    def _what(self) -> str:
        """What an export holds: "5 levels" or "13 frames (levels and smoothing stages)"."""
        if self.stages.isChecked() and self.stages.isEnabled():
            return f"{len(self.frames)} frames (levels and smoothing stages)"
        return f"{len(self.frames)} levels"

    def save_mp4(self, path=None):
        """Every frame (level or stage) as an MP4 at the player's speed; the path written or None (a
        missing ffmpeg is said, with what to install)."""
        try:
            level_video.ffmpeg()
        except ValueError as exc:
            self.win.say(f"⚠ {exc}")
            self.words.setText(f"⚠ {exc}")
            return None
        p = path or self.win._ask(
            "save", "Export the levels as an MP4 video", "MP4 video (*.mp4)", self.win.suggested("levels", ".mp4")
        )
        if not p:
            return None
        out = Path(p).with_suffix(".mp4")
        if self.win._export("the levels", lambda: level_video.write_mp4(out, self.pictures(), self.fps.value())):
            self.win.say(f"exported {self._what()} as an MP4 to {out}")
            return out
        return None

    def save_pngs(self, folder=None):
        """Every level as a PNG frame (levels-00.png, ...) in ``folder``; the paths written."""
        if folder is None:
            folder = QFileDialog.getExistingDirectory(self, "Export the levels as PNG frames")
            if not folder:
                return []
        written = []
        if self.win._export(
            "the levels",
            lambda: written.extend(
                level_frames.write_pngs(folder, self.pictures(), stem=self.win.suggested("levels", ""))
            ),
        ):
            self.win.say(f"exported {len(written)} PNG frames to {folder}")
        return written
