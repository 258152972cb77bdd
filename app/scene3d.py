"""The 3-D viewport's scene, shared by the studio and the headless renders: the subdivided curve as a tube
(VTK's tube filter, radius a fraction of the bounding box) coloured by curvature |kappa| or torsion tau
with a scalar bar of the colours' true range, the control polygon as lines and spheres, the curvature comb
along the principal normal (analysis.curves.comb), an optional Frenet frame at a curve point, and axes.

The tube filter and its mapper are made once; a drag changes the polyline's points and scalars in place,
and VTK re-tubes it on the next render.  The tube is drawn from at most ``TUBE_POINTS`` points of the
decimated curve (app.decimate keeps each bin's curvature and torsion extremes)."""

from __future__ import annotations

import numpy as np
import pyvista as pv
from vtkmodules.vtkFiltersCore import vtkTubeFilter
from vtkmodules.vtkRenderingCore import vtkActor, vtkPolyDataMapper

from subdivstudio.analysis import curves
from . import scalar_bar as bar_layout
from .curvature_bar import CurvatureBar
from .decimate import minmax_indices
from .fonts import unicode_title
from .frenet_arrows import FrameArrows, frame_at, index_at
from .meshes import curve_polydata
from .pipeline import kappa_range
from .plots import COMB_COLOR, POINT_COLOR, POLYGON_COLOR

CMAP = "plasma"
TORSION_CMAP = "coolwarm"  # diverging: torsion has a sign (right- or left-handed)
STALE_COLOR = "#9a9a9a"
TUBE_FRACTION = 0.006  # tube radius / bounding-box diagonal
TUBE_SIDES = 8
TUBE_POINTS = 6000
FRAME_FRACTION = 0.14  # Frenet arrows' length / bounding-box diagonal
BAR_TITLES = {"curvature": "curvature κ", "torsion": "torsion τ"}  # kappa: unsigned in 3-D


#: the torsion colours span this percentile of |tau|; beyond it (the spikes next to inflections, where the
#: osculating plane turns fast and is set by the data's smallest errors) the bar's end swatches say so
TORSION_PERCENTILE = 98.0


def torsion_limits(tau, bad=None) -> tuple:
    """(lo, hi, clipped) of the torsion colours: symmetric about 0 (white is planar), up to the
    ``TORSION_PERCENTILE``-th percentile of |tau| at the well-conditioned points, or to its largest |tau|
    when that is at most 5 % more; ``clipped`` says some values lie beyond (drawn in the end swatches)."""
    tau = np.asarray(tau, dtype=float)
    good = np.abs(tau[np.isfinite(tau) & (True if bad is None else ~np.asarray(bad))])
    if not good.size:
        return -1.0, 1.0, False
    top = float(np.abs(tau[np.isfinite(tau)]).max())
    m = float(np.percentile(good, TORSION_PERCENTILE))
    if m <= 0 or top <= 1.05 * m:
        m = top or 1.0
        return -m, m, False
    return -m, m, True


def _lut(cmap, lo, hi):
    """A lookup table of ``cmap``; values beyond the range take the end colours (the bar says ≤ / ≥)."""
    lut = pv.LookupTable(cmap=cmap, n_values=256)
    lut.scalar_range = (lo, hi)
    return lut


