"""The viewport's scene, shared by the studio (pyvistaqt) and the headless renders (PyVista offscreen):
the control polygon, the subdivided curve coloured by curvature with a scalar bar, the curvature comb and
the overlay of several k.  Meshes are kept and updated in place when their sizes do not change."""
from __future__ import annotations

import numpy as np
import pyvista as pv

from subdivstudio.analysis import curves
from .pipeline import OVERLAY_COLORS, kappa_range

CMAP = "plasma"
POLYGON_COLOR = "#7a7a7a"
POINT_COLOR = "#e07b00"
COMB_COLOR = "#3a8f3a"
STALE_COLOR = "#9a9a9a"


def _xyz(P, z: float = 0.0) -> np.ndarray:
    P = np.asarray(P, dtype=float)
    return P if P.shape[1] == 3 else np.c_[P, np.full(len(P), z)]


def _lines(n, closed):
    if closed:
        return np.r_[n + 1, np.arange(n), 0]
    return np.r_[n, np.arange(n)]


def curve_polydata(Q, closed, scalars=None, z: float = 0.0) -> pv.PolyData:
    mesh = pv.PolyData(_xyz(Q, z), lines=_lines(len(Q), closed))
    for name, vals in (scalars or {}).items():
        mesh.point_data[name] = np.asarray(vals)
    return mesh


def auto_comb_scale(Q, kappa, fraction: float = 0.12) -> float:
    """A comb scale whose typical tooth (95th percentile of |kappa|) is ``fraction`` of the curve's size."""
    size = float(np.ptp(Q[:, :2], axis=0).max()) or 1.0
    k = np.percentile(np.abs(kappa[np.isfinite(kappa)]), 95) if np.isfinite(kappa).any() else 1.0
    return fraction * size / max(k, 1e-12)


def comb_polydata(Q, closed, scale, z: float = 0.0, kappa=None) -> pv.PolyData:
    """Comb teeth plus the envelope through their tips (Figure 9).  ``kappa``: the curvature at the
    points when they are a decimated copy of a finer curve (teeth of length scale * kappa)."""
    if kappa is None:
        a, b = curves.comb(Q[:, :2], closed, scale)
    else:
        a = Q[:, :2]
        b = a + (scale * np.asarray(kappa))[:, None] * curves.normals(a, closed)
    n = len(a)
    pts = np.vstack([_xyz(a, z), _xyz(b, z)])
    teeth = np.c_[np.full(n, 2), np.arange(n), np.arange(n) + n].ravel()
    env = _lines(n, closed).copy()
    env[1:] += n
    return pv.PolyData(pts, lines=np.r_[teeth, env])


def curvature_limits(kappa) -> tuple:
    """The range of the curvature colours and of the scalar bar's labels: the curve's κ range."""
    return kappa_range(kappa)


def edge_count(mesh) -> int:
    """Edges of the polylines in ``mesh`` (a closed polygon of n points has n, an open one n - 1)."""
    lines = np.asarray(mesh.lines)
    count, i = 0, 0
    while i < len(lines):
        count += int(lines[i]) - 1
        i += int(lines[i]) + 1
    return count


