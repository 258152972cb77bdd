"""Joint spectral radius of a pair of matrices: bounds from products and an invariant-polytope certificate
(Guglielmi & Protasov, "Exact computation of joint spectral characteristics of linear operators", 2013).

For the difference-scheme matrices of a subdivision symbol, rho = JSR{T0, T1} gives the Hölder exponent
m - log2 rho (Rioul 1992; generalized LR paper, Section 4.3)."""
from __future__ import annotations

from dataclasses import dataclass, field

import numpy as np
from scipy.optimize import linprog

from .progress import check, report


def spectral_radius(M: np.ndarray) -> float:
    return float(np.max(np.abs(np.linalg.eigvals(M)))) if M.size else 0.0


def _is_power(word) -> bool:
    p = len(word)
    return any(p % d == 0 and word == word[:d] * (p // d) for d in range(1, p))


@dataclass
class ProductBounds:
    rho_low: float           # max over products of rho(P)^(1/|P|): a lower bound for the JSR
    word: tuple              # a product attaining it (shortest, not a power)
    rho_high: float          # max over products of length `length` of ||P||_1^(1/length): an upper bound
    length: int
    ties: list = field(default_factory=list)   # every other product (up to rotation) attaining rho_low


def product_bounds(T, max_len: int = 8, progress=None, cancel=None) -> ProductBounds:
    """Bounds on the JSR from all products of length <= max_len."""
    N = T[0].shape[0]
    best, word = 0.0, (0,)
    radii = {}
    prods = {(): np.eye(N)}
    total = 2 ** (max_len + 1) - 2
    done = 0
    high = np.inf
    for p in range(1, max_len + 1):
        nxt = {}
        for w, M in prods.items():
            for e in (0, 1):
                W = w + (e,)
                P = T[e] @ M
                nxt[W] = P
                if not _is_power(W):
                    rho = spectral_radius(P) ** (1.0 / p)
                    radii[W] = rho
                    if rho > best * (1 + 1e-12):
                        best, word = rho, W
                done += 1
        prods = nxt
        norm = max(np.abs(P).sum(axis=0).max() for P in prods.values()) ** (1.0 / p)
        high = min(high, norm)
        report(progress, done / total, f"products of length {p}")
        check(cancel, "joint spectral radius")
    ties, seen = [], set()
    for W, rho in sorted(radii.items(), key=lambda kv: len(kv[0])):
        rot = min(W[i:] + W[:i] for i in range(len(W)))
        if rho >= best * (1 - 1e-10) and rot not in seen:
            seen.add(rot)
            ties.append(W)
    return ProductBounds(best, word, high, max_len, ties)


@dataclass
class PolytopeResult:
    certified: bool
    rho: float
    norm_bound: float        # rho * max_i ||A_i||_P: an upper bound on the JSR even when not certified
    vertices: int
    dimension: int
    quotient_rho: float = 0.0
    notes: list = field(default_factory=list)


def _polytope_norm(V: np.ndarray, y: np.ndarray) -> float:
    """Minkowski norm of y for absconv(columns of V): min sum |t| with V t = y (inf outside the span)."""
    n = V.shape[1]
    res = linprog(np.ones(2 * n), A_eq=np.hstack([V, -V]), b_eq=y, bounds=(0, None), method="highs")
    return float(res.fun) if res.status == 0 else np.inf


def _leading(T, word):
    N = T[0].shape[0]
    P = np.eye(N)
    for e in word:
        P = T[e] @ P
    w, X = np.linalg.eig(P)
    order = np.argsort(-np.abs(w))
    lam = w[order[0]]
    simple = N == 1 or abs(w[order[1]]) < abs(lam) * (1 - 1e-9)
    real = abs(lam.imag) <= 1e-9 * abs(lam)
    v = np.real(X[:, order[0]])
    return lam, v / np.abs(v).max(), simple and real


def invariant_polytope(T, words, max_vertices: int = 300, tol: float = 1e-10,
                       progress=None, cancel=None) -> PolytopeResult:
    """Try to prove JSR{T} = rho(P_word)^(1/|word|) with a symmetric invariant polytope.

    Works when the leading eigenvalue of the candidate product is real and strictly dominant. When the
    polytope's vertices span only an invariant subspace W, the JSR of the induced quotient maps is bounded
    by norms of products; the certificate holds if that bound is below rho."""
    N = T[0].shape[0]
    words = [tuple(w) for w in words]
    lam, _, _ = _leading(T, words[0])
    rho = abs(lam) ** (1.0 / len(words[0]))
    notes = []
    A = [t / rho for t in T]
    verts = []
    for word in words:              # every spectrum-maximizing candidate seeds the polytope
        lam, v, ok = _leading(T, word)
        if not ok:
            notes.append(f"the leading eigenvalue of product {''.join(map(str, word))} is complex or "
                         "not dominant")
            return PolytopeResult(False, rho, np.inf, 0, 0, notes=notes)
        x = v
        verts.append(x)
        for e in word[:-1]:
            x = A[e] @ x
            verts.append(x)
    frontier = list(verts)
    rounds = 0
    while frontier and len(verts) < max_vertices:
        new = []
        for x in frontier:
            for a in A:
                y = a @ x
                if _polytope_norm(np.array(verts).T, y) > 1 + tol:
                    verts.append(y)
                    new.append(y)
        frontier = new
        rounds += 1
        report(progress, min(len(verts) / max_vertices, 0.99), f"invariant polytope: {len(verts)} vertices")
        check(cancel, "invariant polytope")
    V = np.array(verts).T
    # the polytope norm of each A_i: an upper bound on JSR / rho
    norms = [max(_polytope_norm(V, a @ V[:, j]) for j in range(V.shape[1])) for a in A]
    norm_bound = rho * max(norms)
    U, sv, _ = np.linalg.svd(V)
    dim = int(np.sum(sv > 1e-9 * sv[0]))
    certified = not frontier
    qrho = 0.0
    if certified and dim < N:
        C = U[:, dim:]
        D = [C.T @ t @ C for t in T]
        qrho = product_bounds(D, max_len=min(8, 2 + 12 // max(1, N - dim))).rho_high
        if qrho >= rho * (1 - 1e-9):
            certified = False
            notes.append(f"the quotient by the polytope's span has JSR bound {qrho:.6g} >= {rho:.6g}")
        else:
            notes.append(f"polytope spans {dim} of {N} dimensions; quotient JSR <= {qrho:.6g} < rho")
    if not certified and frontier:
        notes.append(f"no invariant polytope within {max_vertices} vertices")
    return PolytopeResult(certified, rho, norm_bound, V.shape[1], dim, qrho, notes)
