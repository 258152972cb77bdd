"""Joint spectral radius of a finite set of matrices (any number, all square of one size): bounds from products and
an invariant-polytope certificate
(Guglielmi & Protasov, "Exact computation of joint spectral characteristics of linear operators", 2013).

For the difference-scheme matrices of a subdivision symbol, rho = JSR{T0, T1} gives the Hölder exponent
m - log2 rho (Rioul 1992; generalized LR paper, Section 4.3)."""

from __future__ import annotations

from dataclasses import dataclass, field

import numpy as np

from .progress import check, report


def spectral_radius(M: np.ndarray) -> float:
    """The largest eigenvalue modulus of a square matrix (0 for an empty one)."""
    return float(np.max(np.abs(np.linalg.eigvals(M)))) if M.size else 0.0


def _is_power(word) -> bool:
    p = len(word)
    return any(p % d == 0 and word == word[:d] * (p // d) for d in range(1, p))


@dataclass
class ProductBounds:
    rho_low: float  # max over products of rho(P)^(1/|P|): a lower bound for the JSR
    word: tuple  # a product attaining it (shortest, not a power)
    rho_high: float  # max over products of length `length` of ||P||_1^(1/length): an upper bound
    length: int
    ties: list = field(default_factory=list)  # every other product (up to rotation) attaining rho_low


def _check_set(T) -> list:
    T = [np.asarray(t, dtype=float) for t in T]
    if not T:
        raise ValueError("the joint spectral radius needs at least one matrix")
    N = T[0].shape[0]
    if any(t.ndim != 2 or t.shape != (N, N) for t in T):
        raise ValueError(
            "the joint spectral radius needs square matrices of one size, got shapes "
            + ", ".join(str(t.shape) for t in T)
        )
    if not all(np.all(np.isfinite(t)) for t in T):
        raise ValueError("the matrices must be finite")
    return T


def product_bounds(T, max_len: int = 8, progress=None, cancel=None) -> ProductBounds:
    """Bounds on the joint spectral radius of the matrices T from all products of length <= max_len.

    Parameters
    ----------
    T : sequence of ndarray, shape (N, N)
        The matrices (any number).
    max_len : int, default 8
        Longest product.
    progress, cancel : callable, optional
        ``progress(fraction, message)``; ``cancel()`` returning True stops the search.

    Returns
    -------
    ProductBounds
        ``rho_low`` = max ``rho(P)^(1/|P|)`` (a lower bound, attained by ``word``) and ``rho_high`` = the
        least over lengths p of max ``||P||_1^(1/p)`` over the products of length p (an upper bound).

    Raises
    ------
    ValueError
        For no matrices, or matrices that are not square and of one size.

    Notes
    -----
    The products of each length are formed as one stacked array (:func:`analysis.products.product_bounds`).
    """
    from .products import product_bounds as batched

    return batched(T, max_len, progress, cancel)


@dataclass
class PolytopeResult:
    certified: bool
    rho: float
    norm_bound: float  # rho * max_i ||A_i||_P: an upper bound on the JSR even when not certified
    vertices: int
    dimension: int
    quotient_rho: float = 0.0
    notes: list = field(default_factory=list)
    points: np.ndarray | None = None  # the vertices (columns), for exact re-checking (analysis.certificates)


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


class _Polytope:
    """absconv of the vertices, with LPs in an orthonormal basis of their span (equality constraints of
    full row rank, so round-off cannot make a point of the span look infeasible)."""

    def __init__(self, verts, span_tol=1e-9):
        self.span_tol = span_tol
        self.V = np.array(verts, dtype=float).T
        self._basis()

    def _basis(self):
        U, sv, _ = np.linalg.svd(self.V, full_matrices=False)
        r = int(np.sum(sv > self.span_tol * sv[0]))
        self.Q = U[:, :r]
        self.C = self.Q.T @ self.V

    @property
    def dim(self):
        return self.Q.shape[1]

    def add(self, y):
        self.V = np.column_stack([self.V, y])
        self._basis()

    def norm(self, y) -> float:
        """Minkowski norm of y (inf when y leaves the span)."""
        c = self.Q.T @ y
        if np.linalg.norm(y - self.Q @ c) > self.span_tol * max(np.linalg.norm(y), 1e-300) * 10:
            return np.inf
        n = self.C.shape[1]
        from scipy.optimize import linprog  # imported when first used: not on the import path

        res = linprog(np.ones(2 * n), A_eq=np.hstack([self.C, -self.C]), b_eq=c, bounds=(0, None), method="highs")
        return float(res.fun) if res.status == 0 else np.inf


def _checked(cancel, value):
    check(cancel, "invariant polytope norm")
    return value


def invariant_polytope(
    T, words, max_vertices: int = 300, tol: float = 1e-10, progress=None, cancel=None, span_tol: float = 1e-9
) -> PolytopeResult:
    """Try to prove JSR{T} = ``rho(P_word)^(1/|word|)`` with a symmetric invariant polytope (Guglielmi &
    Protasov): seeded with the leading eigenvectors of every candidate product and their cyclic images,
    grown by the images A_i x (A_i = T_i / rho) that fall outside, until none does.

    When the polytope spans only an invariant subspace W, the JSR of the quotient maps is bounded by
    norms of products and must be below rho.  ``norm_bound`` = rho * max_i ||A_i||_P is an upper bound on the JSR
    whenever it is finite."""
    T = _check_set(T)
    N = T[0].shape[0]
    words = [tuple(w) for w in words]
    lam, _, _ = _leading(T, words[0])
    rho = abs(lam) ** (1.0 / len(words[0]))
    notes = []
    A = [t / rho for t in T]
    seeds = []
    for word in words:
        lam, v, ok = _leading(T, word)
        if not ok:
            notes.append(f"the leading eigenvalue of product {''.join(map(str, word))} is complex or not dominant")
            return PolytopeResult(False, rho, np.inf, 0, 0, notes=notes)
        x = v
        seeds.append(x)
        for e in word[:-1]:
            x = A[e] @ x
            seeds.append(x)
    P = _Polytope(seeds, span_tol)
    frontier = list(seeds)
    while frontier and P.V.shape[1] < max_vertices:
        new = []
        for x in frontier:
            check(cancel, "invariant polytope")
            for a in A:
                y = a @ x
                if P.norm(y) > 1 + tol:
                    P.add(y)
                    new.append(y)
        frontier = new
        report(progress, min(P.V.shape[1] / max_vertices, 0.99), f"invariant polytope: {P.V.shape[1]} vertices")
        check(cancel, "invariant polytope")
    norms = [max(_checked(cancel, P.norm(a @ P.V[:, j])) for j in range(P.V.shape[1])) for a in A]
    norm_bound = rho * max(1.0, max(norms))
    dim = P.dim
    certified = not frontier
    qrho = 0.0
    if certified and dim < N:
        C = np.linalg.svd(P.Q, full_matrices=True)[0][:, dim:]
        D = [C.T @ t @ C for t in T]
        qrho = np.inf
        for length in range(2, 11):  # longer products until the norm bound drops below rho
            qrho = min(qrho, product_bounds(D, max_len=length, cancel=cancel).rho_high)
            check(cancel, "quotient bound")
            if qrho < rho * (1 - 1e-9):
                break
        if qrho >= rho * (1 - 1e-9):
            certified = False
            notes.append(f"the quotient by the polytope's span has JSR bound {qrho:.6g} >= {rho:.6g}")
        else:
            notes.append(f"polytope spans {dim} of {N} dimensions; quotient JSR <= {qrho:.6g} < rho")
    if frontier:
        notes.append(f"no invariant polytope within {max_vertices} vertices")
    return PolytopeResult(certified, rho, norm_bound, P.V.shape[1], dim, qrho, notes, P.V.copy())
