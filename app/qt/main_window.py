"""The studio's main window: viewport in the middle, scheme panel on the left, analysis docks.
Updates (app.qt.updates), file actions (app.qt.files) and Help (app.qt.help) are mixins of it."""

from __future__ import annotations

import sys
import threading
import time

from qtpy.QtCore import QEvent, QPoint, QRect, QSettings, Qt, QTimer
from qtpy.QtGui import QKeySequence, QPainter
from qtpy.QtWidgets import (
    QAction,
    QApplication,
    QDockWidget,
    QLabel,
    QMainWindow,
    QProgressBar,
    QPushButton,
    QTabBar,
    QToolBar,
)

from .. import autosave
from ..messages import not_opened, short
from ..model import Session
from ..pipeline import Pipeline
from ..session_io import DEFAULT_SESSION, SessionError, read_session
from . import heap
from .figure_view import render_pool
from .compare import Compare, ComparePanel
from .dimension import DimensionMixin
from .exports import ExportsMixin
from .extra_panels import install_extra_panels
from .files import FilesMixin
from .help import EXPLAIN, HelpMixin
from .image_files import save_png
from .levels import LevelPlayer
from .layout import RIGHT_DOCKS, arrange, available, fits, initial_size, scrollable, sideways
from .point_table import PointTable
from .readout import Readout
from .panels import PANELS
from .scheme_panel import SchemePanel
from .updates import PANEL_INTERVAL_MS, UpdatesMixin
from .workers import Runner, hold_jobs, release_jobs

AUTOSAVE_MS = 20000
SAY_S = 8.0  # a status-bar word (MainWindow.say) stays this long
COORDS_MS = 60  # the pointer's coordinates in the status bar are shown at most this often
CURVE_CANCELLED = (
    "The curve's computation was cancelled: the curve shown is not of these settings (it is the last one computed)."
)


