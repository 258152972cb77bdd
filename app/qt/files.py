"""The window's file actions: sessions (open, save, recent files, autosave and restore), CSV points and
curves, VTP curves, viewport and panel images."""

from __future__ import annotations

import time
from pathlib import Path

import numpy as np
from qtpy.QtCore import QSettings
from qtpy.QtWidgets import QFileDialog, QMessageBox

from .. import autosave, session_child
from ..messages import not_opened
from .. import session_conflict
from ..session_io import MAX_SESSION_POINTS
from ..session_io import DEFAULT_SESSION, SessionError, read_points_csv, read_session, write_points_csv, write_vtp
from .export_dialog import PanelExportDialog

MAX_RECENT = 8
CSV_THREAD_BYTES = 2**20  # CSV files of more bytes are read by a worker thread


def slug(title: str) -> str:
    """A file-name word for a panel's title: "Curvature κ(s), κ′(s)" -> "curvature", "c/√a under smoothing" ->
    "under-smoothing"."""
    words = [
        w for w in "".join(ch if ch.isascii() and ch.isalnum() else " " for ch in title.lower()).split() if len(w) > 1
    ]
    return "-".join(words[:3]) or "panel"


def is_bundled(path) -> bool:
    """The default session shipped with the package: opened as a template, never saved over."""
    try:
        return Path(path).resolve() == Path(DEFAULT_SESSION).resolve()
    except OSError:
        return False


def is_big_session(path) -> bool:
    """A session file read in a child process (app.session_child), with the window live meanwhile."""
    try:
        return Path(path).stat().st_size > session_child.CHILD_BYTES
    except OSError:
        return False  # the reader says why, in its words


