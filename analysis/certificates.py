"""Proof-grade Hölder intervals for the generalized LR paper's Table 1 (C-schemes) and the DD schemes:
the invariant polytope of :mod:`analysis.jsr`, found in floating point, re-checked in exact rational
arithmetic.

With r(z) the factored symbol in exact Fractions and T_0, T_1 its difference matrices (exact):

- lower bound: the characteristic polynomial of T_0 (exact) changes sign on [l, h] around the float
  spectral radius, so T_0 has a real eigenvalue >= l and JSR >= rho(T_0) >= l;
- upper bound: the polytope's vertices x_j in exact Fractions (the leading eigenvector improved by exact
  inverse iteration, then its images T_e x / mu, mu a rational near rho), and a rational u slightly above rho;
  for every vertex and every T_e, ``T_e x_j / u = sum_i lambda_i x_i`` with ``sum |lambda_i| <= 1``, where
  lambda solves a square rational system on the LP's basis (exact).  Then the Minkowski norm of
  absconv{x_j} (a norm when the x_j span R^N) has ||T_e|| <= u, so JSR <= u.

The Hölder interval is [m - log2 u, m - log2 l] (log2 outward-rounded).  It is labelled "verified in
exact arithmetic" only when both checks pass (otherwise the interval is the floating-point one).  The
polytopes are very thin in some directions (singular values down to 1e-15 of the largest, along
e_0 -+ e_N, where the tiny end coefficients of r act), so the LPs run in whitened coordinates computed in
exact arithmetic; only their choice of basis matters, the exact solve decides.  A J-symmetric quadratic
form (ellipsoid, T_1 = J T_0 J) does not close here: alternating projections stall 0.1-1 % above rho(T_0).
"""
from __future__ import annotations

import math
from dataclasses import dataclass
from fractions import Fraction

import numpy as np
from scipy.optimize import linprog

from . import exact
from .jsr import product_bounds


def exact_factored(s):
    """(m, r) with r as exact Fractions (lowest power first)."""
    if hasattr(s, "exact_factored_coefficients"):
        m, q, _ = s.exact_factored_coefficients()
        return m, [Fraction(x) for x in q]
    raise ValueError(f"{s!r}: exact certificates need a scheme with a rational mask (L, C, DD, mask)")


def exact_difference_matrices(r) -> list:
    """T_e[i][j] = r_(2i - j + e) in Fractions (analysis.regularity.difference_matrices, exact)."""
    N = max(len(r) - 1, 1)
    out = []
    for e in (0, 1):
        out.append([[r[2 * i - j + e] if 0 <= 2 * i - j + e < len(r) else Fraction(0) for j in range(N)]
                    for i in range(N)])
    return out


def _solve_exact(A, b):
    """Solve the square rational system A x = b (Gaussian elimination); None if singular."""
    n = len(A)
    M = [list(A[i]) + [b[i]] for i in range(n)]
    for c in range(n):
        p = next((i for i in range(c, n) if M[i][c] != 0), None)
        if p is None:
            return None
        M[c], M[p] = M[p], M[c]
        for i in range(n):
            if i != c and M[i][c] != 0:
                f = M[i][c] / M[c][c]
                M[i] = [x - f * y for x, y in zip(M[i], M[c])]
    return [M[i][n] / M[i][i] for i in range(n)]


class _WhitenedLP:
    """The polytope norm min sum |lambda| s.t. V lambda = y, solved in whitened coordinates: a linear map
    G (float entries, applied in exact arithmetic) with G V well conditioned, refined so that even
    directions in which the polytope is 1e-30 thin are resolved.  Exact vertices X (Fractions)."""

    def __init__(self, X):
        self.X = X
        N = len(X[0])
        G = [[Fraction(int(i == j)) for j in range(N)] for i in range(N)]
        for _ in range(6):                 # each round gains up to ~1e15 in conditioning
            GV = np.array([[float(sum(g * x for g, x in zip(row, col))) for col in X] for row in G])
            U, sv, _ = np.linalg.svd(GV, full_matrices=False)
            if sv[-1] <= 0 or sv[-1] > 1e-6 * sv[0]:
                break
            step = [[exact.fr(float(v)) for v in row] for row in (U / sv).T]
            G = exact.matmul(step, G)
        self.G = G
        self.Wt = np.array([[float(sum(g * x for g, x in zip(row, col))) for col in X] for row in G])

    def solve(self, y):
        M = len(self.X)
        b = np.array([float(sum(g * t for g, t in zip(row, y))) for row in self.G])
        res = linprog(np.ones(2 * M), A_eq=np.hstack([self.Wt, -self.Wt]), b_eq=b, bounds=(0, None),
                      method="highs")
        return (res.x[:M] - res.x[M:], float(res.fun)) if res.status == 0 else (None, np.inf)


