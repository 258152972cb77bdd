"""Publication exports of what the window shows: the viewport as PNG at a chosen size and DPI or as SVG
and PDF vector paths (app.scene_figure redraws the scene with matplotlib, without the hover marker), and
every panel with the viewport into one folder in one action.  Each written file is said in the status
bar; the dialogs suggest a name."""

from __future__ import annotations

from pathlib import Path

from qtpy.QtWidgets import QFileDialog

from ..fileio import save_figure
from ..panel_data import write_panel_csv
from ..render import check_size
from .export_dialog import ViewportExportDialog
from .files import slug

FORMATS = (".png", ".svg", ".pdf")
ALL_DPI = 200  # "export all": PNGs at this resolution, at the size each view has on screen


class ExportsMixin:
    """Part of MainWindow."""

    def viewport_figure(self, size_in, dpi):
        """The viewport's scene as a matplotlib Figure of ``size_in`` inches at ``dpi``, the region its
        camera shows (widened to the figure's aspect), the comparison's curve included."""
        from ..scene_figure import scene_figure  # matplotlib's figure: not before the first frame

        vp = self.viewport
        w, h = vp.plotter.interactor.width(), vp.plotter.interactor.height()
        extras = []
        comp = self.panels["ComparePanel"].comparison if "ComparePanel" in self.panels else None
        if comp is not None and comp.drawn is not None and "compare" in vp.scene.meshes:
            from .compare import COMPARE_COLOR

            extras.append((comp.drawn.Q, comp.drawn.closed, COMPARE_COLOR))
        s = self.session
        return scene_figure(
            s.view,
            s.points,
            s.closed,
            self.results,
            vp.camera_state(),
            max(w, 1) / max(h, 1),
            size_in,
            dpi,
            extras=extras,
        )

    def save_viewport(self, path, size_in=None, dpi=200) -> Path:
        """Write the viewport's picture: PNG, SVG or PDF by the suffix (anything else: .png added); a PNG
        over the image limit is refused with its size named (docs/limits.md)."""
        path = Path(path)
        if path.suffix.lower() not in FORMATS:
            path = path.with_suffix(".png")
        if getattr(self.session, "dim", 2) == 3:  # the 3-D view: its screen picture (app/qt/viewport3d.py)
            if path.suffix.lower() != ".png":
                raise ValueError(
                    "a 3-D view is exported as PNG (its picture on screen); SVG and PDF are drawn for 2-D views"
                )
            self.viewport.save_png(path)
            return path
        if size_in is None:
            size_in = (self.viewport.width() / 100, self.viewport.height() / 100)
        if path.suffix.lower() == ".png":
            check_size((round(size_in[0] * dpi), round(size_in[1] * dpi)))
        save_figure(self.viewport_figure(size_in, dpi), path, dpi=dpi)
        return path

    def export_viewport(self, path=None, size_in=None, dpi=None) -> bool:
        """File → Export viewport: size and DPI asked (unless given), then the file (PNG, SVG or PDF)."""
        if size_in is None or dpi is None:
            dialog = ViewportExportDialog(self.viewport, self)
            if not dialog.exec_():
                return False
            size_in, dpi = dialog.choice()
        p = path or self._ask(
            "save", "Export viewport", "PNG (*.png);;SVG (*.svg);;PDF (*.pdf)", self.suggested("viewport", ".png")
        )
        if not p:
            return False
        written = []
        if not self._export("the viewport", lambda: written.append(self.save_viewport(p, size_in, dpi))):
            return False
        self.say(f"exported the viewport to {written[0]}")
        return True

    def export_panel_csv(self, name, path=None) -> bool:
        """File → Export panel data: exactly what panel ``name`` plots, as CSV (app.panel_data)."""
        panel = self.panels[name]
        p = path or self._ask(
            "save", f"Export the data of {panel.title}", "CSV (*.csv)", self.suggested(slug(panel.title), ".csv")
        )
        if not p:
            return False
        out = Path(p).with_suffix(".csv")
        comp = self.panels["ComparePanel"].comparison if name == "ComparePanel" else None
        if not self._export(f"the data of {panel.title}", lambda: write_panel_csv(out, name, self.results, comp)):
            return False
        self.say(f"exported the data of {panel.title} to {out}")
        return True

    def export_all(self, folder=None) -> list:
        """File → Export all views: the viewport and every panel, each as PNG (ALL_DPI) and SVG, into one
        folder, named after the session; the files written (said in the status bar)."""
        if folder is None:
            folder = QFileDialog.getExistingDirectory(
                self, "Export all views into a folder", str(self.session.path.parent) if self.session.path else ""
            )
            if not folder:
                return []
        folder = Path(folder)
        written = []

        def write_all():
            folder.mkdir(parents=True, exist_ok=True)
            for suffix in (".png", ".svg"):
                written.append(self.save_viewport(folder / self.suggested("viewport", suffix), None, ALL_DPI))
            for panel in self.panels.values():
                if panel.results is None:
                    continue
                for suffix in (".png", ".svg"):
                    out = folder / self.suggested(slug(panel.title), suffix)
                    panel.save(out, dpi=ALL_DPI)
                    written.append(out)

        if not self._export("all views", write_all):
            return written
        self.say(f"exported {len(written)} files ({len(written) // 2} views as PNG and SVG) to {folder}")
        return written
