"""``subdiv figures --only space-curve``: a space curve (the trefoil knot example refined by Kobbelt's
variational scheme E_3) as a tube coloured by its torsion, beside |kappa|(s) and tau(s) against arc length
(analysis.curves.torsion, docs/space-curves.md).  The tube is rendered offscreen by VTK (app/scene3d.py,
the viewport's scene) and placed as an image; the colour bar, the plots and all text are vector paths."""

from __future__ import annotations

from pathlib import Path

import numpy as np
from matplotlib.cm import ScalarMappable
from matplotlib.colors import Normalize
from matplotlib.figure import Figure

from subdivstudio import schemes
from .pipeline import decimated, measure

EXAMPLE = "trefoil knot"
SCHEME = ("variational", {"order": 3})
LEVELS = 6
TUBE_PIXELS = 1500
CAMERA = [9.0, -7.5, 8.0, 0.0, 0.0, 0.0, 0.0, 0.0, 1.0, 4.3]


def space_curve_data(levels: int = LEVELS):
    """(control points, closed, CurveResult with torsion) of the figure's curve."""
    from .session_io import examples

    P, closed = examples()[EXAMPLE]
    Q = schemes.make(SCHEME[0], **SCHEME[1]).subdivide(P, levels=levels, closed=closed)
    return P, closed, measure(Q, closed)


def tube_image(P, closed, curve, pixels: int = TUBE_PIXELS) -> np.ndarray:
    """The tube coloured by torsion (no scalar bar: the figure draws its own), rendered offscreen."""
    from .model import Session
    from .pipeline import Results, SchemeResult, Sweep
    from .render import offscreen_plotter
    from .scene3d import Scene3D

    s = Session(P, closed=closed)
    view = {**s.view, **{"colour_by": "torsion", "show_scalar_bar": False, "show_polygon": True}}
    drawn, plotted = decimated(curve, 20000)
    res = Results(curve, {}, Sweep(), SchemeResult(True), drawn=drawn, plotted=plotted)
    p = offscreen_plotter((pixels, pixels))
    try:
        p.enable_anti_aliasing("ssaa")
        scene = Scene3D(p, scale=pixels / 700)
        scene.set_perspective(False)
        scene.update(view, P, closed, res)
        scene.apply_camera3d(CAMERA)
        p.renderer.ResetCameraClippingRange()
        return p.screenshot(None, return_img=True), scene.clim
    finally:
        p.close()


def space_curve_figure(data=None) -> Figure:
    from .figures import WIDTH
    from .plots3d import curvature_torsion
    from .scene3d import TORSION_CMAP

    P, closed, curve = data or space_curve_data()
    img, clim = tube_image(P, closed, curve)
    fig = Figure(figsize=(WIDTH, 3.3), layout="constrained")
    gs = fig.add_gridspec(2, 3, width_ratios=[1.25, 0.06, 1.5])
    ax = fig.add_subplot(gs[:, 0])
    rows = np.flatnonzero((img.astype(int).min(axis=2) < 250).any(axis=1))
    cols = np.flatnonzero((img.astype(int).min(axis=2) < 250).any(axis=0))
    pad = img.shape[0] // 50
    img = img[max(rows[0] - pad, 0) : rows[-1] + pad, max(cols[0] - pad, 0) : cols[-1] + pad]
    ax.imshow(img, interpolation="lanczos")
    ax.set_axis_off()
    ax.set_title("trefoil knot, E₃ (6 levels): tube coloured by τ")
    cax = fig.add_subplot(gs[:, 1])
    fig.colorbar(ScalarMappable(Normalize(*clim), TORSION_CMAP), cax=cax, label="torsion τ")
    ak, at = fig.add_subplot(gs[0, 2]), fig.add_subplot(gs[1, 2], sharex=None)
    curvature_torsion(ak, at, curve)
    ak.sharex(at)
    ak.tick_params(labelbottom=False)
    ak.set_title("curvature |κ| and torsion τ against arc length")
    return fig


def space_curve(out) -> list[Path]:
    from .figures import _save_mpl, print_style

    return print_style(lambda o: _save_mpl(space_curve_figure(), Path(o), "space-curve"))(out)