def _basis_containing(V: np.ndarray, support: list) -> list | None:
    """N linearly independent columns of V including ``support`` (greedy, float rank test)."""
    N = V.shape[0]
    chosen = []
    for j in list(support) + [j for j in range(V.shape[1]) if j not in support]:
        trial = chosen + [j]
        if np.linalg.matrix_rank(V[:, trial], tol=1e-10 * np.abs(V).max()) == len(trial):
            chosen = trial
        if len(chosen) == N:
            return chosen
    return None


def polytope_upper_bound(Te, V: np.ndarray, u: Fraction) -> tuple[bool, str]:
    """Exact check that the absolute convex hull of the columns of V (rounded to rationals) is mapped
    into itself by every T_e / u (see the module docstring)."""
    if isinstance(V, np.ndarray):
        X = [[exact.fr(float(V[i, j])) for i in range(V.shape[0])] for j in range(V.shape[1])]
    else:
        X = [list(x) for x in V]                                                # exact vertices
    Vf = np.array([[float(x) for x in col] for col in X]).T
    N, M = Vf.shape
    if M < N or np.linalg.matrix_rank(Vf, tol=0) < N:
        return False, f"the polytope spans fewer than {N} dimensions"
    lp = _WhitenedLP(X)
    for e, T in enumerate(Te):
        for j, x in enumerate(X):
            y = [sum(T[i][l] * x[l] for l in range(N)) / u for i in range(N)]
            lam, _ = lp.solve(y)
            if lam is None:
                return False, f"LP failed for vertex {j}, T_{e}"
            support = [i for i in np.argsort(-np.abs(lam)) if abs(lam[i]) > 1e-13][:N]
            B = _basis_containing(lp.Wt, support)
            if B is None:
                return False, "no basis"
            sol = _solve_exact([[X[b][i] for b in B] for i in range(N)], y)
            if sol is None or sum(abs(t) for t in sol) > 1:
                return False, f"T_{e} x_{j} / u is not inside the polytope in exact arithmetic"
    return True, f"{M} vertices in dimension {N}"


BITS = 256      # vertices are kept as dyadic rationals with this many fractional bits (error 1e-77)


def _dyadic(x: Fraction, bits: int = BITS) -> Fraction:
    """x rounded to a multiple of 2^-bits: any rational vertex is valid, and short ones keep the exact
    arithmetic fast; 2^-256 is far below the polytopes' thinnest direction (~1e-30)."""
    return Fraction(round(x * (1 << bits)), 1 << bits)


def _exact_eigenvector(P, Pf: np.ndarray):
    """The leading eigenvector of the rational matrix P: the float one, improved by three steps of inverse
    iteration in exact arithmetic (the polytopes are extremely thin in some directions, so the seed must
    be accurate far beyond double precision), scaled to max |x| = 1."""
    w, X = np.linalg.eig(Pf)
    i = int(np.argmax(np.abs(w)))
    mu = exact.fr(float(w[i].real))
    v0 = [exact.fr(float(x)) for x in np.real(X[:, i])]
    n = len(P)
    A = [[P[r][c] - (mu if r == c else 0) for c in range(n)] for r in range(n)]
    v = v0
    for _ in range(3):             # each step multiplies the error by |rho - mu| / |lambda_2 - mu| ~ 1e-16
        v = _solve_exact(A, v) or v
        scale = max(v, key=abs)
        v = [_dyadic(x / scale) for x in v]
    return v


def exact_polytope(Te, words, mu: Fraction, max_vertices: int = 150, tol: float = 1e-10):
    """Vertices (exact Fractions) of the invariant polytope of {T_e / mu}: seeded with the exact leading
    eigenvectors of the products in ``words`` and their cyclic images, grown by the images that a float LP
    finds outside (Guglielmi-Protasov, as analysis.jsr.invariant_polytope, but with exact vertices so
    that thin directions carry no rounding).  None if it does not close within max_vertices."""
    N = len(Te[0])
    seeds = []
    for word in words:
        P = [[Fraction(int(r == c)) for c in range(N)] for r in range(N)]
        for e in word:
            P = exact.matmul(Te[e], P)
        x = _exact_eigenvector(P, np.array(P, dtype=float))
        seeds.append(x)
        for e in word[:-1]:
            x = [_dyadic(sum(Te[e][i][l] * x[l] for l in range(N)) / mu) for i in range(N)]
            seeds.append(x)
    verts = list(seeds)
    frontier = list(seeds)
    lp = None
    while frontier:
        new = []
        for x in frontier:
            for T in Te:
                y = [sum(T[i][l] * x[l] for l in range(N)) / mu for i in range(N)]
                if len(verts) >= N and lp is None:
                    lp = _WhitenedLP(verts)
                if lp is None or lp.solve(y)[1] > 1 + tol:
                    lp = None                                   # rebuilt with the new vertex
                    y = [_dyadic(t) for t in y]
                    verts.append(y)
                    new.append(y)
                    if len(verts) > max_vertices:
                        return None
        frontier = new
    return verts


