"""The viewport's scene, shared by the studio (pyvistaqt) and the headless renders (PyVista offscreen):
the control polygon, the subdivided curve coloured by curvature with a scalar bar, the curvature comb and
the overlay of several k.  Meshes are kept and updated in place when their sizes do not change."""

from __future__ import annotations

import functools
from contextlib import contextmanager

import numpy as np
import pyvista as pv
from vtkmodules.vtkRenderingAnnotation import vtkLegendBoxActor

from . import colouring
from . import scalar_bar as bar_layout
from .bar_region import BarRegion
from .scene_grid import GridLayer
from .curvature_bar import CurvatureBar
from .decimate import PolygonDecimation, marker_indices
from .fonts import unicode_title
from .meshes import _xyz, comb_tips, curve_polydata
from .pipeline import OVERLAY_COLORS, kappa_range
from .plots import POINT_COLOR, POLYGON_COLOR, auto_comb_scale  # shared with Figure 9

CMAP = colouring.SEQUENTIAL
#: the viewport's curvature comb: light teeth, a darker envelope, purple (green is the comparison's curve;
#: the polygon is grey, the points orange, the overlay black, red, blue and brown)
COMB_TEETH_COLOR, COMB_ENVELOPE_COLOR = "#b7a4e3", "#5b33a8"
COMB_TEETH = 160
STALE_COLOR = "#9a9a9a"


@functools.cache
def _legend_face():
    """The legend's line sample, made once: a flat bar in the unit square's upper part, with the square's
    corners as extra points so that the legend box does not stretch it (the shape of PyVista's "line"
    face, built here without PyVista's private helpers)."""
    bar = np.array([[-0.5, -0.1, 0], [0.5, -0.1, 0], [0.5, 0.1, 0], [-0.5, 0.1, 0]], float)
    corners = np.array([[-0.5, -0.5, 0], [0.5, -0.5, 0], [0.5, 0.5, 0], [-0.5, 0.5, 0]], float)
    return pv.PolyData(np.r_[bar, corners] + (0, 0.6, 0), faces=np.array([4, 0, 1, 2, 3]))


