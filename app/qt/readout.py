"""Hover readouts: over the curve in the viewport or over a plot, the arc length s, κ, κ′ and the nearest
control point of the curve point under the mouse, with a crosshair linked across the viewport (a marker
on the curve) and the panels (a vertical line at that s / that edge)."""

from __future__ import annotations

import numpy as np
from qtpy.QtCore import QObject, QTimer
from qtpy.QtWidgets import QLabel

HOVER_PIXELS = 15  # the viewport reports a curve point within this distance of the mouse
MARKER_COLOR = "#e0003c"


class Readout(QObject):
    def __init__(self, win):
        super().__init__(win)
        self.win = win
        self.label = QLabel()
        self.label.setStyleSheet("color: #333")
        self.index = None  # index into the full curve of the point shown
        self._want = None
        self._timer = QTimer(self, singleShot=True, interval=30)  # at most ~30 updates a second
        self._timer.timeout.connect(self._show)
        win.viewport.hovered.connect(self.viewport_hover)
        for panel in win.panels.values():
            panel.view.hovered.connect(self.panel_hover)

    # sources ------------------------------------------------------------------------------------------
    def viewport_hover(self, x, y):
        d = self._drawn()
        if d is None:
            return
        D = self.win.viewport.world_to_display_fast(d.Q)
        dist = np.hypot(D[:, 0] - x, D[:, 1] - y)
        j = int(np.argmin(dist))
        self._request(None if dist[j] > HOVER_PIXELS else int(d.index[j]) if d.index is not None else j)

    def panel_hover(self, key, x):
        c = self._curve()
        if c is None or not np.isfinite(x):
            self._request(None)
            return
        if key == "s":
            i = int(np.clip(np.searchsorted(c.arc, x), 0, len(c.arc) - 1))
        elif key == "edge":
            i = int(np.clip(round(x), 0, len(c.Q) - 1))
        else:
            return
        self._request(i)

    # output -------------------------------------------------------------------------------------------
    def _request(self, i):
        self._want = i
        if not self._timer.isActive():
            self._timer.start()

    def _show(self):
        self.show_index(self._want)

    def values(self, i) -> dict:
        """What the readout says about curve point i (full-curve index)."""
        c = self._curve()
        P = self.win.session.points
        d = min(P.shape[1], c.Q.shape[1]) if len(P) else 2
        near = int(np.argmin(np.linalg.norm(P[:, :d] - c.Q[i, :d], axis=1))) if len(P) else -1
        out = {
            "index": i,
            "s": float(c.arc[i]),
            "kappa": float(c.kappa[i]),
            "kappa_prime": float(c.kappa_prime[i]),
            "control_point": near,
            "xy": c.Q[i].copy(),
        }
        if c.tau is not None:  # a space curve: its torsion too
            out["tau"] = float(c.tau[i])
        return out

    def show_index(self, i):
        c = self._curve()
        self.index = i if c is not None and i is not None and i < len(c.Q) else None
        vp = self.win.viewport
        if self.index is None:
            self.label.setText("")
            changed = vp.scene.set_marker(None)
            for panel in self.win.panels.values():
                panel.view.set_cross("s", None)
                panel.view.set_cross("edge", None)
        else:
            v = self.values(self.index)
            tau = f"  τ = {v['tau']:.4g}" if "tau" in v else ""
            self.label.setText(
                f"s = {v['s']:.4g}  κ = {v['kappa']:.4g}  κ′ = {v['kappa_prime']:.4g}{tau}  "
                f"point {v['index']} · near control point {v['control_point']}"
            )
            changed = vp.scene.set_marker(v["xy"], MARKER_COLOR)
            for panel in self.win.panels.values():
                panel.view.set_cross("s", v["s"])
                panel.view.set_cross("edge", self.index)
        frenet = getattr(vp.scene, "set_frenet_at", None)  # the 3-D viewport: the Frenet frame there
        if frenet is not None:
            changed = frenet(self._curve(), self.index) or changed
        if changed:
            vp.render()

    def _curve(self):
        r = self.win.results
        return None if r is None or r.stale else r.curve

    def _drawn(self):
        r = self.win.results
        return None if r is None or r.stale else r.drawn