class MainWindow(ExportsMixin, FilesMixin, DimensionMixin, UpdatesMixin, HelpMixin, QMainWindow):
    def __init__(
        self,
        session: Session | None = None,
        ask_on_close: bool = True,
        remember_layout: bool | None = None,
        first_update: bool = True,
    ):
        """``first_update=False``: no update of ``session`` here, for a caller that loads one at once
        (``run``: the load's update is the first; another before it was computed, drawn and dropped)."""
        super().__init__()
        self.setWindowTitle("Subdivision Studio")
        self.resize(*initial_size(QApplication.primaryScreen()))
        self.session = session or Session()
        self.pipeline = Pipeline()
        self.runner = Runner(self)
        self.ask_on_close = ask_on_close
        self.remember_layout = ask_on_close if remember_layout is None else remember_layout
        self.results = None
        self.last_update_ms = 0.0
        self._init_updates()
        self.collector = heap.IdleCollector(
            lambda: self.viewport.dragging or self._job is not None or bool(self._pending), self
        )

        self._init_viewports()  # the 2-D or the 3-D viewport, by the session's dimension
        # the right column runs down to the status bar: at 1366 x 768 the bottom row took its height and
        # left the regularity panel's plot 70-115 px tall
        self.setCorner(Qt.BottomRightCorner, Qt.RightDockWidgetArea)
        self.scheme_panel = SchemePanel(self.session, self)
        self.docks = {"Scheme": self._dock(scrollable(self.scheme_panel), "Scheme", Qt.LeftDockWidgetArea)}
        self.panels = {}
        right, bottom = [], []
        for cls in PANELS:
            panel = cls(self)
            self.panels[cls.__name__] = panel
            area = Qt.RightDockWidgetArea if cls.__name__ in RIGHT_DOCKS else Qt.BottomDockWidgetArea
            dock = self._dock(panel, cls.title, area)
            self.docks[cls.__name__] = dock
            (right if area == Qt.RightDockWidgetArea else bottom).append(dock)
        if len(right) > 2:
            self.tabifyDockWidget(right[1], right[2])
        right[0].raise_()
        self._init_tools()
        self._screen_area = available(QApplication.primaryScreen())
        self.compact = arrange(self, (self.width(), self.height()), self._screen_area)
        self.resize(*initial_size(QApplication.primaryScreen()))  # as first asked, now the docks are placed

        self.status = QLabel()
        self.progress = QProgressBar(minimumWidth=150, maximumWidth=180, maximum=1000)
        self.progress.hide()
        self.cancel_button = QPushButton("Cancel")
        self.cancel_button.hide()
        self.cancel_button.clicked.connect(self.cancel_analysis)
        self.statusBar().addWidget(self.status, 1)
        hint = QLabel("drag · Shift+click adds · right-click deletes · F1 help")
        hint.setStyleSheet("color: #666")
        self.readout = Readout(self)
        self.statusBar().addPermanentWidget(self.readout.label)
        self.cursor_label = QLabel()
        self.cursor_label.setStyleSheet("color: #444")
        self.statusBar().addPermanentWidget(self.cursor_label)
        self._coords_want = None
        self._coords_timer = QTimer(self, singleShot=True, interval=COORDS_MS)
        self._coords_timer.timeout.connect(self._show_coords)
        self.statusBar().addPermanentWidget(hint)
        self.statusBar().addPermanentWidget(self.progress)
        self.statusBar().addPermanentWidget(self.cancel_button)
        self._make_menus()

        self.scheme_panel.message.connect(self.show_error)
        self.scheme_panel.note.connect(self.say)
        for w in (self.compare.panel.k, self.compare.panel.n, self.compare.panel.order):
            w.clamped.connect(self.scheme_panel.note.emit)
        self.scheme_panel.example_loaded.connect(self._example_loaded)
        self.panels["RegularityPanel"].restart.connect(lambda: self.start_regularity(force=True))
        self.session.changed.connect(self._schedule)
        self._timer = QTimer(self, singleShot=True, interval=0)
        self._timer.timeout.connect(self._flush)
        self._panel_timer = QTimer(self, singleShot=True, interval=PANEL_INTERVAL_MS)
        self._panel_timer.timeout.connect(self._draw_panels_now)
        self._zoom_timer = QTimer(self, singleShot=True, interval=250)  # re-decimate for the new zoom
        self._zoom_timer.timeout.connect(lambda: self.update_all("view"))
        self._connect_viewport(self.viewport)
        self._panels_stale = False
        self._autosave_idle = threading.Event()  # no autosave being written by a worker (app.qt.files)
        self._autosave_idle.set()
        self._autosave_timer = QTimer(self, interval=AUTOSAVE_MS)
        self._autosave_timer.timeout.connect(self.autosave_now)
        self._autosave_timer.start()
        if self.remember_layout:
            self.restore_layout()
        # the jobs of this first update (the scheme's analyses, its regularity) are held until the event
        # loop runs: begun at once, they ran through show_at_start's load and show, outside its hold
        if first_update:
            hold_jobs()
            try:
                self.update_all("all", reset_camera=True)
            finally:
                QTimer.singleShot(0, release_jobs)

    # layout -------------------------------------------------------------------------------------------
    def _init_tools(self):
        """The expert tools: control-point table, scheme comparison; "what am I looking at" tooltips."""
        for name, panel in self.panels.items():
            panel.setToolTip(EXPLAIN.get(name, ""))
        self.viewport.setToolTip("")
        self.point_table = PointTable(self.session, self)
        self.docks["PointTable"] = self._dock(self.point_table, PointTable.title, Qt.LeftDockWidgetArea)
        self.point_table.message.connect(self.show_error)
        self.point_table.selected.connect(lambda i: setattr(self.viewport, "selected", i))
        self.tabifyDockWidget(self.docks["Scheme"], self.docks["PointTable"])
        self.docks["Scheme"].raise_()
        compare = ComparePanel(self)
        self.panels["ComparePanel"] = compare
        self.docks["ComparePanel"] = self._dock(compare, compare.title, Qt.BottomDockWidgetArea)
        self.tabifyDockWidget(self.docks["BasisPanel"], self.docks["ComparePanel"])
        self.docks["BasisPanel"].raise_()
        self.compare = Compare(self, compare)
        self.levels_player = LevelPlayer(self)
        self.docks["LevelPlayer"] = self._dock(sideways(self.levels_player), LevelPlayer.title, Qt.BottomDockWidgetArea)
        self.tabifyDockWidget(self.docks["ComparePanel"], self.docks["LevelPlayer"])
        install_extra_panels(self)  # the atlas and circle panels (app.qt.extra_panels)
        self.docks["BasisPanel"].raise_()
        self.session.changed.connect(self.levels_player.inputs_changed)

    def _after_apply(self, kind):
        """Keep the tools in step with the results just shown."""
        self.collector.poke()
        if not self.viewport.dragging or self.point_table.isVisible():  # synced on release
            self.point_table.sync()
            self.point_table.show_selected(self.viewport.selected)
        if not self.viewport.dragging and kind != "view":
            self.compare.update()
        if self.readout.index is not None:
            self.readout.show_index(self.readout.index)
        self._sync_space_actions()

    def _dock(self, widget, title, area):
        dock = QDockWidget(title, self)
        dock.setObjectName(title)
        dock.setWidget(widget)
        self.addDockWidget(area, dock)
        return dock

    def restore_layout(self):
        """The size and docks the user left, unless those docks do not fit this screen (they were left on
        a bigger one): then the arrangement made for this screen stays."""
        settings = QSettings("SubdivisionStudio", "studio")
        geometry, state = settings.value("window/geometry"), settings.value("window/state")
        if geometry is not None:
            self.restoreGeometry(geometry)
        if state is not None:
            fresh = self.saveState()
            self.restoreState(state)
            self.layout().activate()
            if self._screen_area is not None and not fits(self, self._screen_area):
                self.restoreState(fresh)
                self.layout().activate()
                self.resize(*initial_size(QApplication.primaryScreen()))

    def save_layout(self):
        settings = QSettings("SubdivisionStudio", "studio")
        settings.setValue("window/geometry", self.saveGeometry())
        settings.setValue("window/state", self.saveState())
        settings.sync()

    def _action(self, menu, text, slot, shortcut=None):
        act = QAction(text, self)
        if isinstance(shortcut, (list, tuple)):
            act.setShortcuts([QKeySequence(s) for s in shortcut])
        elif shortcut:
            act.setShortcut(QKeySequence(shortcut))
        act.triggered.connect(slot)
        menu.addAction(act)
        return act

    def _make_menus(self):
        m = self.menuBar().addMenu("&File")
        self._action(m, "&New", self.new_session, QKeySequence.New)
        self._action(m, "New empty &canvas (draw points)", self.new_canvas, "Ctrl+Shift+N")
        self._action(m, "&Open…", self.open_dialog, QKeySequence.Open)
        self.recent_menu = m.addMenu("Open &Recent")
        self._action(m, "&Save", self.save, QKeySequence.Save)
        self._action(m, "Save &As…", self.save_as, QKeySequence.SaveAs)
        m.addSeparator()
        self._action(m, "Import points (CSV)…", lambda: self.import_csv())
        self._action(m, "Export points (CSV)…", self.export_csv)
        self._action(m, "Export refined curve (CSV)…", lambda: self.export_curve_csv())
        self._action(m, "Export curve (VTP)…", self.export_vtp)
        self._action(m, "Export viewport (PNG, SVG, PDF)…", lambda: self.export_viewport())
        self._action(m, "Export all views to a folder…", lambda: self.export_all())
        pm = m.addMenu("Export panel")
        for panel in self.panels.values():
            self._action(pm, f"{panel.title} (PNG, SVG, PDF)…", lambda _=False, p=panel: self.export_panel(p))
        dm = m.addMenu("Export panel data (CSV)")
        for name, panel in self.panels.items():
            self._action(dm, f"{panel.title}…", lambda _=False, n=name: self.export_panel_csv(n))
        m.addSeparator()
        self._action(m, "&Quit", self.close, QKeySequence.Quit)
        e = self.menuBar().addMenu("&Edit")
        self.undo_action = self._action(e, "&Undo", self.session.undo, QKeySequence.Undo)
        self.redo_action = self._action(e, "&Redo", self.session.redo, ["Ctrl+Y", "Ctrl+Shift+Z"])
        v = self.menuBar().addMenu("&View")
        self._action(v, "Fit curve", lambda: self.viewport.fit(self.results), "F")
        self.draw_action = self._action(v, "Draw points (a click places a point)", self.set_drawing, "D")
        self.draw_action.setCheckable(True)
        self._make_space_menu(v)
        for dock in self.findChildren(QDockWidget):
            v.addAction(dock.toggleViewAction())
        a = self.menuBar().addMenu("&Analysis")
        self._action(a, "Cancel running analysis", self.cancel_analysis, "Esc")
        self._make_help_menu()
        self._refresh_recent()

    def _example_loaded(self):
        self._fit_next = True

    # status -------------------------------------------------------------------------------------------
    def _title(self):
        name = self.session.path.name if self.session.path else "untitled"
        self.setWindowTitle(f"{name}[*] — Subdivision Studio")
        self.setWindowModified(bool(self.session.dirty))

    def set_drawing(self, on=None):
        """Drawing mode (View → Draw points, D): a click on empty space places a point."""
        on = self.draw_action.isChecked() if on is None else bool(on)
        self.draw_action.setChecked(on)
        self.viewport.drawing = on
        if on:
            self.say(
                "drawing: a click places a point (at the nearer end of an open polygon); arrow keys move "
                "the selected point; D ends drawing"
            )

    def _coords(self, x, y, what):
        self._coords_want = (x, y, what)
        if not self._coords_timer.isActive():
            self._coords_timer.start()

    def _show_coords(self):
        if self._coords_want is None:
            return
        x, y, what = self._coords_want
        self.cursor_label.setText(f"{what + ': ' if what else ''}x = {x:.4g}, y = {y:.4g}")

    def say(self, text: str, seconds: float = SAY_S):
        """A word in the status bar that stays ``seconds`` (across the updates it causes), e.g. that a
        typed value was clamped to its range, or where an export went."""
        self._said = (text, time.monotonic() + seconds)
        self._status(getattr(self, "error", ""))

    def _status(self, error="", note=""):
        res = self.results
        n = len(self.session.points)
        N = len(res.curve.Q) if res is not None and res.curve is not None else 0
        shown = len(res.drawn.Q) if res is not None and res.drawn is not None else 0
        name = self.session.path.name if self.session.path else "untitled"
        drawn = f" (drawn: {shown})" if shown and shown < N else ""
        stale = res is not None and res.stale
        curve = (
            f"no curve of these (the last good one shown, {N} points)"
            if stale and N
            else "no curve"
            if stale or not N
            else f"{N} curve points{drawn}"
        )
        text = (
            f"{name}{' *' if self.session.dirty else ''} · {n} control points → {curve} · "
            f"updated in {self.last_update_ms:.1f} ms at {time.strftime('%H:%M:%S')}"
        )
        self.error = error  # the window's error state (a screenshot run exits 1)
        said, until = getattr(self, "_said", ("", 0.0))
        if said and time.monotonic() < until and said != note:
            text += f" · {said}"
        if note:
            text += f" · {note}"
        # a failure is said in full in the banner over the viewport; the status bar only points to it
        banner = (
            error
            or (res.error if res is not None and res.stale else "")
            or (CURVE_CANCELLED if getattr(self, "curve_cancelled", False) else "")
        )
        self.viewport.set_banner(banner)
        if error:  # first: what a narrow status bar cuts is the rest
            text = f"⚠ {short(error)} · {text}"
            self.status.setStyleSheet("color: #b00020")
        else:
            self.status.setStyleSheet("")
        self.status.setText(text)
        self.status.setToolTip(banner)
        self._title()

    def show_error(self, msg):
        self._status(msg)

    def childEvent(self, event):
        """The tab bars Qt makes for tabbed docks show whole names and scroll: with all six analysis panels
        as tabs of a narrow column (the compact layout), elided names read "Cu…", "Ed…", "Re…"."""
        super().childEvent(event)
        if event.type() == QEvent.ChildPolished and isinstance(event.child(), QTabBar):
            event.child().setElideMode(Qt.ElideNone)
            event.child().setUsesScrollButtons(True)

    def closeEvent(self, event):
        if not self.confirm_discard():
            event.ignore()
            return
        self._timer.stop()
        self._panel_timer.stop()
        self._zoom_timer.stop()
        self._autosave_timer.stop()
        if self.remember_layout:
            self.save_layout()
        if self.ask_on_close:
            self.wait_for_autosave()  # one being written would be left behind as if from a crash
            autosave.clear()  # a clean exit (the user chose to save or discard)
            autosave.release()
        try:
            self.session.changed.disconnect(self._schedule)
        except (TypeError, ValueError, RuntimeError):
            pass
        for slot in (self.compare.inputs_changed, self.levels_player.inputs_changed):
            try:
                self.session.changed.disconnect(slot)
            except (TypeError, ValueError, RuntimeError):
                pass
        self.compare.runner.cancel()
        for panel in self.extra_panels.values():
            panel.cancel()
        self.levels_player.timer.stop()
        self.runner.cancel()
        for panel in self.panels.values():
            panel.runner.cancel()
        self.runner.wait(3000)
        self.compare.pool.waitForDone(3000)
        render_pool().waitForDone(3000)
        self.shutdown_viewports()
        event.accept()

    def prepare_to_show(self) -> float:
        """Before the first ``show``: every part of the window but the viewport painted once into a
        throw-away pixmap (Qt's first paint of the docks, menus and status bar, fonts and style included,
        then happens before the window is on screen, not in the first moments after it appears), and the
        viewport rendered once while hidden (``Viewport.warm_up``).  Returns the ms it took."""
        t0 = time.perf_counter()
        self.ensurePolished()
        for part in [*self.findChildren(QDockWidget), *self.findChildren(QToolBar), self.menuBar(), self.statusBar()]:
            part.grab()
        self.viewport.warm_up()
        return (time.perf_counter() - t0) * 1000

    # screenshots --------------------------------------------------------------------------------------
    def grab_window(self):
        """A picture of the whole window as the studio draws it: Qt's rendering of its widgets with the
        viewport's frame from VTK put in its place, and the error banner over it.  A grab of the screen held
        whatever was on top there: with two studios started with ``--screenshot`` on one display, one saved
        the other's window."""
        pix = self.grab()
        frame = self.viewport.frame_image()
        if frame is not None:
            vtk_widget = self.viewport.plotter.interactor
            painter = QPainter(pix)
            painter.drawImage(QRect(vtk_widget.mapTo(self, QPoint(0, 0)), vtk_widget.size()), frame)
            banner = self.viewport.banner  # a native window over the frame: Qt's grab left it out
            if banner.isVisible():
                painter.drawPixmap(banner.mapTo(self, QPoint(0, 0)), banner.grab())
            painter.end()
        return pix


