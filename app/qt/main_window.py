"""The studio's main window: viewport in the middle, scheme panel on the left, analysis docks."""
from __future__ import annotations

import sys
import time
from pathlib import Path

from qtpy.QtCore import QSettings, Qt, QTimer
from qtpy.QtGui import QKeySequence
from qtpy.QtWidgets import (QAction, QApplication, QDockWidget, QFileDialog, QLabel, QMainWindow,
                            QMessageBox, QProgressBar, QPushButton)

from subdivstudio.analysis import regularity
from .. import autosave
from ..model import Session
from ..pipeline import Pipeline
from ..session_io import (DEFAULT_SESSION, SessionError, read_points_csv, read_session, write_points_csv,
                          write_session, write_vtp)
from .panels import PANELS
from .scheme_panel import SchemePanel
from .viewport import Viewport
from .workers import Runner

MAX_RECENT = 8
AUTOSAVE_MS = 20000
PANEL_INTERVAL_MS = 120     # while dragging, panels redraw at most this often; the viewport every move


class MainWindow(QMainWindow):
    def __init__(self, session: Session | None = None, ask_on_close: bool = True):
        super().__init__()
        self.setWindowTitle("Subdivision Studio")
        self.resize(1500, 950)
        self.session = session or Session()
        self.pipeline = Pipeline()
        self.runner = Runner(self)
        self.ask_on_close = ask_on_close
        self.results = None
        self.last_update_ms = 0.0
        self._pending = set()
        self._holder_token = None

        self.viewport = Viewport(self.session, self)
        self.setCentralWidget(self.viewport)
        self.scheme_panel = SchemePanel(self.session, self)
        self._dock(self.scheme_panel, "Scheme", Qt.LeftDockWidgetArea)
        self.panels = {}
        right, bottom = [], []
        for cls in PANELS:
            panel = cls(self)
            self.panels[cls.__name__] = panel
            area = Qt.RightDockWidgetArea if cls.__name__ in ("CurvaturePanel", "EdgePanel",
                                                              "RegularityPanel") else Qt.BottomDockWidgetArea
            (right if area == Qt.RightDockWidgetArea else bottom).append(self._dock(panel, cls.title, area))
        self.tabifyDockWidget(right[1], right[2]) if len(right) > 2 else None
        right[0].raise_()

        self._curve_token = None
        self.status = QLabel()
        self.progress = QProgressBar(maximumWidth=180, maximum=1000)
        self.progress.hide()
        self.cancel_button = QPushButton("Cancel")
        self.cancel_button.hide()
        self.cancel_button.clicked.connect(self.cancel_analysis)
        self.statusBar().addWidget(self.status, 1)
        hint = QLabel("drag a point · Shift+click an edge adds · right-click deletes · wheel zooms")
        hint.setStyleSheet("color: #666")
        self.statusBar().addPermanentWidget(hint)
        self.statusBar().addPermanentWidget(self.progress)
        self.statusBar().addPermanentWidget(self.cancel_button)
        self._make_menus()

        self.viewport.message.connect(self.show_error)
        self.scheme_panel.message.connect(self.show_error)
        self.session.changed.connect(self._schedule)
        self._timer = QTimer(self, singleShot=True, interval=0)
        self._timer.timeout.connect(self._flush)
        self._panel_timer = QTimer(self, singleShot=True, interval=PANEL_INTERVAL_MS)
        self._panel_timer.timeout.connect(self._draw_panels_now)
        self._panels_stale = False
        self._autosave_timer = QTimer(self, interval=AUTOSAVE_MS)
        self._autosave_timer.timeout.connect(self.autosave_now)
        self._autosave_timer.start()
        self.update_all("all", reset_camera=True)

    # layout -------------------------------------------------------------------------------------------
    def _dock(self, widget, title, area):
        dock = QDockWidget(title, self)
        dock.setObjectName(title)
        dock.setWidget(widget)
        self.addDockWidget(area, dock)
        return dock

    def _action(self, menu, text, slot, shortcut=None):
        act = QAction(text, self)
        if shortcut:
            act.setShortcut(QKeySequence(shortcut))
        act.triggered.connect(slot)
        menu.addAction(act)
        return act

    def _make_menus(self):
        m = self.menuBar().addMenu("&File")
        self._action(m, "&New", self.new_session, QKeySequence.New)
        self._action(m, "&Open…", self.open_dialog, QKeySequence.Open)
        self.recent_menu = m.addMenu("Open &Recent")
        self._action(m, "&Save", self.save, QKeySequence.Save)
        self._action(m, "Save &As…", self.save_as, QKeySequence.SaveAs)
        m.addSeparator()
        self._action(m, "Import points (CSV)…", self.import_csv)
        self._action(m, "Export points (CSV)…", self.export_csv)
        self._action(m, "Export curve (VTP)…", self.export_vtp)
        self._action(m, "Export viewport (PNG)…", self.export_viewport)
        pm = m.addMenu("Export panel")
        for name, panel in self.panels.items():
            self._action(pm, f"{panel.title} (PNG, SVG, PDF)…", lambda _=False, p=panel: self.export_panel(p))
        m.addSeparator()
        self._action(m, "&Quit", self.close, QKeySequence.Quit)
        e = self.menuBar().addMenu("&Edit")
        self.undo_action = self._action(e, "&Undo", self.session.undo, QKeySequence.Undo)
        self.redo_action = self._action(e, "&Redo", self.session.redo, "Ctrl+Shift+Z")
        v = self.menuBar().addMenu("&View")
        self._action(v, "Fit curve", lambda: self.viewport.fit(self.results), "F")
        for dock in self.findChildren(QDockWidget):
            v.addAction(dock.toggleViewAction())
        a = self.menuBar().addMenu("&Analysis")
        self._action(a, "Cancel running analysis", self.cancel_analysis, "Esc")
        self._refresh_recent()

    # updates ------------------------------------------------------------------------------------------
    def _schedule(self, kind):
        self._pending.add(kind)
        self._timer.start()

    def _flush(self):
        if not self.viewport.alive:
            return
        kinds, self._pending = self._pending, set()
        kind = "all" if ("all" in kinds or "scheme" in kinds) else ("points" if "points" in kinds else "view")
        if kind == "points" and self.viewport.dragging:
            self.update_viewport()
            return
        self.update_all(kind)

    def update_viewport(self):
        """The fast path while dragging: curve and viewport now, panels throttled."""
        t0 = time.perf_counter()
        try:
            res = self.pipeline.compute(self.session, panels=False)
            self.results = res
            self.viewport.refresh(res)
        except Exception as exc:          # noqa: BLE001
            self.show_error(f"update failed: {type(exc).__name__}: {exc}")
            return
        self._panels_stale = True
        if not self._panel_timer.isActive():
            self._panel_timer.start()
        self.last_update_ms = (time.perf_counter() - t0) * 1000
        self._status(res.error)

    def _draw_panels_now(self):
        if not self._panels_stale or not self.viewport.alive:
            return
        self._panels_stale = False
        try:
            res = self.pipeline.compute(self.session, panels=not self.viewport.dragging)
            for name in ("CurvaturePanel", "EdgePanel", "RatioPanel"):
                self.panels[name].draw(res)
        except Exception as exc:          # noqa: BLE001 - reported, never a crash
            self.show_error(f"panel update failed: {type(exc).__name__}: {exc}")

    def update_all(self, kind="all", reset_camera=False):
        """Recompute through the pipeline and redraw what the change touches.  A curve of more than a
        million points is computed off the GUI thread (with progress, cancellable)."""
        if self.pipeline.needs_worker(self.session):
            self._compute_in_background(kind, reset_camera)
            return
        self._apply(kind, reset_camera, None)

    def _compute_in_background(self, kind, reset_camera):
        token = object()
        self._curve_token = token
        self.progress.setValue(0)
        self.progress.show()
        self.cancel_button.show()
        self._status("computing the curve…")
        self.runner.start("curve", token, lambda progress, cancel: self.pipeline.compute(
            self.session, progress=progress, cancel=cancel),
            lambda tok, res: tok is self._curve_token and self._apply(kind, reset_camera, res),
            self._curve_failed, self._holder_progress)

    def _curve_failed(self, token, msg):
        if token is self._curve_token:
            self._end_progress()
            self.show_error(f"curve: {msg}; showing the last curve")

    def _apply(self, kind, reset_camera, res):
        t0 = time.perf_counter()
        if res is not None:
            self._end_progress()
        try:
            if res is None:
                res = self.pipeline.compute(self.session)
            self.results = res
            self.viewport.refresh(res, reset_camera=reset_camera)
            if kind != "view":
                for name, panel in self.panels.items():
                    if kind == "points" and name in ("BasisPanel", "RegularityPanel"):
                        continue
                    panel.draw(res)
            if kind == "all":
                self.scheme_panel.sync()
                self.start_regularity()
        except Exception as exc:          # noqa: BLE001 - the window reports and keeps the last good state
            self.show_error(f"update failed: {type(exc).__name__}: {exc}")
            return
        self.last_update_ms = (time.perf_counter() - t0) * 1000
        self.undo_action.setEnabled(self.session.can_undo)
        self.redo_action.setEnabled(self.session.can_redo)
        self._status(res.error)

    def _status(self, error=""):
        res = self.results
        n = len(self.session.points)
        N = len(res.curve.Q) if res is not None and res.curve is not None else 0
        name = self.session.path.name if self.session.path else "untitled"
        text = (f"{name}{' *' if self.session.dirty else ''} · {n} control points → {N} curve points · "
                f"updated in {self.last_update_ms:.1f} ms at {time.strftime('%H:%M:%S')}")
        self.error = error                          # the window's error state (a screenshot run exits 1)
        if error:
            text += f" · ⚠ {error}"
            self.status.setStyleSheet("color: #b00020")
        else:
            self.status.setStyleSheet("")
        self.status.setText(text)

    def show_error(self, msg):
        self._status(msg)

    # regularity off the GUI thread ----------------------------------------------------------------------
    def start_regularity(self):
        panel = self.panels["RegularityPanel"]
        try:
            s = self.session.scheme()
        except ValueError as exc:
            panel.set_holder(None, str(exc))
            return
        if not s.linear:
            self.runner.cancel("holder")
            panel.set_holder(None, f"{s.name} is non-linear: no symbol, so no Hölder analysis "
                                   "(see the curvature panel)")
            panel.draw(self.results)
            return
        token = (s.name, repr(s.params))
        if token == self._holder_token:
            return
        self._holder_token = token
        glob = hasattr(s, "factored_symbol")
        kw = dict(max_len=6, rioul_L=10, tol=1e-8) if glob else {}
        panel.set_holder(None, "regularity: computing…")
        panel.draw(self.results)
        self.progress.setValue(0)
        self.progress.show()
        self.cancel_button.show()
        self.runner.start("holder", token, lambda progress, cancel: regularity.holder(
            s, progress=progress, cancel=cancel, **kw), self._holder_done, self._holder_failed,
            self._holder_progress)

    def _holder_progress(self, fraction, message):
        self.progress.setValue(int(1000 * fraction))
        self.progress.setFormat(message[:40])

    def _holder_done(self, token, holder):
        if token != self._holder_token:
            return
        self._end_progress()
        panel = self.panels["RegularityPanel"]
        panel.set_holder(holder)
        panel.draw(self.results)

    def _holder_failed(self, token, msg):
        if token != self._holder_token:
            return
        self._end_progress()
        if msg == "cancelled":
            self._holder_token = None
        panel = self.panels["RegularityPanel"]
        panel.set_holder(None, f"regularity: {msg}")
        panel.draw(self.results)

    def _end_progress(self):
        self.progress.hide()
        self.cancel_button.hide()

    def cancel_analysis(self):
        self.runner.cancel()
        self._end_progress()
        self._holder_token = None
        self.panels["RegularityPanel"].set_holder(None, "regularity: cancelled")
        if self.results is not None:
            self.panels["RegularityPanel"].draw(self.results)

    # files --------------------------------------------------------------------------------------------
    def _ask(self, kind, title, filt):
        fn = QFileDialog.getSaveFileName if kind == "save" else QFileDialog.getOpenFileName
        path, _ = fn(self, title, "", filt)
        return Path(path) if path else None

    def load(self, path) -> bool:
        try:
            state = read_session(path)
        except SessionError as exc:
            self.show_error(str(exc))
            if self.isVisible() and self.ask_on_close:
                QMessageBox.warning(self, "Cannot open session", str(exc))
            return False
        self.session.load_dict(state)
        self.session.path = Path(path)
        self._add_recent(path)
        self.update_all("all", reset_camera=True)
        return True

    def save_to(self, path) -> bool:
        state = self.session.to_dict()
        state["view"]["camera"] = self.viewport.camera_state()      # reopening restores this view
        try:
            write_session(path, state)
        except (OSError, ValueError) as exc:            # full disk, read-only folder; a state that cannot be saved
            self.show_error(f"could not save {path}: {exc.strerror or exc}; the previous file is unchanged")
            return False
        self.session.path = Path(path)
        self.session.load_view_camera(state["view"]["camera"])
        self.session.dirty = False
        autosave.clear()
        self._add_recent(path)
        self._status()
        return True

    def new_session(self):
        if self.confirm_discard():
            self.load(DEFAULT_SESSION)
            self.session.path = None

    def open_dialog(self):
        if self.confirm_discard():
            p = self._ask("open", "Open session", "Sessions (*.json)")
            if p:
                self.load(p)

    def save(self):
        return self.save_to(self.session.path) if self.session.path else self.save_as()

    def save_as(self):
        p = self._ask("save", "Save session", "Sessions (*.json)")
        return self.save_to(p.with_suffix(".json")) if p else False

    def import_csv(self):
        p = self._ask("open", "Import points", "CSV (*.csv *.txt)")
        if p:
            try:
                self.session.set_points(read_points_csv(p))
            except (SessionError, ValueError) as exc:
                self.show_error(str(exc))

    def export_csv(self):
        p = self._ask("save", "Export points", "CSV (*.csv)")
        if p:
            write_points_csv(p, self.session.points)

    def export_vtp(self):
        p = self._ask("save", "Export curve", "VTK PolyData (*.vtp)")
        if p and self.results is not None and self.results.curve is not None:
            c = self.results.curve
            write_vtp(p.with_suffix(".vtp"), c.Q, c.closed, {"curvature": c.kappa})

    def export_viewport(self):
        p = self._ask("save", "Export viewport", "PNG (*.png)")
        if p:
            self.viewport.save_png(p.with_suffix(".png"))

    def export_panel(self, panel):
        p = self._ask("save", f"Export {panel.title}", "PNG (*.png);;SVG (*.svg);;PDF (*.pdf)")
        if p:
            panel.save(p if p.suffix in (".png", ".svg", ".pdf") else p.with_suffix(".png"))

    def _recent(self):
        return [p for p in (QSettings("SubdivisionStudio", "studio").value("recent", []) or []) if p]

    def _add_recent(self, path):
        items = [str(Path(path).resolve())] + [p for p in self._recent() if p != str(Path(path).resolve())]
        QSettings("SubdivisionStudio", "studio").setValue("recent", items[:MAX_RECENT])
        self._refresh_recent()

    def _refresh_recent(self):
        self.recent_menu.clear()
        for p in self._recent():
            self._action(self.recent_menu, p, lambda _=False, q=p: self.confirm_discard() and self.load(q))

    def autosave_now(self):
        """Write unsaved work to the autosave file (atomic); nothing when the session is saved."""
        if self.session.dirty:
            try:
                autosave.write(self.session.to_dict(), str(self.session.path) if self.session.path else None)
            except OSError as exc:
                self.show_error(f"autosave failed: {exc.strerror or exc}")

    def offer_restore(self, ask=True) -> bool:
        """After a crash: offer the autosaved work back (``ask=False`` restores without asking)."""
        found = autosave.read()
        if found is None:
            if autosave.problem():                      # moved aside or kept: say where
                self.show_error(autosave.problem())
            return False
        state, info = found
        when = time.strftime("%Y-%m-%d %H:%M", time.localtime(info.get("time", time.time())))
        if ask and QMessageBox.question(self, "Restore unsaved work?",
                                        f"Subdivision Studio did not close cleanly. Restore the work "
                                        f"autosaved at {when}?") != QMessageBox.Yes:
            autosave.clear()
            return False
        self.session.load_dict(state)
        self.session.path = Path(info["source"]) if info.get("source") else None
        self.session.dirty = True
        self.update_all("all", reset_camera=True)
        self._status(f"restored the work autosaved at {when}")
        return True

    def confirm_discard(self) -> bool:
        if not self.session.dirty or not self.ask_on_close:
            return True
        ans = QMessageBox.question(self, "Unsaved changes", "Save the changes to this session first?",
                                   QMessageBox.Save | QMessageBox.Discard | QMessageBox.Cancel)
        if ans == QMessageBox.Save:
            return bool(self.save())
        return ans == QMessageBox.Discard

    def closeEvent(self, event):
        if not self.confirm_discard():
            event.ignore()
            return
        self._timer.stop()
        self._panel_timer.stop()
        self._autosave_timer.stop()
        if self.ask_on_close:
            autosave.clear()            # a clean exit (the user chose to save or discard)
        try:
            self.session.changed.disconnect(self._schedule)
        except (TypeError, ValueError, RuntimeError):
            pass
        self.runner.cancel()
        self.runner.wait(3000)
        self.viewport.shutdown()
        event.accept()

    # screenshots --------------------------------------------------------------------------------------
    def grab_window(self):
        """A grab of the whole window as shown on screen (VTK's OpenGL area included)."""
        screen = self.windowHandle().screen() if self.windowHandle() else QApplication.primaryScreen()
        img = screen.grabWindow(self.winId())
        return img if not img.isNull() else self.grab()