class Scene:
    """Actors of one plotter; ``update(session_view, points, closed, results)`` redraws what changed.
    Each actor is made once and its mapper is given the new mesh on every update, so the scalar bar
    stays bound to the curve's colour map whatever the point count or topology."""

    def __init__(self, plotter, scale: float = 1.0):
        """``scale``: device pixels per logical pixel (2 at QT_SCALE_FACTOR=2), so that lines, points and
        the scalar bar's text keep their size on screen."""
        self.p = plotter
        self.scale = float(scale)
        self.actors = {}
        self.meshes = {}
        self.scalar_bar = None
        self.legend = None
        plotter.set_background("white")
        plotter.enable_parallel_projection()

    def _set(self, name, mesh, clim=None, **kw):
        actor = self.actors.get(name)
        if actor is not None:
            if kw.get("scalars"):
                mesh.set_active_scalars(kw["scalars"])
            actor.mapper.dataset = mesh
            self.meshes[name] = mesh
        else:
            self.meshes[name] = mesh
            for key in ("line_width", "point_size"):
                if key in kw:
                    kw[key] = kw[key] * self.scale
            actor = self.actors[name] = self.p.add_mesh(mesh, name=name, reset_camera=False, clim=clim,
                                                        **kw)
        if clim is not None:
            actor.mapper.scalar_range = clim
            actor.mapper.lookup_table.SetRange(*clim)
        return actor

    def _remove(self, name):
        if name in self.actors:
            if name == "curve":
                self._remove_scalar_bar()
            self.p.remove_actor(self.actors.pop(name), reset_camera=False)
            self.meshes.pop(name, None)

    def _remove_scalar_bar(self):
        if self.scalar_bar is not None:
            self.p.remove_scalar_bar()
            self.scalar_bar = None

    def scalar_bar_labels(self) -> list:
        """The labels the scalar bar draws, as VTK computes them from its own lookup table and format
        (evenly spaced from the table's minimum to its maximum)."""
        bar = self.scalar_bar
        if bar is None:
            return []
        lo, hi = bar.GetLookupTable().GetRange()
        n = bar.GetNumberOfLabels()
        return [bar.GetLabelFormat() % v for v in np.linspace(lo, hi, n)]

    def update(self, view: dict, P, closed, results, reset_camera=False):
        curve = results.drawn if results is not None else None
        stale = bool(results is not None and results.stale)
        P = np.asarray(P, dtype=float)
        ref = curve.Q if curve is not None else P
        dz = 1e-3 * (float(np.ptp(ref[:, :2], axis=0).max()) if len(ref) else 1.0)   # draw order in depth
        if curve is not None:
            clim = curve.kappa_range or curvature_limits(curve.kappa)
            mesh = curve_polydata(curve.Q, curve.closed, {"curvature": curve.kappa}, z=dz)
            actor = self._set("curve", mesh, scalars="curvature", cmap=CMAP, clim=clim, line_width=4,
                              show_scalar_bar=False, render_lines_as_tubes=False)
            actor.mapper.scalar_visibility = not stale          # a stale curve is drawn grey
            actor.prop.color = STALE_COLOR
            actor.prop.opacity = 0.45 if stale else 1.0
            if view.get("show_scalar_bar", True) and not stale:
                if self.scalar_bar is None:
                    self.scalar_bar = self.p.add_scalar_bar(
                        "curvature κ", mapper=actor.mapper, vertical=True, position_x=0.88,
                        position_y=0.15, height=0.7, width=0.06, color="black",
                        title_font_size=round(14 * self.scale), label_font_size=round(12 * self.scale),
                        fmt="%.2f")
            else:
                self._remove_scalar_bar()
            if view.get("show_comb"):
                scale = float(view.get("comb_scale", 0.3)) * auto_comb_scale(curve.Q, curve.kappa) / 0.3
                self._set("comb", comb_polydata(curve.Q, curve.closed, scale, z=-0.5 * dz, kappa=curve.kappa),
                          color=COMB_COLOR, line_width=1)
            else:
                self._remove("comb")
        else:
            self._remove("curve")
            self._remove("comb")
        shown = []
        for k, color in OVERLAY_COLORS.items():
            name = f"overlay{k}"
            if results is not None and k in results.overlays and not stale:
                # above the curvature-coloured curve and thinner, so both stay visible
                self._set(name, curve_polydata(results.overlays[k], closed, z=(1.2 + 0.1 * k / 8) * dz),
                          color=color, line_width=2.5 if curve is None else 1.6)
                shown.append((f"k = {k}", color))
            else:
                self._remove(name)
        self._overlay_legend(shown if view.get("overlay_k") else [])
        self.update_polygon(view, P, closed, dz)
        if reset_camera:
            self.fit(P, curve)

    def update_polygon(self, view: dict, P, closed, dz=None):
        """The control polygon and its points only (the drag path while a big curve is computed)."""
        P = np.asarray(P, dtype=float)
        if dz is None:
            ref = self.meshes.get("curve")
            dz = 1e-3 * (float(np.ptp(ref.points[:, :2], axis=0).max()) if ref is not None else 1.0)
        if view.get("show_polygon", True) and len(P):
            self._set("polygon", curve_polydata(P, closed, z=-dz), color=POLYGON_COLOR, line_width=1.5)
            self._set("points", pv.PolyData(_xyz(P, 4 * dz)), color=POINT_COLOR, point_size=11,
                      render_points_as_spheres=True)
        else:
            self._remove("polygon")
            self._remove("points")

    def set_marker(self, xy, color="#e0003c"):
        """A marker on the curve (the hover readout's crosshair in the viewport); None removes it."""
        if xy is None:
            self._remove("marker")
            return
        ref = self.meshes.get("curve")
        dz = 1e-3 * (float(np.ptp(ref.points[:, :2], axis=0).max()) if ref is not None else 1.0)
        self._set("marker", pv.PolyData(_xyz(np.asarray(xy, dtype=float)[None, :2], 6 * dz)), color=color,
                  point_size=14, render_points_as_spheres=True)

    def set_extra(self, name, Q, closed, color, width=2.0):
        """A further curve (e.g. a second scheme to compare), drawn above the main one; None removes it."""
        if Q is None:
            self._remove(name)
            return
        ref = self.meshes.get("curve")
        dz = 1e-3 * (float(np.ptp(ref.points[:, :2], axis=0).max()) if ref is not None else 1.0)
        self._set(name, curve_polydata(Q, closed, z=1.5 * dz), color=color, line_width=width)

    def _overlay_legend(self, entries):
        if entries == (self.legend[1] if self.legend else None):
            return
        if self.legend is not None:
            self.p.remove_legend(render=False)
            self.legend = None
        if entries:
            actor = self.p.add_legend(labels=[list(e) for e in entries], bcolor="white", border=True,
                                      size=(0.13, 0.16), loc="upper left", face="line")
            self.legend = (actor, entries)

    def camera_state(self) -> list:
        """[centre x, centre y, half height] of the 2-D view (what a session stores)."""
        cam = self.p.camera
        fx, fy, _ = cam.focal_point
        return [float(fx), float(fy), float(cam.parallel_scale)]

    def apply_camera(self, state) -> None:
        cx, cy, scale = state
        cam = self.p.camera
        cam.focal_point = (cx, cy, 0.0)
        cam.position = (cx, cy, 50.0 * scale)
        cam.up = (0, 1, 0)
        cam.parallel_projection = True
        cam.parallel_scale = scale
        self.p.renderer.ResetCameraClippingRange()

    def fit(self, P, curve=None, aspect=None):
        pts = [_xyz(P)] + ([_xyz(curve.Q)] if curve is not None else [])
        allp = np.vstack(pts)
        lo, hi = allp.min(axis=0), allp.max(axis=0)
        c = (lo + hi) / 2
        size = max(hi[0] - lo[0], hi[1] - lo[1], 1e-9)
        cam = self.p.camera
        cam.focal_point = c
        cam.position = c + [0, 0, 10 * size]
        cam.up = (0, 1, 0)
        cam.parallel_projection = True
        if aspect is None:
            aspect = self.p.window_size[0] / max(self.p.window_size[1], 1)
        cam.parallel_scale = 0.62 * max(hi[1] - lo[1], (hi[0] - lo[0]) / max(aspect, 1e-3) / 0.85)
        self.p.renderer.ResetCameraClippingRange()