def install_excepthook(win):
    """PyQt5 aborts on an exception that escapes a slot; report it in the window and carry on."""
    import logging

    def hook(kind, value, tb):
        logging.getLogger(__name__).error("internal error in the studio", exc_info=(kind, value, tb))
        win.internal_error = f"{kind.__name__}: {value}"
        try:
            win.show_error(f"internal error: {kind.__name__}: {value} (details on the terminal)")
        except Exception:  # noqa: BLE001
            pass

    sys.excepthook = hook


def screenshot_problem(win, saved: bool, path) -> str:
    """Why a ``--screenshot`` run failed ("" when it did not): not written, or the window in an error state."""
    if not saved:
        why = getattr(win, "save_error", "")
        return f"could not write the screenshot {path}" + (f": {why}" if why else "")
    why = getattr(win, "internal_error", "") or getattr(win, "error", "")
    if not why and (win.results is None or win.results.curve is None):
        why = "no curve was computed"
    return f"the window shows an error ({why}); {path} shows it" if why else ""


def load_at_start(win, session_path) -> str:
    """Open the session given at start; if it cannot be read, open the default one instead and return
    the load error for the window to show (never an empty session and an internal error)."""
    if session_path is not None:
        from .files import is_big_session

        if is_big_session(session_path):  # read by a child while the window shows the default session
            win.load(DEFAULT_SESSION)
            win.session.path = None
            win.load(session_path, fallback="The default session is shown instead.")
            return ""
        try:
            read_session(session_path)
        except SessionError as exc:
            win.load(DEFAULT_SESSION)
            win.session.path = None
            return not_opened(str(exc), "The default session is shown instead.")
        win.load(session_path)
        return ""
    win.load(DEFAULT_SESSION)
    win.session.path = None
    return ""


