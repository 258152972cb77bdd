"""Smoothness of open-polygon limits at their end points: the boundary's own refinement operator.

Kobbelt (1996, after Theorem 6) proves smoothness bounds for closed polygons only and "conjectures that
the differentiability agree in the open and closed polygon case".  The same question applies to the
project's own boundary rules for every family (``docs/boundary-rules.md``).  This module answers it per
scheme with two independent routes:

1. **The end's subdivision matrix** (:func:`end_spectrum`).  A stationary open step is a linear map
   ``M`` (``2n - 1`` or ``2n`` points from ``n``).  Its leading ``p x p`` block ``S_p`` maps the first ``p``
   points of one level to the first ``p`` of the next; when the rows ``0..p-1`` of ``M`` do not depend on
   the points beyond ``p`` (exactly for the local schemes, to an exponentially small *leak* for Kobbelt's
   global ones) the neighbourhood ``[0, p h]`` of the end is invariant and the limit near the end is a
   combination of eigenfunctions ``f(x/2) = lambda f(x)`` of ``S_p``.  This is the eigen-analysis of
   boundary and extraordinary rules (Warren, "Binary subdivision schemes for functions over irregular
   knot sequences", 1995; Zorin, "Smoothness of stationary subdivision on irregular meshes", Constr.
   Approx. 16, 2000, §3): an eigenfunction of eigenvalue ``lambda = 2^(-a)`` is homogeneous,
   ``f(x) = x^a g(log2 x)`` with ``g`` one-periodic, so it is Hölder-``a`` at the end point unless it is
   the monomial ``x^a`` (``a`` an integer, a *polynomial germ*).  The end exponent is therefore the least
   ``-log2 |lambda|`` over the eigenvalues whose eigenvector is not a polynomial sequence
   (:func:`end_exponent`); it bounds the local Hölder exponent at the end point from above, and equals it
   when that eigenvalue's eigenfunction is present in generic data.  On ``(0, eps)`` away from the end
   the limit has the interior (closed) exponent, so the exponent of the limit up to the end is
   ``min(end, interior)`` (:func:`open_vs_closed`).
2. **Decay of differences near the end** (:func:`end_decay`): random data refined by the full open
   scheme (no truncation), the divided differences of order ``d`` over the first ``K`` points at each
   level, scaled by ``h^d``.  The window ``[0, K h]`` shrinks with ``h``, so this is the power iteration
   of the end's operator on the polynomial-free part: its level-to-level rate tends to the end exponent.

Both routes are computed in floating point; nothing here is a proof.  For the local schemes the section
is exact (``leak == 0``) and the spectrum is that of a finite matrix; for Kobbelt's global schemes the
section is a truncation whose leak is reported and whose eigenvalues are compared at two sizes.
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field

import numpy as np

from .linear import require_linear

#: eigenvalues below this modulus are treated as zero (no finite exponent)
ZERO = 1e-10


def _stationary_state(s, n: int):
    _, state = s._step_open(np.eye(n), None)
    return state


def open_step_matrix(s, n: int) -> np.ndarray:
    """The matrix ``M`` of one stationary open step of the linear scheme ``s`` on ``n`` points.

    Column ``j`` is the step applied to the ``j``-th unit vector, in the state an open polygon has after
    its first step (for odd ``k`` the end intervals are then half a spacing, ``docs/boundary-rules.md``).
    """
    require_linear(s, "the open-end analysis")
    state = _stationary_state(s, n)
    M, after = s._step_open(np.eye(n), state)
    if after != state:
        raise ValueError(f"{s.label()}: the open step is not stationary (state {state!r} -> {after!r})")
    return np.asarray(M, dtype=float)


def end_abscissae(s, n: int) -> np.ndarray:
    """Parameter values of the first ``n`` points of a stationary open polygon (end point at 0, unit
    spacing inside): the scheme's own image of linear data, ``2^2 x`` its second level."""
    P = np.c_[np.arange(n + 8, dtype=float), np.zeros(n + 8)]
    Q = s.subdivide(P, levels=2, closed=False)
    return 4.0 * Q[:n, 0]


@dataclass
class EndSpectrum:
    """Eigen-structure of the end's section ``S_p`` (module docstring, route 1)."""

    size: int
    leak: float
    eigenvalues: np.ndarray
    polynomial: list
    exponents: list
    drift: float = float("nan")
    notes: list = field(default_factory=list)

    @property
    def end_exponent(self) -> float:
        """Least ``-log2|lambda|`` over the non-polynomial eigenvalues (inf: the germ is polynomial)."""
        vals = [a for a, poly in zip(self.exponents, self.polynomial) if not poly and math.isfinite(a)]
        return min(vals) if vals else math.inf


