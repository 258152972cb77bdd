"""One update pipeline: from the session's state to everything the studio and the headless renders
draw.  Results are cached by what they depend on, so a point move recomputes the curve and its measures
but not the scheme's basis function, shrinkage or regularity, and a view change recomputes nothing.

The views draw a decimated copy of a big curve (``Results.drawn``, at most a few points per pixel,
curvature extremes and ends kept: app.decimate) while ``Results.curve`` stays the full data.  The studio
runs ``compute`` off the GUI thread on a :class:`Request` (a snapshot of the session) for big curves."""

from __future__ import annotations

import copy
import threading
import time
from dataclasses import dataclass, field, replace

import numpy as np

from subdivstudio import schemes
from subdivstudio.analysis import basis, curves, shrinkage, space_curves
from . import colouring, scheme_kinds
from .decimate import minmax_indices
from .origin import origin_index
from .messages import explain
from .plots import edge_statistics

#: the paper's colours for k = 0, 2, 4, 8 smoothing stages (Figures 2, 5, 7)
OVERLAY_COLORS = {0: "#000000", 2: "#d62728", 4: "#1f4fd6", 8: "#8c4a1a"}
SMOOTHING_STAGES = 100  # c/sqrt(a) against the number of stages (Figure 10)
VIEW_BUDGET = 60000  # points drawn in the viewport unless the caller says how many fit
PLOT_BUDGET = 4000  # points per series in a panel (a panel is a few hundred pixels wide)


@dataclass
class CurveResult:
    Q: np.ndarray
    closed: bool
    kappa: np.ndarray
    kappa_prime: np.ndarray
    arc: np.ndarray
    edges: np.ndarray
    index: np.ndarray | None = None  # for a decimated copy: which samples of the full curve
    edge_index: np.ndarray | None = None  # ... and which edges
    kappa_range: tuple | None = None  # (min, max) of the full curve's finite curvature
    kp_limits: tuple | None = None  # y-limits of kappa' from the full data
    edge_hist: tuple | None = None  # (counts, bin edges, statistics) of the full edge lengths
    point_edges: np.ndarray | None = None  # for a decimated copy: the full curve's edge leaving each sample
    colour_ranges: dict | None = None  # quantity -> app.colouring.ranges of the full curve
    tau: np.ndarray | None = None  # space curves: torsion (analysis.curves.torsion)
    tau_bad: np.ndarray | None = None  # ... and where it is ill-conditioned (interpolated there)
    tau_range: tuple | None = None  # (min, max) of the full curve's torsion

    @property
    def n(self) -> int:
        return len(self.Q) if self.index is None else int(self.index[-1]) + 1


@dataclass
class SchemeResult:
    """Analyses that depend on the scheme only (not on the points)."""

    linear: bool
    basis: tuple | None = None  # (u, phi)
    support: float | None = None
    sigma: dict = field(default_factory=dict)  # tau -> sigma(tau)
    shrinkage: dict | None = None  # n -> array of |lambda_1|^k, k = 0..K
    reason: str = ""  # why an analysis does not apply
    basis_note: str = ""  # whose basis ``basis`` is, when not the scheme's own
    pending: bool = False  # being computed (off the GUI thread)


class Sweep:
    """Normalized c/sqrt(a) under 0..SMOOTHING_STAGES smoothing stages of one polygon (Figure 10), computed
    on first use by whichever thread asks first, then kept (thread-safe).  In the studio that is the ratio
    panel's render thread: the sweep is 100 stages of small numpy calls, which would otherwise run on the
    GUI thread at the end of every drag and scheme change."""

    def __init__(self, compute=None, values=None, reason: str = ""):
        self._compute, self._out, self._lock = compute, (values, reason), threading.Lock()

    def result(self) -> tuple:
        """(ratios or None, the reason when None)."""
        with self._lock:
            if self._compute is not None:
                self._out, self._compute = self._compute(), None
            return self._out


@dataclass
class Results:
    curve: CurveResult | None
    overlays: dict  # k -> Q
    sweep: Sweep  # c/sqrt(a) under smoothing: ``ratios``, ``ratios_reason``
    scheme: SchemeResult
    error: str = ""
    seconds: float = 0.0
    drawn: CurveResult | None = None  # what the viewport draws of ``curve``
    plotted: CurveResult | None = None  # what the panels plot of ``curve``
    stale: bool = False  # ``curve`` is the last good one, not this state's
    scheme_stale: bool = False  # ``scheme`` too (the scheme itself failed)

    def __post_init__(self):
        if self.drawn is None:
            self.drawn = self.curve
        if self.plotted is None:
            self.plotted = self.curve

    @property
    def ratios(self) -> np.ndarray | None:
        return self.sweep.result()[0]

    @property
    def ratios_reason(self) -> str:
        return self.sweep.result()[1]