#: the window's jobs are held (workers.hold_jobs) from the load until FIRST_FRAME_GRACE_MS after the
#: viewport's first frame on screen, and at most START_HOLD_MS after ``show``: Qt's first paint of the window
#: and VTK's first frame end well within either on llvmpipe (bench/studio.py's start)
START_HOLD_MS = 300
FIRST_FRAME_GRACE_MS = 40


def show_at_start(win, session_path=None) -> str:
    """Open ``session_path`` (or the default session) and show the window, as ``run`` does: the window's
    jobs (panel renders, the scheme's analyses, its regularity) held from the load until
    FIRST_FRAME_GRACE_MS after the viewport's first frame on screen (START_HOLD_MS after ``show`` at the
    latest); the window painted and the viewport rendered once before it shows (``prepare_to_show``); old
    objects moved out of the collector's way (``heap.settle``).  Holding the jobs keeps them from
    competing with Qt's first paint (bench/studio.py measures the start's longest stall).  Returns the load
    problem to show ("" if none); ``win.start_ms`` holds the ms of the off-screen preparation and of
    ``show``."""
    hold_jobs()
    released = []

    def release():
        if not released:  # once: whichever of the first frame and the timer comes first
            released.append(True)
            release_jobs()

    try:
        problem = load_at_start(win, session_path)
        prepare = win.prepare_to_show()
        heap.settle()  # before the window shows: later full collections skip what exists now (app/qt/heap)
        ren_win = win.viewport.plotter.ren_win
        tag = []

        def rendered(*_):
            if win.isVisible() and tag:
                ren_win.RemoveObserver(tag.pop())
                QTimer.singleShot(FIRST_FRAME_GRACE_MS, release)

        tag.append(ren_win.AddObserver("EndEvent", rendered))
        t0 = time.perf_counter()
        win.show()
        win.start_ms = {"prepare": prepare, "show": (time.perf_counter() - t0) * 1000}
    finally:
        QTimer.singleShot(START_HOLD_MS, release)  # not the window's timer: released even if it dies
    return problem


