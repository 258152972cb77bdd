"""How the window keeps its views in step with the model without freezing.

A change is computed on the GUI thread only when it is small (the curve has at most ``SYNC_POINTS``
points); anything bigger is computed off the GUI thread on a snapshot of the session, latest request
wins: while a job runs, newer requests are coalesced into one follow-up job (during a drag the running
job is allowed to finish, so the curve keeps up; otherwise it is cancelled).  The scheme's own analyses
(basis function, shrinkage) and its regularity are always computed off the GUI thread.  The views draw a
decimated copy of big curves (app.pipeline), so drawing is cheap at any size."""

from __future__ import annotations

import time

from qtpy.QtCore import Qt, QTimer

from subdivstudio.analysis import regularity
from .. import regularity_notes as notes, scheme_kinds
from ..messages import about_scheme
from ..decimate import pixel_budget
from ..pipeline import Request, scheme_analysis
from .workers import POINTER_MOVING, gui_frame

SYNC_POINTS = 16384
PANEL_CANCELLED = "cancelled: not of these settings"
SCHEME_PANELS = ("BasisPanel", "RegularityPanel")  # of the scheme alone, not of the curve
CURVE_PANELS = ("CurvaturePanel", "EdgePanel", "RatioPanel")  # of the curve
PROGRESS_MS = 100  # the progress bar shows a job's progress at most this often
#: a drag starts no curve job when the last one took longer than this: its curve would arrive seconds
#: after the pointer moved on, while the job took CPU and the GIL from the drag's frames (a 3-D curve of
#: a million points on a busy machine); the curve follows at the release
DRAG_FOLLOW_S = 1.0
PANEL_INTERVAL_MS = 120  # while dragging, panels redraw once the pointer rests this long (debounced: a
#                             redraw on the render thread holds the GIL and tripled drag frames); on release


