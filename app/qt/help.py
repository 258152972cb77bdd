"""Help: an About box (library versions, OpenGL renderer), the shortcuts, and per panel a short
"what am I looking at" text that cites the paper's figure it reproduces."""

from __future__ import annotations

import importlib.metadata
import platform
from html import escape

from qtpy.QtWidgets import QMessageBox

from .native_view import NativePlotter

SHORTCUTS = [
    ("drag a control point", "move it (one undo step per drag)"),
    ("Shift + click on an edge", "insert a point there"),
    ("right-click (or Ctrl + click) a point", "delete it"),
    ("drag on empty space", "pan"),
    ("mouse wheel", "zoom about the cursor"),
    ("F", "fit the curve into the view"),
    ("Ctrl+Z", "undo"),
    ("Ctrl+Y or Ctrl+Shift+Z", "redo"),
    ("Ctrl+N / Ctrl+O / Ctrl+S / Ctrl+Shift+S", "new, open, save, save as"),
    ("Esc", "cancel a running computation"),
    ("Ctrl+3", "make the session 3-D (z = 0) or 2-D again"),
    ("3-D: drag on empty space", "rotate (Shift+drag or middle button pans, wheel or right button zooms)"),
    ("3-D: X, Y or Z held while dragging a point", "move it along that axis only"),
    ("3-D: R · 1 / 2 / 3 · 0 · P", "reset · look along x / y / z · isometric · perspective/orthographic"),
    ("Ctrl+Q", "quit"),
]

#: per panel (class name): what it shows and which figure of which paper it reproduces
EXPLAIN = {
    "viewport": "The control polygon (grey, orange points) and the limit curve coloured by its signed "
    "curvature κ (scalar bar: the curve's κ range). Optional: the curvature comb (teeth along "
    "the normal of length proportional to κ, generalized LR paper, Figure 9, top) and the "
    "limit curves for k = 0, 2, 4, 8 smoothing stages in the paper's colours (Figures 2, 5, 7).",
    "CurvaturePanel": "κ(s) and κ′(s) of the refined polygon against its arc length s, the discrete "
    "curvature being that of the circle through each vertex and its neighbours. "
    "Compare the generalized LR paper, Figure 9 (bottom rows): a C² scheme gives a "
    "continuous κ, a C³ one also a continuous κ′.",
    "EdgePanel": "The length of every edge of the refined polygon, against the edge's index, and their "
    "distribution (histogram, min/max ratio, coefficient of variation). Compare the "
    "generalized LR paper, Figure 8: κ-schemes keep the parametrisation of the L-schemes "
    "(uneven edges), C-schemes even it out.",
    "RatioPanel": "The isoperimetric ratio c/√a of the control polygon after each of up to 100 smoothing "
    "stages S, normalized by the regular n-gon's so that 1 is the regular polygon. "
    "Generalized LR paper, Figure 10.",
    "BasisPanel": "The scheme's basis function φ (the limit of the Kronecker delta) with its effective "
    "support σ(τ), the width outside which |φ| < τ. Generalized LR paper, Figures 1, 3, 4 "
    "and §3.2; for Kobbelt's schemes, Kobbelt, Figure 2.",
    "RegularityPanel": "The Hölder regularity of the scheme (an interval, or an exact value certified by "
    "an invariant polytope) with its lower bounds marked (Theorem 7, Rioul), and the "
    "shrinkage |λ₁|^k of a closed n-gon under k smoothing stages. Generalized LR "
    "paper, Table 1 and Figure 6; Kobbelt, Table 1.",
    "ComparePanel": "A second scheme on the same control polygon (green in the viewport): the distance "
    "between the two refined polygons (symmetric Hausdorff and mean) and their κ(s) side by "
    "side — e.g. κ- against C-schemes as in the generalized LR paper, Figures 7 and 9.",
}


def versions() -> list:
    """(name, version) of the libraries the studio runs on."""
    out = [("Python", platform.python_version())]
    for dist in (
        "subdivision-studio",
        "numpy",
        "scipy",
        "matplotlib",
        "vtk",
        "pyvista",
        "pyvistaqt",
        "PyQt5",
        "qtpy",
        "psygnal",
        "numba",
    ):
        try:
            out.append((dist, importlib.metadata.version(dist)))
        except importlib.metadata.PackageNotFoundError:
            pass
    from qtpy import QT_VERSION

    out.append(("Qt", QT_VERSION))
    return out


def opengl_renderer(plotter) -> str:
    """The OpenGL renderer VTK is drawing with (e.g. 'llvmpipe (LLVM 15.0.6, 256 bits)')."""
    try:
        info = plotter.render_window.ReportCapabilities()
    except Exception:  # noqa: BLE001 - a report, never a crash
        return "unknown"
    for line in info.splitlines():
        if "OpenGL renderer string" in line:
            return line.split(":", 1)[1].strip()
    return "unknown"


def viewport_kind(plotter) -> str:
    """Which viewport draws the curve: a native window, or a framebuffer Qt composes (app/qt/native_view)."""
    if isinstance(plotter, NativePlotter):
        return "native window (VTK)"
    return "framebuffer composed by Qt (pyvistaqt; SUBDIV_VIEWPORT=fbo or no native windows)"


class HelpMixin:
    """Part of MainWindow."""

    def _make_help_menu(self):
        h = self.menuBar().addMenu("&Help")
        self._action(h, "What am I looking at?", self.show_explanations, "F1")
        self._action(h, "Keyboard and mouse shortcuts", self.show_shortcuts)
        self._action(h, "About Subdivision Studio", self.show_about)

    def about_text(self) -> str:
        rows = "".join(f"<tr><td>{n}</td><td>{v}</td></tr>" for n, v in versions())
        gl = opengl_renderer(self.viewport.plotter)
        return (
            f"<h3>Subdivision Studio</h3><p>Generalized Lane–Riesenfeld (Cashman, Hormann, Reif) and "
            f"variational (Kobbelt) subdivision of curves.</p><table>{rows}"
            f"<tr><td>OpenGL renderer</td><td>{gl}</td></tr>"
            f"<tr><td>Viewport</td><td>{viewport_kind(self.viewport.plotter)}</td></tr></table>"
        )

    def shortcuts_text(self) -> str:
        rows = "".join(f"<tr><td><b>{k}</b></td><td>{v}</td></tr>" for k, v in SHORTCUTS)
        return f"<table cellspacing='4'>{rows}</table>"

    def explanations_text(self) -> str:
        titles = {"viewport": "Viewport", **{k: p.title for k, p in self.panels.items()}}
        # escaped: the basis entry's "|φ| < τ. ..." was read as the start of a tag, and the box dropped the
        # rest of that paragraph
        return "".join(f"<p><b>{escape(titles.get(k, k))}</b>: {escape(t)}</p>" for k, t in EXPLAIN.items())

    def _box(self, title, html):
        box = QMessageBox(self)
        box.setWindowTitle(title)
        box.setText(html)
        box.setStyleSheet("QLabel { min-width: 520px; }")
        box.open() if not self.ask_on_close else box.exec_()
        return box

    def show_about(self):
        return self._box("About Subdivision Studio", self.about_text())

    def show_shortcuts(self):
        return self._box("Shortcuts", self.shortcuts_text())

    def show_explanations(self):
        return self._box("What am I looking at?", self.explanations_text())