def run(session_path=None, screenshot=None) -> int:
    from .kernel_start import KernelSwitch
    from .start_times import StartTimes
    from .process import install

    install()  # the studio's process-wide settings (app/qt/process): here, never on import
    app = QApplication.instance() or QApplication(sys.argv[:1])
    kernels = KernelSwitch()  # the numpy forms until a child has cached the kernels (docs/kernels.md)
    win = MainWindow(ask_on_close=screenshot is None, first_update=False)  # show_at_start loads
    install_excepthook(win)
    kernels.attach(win)
    win.start_times = StartTimes.from_env(win)  # None unless SUBDIV_START_TIMES is set
    problem = show_at_start(win, session_path)
    kernels.start()
    if problem:
        QTimer.singleShot(0, lambda: win.show_error(problem))
    if not screenshot:
        QTimer.singleShot(300, win.offer_restore)
    if screenshot:

        def shoot():
            t_end = time.monotonic() + 30  # the kernels' switch settled, unless they are compiling
            while kernels.state in KernelSwitch.SOON and time.monotonic() < t_end:
                app.processEvents()
                time.sleep(0.02)
            for _ in range(2):  # analyses, then the panels they feed (rendered off-thread)
                win.runner.wait(20000)
                for _ in range(20):
                    app.processEvents()
                render_pool().waitForDone(20000)
                for _ in range(20):
                    app.processEvents()
            win.viewport.plotter.render()
            app.processEvents()
            try:
                save_png(win.grab_window(), screenshot)
                saved = True
            except (OSError, ValueError) as exc:
                saved, win.save_error = False, str(exc)
            problem = screenshot_problem(win, saved, screenshot)
            if problem:
                sys.stderr.write(f"subdiv: error: {problem}\n")
            else:
                print(f"saved {screenshot}")
            win.close()
            app.exit(1 if problem else 0)

        QTimer.singleShot(1500, shoot)
    try:
        return app.exec_()
    finally:
        heap.thaw()
