"""Watch the levels: a dock with a level slider, step buttons and play/pause that shows, in the
viewport, the control polygon and the refined polygon of the chosen level (optionally every level up
to it, fading), and exports the sequence as an animated GIF or as PNG frames (app.level_frames; a 3-D
session's in 3-D from the viewport's camera, app.level_frames3d)."""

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
from .. import level_frames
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
        self.slider.setMinimumWidth(140)
        self.slider.setTickPosition(QSlider.TicksBelow)
        self.slider.setTickInterval(1)
        self.fps = QDoubleSpinBox(minimum=0.2, maximum=20.0, value=1.5, singleStep=0.5, decimals=1, suffix=" /s")
        self.all_levels = QCheckBox("all levels, fading")
        for w in (self.active, self.back, self.slider, self.forward, self.play, self.fps, self.all_levels):
            row.addWidget(w, 1 if w is self.slider else 0)
        layout.addLayout(row)
        out = QHBoxLayout()
        self.words = QLabel()
        self.export_gif = QPushButton("Export GIF…")
        self.export_pngs = QPushButton("Export PNG frames…")
        out.addWidget(self.words, 1)
        out.addWidget(self.export_gif)
        out.addWidget(self.export_pngs)
        layout.addLayout(out)
        layout.addStretch(1)
        self.timer = QTimer(self)
        self.timer.timeout.connect(self._tick)
        self.active.toggled.connect(lambda _: self.refresh())
        self.slider.valueChanged.connect(lambda _: self.refresh())
        self.all_levels.toggled.connect(lambda _: self.refresh())
        self.back.clicked.connect(lambda: self.slider.setValue(self.slider.value() - 1))
        self.forward.clicked.connect(lambda: self.slider.setValue(self.slider.value() + 1))
        self.play.toggled.connect(self._play)
        self.fps.valueChanged.connect(lambda v: self.timer.setInterval(int(1000 / v)))
        self.export_gif.clicked.connect(lambda: self.save_gif())
        self.export_pngs.clicked.connect(lambda: self.save_pngs())
        tips = {
            self.slider: "the level shown: 0 is the control polygon, each level one step T of the scheme",
            self.all_levels: "every level up to the one chosen, the earlier ones paler",
            self.play: "step through the levels, then start again",
            self.fps: "levels a second",
        }
        for w, tip in tips.items():
            w.setToolTip(tip)

    @property
    def level(self) -> int:
        return self.slider.value()

    # the polygons ------------------------------------------------------------------------------------
    def compute(self) -> list:
        """The polygons of the session now (cached until its points, scheme or levels change)."""
        s = self.win.session
        key = (s.points.tobytes(), s.points.shape, s.closed, s.scheme_name, repr(s.scheme_params), s.levels)
        if key != self._key:
            self._key = key
            self.polygons = level_frames.level_polygons(
                schemes.make(s.scheme_name, **s.scheme_params), s.points, s.closed, s.levels
            )
            last = len(self.polygons) - 1
            self.slider.setMaximum(last)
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
                level = min(self.level, len(polys) - 1)
                for j in range(1, level + 1):
                    if j == level or self.all_levels.isChecked():
                        want[f"level{j}"] = (polys[j], level_frames.fade(j, level), 2.0 if j == level else 1.2)
                self.words.setText(f"level {level} of {len(polys) - 1}: {len(polys[level])} points")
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
        self.slider.setValue(0 if self.level >= self.slider.maximum() else self.level + 1)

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
        return level_frames.frames(
            self.compute(),
            s.closed,
            self.all_levels.isChecked(),
            size_in,
            dpi,
            title=scheme_words(s.scheme_name, s.scheme_params),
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
            self.win.say(f"exported {len(self.polygons)} levels as a GIF to {out}")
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