class UpdatesMixin:
    """Part of MainWindow: scheduling, computing (here or on a worker) and applying results."""

    def _init_updates(self):
        self._pending = set()
        self._generation = 0  # bumped by every request
        self._shown_generation = 0  # the request whose results are on screen
        self._job = None  # (generation, kind, reset) of the running curve job
        self._job_started = 0.0  # perf_counter() when it started
        self.last_job_s = 0.0  # how long the last curve job that finished took
        self._queued = None  # (kind, reset) waiting for the running job to finish
        self._holder_token = self._holder_key = None
        self._scheme_token = None
        self._fit_next = False
        self._drawn_scheme = None  # the scheme whose basis and regularity the panels show
        self._progress_want = None  # the latest (fraction, message) of a job, shown by the timer
        self.curve_cancelled = False  # the curve shown is not of the session: its computation was cancelled
        self._progress_timer = QTimer(self, singleShot=True, interval=PROGRESS_MS)
        self._progress_timer.timeout.connect(self._show_progress)

    # scheduling ---------------------------------------------------------------------------------------
    def _schedule(self, kind):
        self._pending.add(kind)
        self._timer.start()
        if kind != "view":
            self._mark_computing(kind)

    def _mark_computing(self, kind):
        """The session's inputs changed: the curve's panels (and, for a new scheme, the scheme's) say
        "computing…" from now until their new pictures arrive."""
        for name, panel in self.panels.items():
            if name in CURVE_PANELS or (kind != "points" and name in SCHEME_PANELS):
                panel.mark_computing()

    def _flush(self):
        if not self.viewport.alive:
            return
        kinds, self._pending = self._pending, set()
        kind = "all" if ("all" in kinds or "scheme" in kinds) else ("points" if "points" in kinds else "view")
        with gui_frame():
            self.update_all(kind)

    def view_budget(self) -> int:
        """Points worth drawing for the current curve at the current zoom (a few per pixel)."""
        c = self.results.curve if self.results is not None else None
        if c is None or not len(c.arc):
            return pixel_budget(1e9)
        length = float(c.arc[-1] + (c.edges[-1] if c.closed else 0.0))
        return pixel_budget(length * self.viewport.pixels_per_unit(), per_pixel=3.0)

    def is_heavy(self) -> bool:
        return self.pipeline.output_count(self.session) > SYNC_POINTS and not self.pipeline.is_cached(
            self.session, self.view_budget()
        )

    def update_all(self, kind="all", reset_camera=False):
        """Recompute what the change touches and redraw.  Big curves are computed off the GUI thread
        (with progress, cancellable, latest request wins) and the last good curve stays meanwhile."""
        self._generation += 1
        dragging = self.viewport.dragging
        if self.is_heavy():
            if dragging and self.last_job_s > DRAG_FOLLOW_S:
                self._queued = None  # the release computes the curve of where the pointer ends
                if self._job is not None:
                    self.runner.cancel("curve")  # of a point the pointer has left
                self.viewport.refresh_polygon()
                return
            if kind == "all" and not dragging:
                self.scheme_panel.sync()  # the new family's fields now, not once (if ever) its curve is shown
                self._blank_old_scheme(kind)  # and no panel shows the old scheme as if current meanwhile
            if self._job is not None:
                old = self._queued or ("view", False)
                self._queued = (_merge(old[0], kind), old[1] or reset_camera)
                if not dragging:
                    self.runner.cancel("curve")
                if dragging:  # the control points follow the mouse; the curve follows later
                    self.viewport.refresh_polygon()
                return
            self._start_curve_job(kind, reset_camera)
            if dragging:
                self.viewport.refresh_polygon()
            return
        if self._job is not None:
            self.runner.cancel("curve")
            self._queued = None
        self._apply(kind, reset_camera, None, self._generation)

    def _start_curve_job(self, kind, reset_camera):
        gen, fork, req = self._generation, self.pipeline.fork(), Request.of(self.session)
        panels, budget = not self.viewport.dragging, self.view_budget()
        self._job = (gen, kind, reset_camera)
        self._job_started = time.perf_counter()
        if not self.viewport.dragging:
            self.progress.setValue(0)
            self._progress_want = None
            self.progress.show()
            self.cancel_button.show()
            self._status(note="computing the curve…")
        self.runner.start(
            "curve",
            gen,
            lambda progress, cancel: (
                fork,
                fork.compute(req, panels=panels, progress=progress, cancel=cancel, budget=budget, scheme=False),
            ),
            self._curve_done,
            self._curve_failed,
            self._holder_progress,
        )

    def _curve_done(self, gen, out):
        fork, res = out
        if self._job and self._job[0] == gen:
            self.last_job_s = time.perf_counter() - self._job_started
        kind, reset = self._job[1:] if self._job and self._job[0] == gen else ("all", False)
        self._job_finished(gen)
        if gen <= self._shown_generation:
            return  # something newer is on screen already
        if gen < self._generation and self._job is None and self._queued is None:
            return  # of settings changed since, whose curve was cancelled (Esc): the
            #                               last curve stays, said not to be theirs (cancel_analysis)
        fork.adopt_scheme(self.pipeline)
        self.pipeline = fork
        with gui_frame():
            self._apply(kind, reset, res, gen)

    def _curve_failed(self, gen, msg):
        self._job_finished(gen)
        if msg != "cancelled":
            self.show_error(f"the curve could not be computed ({msg}); showing the last curve")

    def _job_finished(self, gen):
        if self._job is None or self._job[0] != gen:
            return
        self._job = None
        self._end_progress()
        if self._queued is not None:
            kind, reset = self._queued
            self._queued = None
            if self.is_heavy():
                self._start_curve_job(kind, reset)
            else:
                self._apply(kind, reset, None, self._generation)

    def _apply(self, kind, reset_camera, res, gen):
        t0 = time.perf_counter()
        try:
            if res is None:
                res = self.pipeline.compute(
                    self.session, panels=not self.viewport.dragging, budget=self.view_budget(), scheme=False
                )
            self.results, self._shown_generation = res, max(gen, self._shown_generation)
            if self.curve_cancelled and kind == "view":
                kind = "all"  # the first curve after a cancel: every panel and analysis too
            self.curve_cancelled = False
            self.viewport.refresh(res, reset_camera=reset_camera)
            self.viewport.set_banner(res.error if res.stale else "")
            if self._fit_next and not res.stale:
                self._fit_next = False
                self.viewport.fit(res)
            if self.viewport.dragging:
                self._panels_stale = True
                self._panel_timer.start()
            elif kind != "view":
                self._blank_old_scheme(kind)
                for name, panel in self.panels.items():
                    if kind == "points" and name in SCHEME_PANELS:
                        continue
                    panel.draw(res)
            if kind == "view":
                self.scheme_panel.sync_view()
            if kind == "all":
                self.scheme_panel.sync()
                self.start_scheme_analysis()
                self.start_regularity()
            self._after_apply(kind)
        except Exception as exc:  # noqa: BLE001 - the window reports and keeps the last good state
            self.show_error(f"update failed: {type(exc).__name__}: {exc}")
            return
        self.last_update_ms = (time.perf_counter() - t0) * 1000
        self.undo_action.setEnabled(self.session.can_undo)
        self.redo_action.setEnabled(self.session.can_redo)
        if not self.viewport.dragging or res.error != getattr(self, "error", ""):
            self._status(res.error)  # while dragging only a new error is said (the rest on release)

    def _blank_old_scheme(self, kind):
        """A new scheme: its basis and regularity panels say "updating…" until their pictures arrive (they
        showed the previous scheme's for 1-2 s, beside the new scheme's notes), and the curve's panels
        veil the old scheme's curve until the new one's is drawn (about 1 s beside two busy processes)."""
        key = self.pipeline.scheme_key(self.session)
        if kind == "all" and key != self._drawn_scheme:
            self._drawn_scheme = key
            for name, panel in self.panels.items():
                if name in SCHEME_PANELS:
                    panel.clear()
                else:
                    panel.view.mark_outdated()

    def _after_apply(self, kind):
        """Hook for the window's tools."""

    def update_viewport(self):
        """The drag path (kept for scripts and the bench): the same as a "points" update."""
        self.update_all("points")

    def _draw_panels_now(self):
        POINTER_MOVING.clear()  # the pointer rests: panel renders may run
        if not self._panels_stale or not self.viewport.alive or self.results is None:
            return
        self._panels_stale = False
        try:
            for name in CURVE_PANELS:
                self.panels[name].draw(self.results)
        except Exception as exc:  # noqa: BLE001 - reported, never a crash
            self.show_error(f"panel update failed: {type(exc).__name__}: {exc}")

    # the scheme's analyses off the GUI thread -----------------------------------------------------------
    def start_scheme_analysis(self):
        if self.pipeline.scheme_cached(self.session):
            return
        key = self.pipeline.scheme_key(self.session)
        if key == self._scheme_token:
            return
        try:
            s = self.session.scheme()
        except ValueError:
            return
        self._scheme_token = key
        self.runner.start(
            "scheme", key, lambda progress, cancel: scheme_analysis(s), self._scheme_done, lambda key, msg: None
        )

    def _scheme_done(self, key, result):
        if key != self._scheme_token:
            return
        self._scheme_token = None
        self.pipeline.set_scheme_result(key, result)
        if self.results is not None and self.pipeline.scheme_key(self.session) == key:
            self.results.scheme = result
            self.panels["BasisPanel"].draw(self.results)
            self.panels["RegularityPanel"].draw(self.results)

    # regularity off the GUI thread ----------------------------------------------------------------------
    def start_regularity(self, force=False):
        panel = self.panels["RegularityPanel"]
        try:
            s = self.session.scheme()
        except ValueError as exc:
            panel.set_holder(None, str(exc))
            return
        key = (s.name, repr(s.params))
        if key == self._holder_key and not force:
            return
        self._holder_key, self._holder_token = key, object()  # one token per run
        token = self._holder_token
        self._start_kobbelt(s, token)
        if not s.linear:  # no symbol: the numerical estimate (app.regularity_notes), same job slot
            self._run_holder_job(
                panel,
                token,
                "regularity estimate: computing…",
                lambda progress, cancel: notes.estimate_comparison(s, progress=progress, cancel=cancel),
            )
            return
        if scheme_kinds.beyond_binary(s):  # arity m != 2 or non-stationary (app.scheme_kinds)
            self._run_holder_job(panel, token, "regularity: computing…", scheme_kinds.regularity_job(s))
            return
        glob = hasattr(s, "factored_symbol")
        kw = dict(max_len=6, rioul_L=10, tol=1e-8) if glob else {}
        self._run_holder_job(
            panel,
            token,
            "regularity: computing…",
            lambda progress, cancel: regularity.holder(s, progress=progress, cancel=cancel, **kw),
        )

    def _run_holder_job(self, panel, token, message, job):
        """Say ``message`` in the regularity panel and run ``job`` in the holder slot with progress."""
        panel.set_holder(None, message)
        panel.draw(self.results)
        self.progress.setValue(0)
        self._progress_want = None
        self.progress.show()
        self.cancel_button.show()
        self.runner.start(
            "holder", token, job, self._holder_done, self._holder_failed, self._holder_progress, step_aside=True
        )

    def _start_kobbelt(self, s, token):
        """Kobbelt's conjecture verdict for E_k, on its own worker, under the holder's token."""
        panel = self.panels["RegularityPanel"]
        panel.kobbelt = None
        if not notes.kobbelt_applies(s):
            self.runner.cancel("kobbelt")
            return
        k = s.params["order"]

        def done(tok, line):
            if tok is self._holder_token:
                panel.kobbelt = line
                panel.draw(self.results)

        self.runner.start(
            "kobbelt",
            token,
            lambda progress, cancel: notes.kobbelt_line(k),
            done,
            lambda tok, msg: tok is self._holder_token and done(tok, f"Kobbelt's conjecture: {msg}"),
        )

    def _holder_progress(self, fraction, message):
        """Progress of a job, shown at most every PROGRESS_MS: QProgressBar.setValue repaints at once,
        and a repaint of a window holding an OpenGL view composes the whole window (slow in software
        OpenGL), so a burst of queued reports (fast first levels) must not be a burst of repaints."""
        self._progress_want = (fraction, message)
        if not self._progress_timer.isActive():
            self._progress_timer.start()

    def _show_progress(self):
        if self._progress_want is None:
            return
        fraction, message = self._progress_want
        self._progress_want = None
        if int(1000 * fraction) != self.progress.value():
            self.progress.setValue(int(1000 * fraction))
        # the bar is 180 px: the message is cut to its width there (with an ellipsis) and whole in its tooltip
        text = self.progress.fontMetrics().elidedText(message, Qt.ElideRight, self.progress.width() - 8)
        if text != self.progress.format():
            self.progress.setFormat(text)
            self.progress.setToolTip(message)

    def _holder_done(self, token, holder):
        if token != self._holder_token:
            return
        self._end_progress()
        panel = self.panels["RegularityPanel"]
        if isinstance(holder, notes.EstimateComparison):
            panel.set_holder(None, "", estimate=holder)
        else:
            panel.set_holder(holder)
        panel.draw(self.results)

    def _holder_failed(self, token, msg):
        if token != self._holder_token:
            return
        self._end_progress()
        self._holder_token = None
        if msg == "cancelled":
            self._holder_key = None
        elif msg.startswith("ValueError: "):  # the engine's reason, in the window's words
            msg = about_scheme(self.session.scheme_name, self.session.scheme_params, msg[len("ValueError: ") :])
        panel = self.panels["RegularityPanel"]
        panel.set_holder(None, f"regularity: {msg}", can_restart=msg == "cancelled")
        panel.draw(self.results)

    def _end_progress(self):
        if self._job is None:
            self.progress.hide()
            self.cancel_button.hide()

    def cancel_analysis(self):
        running_holder = "holder" in self.runner.jobs
        running_kobbelt = "kobbelt" in self.runner.jobs
        curve = self._job is not None or self._queued is not None
        self.runner.cancel()
        self._queued = None
        self._job = None
        self._end_progress()
        panel = self.panels["RegularityPanel"]
        if running_holder or (panel.holder is None and panel.estimate is None):
            # a finished analysis (the Hölder interval, or a non-linear scheme's estimate) stays
            self._holder_token = self._holder_key = None
            panel.set_holder(None, "regularity: cancelled", can_restart=True)
            if self.results is not None:
                panel.draw(self.results)
        elif running_kobbelt:
            self._holder_key = None  # Kobbelt's verdict line is computed again at the next change
        if curve:  # the last curve stays: said, over the viewport, not to be these
            self.curve_cancelled = True  # settings' (it showed unmarked beside them)
            self._status()
            for name, p in self.panels.items():  # the panels of the last curve, and a new scheme's
                if p.view.outdated or name in CURVE_PANELS:  # that waited for it
                    p.view.mark_outdated(PANEL_CANCELLED)
                elif p.view.image is None and not p.view.message:
                    p.view.show_message(PANEL_CANCELLED)


def _merge(a, b):
    order = ["view", "points", "all"]
    return max(a, b, key=order.index)
