"""Part of MainWindow: the viewport follows the session's dimension (the 2-D viewport for 2-D sessions,
app/qt/viewport3d.py for 3-D ones, made anew at each switch), the action that makes a session 3-D or 2-D,
and the 3-D view menu (colour by curvature or torsion, projection, views along the axes)."""

from __future__ import annotations

from qtpy.QtWidgets import QAction

from .viewport import Viewport
from .viewport3d import Viewport3D


SPACE_CURVATURE_TITLE = "Curvature |κ|(s), torsion τ(s)"


class DimensionMixin:
    def _init_viewports(self):
        self.viewport = None
        self._use_viewport(self.session.dim)

    def _connect_viewport(self, vp, readout=False):
        vp.message.connect(self.show_error)
        vp.hint.connect(lambda text: self._status(getattr(self, "error", ""), note=text))
        vp.zoomed.connect(lambda: self._zoom_timer.start())
        if hasattr(vp, "coords"):  # the 2-D viewport: the pointer's coordinates in the status bar
            vp.coords.connect(self._coords)
        if readout:  # the readout connects the window's first viewport itself
            vp.hovered.connect(self.readout.viewport_hover)

    def _use_viewport(self, dim) -> bool:
        """Make the viewport of dimension ``dim`` the central widget (the other one is closed: the window
        holds one VTK view, as before, and its layout is the 2-D studio's); True when it changed."""
        cls = Viewport if dim == 2 else Viewport3D
        old = self.viewport
        if isinstance(old, cls):
            return False
        vp = cls(self.session, self)
        if old is not None:
            if old.dragging:
                old.release()
            vp.setMinimumSize(old.minimumSize())
            old.shutdown()
        self.setCentralWidget(vp)  # deletes the old one
        self.viewport = vp
        if old is not None:
            self._connect_viewport(vp, readout=True)
        return True

    def update_all(self, kind="all", reset_camera=False):
        if self._use_viewport(self.session.dim):
            kind, reset_camera = "all", True
        super().update_all(kind, reset_camera)

    def shutdown_viewports(self):
        self.viewport.shutdown()

    # actions ------------------------------------------------------------------------------------------
    def toggle_dimension(self):
        """2-D -> 3-D (z = 0) or back (refused with the reason when z is not constant)."""
        try:
            self.session.set_dimension(2 if self.session.dim == 3 else 3)
        except ValueError as exc:
            self.show_error(str(exc))

    def _make_space_menu(self, menu):
        self.dimension_action = self._action(menu, "Make the session 3-D", self.toggle_dimension, "Ctrl+3")
        sub = menu.addMenu("3-D view")
        self.torsion_action = QAction("Colour the tube by torsion τ", self, checkable=True)
        self.torsion_action.toggled.connect(
            lambda on: self.session.set_view(colour_by="torsion" if on else "curvature")
        )
        sub.addAction(self.torsion_action)
        self.tube_action = QAction("Draw the curve as a tube", self, checkable=True)
        self.tube_action.toggled.connect(lambda on: self.session.set_view(show_tube=on))
        sub.addAction(self.tube_action)
        self.frenet_action = QAction("Frenet frame at a chosen point (the slider under the view)", self, checkable=True)
        self.frenet_action.toggled.connect(lambda on: self._frenet(on))
        sub.addAction(self.frenet_action)
        self.perspective_action = QAction("Perspective projection", self, checkable=True)
        self.perspective_action.toggled.connect(lambda on: self.session.set_view(perspective=on))
        sub.addAction(self.perspective_action)
        for text, plane in (
            ("Look along x (1)", "yz"),
            ("Look along y (2)", "xz"),
            ("Look along z (3)", "xy"),
            ("Isometric view (0)", "isometric"),
        ):
            self._action(sub, text, lambda _=False, p=plane: self._view3d(lambda vp: vp.view_along(p)))
        self._action(sub, "Reset camera (R)", lambda: self._view3d(lambda vp: vp.reset_view()))
        self._space_submenu = sub
        self._sync_space_actions()

    def _frenet(self, on):
        """The Frenet frame at the slider's point (the viewport's row), or none."""
        control = getattr(self.viewport, "frenet", None)
        self.session.set_view(frenet_at=(control.fraction() if control is not None else 0.5) if on else None)

    def _view3d(self, act):
        if isinstance(self.viewport, Viewport3D):
            act(self.viewport)

    def _sync_space_actions(self):
        if not hasattr(self, "dimension_action"):
            return
        three = self.session.dim == 3
        dock = self.docks.get("CurvaturePanel")
        if dock is not None:  # what the panel plots of a space curve (app/plots3d.py)
            title = SPACE_CURVATURE_TITLE if three else self.panels["CurvaturePanel"].title
            if dock.windowTitle() != title:
                dock.setWindowTitle(title)
        self.dimension_action.setText("Make the session 2-D (drop z)" if three else "Make the session 3-D (z = 0)")
        self._space_submenu.setEnabled(three)
        view = self.session.view
        for action, on in (
            (self.torsion_action, view.get("colour_by") == "torsion"),
            (self.perspective_action, bool(view.get("perspective", True))),
            (self.tube_action, bool(view.get("show_tube", True))),
            (self.frenet_action, view.get("frenet_at") is not None),
        ):
            if action.isChecked() != on:
                action.blockSignals(True)
                action.setChecked(on)
                action.blockSignals(False)