def end_spectrum(s, size: int = 40, points: int | None = None, count: int = 12) -> EndSpectrum:
    """The leading eigenvalues of the end's section ``S_p`` (``p = size``) and their classification.

    Parameters
    ----------
    s : Scheme
        A linear scheme (L, C, DD, variational, implicit with a difference-operator alpha, masks refuse
        open polygons).
    size : int
        ``p``: the section's size; the result is compared with ``S_(p + 8)`` (``drift``).
    points : int, optional
        Points of the open polygon whose step matrix is sectioned (default ``3 p + 24``, far enough from
        the other end that the global schemes' influence of it is below rounding).
    count : int
        How many eigenvalues (largest modulus first) are returned.

    Returns
    -------
    EndSpectrum
        ``eigenvalues`` by decreasing modulus, ``polynomial[i]`` whether eigenvalue ``i`` is ``2^-n`` with
        an eigenvector that is a degree-``n`` polynomial sequence (a polynomial germ), ``exponents[i]`` its
        ``-log2|lambda|``, ``leak`` the largest entry of ``M[:p, p:]``.
    """
    p = int(size)
    n = int(points or 3 * p + 24)
    M = open_step_matrix(s, n)
    while np.abs(M[:p, p:]).max() > 1e-12 and p < 120 and points is None:  # global schemes
        p += 20
        n = 3 * p + 24
        M = open_step_matrix(s, n)
    tau = end_abscissae(s, p + 8)
    out = _section(M, p, tau, count)
    wider = _section(open_step_matrix(s, n + 8), p + 8, tau, count)
    k = min(len(out.eigenvalues), len(wider.eigenvalues), 8)
    big = np.abs(out.eigenvalues[:k]) > ZERO
    if big.any():
        out.drift = float(np.abs(np.abs(out.eigenvalues[:k][big]) - np.abs(wider.eigenvalues[:k][big])).max())
    else:
        out.drift = 0.0
    return out


def polynomial_germs(S: np.ndarray, tau: np.ndarray, tol: float, max_degree: int = 16):
    """The eigenvalues of the end's section on polynomial sequences.

    The space ``P_n`` of sequences ``u_i = q(tau_i)``, ``deg q <= n``, is invariant under ``S`` when the
    end rule maps such data to such data (up to the degree its ghosts sample, and beyond in special
    cases).  Returns ``(n, eigenvalues of S on P_n)`` for the largest invariant ``P_n`` (residual
    below ``tol`` on the rows farthest from the section's truncation), or ``(-1, [])``."""
    p = len(S)
    half = p // 2
    best: tuple[int, np.ndarray] = (-1, np.zeros(0))
    for n in range(min(max_degree, half - 2) + 1):
        V = np.vander(tau[:p] / tau[p - 1], n + 1, increasing=True)
        A, *_ = np.linalg.lstsq(V[:half], (S @ V)[:half], rcond=None)
        res = float(np.abs(V[:half] @ A - (S @ V)[:half]).max())
        if res <= tol * float(np.abs(S @ V).max()):
            best = (n, np.linalg.eigvals(A))
    return best


def _section(M: np.ndarray, p: int, tau: np.ndarray, count: int) -> EndSpectrum:
    S = M[:p, :p]
    leak = float(np.abs(M[:p, p:]).max()) if M.shape[1] > p else 0.0
    w = np.linalg.eigvals(S)
    w = w[np.argsort(-np.abs(w), kind="stable")][:count]
    tol = max(1e-9, 1e3 * leak)
    degree, germ = polynomial_germs(S, tau, tol)
    free = [g for g in germ if abs(g) > ZERO]
    poly, expo = [], []
    for lam in w:
        expo.append(-math.log2(abs(lam)) if abs(lam) > ZERO else math.inf)
        near = [i for i, g in enumerate(free) if abs(g - lam) <= 1e3 * tol * max(abs(lam), ZERO)]
        poly.append(bool(near))
        if near:
            free.pop(near[0])
    return EndSpectrum(
        p,
        leak,
        w,
        poly,
        expo,
        notes=[f"polynomial sequences of degree <= {degree} are invariant under the end's section"],
    )


