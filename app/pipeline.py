"""One update pipeline: from the session's state to everything the studio and the headless renders
draw.  Results are cached by what they depend on, so a point move recomputes the curve and its measures
but not the scheme's basis function, shrinkage or regularity, and a view change recomputes nothing."""
from __future__ import annotations

import time
from dataclasses import dataclass, field

import numpy as np

from subdivstudio import schemes
from subdivstudio.analysis import basis, curves, shrinkage

#: the paper's colours for k = 0, 2, 4, 8 smoothing stages (Figures 2, 5, 7)
OVERLAY_COLORS = {0: "#000000", 2: "#d62728", 4: "#1f4fd6", 8: "#8c4a1a"}
SMOOTHING_STAGES = 100          # c/sqrt(a) against the number of stages (Figure 10)


@dataclass
class CurveResult:
    Q: np.ndarray
    closed: bool
    kappa: np.ndarray
    kappa_prime: np.ndarray
    arc: np.ndarray
    edges: np.ndarray


@dataclass
class SchemeResult:
    """Analyses that depend on the scheme only (not on the points)."""
    linear: bool
    basis: tuple | None = None                 # (u, phi)
    support: float | None = None
    sigma: dict = field(default_factory=dict)  # tau -> sigma(tau)
    shrinkage: dict | None = None              # n -> array of |lambda_1|^k, k = 0..K
    reason: str = ""                           # why an analysis does not apply


@dataclass
class Results:
    curve: CurveResult | None
    overlays: dict                              # k -> Q
    ratios: np.ndarray | None
    ratios_reason: str
    scheme: SchemeResult
    error: str = ""
    seconds: float = 0.0


def measure(Q, closed) -> CurveResult:
    k = curves.curvature(Q, closed)
    try:
        kp = curves.curvature_derivative(Q, closed)
    except ValueError:
        kp = np.full(len(Q), np.nan)
    return CurveResult(Q, closed, k, kp, curves.arc_length(Q, closed), curves.edge_lengths(Q, closed))


def scheme_analysis(s) -> SchemeResult:
    if not s.linear:
        return SchemeResult(False, reason=f"{s.name} is non-linear: no basis function, mask or symbol")
    out = SchemeResult(True)
    try:
        out.basis = basis.basis_function(s, levels=8)
        out.support = basis.support_width(s)
        out.sigma = {t: basis.effective_support(s, t, levels=8) for t in (0.1, 0.01)}
    except ValueError as exc:
        out.reason = str(exc)
    if hasattr(s, "smoothing_mask"):
        ks = np.arange(0, 21)
        out.shrinkage = {n: shrinkage.subdominant(s, n) ** ks for n in (4, 8, 16)}
    return out


class Pipeline:
    """Computes :class:`Results` for a session, reusing what did not change."""

    def __init__(self):
        self._curve_key = self._scheme_key = self._overlay_key = self._ratio_key = None
        self._curve = self._scheme = None
        self._overlays, self._ratios, self._ratio_reason = {}, None, ""
        self.last_good = None

    def needs_worker(self, session, limit: int = 1_000_000) -> bool:
        """Whether the curve this session asks for is large enough to compute off the GUI thread."""
        try:
            s = schemes.make(session.scheme_name, **session.scheme_params)
            n = s.output_count(len(session.points), session.levels, session.closed)
        except ValueError:
            return False
        return n > limit and self.curve_key(session) != self._curve_key

    @staticmethod
    def scheme_key(session) -> tuple:
        return session.scheme_name, repr(session.scheme_params)

    @classmethod
    def curve_key(cls, session) -> tuple:
        """What the subdivided curve depends on."""
        P = session.points
        return P.tobytes(), P.shape, session.closed, session.levels, cls.scheme_key(session)

    def compute(self, session, panels: bool = True, progress=None, cancel=None) -> Results:
        """Everything the views draw; with ``panels=False`` (during a drag) the panel-only analyses
        (c/sqrt(a) under smoothing) are not recomputed and keep their last value."""
        t0 = time.perf_counter()
        P, closed, levels = session.points, session.closed, session.levels
        name, params = session.scheme_name, session.scheme_params
        error = ""
        try:
            s = schemes.make(name, **params)
        except ValueError as exc:
            return self._failed(str(exc), t0)
        skey = self.scheme_key(session)
        if skey != self._scheme_key:
            self._scheme = scheme_analysis(s)
            self._scheme_key = skey
        ckey = self.curve_key(session)
        if ckey != self._curve_key:
            try:
                Q = s.subdivide(P, levels=levels, closed=closed, progress=progress, cancel=cancel)
                self._curve = measure(Q, closed)
                self._curve_key = ckey
            except ValueError as exc:
                return self._failed(str(exc), t0)
        view = session.view
        okey = (ckey, view.get("overlay_k"))
        if okey != self._overlay_key:
            self._overlays = {}
            if view.get("overlay_k") and "k" in params:
                for k in OVERLAY_COLORS:
                    try:
                        self._overlays[k] = schemes.make(name, **{**params, "k": k}).subdivide(
                            P, levels=levels, closed=closed)
                    except ValueError as exc:
                        error = f"overlay k={k}: {exc}"
            self._overlay_key = okey
        rkey = (P.tobytes(), closed, skey)
        if panels and rkey != self._ratio_key:
            self._ratios, self._ratio_reason = self._smoothing_ratios(s, P, closed)
            self._ratio_key = rkey
        res = Results(self._curve, dict(self._overlays), self._ratios, self._ratio_reason, self._scheme,
                      error, time.perf_counter() - t0)
        self.last_good = res
        return res

    @staticmethod
    def _smoothing_ratios(s, P, closed):
        if not hasattr(s, "S"):
            return None, "c/√a under repeated smoothing needs a scheme with a smoothing stage (L, C, DD, κ)"
        if not closed or P.shape[1] != 2:
            return None, "c/√a needs a closed planar polygon"
        try:
            return curves.smoothing_ratios(P, s, SMOOTHING_STAGES), ""
        except ValueError as exc:
            return None, str(exc)

    def _failed(self, msg, t0) -> Results:
        last = self.last_good
        if last is None:
            return Results(None, {}, None, msg, SchemeResult(False, reason=msg), msg,
                           time.perf_counter() - t0)
        return Results(last.curve, last.overlays, last.ratios, last.ratios_reason, last.scheme, msg,
                       time.perf_counter() - t0)