def curvature_limits(kappa) -> tuple:
    """The range of the curvature colours and of the scalar bar's labels: the curve's κ range."""
    return kappa_range(kappa)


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
        self._keys = {}  # name -> (point count, closed, lines, scalars) of its mesh
        self.keep_point = None  # the control point always drawn with its edges (the viewport's selected one)
        self._polygon_view = PolygonDecimation()  # the decimated polygon, updated where points moved
        self._bar_key = None  # (viewport size, labels, scale) the scalar bar was placed for
        self._curve_cmap = {}  # id of the curve's actor -> the colour map its lookup table holds
        plotter.set_background("white")
        self.bar_region = BarRegion(plotter)  # the bar's own strip at the right: never over the curve
        self.bar_renderer = self.bar_region.renderer
        self.grid = GridLayer(plotter.renderer)  # the grid and axes (view option show_grid)
        self._view = {}  # the view options of the last update (the grid reads them before each render)
        plotter.renderer.AddObserver("StartEvent", self._place_bar)  # each render: text inside the view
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
            with self.quiet():
                actor = self.actors[name] = self.p.add_mesh(
                    mesh, name=name, reset_camera=False, clim=clim, render=False, **kw
                )
        if clim is not None:
            self._set_range(actor, clim)
        return actor

    @staticmethod
    def _set_range(actor, clim):
        """The curve's colour range, touched only when it changes (a modified lookup table makes VTK
        rebuild the colours of the mesh on the next render); the bar's labels follow in ``_update``."""
        lo, hi = float(clim[0]), float(clim[1])
        if tuple(actor.mapper.lookup_table.GetRange()) != (lo, hi):
            actor.mapper.lookup_table.SetRange(lo, hi)
        if tuple(actor.mapper.GetScalarRange()) != (lo, hi):
            actor.mapper.SetScalarRange(lo, hi)

    def _polyline(self, name, Q, closed, z=0.0, data=None, clim=None, lines=True, plain=False, **kw):
        """Set mesh ``name`` to the polyline (or the points, ``lines=False``) through ``Q``: updated in
        place when its point count and topology are unchanged (during a drag), else rebuilt."""
        mesh, key = self.meshes.get(name), (len(Q), bool(closed), lines, tuple(data or ()))
        if mesh is not None and name in self.actors and self._keys.get(name) == key:
            pts = mesh.GetPoints()
            arr = mesh.points
            arr[:, :2] = np.asarray(Q, dtype=float)[:, :2]
            arr[:, 2] = z if np.asarray(Q).shape[1] == 2 else np.asarray(Q, dtype=float)[:, 2]
            pts.Modified()
            for vname, vals in (data or {}).items():
                mesh.point_data[vname][:] = vals
                mesh.GetPointData().GetArray(vname).Modified()
            mesh.Modified()
            actor = self.actors[name]
            if "color" in kw:
                actor.prop.color = kw["color"]
            if "line_width" in kw:
                actor.prop.line_width = kw["line_width"] * self.scale
            if clim is not None:
                self._set_range(actor, clim)
            return actor
        if lines:
            mesh = curve_polydata(Q, closed, data, z=z)
        else:
            mesh = pv.PolyData(_xyz(Q, z))
        self._keys[name] = key
        if plain:
            return self._set_plain(name, mesh, **kw)
        return self._set(name, mesh, clim=clim, **kw)

    def _set_plain(self, name, mesh, color, line_width):
        """A single-colour polyline actor made without ``add_mesh``, whose colour map, property and mapper
        set-up would be repeated for each actor (four for the k overlay) at every change."""
        actor = self.actors.get(name)
        if actor is None:
            mapper = pv.DataSetMapper(mesh)
            mapper.scalar_visibility = False
            actor = pv.Actor(mapper=mapper, prop=pv.Property(color=color, line_width=line_width * self.scale))
            self.p.add_actor(actor, name=name, reset_camera=False, pickable=False, render=False)
            self.actors[name] = actor
        else:
            actor.mapper.dataset = mesh
            actor.prop.color = color
            actor.prop.line_width = line_width * self.scale
        self.meshes[name] = mesh
        return actor

    @contextmanager
    def quiet(self):
        """No render while the scene is changed (PyVista renders after each actor it adds or removes, a
        full frame each, with FXAA, in software OpenGL); the caller renders once when all is in place."""
        before = self.p.suppress_rendering
        self.p.suppress_rendering = True
        try:
            yield
        finally:
            self.p.suppress_rendering = before

    def _remove(self, name) -> bool:
        if name not in self.actors:
            return False
        if name == "curve":
            self._remove_scalar_bar()
        self.p.remove_actor(self.actors.pop(name), reset_camera=False, render=False)
        self.meshes.pop(name, None)
        self._keys.pop(name, None)
        return True

    def _remove_scalar_bar(self):
        if self.scalar_bar is not None:
            self.scalar_bar.remove_from(self.bar_renderer)
            self.scalar_bar = None
            self._bar_key = None

    def _place_bar(self, *_):
        """Before a render: the bar's strip reserved and the bar laid out in it (app.bar_region), again
        only when the window's size, the labels, the title or the scale changed; no bar, no strip."""
        self._place_grid()
        bar = self.scalar_bar
        if bar is None:
            self.bar_region.release(self._camera())
            return
        size, dpi = tuple(self.p.ren_win.GetSize()), self.p.ren_win.GetDPI()
        key = (size, tuple(self.scalar_bar_labels()), bar.GetTitle(), self.scale, dpi)
        if key != self._bar_key:
            self._bar_key = key
            self._bar_fonts()
            self.bar_region.place(bar, size, self.scale, dpi, self._camera())

    def _place_grid(self):
        if self.grid.update(self._view, self._camera(), tuple(self.p.renderer.GetSize()), self._dz(), self.scale):
            self.p.renderer.ResetCameraClippingRange()

    def grid_step(self) -> float:
        """The step of the grid the view shows now (snapping rounds to it), None when none is shown."""
        if not self._view.get("show_grid"):
            return None
        from . import grid

        return grid.grid_step(self._view, 2 * float(self._camera().GetParallelScale() or 1.0))

    def view_fraction(self) -> float:
        """The share of the window's width the curve's view has (the rest is the colour bar's strip)."""
        return self.bar_region.view_fraction()

    def set_scale(self, scale: float) -> bool:
        """Device pixels per logical pixel changed (the window was shown on, or moved to, a scaled screen):
        lines, points and the scalar bar's text follow.  True when it changed."""
        scale = float(scale)
        if scale <= 0 or scale == self.scale:
            return False
        f = scale / self.scale
        for actor in self.actors.values():
            actor.prop.line_width = actor.prop.line_width * f
            actor.prop.point_size = actor.prop.point_size * f
        self.scale = scale
        return True

    def _bar_fonts(self):
        """The scalar bar's font sizes: VTK scales text by the window's DPI / 72 (pyvistaqt sets 144 DPI at
        a device ratio of 2), the rest of ``scale`` is in the size."""
        if self.scalar_bar is not None:
            self.scalar_bar.scale = self.scale
            f = self.scale * 72.0 / (self.p.ren_win.GetDPI() or 72)
            self.scalar_bar.GetTitleTextProperty().SetFontSize(round(bar_layout.TITLE_SIZE * f))
            self.scalar_bar.GetLabelTextProperty().SetFontSize(round(bar_layout.LABEL_SIZE * f))

    def _show_bar(self, title, cmap, lo, hi, clipped):
        """The colour bar of the curve's colours: ``title`` (the quantity), ``cmap``, the range and its
        clipped ends (app.curvature_bar labels it with the digits the range needs)."""
        if self.scalar_bar is None:
            self.scalar_bar = CurvatureBar(
                title, cmap, labels=5, fmt=None, scale=self.scale, family=str(self.p.theme.font.family).capitalize()
            )
            self.scalar_bar.add_to(self.bar_renderer)
            self._bar_fonts()
            unicode_title(self.scalar_bar.GetTitleTextProperty())
            self._bar_key = None
        self.scalar_bar.set_base_title(title)
        self.scalar_bar.set_colormap(cmap)
        self.scalar_bar.set_range(lo, hi, clipped=clipped)

    def _curve_colormap(self, actor, cmap):
        """The curve's lookup table follows the map (sequential, or diverging about zero); touched only
        when it changes (a modified table recolours the whole mesh at the next render)."""
        if self._curve_cmap.get(id(actor), CMAP) is not cmap:
            lo, hi = actor.mapper.lookup_table.GetRange()
            actor.mapper.lookup_table.apply_cmap(cmap, 256)
            actor.mapper.lookup_table.SetRange(lo, hi)
            self._curve_cmap = {id(actor): cmap}

    def scalar_bar_labels(self) -> list:
        """The labels the scalar bar draws (its text actors' text, bottom to top)."""
        return self.scalar_bar.labels() if self.scalar_bar is not None else []

    def update(self, view: dict, P, closed, results, reset_camera=False):
        with self.quiet():
            self._update(view, P, closed, results, reset_camera)

    def _update(self, view, P, closed, results, reset_camera):
        self._view = dict(view)
        curve = results.drawn if results is not None else None
        stale = bool(results is not None and results.stale)
        P = np.asarray(P, dtype=float)
        ref = curve.Q if curve is not None else P
        dz = 1e-3 * (float(np.ptp(ref[:, :2], axis=0).max()) if len(ref) else 1.0)  # draw order in depth
        if curve is not None:
            quantity, values, (lo, hi, clip_lo, clip_hi, diverging) = colouring.colour_of(curve, view)
            cmap = colouring.DIVERGING if diverging else CMAP
            actor = self._polyline(
                "curve",
                curve.Q,
                curve.closed,
                dz,
                {"curvature": values},
                (lo, hi),
                scalars="curvature",
                cmap=CMAP,
                line_width=4,
                show_scalar_bar=False,
                render_lines_as_tubes=False,
            )
            self._curve_colormap(actor, cmap)
            actor.mapper.scalar_visibility = not stale  # a stale curve is drawn grey
            actor.prop.color = STALE_COLOR
            actor.prop.opacity = 0.45 if stale else 1.0
            if view.get("show_scalar_bar", True) and not stale:
                self._show_bar(colouring.QUANTITIES[quantity], cmap, lo, hi, (clip_lo, clip_hi))
            else:
                self._remove_scalar_bar()
            if view.get("show_comb"):
                scale = float(view.get("comb_scale", 0.3)) * auto_comb_scale(curve.Q, curve.kappa) / 0.3
                self._comb(curve, scale, dz)
            else:
                self._remove("comb")
                self._remove("comb_envelope")
        else:
            self._remove("curve")
            self._remove("comb")
            self._remove("comb_envelope")
        shown = []
        for k, color in OVERLAY_COLORS.items():
            name = f"overlay{k}"
            if results is not None and k in results.overlays and not stale:
                # above the curvature-coloured curve and thinner, so both stay visible
                self._polyline(
                    name,
                    results.overlays[k],
                    closed,
                    (1.2 + 0.1 * k / 8) * dz,
                    plain=True,
                    color=color,
                    line_width=2.5 if curve is None else 1.6,
                )
                shown.append((f"k = {k}", color))
            else:
                self._remove(name)
        self._overlay_legend(shown if view.get("overlay_k") else [])
        self._update_polygon(view, P, closed, dz)
        if reset_camera:
            self.fit(P, curve)

    def _comb(self, curve, scale, dz):
        """The curvature comb in colours of its own (not the comparison's green): at most COMB_TEETH
        teeth, evenly spread over the points (every drawn point's tooth crossed its neighbours' at
        curvature peaks), and the envelope through every point's tooth tip, darker and above them."""
        n = len(curve.Q)
        every = max(1, -(-n // COMB_TEETH))
        teeth = np.arange(0, n, every)
        tips = comb_tips(curve.Q, curve.closed, scale, curve.kappa)
        m = len(teeth)
        pts = np.vstack([_xyz(curve.Q[teeth, :2], -0.5 * dz), _xyz(tips[teeth], -0.5 * dz)])
        mesh = pv.PolyData(pts, lines=np.c_[np.full(m, 2), np.arange(m), np.arange(m) + m].ravel())
        self._set("comb", mesh, color=COMB_TEETH_COLOR, line_width=1)
        self._polyline(
            "comb_envelope", tips, curve.closed, -0.4 * dz, plain=True, color=COMB_ENVELOPE_COLOR, line_width=1.6
        )

    def update_polygon(self, view: dict, P, closed, dz=None):
        """The control polygon and its points only (the drag path while a big curve is computed)."""
        with self.quiet():
            self._update_polygon(view, P, closed, dz)

    def _update_polygon(self, view, P, closed, dz=None):
        self._view = dict(view)
        P = np.asarray(P, dtype=float)
        if dz is None:
            dz = self._dz()
        if view.get("show_polygon", True) and len(P):
            line = self._polygon_view.indices(P, keep=self.keep_point)  # a big polygon: what the screen shows
            self._polyline(
                "polygon", P[line] if len(line) < len(P) else P, closed, -dz, color=POLYGON_COLOR, line_width=1.5
            )
            marks = marker_indices(len(P), keep=self.keep_point)
            self._polyline(
                "points",
                P[marks] if len(marks) < len(P) else P,
                closed,
                4 * dz,
                lines=False,
                color=POINT_COLOR,
                point_size=11,
                render_points_as_spheres=True,
            )
        else:
            self._remove("polygon")
            self._remove("points")

    def _dz(self) -> float:
        """The depth step that orders the layers (a thousandth of the drawn curve's size)."""
        ref = self.meshes.get("curve")
        return 1e-3 * (float(np.ptp(ref.points[:, :2], axis=0).max()) if ref is not None else 1.0)

    def set_marker(self, xy, color="#e0003c") -> bool:
        """A marker on the curve (the hover readout's crosshair in the viewport); None removes it.
        True when the scene changed."""
        with self.quiet():
            if xy is None:
                return self._remove("marker")
            self._polyline(
                "marker",
                np.asarray(xy, dtype=float)[None, :2],
                False,
                6 * self._dz(),
                lines=False,
                color=color,
                point_size=14,
                render_points_as_spheres=True,
            )
            return True

    def set_extra(self, name, Q, closed, color, width=2.0) -> bool:
        """A further curve (e.g. a second scheme to compare), drawn above the main one; None removes it.
        True when the scene changed."""
        with self.quiet():
            if Q is None:
                return self._remove(name)
            self._polyline(name, Q, closed, 1.5 * self._dz(), color=color, line_width=width)
            return True

    def _overlay_legend(self, entries):
        """The overlay's legend (upper left, one line sample per k), a vtkLegendBoxActor made directly:
        PyVista's add_legend rebuilds and rescales its sample glyphs each time it is called."""
        if entries == (self.legend[1] if self.legend else None):
            return
        if self.legend is not None:
            self.p.remove_actor(self.legend[0], reset_camera=False, render=False)
            self.legend = None
        if entries:
            actor = vtkLegendBoxActor()
            actor.SetNumberOfEntries(len(entries))
            face = _legend_face()
            for i, (text, color) in enumerate(entries):
                actor.SetEntry(i, face, text, list(pv.Color(color).float_rgb))
            width, height, border = 0.13, 0.16, 0.05  # upper left, as add_legend puts it
            actor.SetPosition(border, 1 - height - border)
            actor.SetPosition2(width, height)
            actor.SetUseBackground(True)
            actor.SetBackgroundColor(1.0, 1.0, 1.0)
            actor.SetBorder(True)
            actor.GetEntryTextProperty().SetFontFamilyAsString(str(self.p.theme.font.family).capitalize())
            self.p.add_actor(actor, reset_camera=False, name="overlay legend", pickable=False, render=False)
            self.legend = (actor, entries)

    def _camera(self):
        """The renderer's camera, marked as set: the scene sets all of it itself, and PyVista's
        ``Plotter.camera`` resets (and renders) a camera not yet marked so."""
        cam = self.p.renderer.camera
        cam.is_set = True
        return cam

    def camera_state(self) -> list:
        """[centre x, centre y, half height] of the 2-D view (what a session stores)."""
        cam = self._camera()
        fx, fy, _ = cam.focal_point
        return [float(fx), float(fy), float(cam.parallel_scale)]

    def apply_camera(self, state) -> None:
        """The view centred on (x, y) with half height ``scale`` (its strip for the bar reserved first, so
        that the centre is the curve's view's centre)."""
        cx, cy, scale = state
        self._place_bar()
        cam = self._camera()
        cam.focal_point = (cx, cy, 0.0)
        cam.position = (cx, cy, 50.0 * scale)
        cam.up = (0, 1, 0)
        cam.parallel_projection = True
        cam.parallel_scale = scale
        self.p.renderer.ResetCameraClippingRange()

    def fit(self, P, curve=None, aspect=None):
        """Centre the polygon and the curve in the curve's view (left of the bar's strip), with a margin.
        ``aspect``: the window's width / height (the ren_win's by default)."""
        pts = [a for a in [_xyz(P)] + ([_xyz(curve.Q)] if curve is not None else []) if len(a)]
        if not pts:
            return  # nothing to fit (a window shown before a session is loaded)
        lo = np.min([a.min(axis=0) for a in pts], axis=0)  # no stacked copy of a million points
        hi = np.max([a.max(axis=0) for a in pts], axis=0)
        c = (lo + hi) / 2
        size = max(hi[0] - lo[0], hi[1] - lo[1], 1e-9)
        if aspect is None:
            aspect = self.p.window_size[0] / max(self.p.window_size[1], 1)
        self._place_bar()
        aspect = max(aspect * self.view_fraction(), 1e-3)
        scale = 0.62 * max(hi[1] - lo[1], (hi[0] - lo[0]) / aspect / 0.85)
        cam = self._camera()
        cam.focal_point = c
        cam.position = c + [0, 0, 10 * size]
        cam.up = (0, 1, 0)
        cam.parallel_projection = True
        cam.parallel_scale = scale
        self.p.renderer.ResetCameraClippingRange()