@dataclass(frozen=True)
class Request:
    """A snapshot of what the pipeline reads from a session (safe to hand to another thread)."""

    points: np.ndarray
    closed: bool
    levels: int
    scheme_name: str
    scheme_params: dict
    view: dict

    @classmethod
    def of(cls, session) -> Request:
        return cls(
            session.points, session.closed, session.levels, session.scheme_name, session.scheme_params, session.view
        )


def measure(Q, closed, origin: float = 0.0) -> CurveResult:
    """κ, κ′, arc length and edge lengths of the refined polygon ``Q``.  ``origin`` (a closed curve's
    fractional index of control point 0's limit point, app.origin): the polygon is rolled to begin at the
    sample at or before it and the arc length is measured from it, so that every scheme's s = 0 is the
    same point of the curve (docs/conventions.md)."""
    shift = 0.0
    if closed and origin and len(Q):
        r = int(np.floor(origin)) % len(Q)
        shift = float(origin) - np.floor(origin)
        Q = np.roll(Q, -r, axis=0) if r else Q
    k, kp, arc, edges = curves.curve_measures(Q, closed=closed)  # each once (κ' shares κ and the edges)
    if kp is None:
        kp = np.full(len(Q), np.nan)
    if shift and len(edges):
        arc = arc - shift * edges[0]
    c = CurveResult(Q, closed, k, kp, arc, edges)
    if Q.shape[1] == 3:
        c.tau, c.tau_bad = space_curves.torsion_with_mask(Q, closed=closed)
    return c


def kappa_range(kappa) -> tuple:
    """The range the curvature colours span: the curve's finite min and max (widened when flat)."""
    k = kappa[np.isfinite(kappa)]
    if k.size == 0:
        return (-1.0, 1.0)
    lo, hi = float(k.min()), float(k.max())
    if hi - lo < 1e-9 * max(1.0, abs(lo), abs(hi)):
        lo, hi = lo - 0.5, hi + 0.5
    return lo, hi


def _kp_limits(kp):
    finite = kp[np.isfinite(kp)]
    if not finite.size:
        return None
    lo, hi = np.percentile(finite, [0.5, 99.5])
    pad = 0.1 * (hi - lo + 1e-12)
    return float(lo - pad), float(hi + pad)


def edge_bins(edges, bins: int = 40):
    """(counts, bin edges) of the edge lengths: 40 bins over their range; fewer when the range holds
    fewer distinct floats (edges near 5e-324, the smallest subnormal: numpy's "too many bins for data
    range"), down to one bin of every edge."""
    edges = np.asarray(edges, dtype=float)
    for k in (bins, 8, 1):
        try:
            counts, b = np.histogram(edges, bins=k)
        except ValueError:
            continue
        if np.all(np.diff(b) > 0):
            return counts, b
    lo = float(edges.min()) if len(edges) else 0.0
    return np.array([len(edges)]), np.array([lo, np.nextafter(lo, np.inf)])


def decimated(c: CurveResult, view_budget: int, plot_budget: int = PLOT_BUDGET):
    """(drawn, plotted): copies of ``c`` for the viewport and for the panels (app.decimate)."""
    rng, kpl = kappa_range(c.kappa), _kp_limits(c.kappa_prime)
    n = len(c.Q)
    extra = [] if c.tau is None else [c.tau]  # torsion's extremes kept too
    iv = minmax_indices(n, [c.kappa, *extra], view_budget)
    ip = minmax_indices(n, [c.kappa, c.kappa_prime, *extra], plot_budget)
    ie = minmax_indices(len(c.edges), [c.edges], plot_budget)

    hist = (*edge_bins(c.edges), edge_statistics(c.edges))

    full = {
        q: colouring.ranges(colouring.point_values(c.kappa, c.kappa_prime, c.edges, c.closed, q))
        for q in colouring.QUANTITIES
    }
    trng = None if c.tau is None else kappa_range(c.tau)

    def take(i):
        pe = c.edges[np.minimum(i, len(c.edges) - 1)] if len(c.edges) else np.zeros(len(i))
        return CurveResult(
            c.Q[i],
            c.closed,
            c.kappa[i],
            c.kappa_prime[i],
            c.arc[i],
            c.edges[ie],
            i,
            ie,
            rng,
            kpl,
            hist,
            pe,
            full,
            None if c.tau is None else c.tau[i],
            None if c.tau_bad is None else c.tau_bad[i],
            trng,
        )

    return take(iv), take(ip)