def spectral_lower_bound(T0, rho: float, rel: float = 1e-12) -> Fraction | None:
    """A rational l <= rho(T0): a sign change of det(x I - T0) on [l, h] around the float value."""
    p = exact.charpoly(T0)
    for r in (rel, rel * 100, rel * 1e4):
        lo, hi = exact.fr(rho * (1 - r)), exact.fr(rho * (1 + r))
        if exact.root_below(p, lo, hi):
            return lo
    return None


@dataclass
class Certificate:
    """A Hölder interval of a linear scheme, verified in exact arithmetic or not (:func:`certify`).

    Attributes
    ----------
    lower, upper : float
        The interval ``[m - log2 u, m - log2 l]``, log2 rounded outward.
    verified : bool
        Both the lower and the upper bound on the joint spectral radius were checked in exact rational
        arithmetic; otherwise the interval is the floating-point one.
    m : int
        Number of factors (1+z)/2 of the symbol.
    note : str
        Why the interval is not verified, or how it was.
    """
    lower: float
    upper: float
    verified: bool
    m: int
    note: str

    @property
    def width(self) -> float:
        return self.upper - self.lower

    @property
    def label(self) -> str:
        return "verified in exact arithmetic" if self.verified else "floating point (not verified)"

    def as_dict(self) -> dict:
        return {"lower": self.lower, "upper": self.upper, "width": self.width, "verified": self.verified,
                "certificate": self.label, "m": self.m, "note": self.note}


def certify(s, deltas=(1e-10, 3e-10, 6e-10), max_dimension: int = 20) -> Certificate:
    """Exact-arithmetic Hölder interval of a linear scheme with a rational mask (generalized LR paper, Table 1).

    The invariant polytope of :func:`subdivstudio.analysis.jsr.invariant_polytope`, found in floating point, is
    re-checked with exact solves, and a sign change of the characteristic polynomial of T_0 bounds its
    spectral radius from below (see the module docstring).

    Parameters
    ----------
    s : Scheme
        A linear scheme whose mask is rational (L, C, DD, a mask).
    deltas : tuple of float, default (1e-10, 3e-10, 6e-10)
        Relative margins above the spectral radius tried for the polytope's rational bound u.
    max_dimension : int, default 20
        Largest difference matrices attempted.

    Returns
    -------
    Certificate
        For the C-schemes k = 0..4 intervals of width about 1.5e-10 around Table 1's upper bounds.

    Raises
    ------
    ValueError
        For a non-linear scheme or a global variational one (its mask is not finite).
    """
    m, r = exact_factored(s)
    Te = exact_difference_matrices(r)
    Tf = [np.array([[float(x) for x in row] for row in T]) for T in Te]
    if len(r) <= 2:
        val = m - math.log2(abs(float(r[0]))) if len(r) == 1 else None
        if val is not None:
            return Certificate(val, val, True, m, "r is a constant")
    pb = product_bounds(Tf, max_len=6)
    if pb.word != (0,):
        return Certificate(m - math.log2(pb.rho_high), m - math.log2(pb.rho_low), False, m,
                           f"the best product is {pb.word}, not T_0: no exact certificate here")
    rho = pb.rho_low
    if len(Tf[0]) > max_dimension:
        return Certificate(m - math.log2(pb.rho_high), m - math.log2(rho), False, m,
                           f"dimension {len(Tf[0])} is above {max_dimension}: no exact check attempted")
    lo = spectral_lower_bound(Te[0], rho)
    words = pb.ties or [pb.word]
    ok, note, u = False, "", None
    verts = exact_polytope(Te, words, exact.fr(rho))
    if verts is None:
        note = "no invariant polytope with exact vertices within 150 vertices"
    else:
        for d in deltas:
            u = exact.fr(rho * (1 + d))
            ok, note = polytope_upper_bound(Te, verts, u)
            if ok:
                break
    upper_rho = u if ok else None
    hi = m - exact.log2_bounds(lo)[0] if lo is not None else m - math.log2(rho)
    low = m - exact.log2_bounds(upper_rho)[1] if upper_rho is not None else m - math.log2(rho)
    return Certificate(low, hi, bool(ok and lo is not None), m, note)