def install_excepthook(win):
    """PyQt5 aborts on an exception that escapes a slot; report it in the window and carry on."""
    import logging

    def hook(kind, value, tb):
        logging.getLogger(__name__).error("internal error in the studio", exc_info=(kind, value, tb))
        win.internal_error = f"{kind.__name__}: {value}"
        try:
            win.show_error(f"internal error: {kind.__name__}: {value} (details on the terminal)")
        except Exception:             # noqa: BLE001
            pass
    sys.excepthook = hook


def screenshot_problem(win, saved: bool, path) -> str:
    """Why a ``--screenshot`` run failed ("" when it did not): not written, or the window in an error state."""
    if not saved:
        return f"could not write the screenshot {path}"
    why = getattr(win, "internal_error", "") or getattr(win, "error", "")
    if not why and (win.results is None or win.results.curve is None):
        why = "no curve was computed"
    return f"the window shows an error ({why}); {path} shows it" if why else ""


def load_at_start(win, session_path) -> str:
    """Open the session given at start; if it cannot be read, open the default one instead and return
    the load error for the window to show (never an empty session and an internal error)."""
    if session_path is not None:
        try:
            read_session(session_path)
        except SessionError as exc:
            win.load(DEFAULT_SESSION)
            win.session.path = None
            return f"could not open the session: {exc}"
        win.load(session_path)
        return ""
    win.load(DEFAULT_SESSION)
    win.session.path = None
    return ""


def run(session_path=None, screenshot=None) -> int:
    from subdivstudio.schemes import kernels
    kernels.warm_up()     # compiled (or loaded from the cache) now, before any OpenGL context exists,
    kernels.freeze()      # and never while the window renders (docs/kernels.md)
    app = QApplication.instance() or QApplication(sys.argv[:1])
    win = MainWindow(ask_on_close=screenshot is None)
    install_excepthook(win)
    problem = load_at_start(win, session_path)
    win.show()
    if problem:
        QTimer.singleShot(0, lambda: win.show_error(problem))
    if not screenshot:
        QTimer.singleShot(300, win.offer_restore)
    if screenshot:
        def shoot():
            win.runner.wait(20000)
            for _ in range(20):
                app.processEvents()
            win.viewport.plotter.render()
            app.processEvents()
            problem = screenshot_problem(win, win.grab_window().save(str(screenshot)), screenshot)
            if problem:
                sys.stderr.write(f"subdiv: error: {problem}\n")
            else:
                print(f"saved {screenshot}")
            win.close()
            app.exit(1 if problem else 0)
        QTimer.singleShot(1500, shoot)
    return app.exec_()