class Scene3D:
    """Actors of one plotter; ``update(view, points, closed, results)`` redraws what changed."""

    def __init__(self, plotter, scale: float = 1.0):
        self.p = plotter
        self.scale = float(scale)
        self.actors = {}
        self.meshes = {}
        self.scalar_bar = None
        self.colour_by = None
        self.clim = None
        self.clipped = False
        self._luts = {}
        self._bar_key = None
        self._frames = {}  # "chosen" (view["frenet_at"]) and "hover" (the readout's point): FrameArrows
        self.frame_index = None  # the full curve's vertex of the chosen frame
        self._line = pv.PolyData()
        self._tube = vtkTubeFilter()
        self._tube.SetInputData(self._line)
        self._tube.SetNumberOfSides(TUBE_SIDES)
        self._tube.CappingOn()
        self._tube_mapper = vtkPolyDataMapper()
        self._tube_mapper.SetInputConnection(self._tube.GetOutputPort())
        self._tube_mapper.SetScalarModeToUsePointData()
        self._tube_actor = vtkActor()
        self._tube_actor.SetMapper(self._tube_mapper)
        self._tube_actor.GetProperty().SetInterpolationToGouraud()
        prop = self._tube_actor.GetProperty()
        prop.SetAmbient(0.35)  # the colour reads true also where the tube turns from the light
        prop.SetDiffuse(0.7)
        prop.SetSpecular(0.2)
        # the tube is a closed surface seen from outside: its inner faces are never visible, and not
        # rasterizing them takes about a third of the tube's cost of a frame on a software rasterizer
        prop.BackfaceCullingOn()
        self._tube_in = False
        self._as_tube = True
        self._radius = None
        self._key = None
        plotter.set_background("white")
        # one headlight instead of PyVista's five-light kit: on a software rasterizer each light is paid per
        # pixel of the tube (a drag frame of the default session drew in about 2/3 of the time)
        plotter.renderer.RemoveAllLights()
        plotter.add_light(pv.Light(light_type="headlight"))
        plotter.renderer.AddObserver("StartEvent", self._place_bar)

    # the curve -----------------------------------------------------------------------------------------
    def _scalars(self, view, c):
        by = view.get("colour_by", "curvature")
        if by == "torsion" and c.tau is not None:
            lo, hi, clipped = torsion_limits(c.tau, c.tau_bad)
            return "torsion", c.tau, (lo, hi), clipped
        return (
            "curvature",
            np.abs(c.kappa),
            kappa_range(np.abs(np.asarray(c.kappa_range if c.kappa_range is not None else c.kappa))),
            False,
        )

    def _set_curve(self, view, c, stale, P):
        idx = minmax_indices(len(c.Q), [c.kappa] + ([] if c.tau is None else [c.tau]), TUBE_POINTS)
        Q = np.asarray(c.Q, dtype=float)[idx]
        by, vals, clim, clipped = self._scalars(view, c)
        vals = np.asarray(vals, dtype=float)[idx]
        radius = TUBE_FRACTION * self._diagonal(P, c.Q)
        key = (len(Q), bool(c.closed))
        if self._key != key:
            self._line.deep_copy(curve_polydata(Q, c.closed))
            self._line.point_data["s"] = vals
            self._line.point_data.active_scalars_name = "s"
            self._key = key
        else:  # a drag: the same arrays, new values
            self._line.points[:] = Q
            self._line.GetPoints().Modified()
            self._line.point_data["s"][:] = vals
            self._line.GetPointData().GetArray("s").Modified()
        self._line.Modified()
        if self._radius != radius:
            self._tube.SetRadius(radius)
            self._radius = radius
        if stale:
            self._tube_mapper.ScalarVisibilityOff()
            self._tube_actor.GetProperty().SetColor(pv.Color(STALE_COLOR).float_rgb)
        else:
            self._tube_mapper.ScalarVisibilityOn()
        if by != self.colour_by:
            lut = self._luts.get(by)
            if lut is None:
                lut = self._luts[by] = _lut(TORSION_CMAP if by == "torsion" else CMAP, *clim)
            self._tube_mapper.SetLookupTable(lut)
            self.colour_by, self.clim = by, None
        self.clipped = clipped
        self._bar(view, by, clim, clipped)
        if clim != self.clim:  # a drag: the range moves, the colour map and bar stay
            self._tube_mapper.GetLookupTable().SetRange(*clim)
            self._tube_mapper.SetScalarRange(*clim)
            self.clim = clim
        tube = bool(view.get("show_tube", True))
        if tube != self._as_tube:  # the tube, or the plain polyline (cheaper) in the same colours
            if tube:
                self._tube_mapper.SetInputConnection(self._tube.GetOutputPort())
            else:
                self._tube_mapper.SetInputData(self._line)
            self._tube_actor.GetProperty().SetLineWidth(2.5 * self.scale)
            self._tube_actor.GetProperty().SetLighting(tube)
            self._as_tube = tube
        if not self._tube_in:
            self.p.renderer.AddActor(self._tube_actor)
            self._tube_in = True
        self._tube_actor.SetVisibility(True)

    def _bar(self, view, by, clim, clipped=False):
        """The colour bar of the tube's colours (app.curvature_bar, as the 2-D viewport's): made once, its
        title, colour strip and labels changed in place (a drag changes the range at every move, and a
        ``vtkScalarBarActor`` rebuilt all its text and textures for each); clipped torsion colours are
        the end colours, the end labels say ≤ / ≥."""
        if not view.get("show_scalar_bar", True):
            if self.scalar_bar is not None:
                self.scalar_bar.remove_from(self.p.renderer)
                self.scalar_bar = None
            return
        if self.scalar_bar is None:
            self.scalar_bar = CurvatureBar(
                BAR_TITLES[by],
                CMAP,
                labels=5,
                fmt=None,
                scale=self.scale,
                family=str(self.p.theme.font.family).capitalize(),
            )
            self.scalar_bar.add_to(self.p.renderer)
            unicode_title(self.scalar_bar.GetTitleTextProperty())  # κ, τ
            self._bar_key = None
        self.scalar_bar.set_base_title(BAR_TITLES[by])
        self.scalar_bar.set_colormap(TORSION_CMAP if by == "torsion" else CMAP)
        self.scalar_bar.set_range(*clim, clipped=(clipped, clipped))

    def _place_bar(self, *_):
        """Before each render: the bar placed inside the view for its size, labels and title
        (app.scalar_bar), again only when one of them changed."""
        bar = self.scalar_bar
        if bar is None:
            return
        size, dpi = tuple(self.p.renderer.GetSize()), self.p.ren_win.GetDPI()
        key = (size, tuple(bar.labels()), bar.GetTitle(), self.scale, dpi)
        if key != self._bar_key:
            self._bar_key = key
            bar.scale = self.scale
            f = self.scale * 72.0 / (dpi or 72)  # VTK scales text by DPI / 72; the rest of the scale here
            bar.GetTitleTextProperty().SetFontSize(round(bar_layout.TITLE_SIZE * f))
            bar.GetLabelTextProperty().SetFontSize(round(bar_layout.LABEL_SIZE * f))
            bar_layout.place(bar, size, self.scale, dpi)

    @staticmethod
    def _diagonal(P, Q):
        X = np.vstack([np.asarray(P, dtype=float)[:, :3], np.asarray(Q, dtype=float)[:: max(1, len(Q) // 4096)]])
        return float(np.linalg.norm(np.ptp(X, axis=0))) or 1.0

    # the rest --------------------------------------------------------------------------------------------
    def _polyline(self, name, Q, closed, **kw):
        mesh = self.meshes.get(name)
        if mesh is not None and mesh.n_points == len(Q) and name in self.actors:
            mesh.points[:] = Q
            mesh.GetPoints().Modified()
            mesh.Modified()
            actor = self.actors[name]
            actor.SetVisibility(True)
            if "color" in kw:  # a level player's earlier level fades as the next is shown
                actor.prop.color = kw["color"]
            if "line_width" in kw:
                actor.prop.line_width = kw["line_width"]
            return
        mesh = curve_polydata(Q, closed)
        self.meshes[name] = mesh
        self._remove(name)
        self.actors[name] = self.p.add_mesh(mesh, name=name, reset_camera=False, render=False, **kw)

    def _points(self, name, P, **kw):
        mesh = self.meshes.get(name)
        if mesh is not None and mesh.n_points == len(P) and name in self.actors:
            mesh.points[:] = P
            mesh.GetPoints().Modified()
            mesh.Modified()
            self.actors[name].SetVisibility(True)
            return
        mesh = pv.PolyData(np.asarray(P, dtype=float))
        self.meshes[name] = mesh
        self._remove(name)
        self.actors[name] = self.p.add_mesh(
            mesh, name=name, reset_camera=False, render=False, render_points_as_spheres=True, **kw
        )

    def _remove(self, name):
        actor = self.actors.pop(name, None)
        if actor is not None:
            self.p.remove_actor(actor, render=False)

    def _hide(self, name):
        if name in self.actors:
            self.actors[name].SetVisibility(False)

    def update_polygon(self, view, P, closed):
        P = _xyz(P)
        if view.get("show_polygon", True) and len(P):
            self._polyline("polygon", P, closed, color=POLYGON_COLOR, line_width=1.5 * self.scale)
            self._points("points", P, color=POINT_COLOR, point_size=11 * self.scale)
        else:
            self._hide("polygon")
            self._hide("points")

    def update(self, view: dict, P, closed, results, reset_camera=False):
        P = _xyz(P)
        self.update_polygon(view, P, closed)
        c = results.drawn if results is not None else None
        if c is None or not len(c.Q):
            self._tube_actor.SetVisibility(False)
            self._hide("comb")
        else:
            Qd = _xyz(c.Q)
            c3 = c if c.Q.shape[1] == 3 else _lift(c, Qd)
            self._set_curve(view, c3, results.stale, P)
            if view.get("show_comb") and not results.stale:
                scale = (
                    view.get("comb_scale", 0.3)
                    * 0.4
                    * self._diagonal(P, Qd)
                    / max(float(np.percentile(np.abs(c.kappa), 95)), 1e-12)
                )
                N = curves.principal_normals(Qd, closed=c.closed)
                tips = Qd + (scale * np.abs(c.kappa))[:, None] * N
                self._polyline("comb", _teeth(Qd, tips), False, color=COMB_COLOR, line_width=1.0 * self.scale)
            else:
                self._hide("comb")
        self._chosen_frame(view, None if results is None else results.curve, results is None or results.stale)
        if reset_camera:
            self.fit(P, None if c is None else c.Q)

    def set_marker(self, xyz, color="#e0003c") -> bool:
        """A sphere at curve point ``xyz`` (the hover readout), or none; True when something changed."""
        if xyz is None:
            if "marker" in self.actors and self.actors["marker"].GetVisibility():
                self._hide("marker")
                return True
            return False
        self._points("marker", _xyz(np.atleast_2d(xyz)), color=color, point_size=14 * self.scale)
        return True

    def set_extra(self, name, Q, closed, color, width=2.0) -> bool:
        """An extra polyline (a compared scheme's curve), or none."""
        if Q is None:
            had = name in self.actors
            self._remove(name)
            self.meshes.pop(name, None)
            return had
        self._polyline(name, _xyz(Q), closed, color=color, line_width=width * self.scale)
        return True

    def _arrows(self, which):
        arrows = self._frames.get(which)
        if arrows is None:
            arrows = self._frames[which] = FrameArrows(self.p.renderer)
        return arrows

    def frame_length(self, curve) -> float:
        """The Frenet arrows' length: a fraction of the bounding box's diagonal."""
        return FRAME_FRACTION * self._diagonal(curve.Q[:1], curve.Q)

    def set_frenet_at(self, curve, i) -> bool:
        """The Frenet frame (T red, N green, B blue) at point ``i`` of the full curve (the hover readout's
        point), or none; True when the scene changed."""
        if curve is None or i is None or curve.Q.shape[1] != 3:
            return self._arrows("hover").place(None, 0.0) if "hover" in self._frames else False
        return self._arrows("hover").place(frame_at(curve, i), self.frame_length(curve))

    def _chosen_frame(self, view, curve, stale):
        """The Frenet frame at the arc-length fraction ``view["frenet_at"]`` of the full curve, or none."""
        f = view.get("frenet_at")
        if f is None or curve is None or stale or curve.Q.shape[1] != 3 or len(curve.Q) < 3:
            if "chosen" in self._frames:
                self._frames["chosen"].place(None, 0.0)
            self.frame_index = None
            return
        self.frame_index = index_at(curve, f)
        self._arrows("chosen").place(frame_at(curve, self.frame_index), self.frame_length(curve))

    def frame_arrows(self, which="chosen"):
        """The :class:`app.frenet_arrows.FrameArrows` of the chosen parameter ("chosen") or of the hover
        readout ("hover"), or None when never drawn."""
        return self._frames.get(which)

    def set_scale(self, scale: float) -> bool:
        changed = float(scale) != self.scale
        self.scale = float(scale)
        return changed

    # camera ------------------------------------------------------------------------------------------
    def fit(self, P, Q=None, aspect=None):
        X = _xyz(P)
        if Q is not None and len(Q):
            X = np.vstack([X, _xyz(Q)[:: max(1, len(Q) // 4096)]])
        if not len(X):
            return
        lo, hi = X.min(axis=0), X.max(axis=0)
        pad = 0.08 * (float(np.linalg.norm(hi - lo)) or 1.0)
        self.p.reset_camera(bounds=[lo[0] - pad, hi[0] + pad, lo[1] - pad, hi[1] + pad, lo[2] - pad, hi[2] + pad])

    # The camera is read as ``renderer.camera``, never as PyVista's ``Plotter.camera``: that property resets
    # the camera when its "set" flag is off, and ``view_isometric`` turns the flag off, so the first read
    # after the isometric view (each update reads the zoom) refitted the view the user was looking at.
    def camera3d(self) -> list:
        """[position xyz, focal point xyz, view up xyz, parallel scale] (the session's ``camera3d``)."""
        cam = self.p.renderer.camera
        return [
            *map(float, cam.position),
            *map(float, cam.focal_point),
            *map(float, cam.up),
            float(cam.parallel_scale) or 1.0,
        ]

    def apply_camera3d(self, state) -> None:
        cam = self.p.renderer.camera
        cam.position, cam.focal_point, cam.up = state[0:3], state[3:6], state[6:9]
        cam.parallel_scale = state[9]
        self.p.renderer.ResetCameraClippingRange()

    def set_perspective(self, on: bool) -> None:
        """Perspective or orthographic projection, the view kept (only when it changes: PyVista's switch
        recomputes the camera's distance or scale from the other)."""
        if bool(self.p.renderer.camera.parallel_projection) != bool(on):
            return
        if on:
            self.p.disable_parallel_projection()
        else:
            self.p.enable_parallel_projection()

    def tube_mesh(self):
        """The tube VTK draws (for tests and the bench): the filter's output, brought up to date."""
        self._tube.Update()
        return pv.wrap(self._tube.GetOutput())


def _xyz(P) -> np.ndarray:
    P = np.asarray(P, dtype=float)
    if P.ndim != 2 or P.shape[1] == 3:
        return P.reshape(-1, 3) if P.size else np.zeros((0, 3))
    return np.c_[P, np.zeros(len(P))]


def _lift(c, Q3):
    from dataclasses import replace

    return replace(c, Q=Q3)


def _teeth(a, b):
    """Polyline points for the comb drawn as one open line: tooth, back along it, next tooth ... (the
    envelope is implied by the tips); as a line set this is 3 points per tooth."""
    n = len(a)
    out = np.empty((3 * n, 3))
    out[0::3], out[1::3], out[2::3] = a, b, a
    return out