def collinear_scheme(s):
    """The linear scheme a non-linear one is on collinear data (S_κ is exactly S_L there, docs/architecture.md), or
    None."""
    return schemes.make("L", **s.params) if s.name == "kappa" else None


def _basis_of(out: SchemeResult, s) -> SchemeResult:
    try:
        out.basis = basis.basis_function(s, levels=8)
        out.support = basis.support_width(s)
        out.sigma = {t: basis.effective_support(s, t, levels=8) for t in (0.1, 0.01)}
    except ValueError as exc:
        out.reason = str(exc)
    return out


def scheme_analysis(s) -> SchemeResult:
    if not s.linear:
        out = SchemeResult(False, reason=f"{s.name} is non-linear: no basis function, mask or symbol")
        lin = collinear_scheme(s)
        if lin is not None:  # labelled: the basis of the linear scheme it is on collinear data
            out.basis_note = f"on collinear data S_κ = S_L: basis of the L-scheme, k={lin.params['k']}"
            _basis_of(out, lin)
        return out
    if scheme_kinds.beyond_binary(s):  # arity m != 2, non-stationary (app.scheme_kinds)
        return scheme_kinds.basis_of(SchemeResult(True), s)
    out = _basis_of(SchemeResult(True), s)
    if hasattr(s, "smoothing_mask"):
        ks = np.arange(0, 21)
        out.shrinkage = {n: shrinkage.subdominant(s, n) ** ks for n in (4, 8, 16)}
    return out


#: coordinates the viewport can draw: VTK's camera and clipping arithmetic squares distances, so sizes
#: and positions must stay within 1e+-150 (the engine itself works from 1e-300 to 1e300)
DRAWABLE = (1e-150, 1e150)


def check_drawable(P) -> None:
    """ValueError when the points' size or position is outside what the viewport can draw correctly."""
    P = np.asarray(P, dtype=float)
    if P.size == 0:
        return
    top = float(np.abs(P).max())
    with np.errstate(over="ignore"):
        extent = float(np.max(np.max(P, axis=0) - np.min(P, axis=0)))
    if not np.isfinite(extent):  # beyond the floats: halved first (halving first would make 5e-324 zero)
        extent = float(np.max(np.max(P, axis=0) / 2 - np.min(P, axis=0) / 2)) * 2
    if top > DRAWABLE[1] or (0 < extent < DRAWABLE[0]):
        raise ValueError(
            f"the viewport cannot draw points of size {extent:.3g} at up to {top:.3g}: "
            f"it draws coordinates up to {DRAWABLE[1]:g} and sizes from {DRAWABLE[0]:g} "
            "(scale the points; the engine and `subdiv refine` work from 1e-300 to 1e300)"
        )