class FilesMixin:
    """Part of MainWindow."""

    _loading = None  # the token of a big session being read, None when none is
    _importing = None  # the token of a big CSV file being read

    def _ask(self, kind, title, filt, name=""):
        """A path from a file dialog; ``name``: the file name a save dialog suggests (in the session's
        folder when it has one)."""
        fn = QFileDialog.getSaveFileName if kind == "save" else QFileDialog.getOpenFileName
        start = str(self.session.path.parent / name) if name and self.session.path else name
        path, _ = fn(self, title, start, filt)
        return Path(path) if path else None

    def suggested(self, what: str, suffix: str) -> str:
        """A file name for an export: the session's name (or "untitled") and what it holds."""
        stem = self.session.path.stem if self.session.path else "untitled"
        return f"{stem}-{what}{suffix}" if what else f"{stem}{suffix}"

    def load(self, path, fallback: str = "") -> bool:
        """Open the session at ``path``.  A big file (over ``session_child.CHILD_BYTES``) is read and
        validated in a child process while the window stays live and says "loading…" (``_loading`` is
        its path meanwhile; a later load or a new session supersedes it); True: opened or started.
        ``fallback``: what the window says (after the reason) if it cannot be opened."""
        self._loading = None
        if is_big_session(path):
            self._loading = token = object()
            self.progress.setRange(0, 0)  # busy: no fraction to show
            self.progress.setFormat("loading…")
            self.progress.show()
            self._status(note=f"loading {Path(path).name}…")
            self.runner.start(
                "load",
                token,
                lambda progress, cancel: session_child.read_session(path),
                lambda tok, state: self._loaded(tok, path, state, None, fallback),
                lambda tok, msg: self._loaded(tok, path, None, msg, fallback),
            )
            return True
        try:
            state = read_session(path)
        except SessionError as exc:
            return self._not_loaded(str(exc), fallback)
        return self._open_state(path, state)

    def _loaded(self, token, path, state, msg, fallback):
        """A big session's read finished (on the GUI thread): open it, unless a later load superseded it."""
        if token is not self._loading:
            return
        self._loading = None
        self.progress.setRange(0, 1000)
        self.progress.setFormat("%p%")
        self._end_progress()
        if state is None:  # SessionError: its message; anything else: said as what it was
            self._not_loaded(msg.partition("SessionError: ")[2] or msg, fallback)
            return
        self._open_state(path, state)

    def _not_loaded(self, reason, fallback) -> bool:
        self.show_error(not_opened(reason, fallback) if fallback else not_opened(reason))
        if self.isVisible() and self.ask_on_close:
            QMessageBox.warning(self, "Cannot open session", reason)
        return False

    def _open_state(self, path, state) -> bool:
        self._replace_session(state, None if is_bundled(path) else Path(path))
        self._disk_stamp = session_conflict.stamp(path)  # to tell a change on disk at save
        if self.session.path is not None:
            self._add_recent(path)
        self._show_new_session()
        self._title()
        return True

    def _replace_session(self, state, path, dirty=False):
        """Replace the whole session (open, new, restore) and blank every panel: none may show the
        previous session's data, even for the moment its new picture takes to render."""
        self._loading = None  # a big session still being read is superseded
        self.session.load_dict(state)
        self.session.path, self.session.dirty = path, dirty
        self._disk_stamp = None  # unknown until opened from disk or saved
        self.set_drawing(False)
        if state.get("compare") is not None:
            self.compare.panel.apply_settings(state["compare"])
        for panel in self.panels.values():
            panel.clear()

    def _show_new_session(self):
        """One update for the replaced session, its camera fitted to it.  The update that ``load_dict``
        scheduled is dropped: a second one would cancel this one's off-thread curve (and its fit)."""
        self._pending.clear()
        self._timer.stop()
        self.update_all("all", reset_camera=True)

    def save_to(self, path) -> bool:
        if is_bundled(path):
            self.show_error("the bundled default session cannot be overwritten; choose another file")
            return False
        state = self.session.to_dict()
        state["view"]["camera"] = self.viewport.camera_state()  # reopening restores this view
        state["compare"] = self.compare.panel.settings()  # and this comparison
        if "view3d" in state:  # a 3-D session: its trackball camera
            state["view3d"]["camera3d"] = self.viewport.camera3d_state()
        same = self.session.path is not None and Path(path) == Path(self.session.path)
        try:
            self._disk_stamp = session_conflict.save(path, state, getattr(self, "_disk_stamp", None) if same else None)
        except session_conflict.ConflictError as exc:  # both kept: theirs in place, ours beside it
            self.show_error(str(exc))
            path = exc.kept_as
            self._disk_stamp = session_conflict.stamp(path)
        except (OSError, ValueError) as exc:  # full disk, read-only folder; a state that cannot be saved
            self.show_error(f"could not save {path}: {exc.strerror or exc}; the previous file is unchanged")
            return False
        self.session.path = Path(path)
        self.session.load_view_camera(state["view"]["camera"])
        if "view3d" in state:
            self.session.load_view_camera3d(state["view3d"]["camera3d"])
        self.session.dirty = False
        self.wait_for_autosave()  # an autosave of the work just saved, still being written, would outlive it
        autosave.clear()
        self._add_recent(path)
        self._status()
        return True

    def new_canvas(self) -> bool:
        """File → New empty canvas: no points, an open polygon, the view from -5 to 5 with its grid and
        axes (app.grid), drawing mode on (a click places a point)."""
        if not self.confirm_discard():
            return False
        from ..model import DEFAULT_VIEW, Session

        blank = Session().to_dict()
        blank.update(points=[], closed=False, view={**DEFAULT_VIEW, "camera": [0.0, 0.0, 5.0], "show_grid": True})
        self._replace_session(blank, None)
        self._show_new_session()
        self.set_drawing(True)
        return True

    def new_session(self):
        if self.confirm_discard():
            self.load(DEFAULT_SESSION)

    def open_dialog(self):
        if self.confirm_discard():
            p = self._ask("open", "Open session", "Sessions (*.json)")
            if p:
                self.load(p)

    def save(self):
        return self.save_to(self.session.path) if self.session.path else self.save_as()

    def save_as(self):
        p = self._ask("save", "Save session", "Sessions (*.json)", self.suggested("", ".json"))
        return self.save_to(p.with_suffix(".json")) if p else False

    def import_csv(self, path=None):
        """Replace the control points by a CSV file's.  A big file (over ``CSV_THREAD_BYTES``) is read
        by a worker thread (the reader parses it in blocks, each a short hold of the GIL) while the
        window stays live; ``_importing`` is its token meanwhile."""
        p = path or self._ask("open", "Import points", "CSV (*.csv *.txt)")
        if not p:
            return
        try:
            big = Path(p).stat().st_size > CSV_THREAD_BYTES
        except OSError:
            big = False  # the reader says why
        if not big:
            try:
                self._imported(None, read_points_csv(p, max_points=MAX_SESSION_POINTS))
            except (SessionError, ValueError) as exc:
                self._imported(None, None, str(exc))
            return
        self._importing = token = object()
        self._status(note=f"reading {Path(p).name}…")
        self.runner.start(
            "import",
            token,
            lambda progress, cancel: read_points_csv(p, max_points=MAX_SESSION_POINTS),
            self._imported,
            lambda tok, msg: self._imported(tok, None, msg.partition(": ")[2] or msg),
        )

    def _imported(self, token, P, msg=""):
        if token is not self._importing:
            return  # superseded by a later import
        self._importing = None
        try:
            if P is None:
                raise ValueError(msg)
            self._fit_next = True
            self.session.set_points(P)
        except ValueError as exc:
            self._fit_next = False
            self.show_error(str(exc))

    def _export(self, what, write) -> bool:
        """Run ``write``; a file that cannot be written (a missing folder, a full disk) is said in the
        banner, never an internal error with a traceback."""
        try:
            write()
        except (OSError, ValueError) as exc:
            self.show_error(f"Could not export {what}: {exc}.")
            return False
        return True

    def export_csv(self):
        p = self._ask("save", "Export points", "CSV (*.csv)", self.suggested("points", ".csv"))
        if p:
            self._export("the control points", lambda: write_points_csv(p, self.session.points))

    def export_curve_csv(self, path=None) -> bool:
        """The refined curve (every point, not the drawn copy) as CSV."""
        c = self.results.curve if self.results is not None else None
        if c is None:
            self.show_error("there is no curve to export")
            return False
        p = path or self._ask("save", "Export refined curve", "CSV (*.csv)", self.suggested("curve", ".csv"))
        if not p:
            return False
        out = Path(p).with_suffix(".csv")
        if not self._export("the refined curve", lambda: write_points_csv(out, np.asarray(c.Q))):
            return False
        self._status(note=f"wrote {len(c.Q)} curve points to {out.name}")
        return True

    def export_vtp(self):
        p = self._ask("save", "Export curve", "VTK PolyData (*.vtp)", self.suggested("curve", ".vtp"))
        if p and self.results is not None and self.results.curve is not None:
            c = self.results.curve
            arrays = {"curvature": c.kappa} if c.tau is None else {"curvature": c.kappa, "torsion": c.tau}
            self._export("the curve", lambda: write_vtp(p.with_suffix(".vtp"), c.Q, c.closed, arrays))

    def export_panel(self, panel):
        dialog = PanelExportDialog(panel, self)
        if not dialog.exec_():
            return
        size, dpi = dialog.choice()
        p = self._ask(
            "save",
            f"Export {panel.title}",
            "PNG (*.png);;SVG (*.svg);;PDF (*.pdf)",
            self.suggested(slug(panel.title), ".png"),
        )
        if p:
            out = p if p.suffix in (".png", ".svg", ".pdf") else p.with_suffix(".png")
            if self._export(f"the panel {panel.title}", lambda: panel.save(out, size=size, dpi=dpi)):
                self.say(f"exported {panel.title} to {out}")

    # recent files -------------------------------------------------------------------------------------
    def _recent(self):
        items = QSettings("SubdivisionStudio", "studio").value("recent", []) or []
        if isinstance(items, str):
            items = [items]
        return [p for p in items if p and not is_bundled(p)]

    def _add_recent(self, path):
        items = [str(Path(path).resolve())] + [p for p in self._recent() if p != str(Path(path).resolve())]
        QSettings("SubdivisionStudio", "studio").setValue("recent", items[:MAX_RECENT])
        self._refresh_recent()

    def _refresh_recent(self):
        self.recent_menu.clear()
        for p in self._recent():
            self._action(self.recent_menu, p, lambda _=False, q=p: self.confirm_discard() and self.load(q))

    # autosave -----------------------------------------------------------------------------------------
    def autosave_now(self) -> bool:
        """Write unsaved work to this studio's autosave file (atomic); nothing when the session is saved.
        A big session is written by a worker thread (through a child process, app.session_child) from
        a snapshot of the session taken here, which costs nothing (the model's arrays are never written
        into); while one runs, the next autosave waits for the timer after it.  False if the write
        failed (said in the window; a worker's failure when it ends)."""
        if not self.session.dirty:
            return True
        state = self.session.to_dict(arrays=True)
        source = str(self.session.path) if self.session.path else None
        if len(state["points"]) <= session_child.CHILD_POINTS:
            try:
                autosave.write(state, source)
            except OSError as exc:
                self.show_error(f"autosave failed: {exc.strerror or exc}")
                return False
            except SessionError as exc:  # no session file can hold it yet (an empty canvas, one point):
                if len(self.session.points) >= 2:  # nothing to restore; anything else is said
                    self.show_error(f"autosave failed: {exc}")
                    return False
            return True
        if self.autosaving():
            return True
        self._autosave_idle.clear()

        def write(progress, cancel):
            try:
                return autosave.write(state, source)
            finally:
                self._autosave_idle.set()

        def failed(token, msg):
            if self.session.dirty:  # else saved meanwhile: that autosave is moot
                self.show_error(f"autosave failed: {msg.partition(': ')[2] or msg}")

        self.runner.start("autosave", state, write, lambda token, out: None, failed)
        return True

    def autosaving(self) -> bool:
        """An autosave is being written by a worker."""
        return not self._autosave_idle.is_set()

    def wait_for_autosave(self, timeout: float = 60.0) -> bool:
        """Wait until no autosave is being written (before the autosave is removed: a save, a clean
        exit); False if one still runs after ``timeout`` seconds."""
        return self._autosave_idle.wait(timeout)

    def offer_restore(self, ask=True) -> bool:
        """After a crash: offer the autosaved work back (``ask=False`` restores without asking)."""
        found = autosave.read()
        if found is None:
            if autosave.problem():  # moved aside or kept: say where
                self.show_error(autosave.problem())
            return False
        state, info = found
        when = time.strftime("%Y-%m-%d %H:%M", time.localtime(info.get("time", time.time())))
        if (
            ask
            and QMessageBox.question(
                self,
                "Restore unsaved work?",
                f"Subdivision Studio did not close cleanly. Restore the work autosaved at {when}?",
            )
            != QMessageBox.Yes
        ):
            autosave.resolve()  # declined: that file goes (this studio's stays)
            return False
        self._replace_session(state, Path(info["source"]) if info.get("source") else None, dirty=True)
        if self.autosave_now():  # now this studio's own autosave ...
            autosave.resolve()  # ... so the one restored can go
        self._show_new_session()
        self._status(note=f"restored the work autosaved at {when}")  # news, not a failure
        return True

    def confirm_discard(self) -> bool:
        if not self.session.dirty or not self.ask_on_close:
            return True
        ans = QMessageBox.question(
            self,
            "Unsaved changes",
            "Save the changes to this session first?",
            QMessageBox.Save | QMessageBox.Discard | QMessageBox.Cancel,
        )
        if ans == QMessageBox.Save:
            return bool(self.save())
        return ans == QMessageBox.Discard