@dataclass
class EndDecay:
    """Power iteration of the open scheme near its end with the polynomial germ removed (route 2)."""

    degree: int
    window: int
    ratios: list
    polynomial_germ: bool = False

    @property
    def estimate(self) -> float:
        """``-log2`` of the geometric mean of the last half of the level-to-level ratios (a complex
        eigenvalue pair makes single ratios oscillate about its modulus); inf for a polynomial germ."""
        r = self.ratios[len(self.ratios) // 2 :]
        if self.polynomial_germ or not r:
            return math.inf
        return -float(np.mean(np.log2(r)))

    @property
    def spread(self) -> float:
        """Difference of the estimate from the first and from the second half of those ratios."""
        r = self.ratios[len(self.ratios) // 2 :]
        if self.polynomial_germ or len(r) < 4:
            return math.nan
        a, b = r[: len(r) // 2], r[len(r) // 2 :]
        return float(abs(np.mean(np.log2(a)) - np.mean(np.log2(b))))


def end_decay(s, degree: int, levels: int = 40, window: int = 40, seed: int = 1) -> EndDecay:
    """Route 2 of the module docstring, through the scheme's own open step (no matrix, no truncation of
    the operator): random data on ``3 window`` points; at each level one stationary open step, the first
    ``3 window`` points kept (the far end's influence on the first ``window`` is nil for the local schemes
    and below rounding for the global ones), the least-squares polynomial of degree ``degree`` on the
    first ``window`` points removed, and the data rescaled.  The ratio of the remainder's size between
    levels tends to the modulus of the largest non-polynomial eigenvalue of the end's operator."""
    require_linear(s, "the open-end analysis")
    n = 3 * int(window)
    state = _stationary_state(s, n)
    tau = end_abscissae(s, n)
    V = np.vander(tau / tau[window - 1], degree + 1, increasing=True)
    rng = np.random.default_rng(seed)
    F = rng.standard_normal((n, 1))
    ratios: list = []

    def deflate(G):
        c, *_ = np.linalg.lstsq(V[:window], G[:window, 0], rcond=None)
        G = G - (V @ c)[:, None]
        return G, float(np.abs(G[:window, 0]).max())

    F, size = deflate(F)
    for _ in range(levels):
        F = F / size
        G, _ = s._step_open(F, state)
        F, size = deflate(np.asarray(G[:n], dtype=float))
        ratios.append(size)
        if size <= 1e-11:  # nothing but the polynomial germ: the remainder is rounding
            return EndDecay(degree, window, ratios, polynomial_germ=True)
    return EndDecay(degree, window, ratios)


def interior_exponent(s):
    """The closed-polygon (bi-infinite) Hölder exponent of ``s`` as ``(lower, upper, how)``: Kobbelt's
    ``E_k`` from the true symbol (:func:`analysis.transfer.holder_ek`), every other linear scheme from
    :func:`analysis.regularity.holder`."""
    if s.name == "variational" and s.params.get("window") is None:
        from .transfer import holder_ek

        h = holder_ek(int(s.params["order"]))
        return h.lower, h.upper, h.label
    from .regularity import holder

    h = holder(s)
    return h.lower, h.upper, h.method


AGREES, ROUGHER_EXPONENT, ROUGHER_CLASS = ("agrees", "same class, smaller exponent at the end", "rougher at the end")


def continuity_class(alpha: float) -> float:
    """C^n guaranteed by a Hölder exponent ``alpha`` (n = ceil(alpha) - 1; inf stays inf)."""
    return math.inf if math.isinf(alpha) else int(math.ceil(alpha - 1e-9)) - 1


def open_vs_closed(s) -> dict:
    """Kobbelt's question for one scheme: the end exponent (both routes), the interior exponent, the
    exponent of the open limit up to its end (``min``), and the verdict (module docstring).

    Returns a dict (JSON-ready; ``inf`` as the string ``"inf"`` is left to the caller)."""
    sp = end_spectrum(s)
    degree = max([round(a) for a, p in zip(sp.exponents, sp.polynomial) if p], default=0)
    dec = end_decay(s, degree=degree)
    lo, hi, how = interior_exponent(s)
    end = sp.end_exponent
    up_to_end = min(end, lo)
    if end >= lo - 1e-9:
        verdict = AGREES
    elif continuity_class(end) >= continuity_class(lo):
        verdict = ROUGHER_EXPONENT
    else:
        verdict = ROUGHER_CLASS
    return {
        "scheme": s.label(),
        "name": s.name,
        "params": dict(s.params),
        "interior_lower": lo,
        "interior_upper": hi,
        "interior_method": how,
        "interior_class": continuity_class(lo),
        "end_exponent": end,
        "end_class": continuity_class(min(end, lo)),
        "end_exponent_decay": dec.estimate,
        "decay_spread": dec.spread,
        "eigenvalues": [abs(complex(e)) for e in sp.eigenvalues[:8]],
        "polynomial": list(sp.polynomial[:8]),
        "section": sp.size,
        "leak": sp.leak,
        "drift": sp.drift,
        "open_exponent": up_to_end,
        "verdict": verdict,
        "status": (
            "interior: "
            + how
            + "; end: measured (floating-point eigenvalues of the "
            + ("exact section" if sp.leak == 0 else f"section truncated at leak {sp.leak:.1e}")
            + ", cross-checked by the decay of differences)"
        ),
    }