class Pipeline:
    """Computes :class:`Results` for a session, reusing what did not change."""

    def __init__(self):
        self._curve_key = self._scheme_key = self._overlay_key = self._ratio_key = self._drawn_key = None
        self._curve = self._scheme = None
        self._drawn = (None, None)
        self._overlays, self._sweep = {}, Sweep()
        self.last_good = None

    def fork(self) -> Pipeline:
        """A copy with the same caches, for a computation on another thread (arrays are never mutated,
        so sharing them is safe); the GUI thread adopts it when its result is still wanted."""
        return copy.copy(self)

    def output_count(self, session) -> int:
        try:
            s = schemes.make(session.scheme_name, **session.scheme_params)
            return s.output_count(len(session.points), session.levels, session.closed)
        except ValueError:
            return 0

    def curve_cached(self, session) -> bool:
        return self.curve_key(session) == self._curve_key

    def scheme_cached(self, session) -> bool:
        return self.scheme_key(session) == self._scheme_key

    def is_cached(self, session, budget=VIEW_BUDGET) -> bool:
        """Whether ``compute`` would reuse everything heavy (curve, drawn copies, overlays)."""
        ckey = self.curve_key(session)
        return (
            ckey == self._curve_key
            and (ckey, int(budget)) == self._drawn_key
            and (ckey, session.view.get("overlay_k"), int(budget)) == self._overlay_key
        )

    def adopt_scheme(self, other: Pipeline) -> None:
        """Take ``other``'s scheme analysis (the GUI side installs it; forks never compute one)."""
        self._scheme_key, self._scheme = other._scheme_key, other._scheme

    def needs_worker(self, session, limit: int = 1_000_000) -> bool:
        """Whether the curve this session asks for is large enough to compute off the GUI thread."""
        return self.output_count(session) > limit and not self.curve_cached(session)

    def set_scheme_result(self, key, result: SchemeResult) -> None:
        self._scheme_key, self._scheme = key, result

    @staticmethod
    def scheme_key(session) -> tuple:
        return session.scheme_name, repr(session.scheme_params)

    @classmethod
    def curve_key(cls, session) -> tuple:
        """What the subdivided curve depends on."""
        P = session.points
        return P.tobytes(), P.shape, session.closed, session.levels, cls.scheme_key(session)

    def compute(
        self, session, panels: bool = True, progress=None, cancel=None, budget=VIEW_BUDGET, scheme: bool = True
    ) -> Results:
        """Everything the views draw; with ``scheme=False`` a scheme analysis that is not cached is left
        ``pending`` (the caller computes it elsewhere).  ``panels`` is accepted for the callers and no
        longer skips anything: the c/sqrt(a) sweep (Figure 10) is a lazy :class:`Sweep` of this polygon,
        made for every change (a closure, no arithmetic) and computed by whoever reads it first.  With
        ``panels=False`` skipping it, the ratio panel drawn when the pointer rests mid-drag showed the
        polygon from before the drag."""
        t0 = time.perf_counter()
        P, closed, levels = session.points, session.closed, session.levels
        name, params = session.scheme_name, session.scheme_params
        error = ""
        try:
            s = schemes.make(name, **params)
        except ValueError as exc:
            return self._failed(explain(session, str(exc)), t0)
        skey = self.scheme_key(session)
        if skey != self._scheme_key:
            if scheme:
                self.set_scheme_result(skey, scheme_analysis(s))
                sres = self._scheme
            else:
                sres = SchemeResult(s.linear, reason="computing…", pending=True)
        else:
            sres = self._scheme
        try:
            check_drawable(P)  # the studio says so, as `subdiv render` does, instead of a blank viewport
        except ValueError as exc:
            return self._failed(str(exc), t0, sres)
        ckey = self.curve_key(session)
        if ckey != self._curve_key:
            try:
                Q = s.subdivide(P, levels=levels, closed=closed, progress=progress, cancel=cancel)
                self._curve = measure(Q, closed, origin_index(name, params, levels, closed, len(Q)))
                self._curve_key = ckey
            except ValueError as exc:
                return self._failed(explain(session, str(exc)), t0, sres)
        dkey = (ckey, int(budget))
        if dkey != self._drawn_key:
            self._drawn = decimated(self._curve, int(budget))
            self._drawn_key = dkey
        view = session.view
        okey = (ckey, view.get("overlay_k"), int(budget))
        if okey != self._overlay_key:
            self._overlays = {}
            if view.get("overlay_k") and "k" in params:
                for k in OVERLAY_COLORS:
                    try:
                        Qk = schemes.make(name, **{**params, "k": k}).subdivide(
                            P, levels=levels, closed=closed, cancel=cancel
                        )
                        self._overlays[k] = Qk[minmax_indices(len(Qk), [], int(budget))]
                    except ValueError as exc:
                        error = f"overlay k={k}: {explain(session, str(exc))}"
            self._overlay_key = okey
        rkey = (P.tobytes(), closed, skey)
        if rkey != self._ratio_key:
            self._sweep = self._smoothing_sweep(s, P.copy(), closed)
            self._ratio_key = rkey
        res = Results(
            self._curve, dict(self._overlays), self._sweep, sres, error, time.perf_counter() - t0, *self._drawn
        )
        self.last_good = res
        return res

    @staticmethod
    def _smoothing_sweep(s, P, closed) -> Sweep:
        if not hasattr(s, "S"):
            return Sweep(reason="c/√a under repeated smoothing needs a scheme with a smoothing stage (L, C, DD, κ)")
        if not closed or P.shape[1] != 2:
            return Sweep(reason="c/√a needs a closed planar polygon")

        def sweep():
            try:
                return curves.smoothing_ratios(P, s, SMOOTHING_STAGES), ""
            except ValueError as exc:
                return None, str(exc)
            except Exception as exc:  # noqa: BLE001 - said in the panel (it runs on its render thread)
                return None, f"c/√a could not be computed ({type(exc).__name__}: {exc})"

        return Sweep(sweep)

    def _failed(self, msg, t0, scheme_result=None) -> Results:
        last = self.last_good
        if last is None:
            return Results(
                None,
                {},
                Sweep(reason=msg),
                scheme_result or SchemeResult(False, reason=msg),
                msg,
                time.perf_counter() - t0,
                stale=True,
                scheme_stale=scheme_result is None,
            )
        return replace(
            last,
            error=msg,
            seconds=time.perf_counter() - t0,
            stale=True,
            scheme=scheme_result or last.scheme,
            scheme_stale=scheme_result is None,
        )
