"""The invariant polytope of {T_e / mu} with exact vertices, and the exact check that it proves
JSR <= u (used by :mod:`analysis.certificates`; Guglielmi & Protasov 2013, as :mod:`analysis.jsr`, but
with vertices in exact rationals so that the polytope's thin directions carry no rounding).

Every function takes the exact engine ``E`` (:mod:`analysis.exact_engine`: python-flint or Fractions);
matrices are ``E``'s, vectors lists of its scalars.  Floating point only chooses (LP bases, whitening);
the exact solves decide.
"""

from __future__ import annotations

import numpy as np

from .exact_engine import to_float

#: vertices are kept as dyadic rationals with this many fractional bits (error 1e-77)
BITS = 256


def float_matrix(E, A) -> np.ndarray:
    return np.array([[to_float(x) for x in row] for row in E.entries(A)], dtype=float)


class WhitenedLP:
    """The polytope norm min sum |lambda| s.t. V lambda = y, solved in whitened coordinates: a linear map
    G (float entries, applied in exact arithmetic) with G V well conditioned, refined so that even
    directions in which the polytope is 1e-30 thin are resolved.  Exact vertices X."""

    def __init__(self, E, X):
        self.E, self.X = E, list(X)
        N = len(X[0])
        Xm = E.columns(X)
        G = E.identity(N)
        for _ in range(6):  # each round gains up to ~1e15 in conditioning
            GV = float_matrix(E, E.matmul(G, Xm))
            U, sv, _ = np.linalg.svd(GV, full_matrices=False)
            if sv[-1] <= 0 or sv[-1] > 1e-6 * sv[0]:
                break
            G = E.matmul(E.matrix((U / sv).T.tolist()), G)
        self.G = G
        self.Wt = float_matrix(E, E.matmul(G, Xm))

    def extend(self, y):
        """Add the vertex y (exact), in the same whitened coordinates."""
        self.X.append(y)
        self.Wt = np.column_stack([self.Wt, [to_float(t) for t in self.E.matvec(self.G, y)]])

    def solve(self, y):
        lam, norms = self.solve_many([y])
        return (None, np.inf) if lam is None else (lam[0], float(norms[0]))

    def solve_many(self, ys):
        """(lambdas (K, M), norms (K,)) of the points ys: one LP with a block per point (the problems are
        separate, so the minimum of the sum is every block's minimum); (None, inf) if it fails."""
        M, K = len(self.X), len(ys)
        b = np.concatenate([[to_float(t) for t in self.E.matvec(self.G, y)] for y in ys])
        from scipy import sparse  # imported when an LP runs: not on the CLI's import path
        from scipy.optimize import linprog

        block = np.hstack([self.Wt, -self.Wt])
        A = block if K == 1 else sparse.kron(sparse.identity(K, format="csr"), sparse.csr_matrix(block)).tocsc()
        res = linprog(np.ones(2 * M * K), A_eq=A, b_eq=b, bounds=(0, None), method="highs")
        if res.status != 0:
            return None, np.full(K, np.inf)
        x = res.x.reshape(K, 2 * M)
        lam = x[:, :M] - x[:, M:]
        return lam, np.abs(lam).sum(axis=1)


def basis_containing(V: np.ndarray, support: list) -> list | None:
    """N linearly independent columns of V: the ``support`` columns (largest weight first) that are
    independent, completed by the columns farthest from the span chosen so far (pivoted Gram-Schmidt on
    the whitened vertices), so that the square exact system is well conditioned."""
    N = V.shape[0]
    chosen, Q = [], np.zeros((N, 0))
    norms = np.linalg.norm(V, axis=0)

    def residual(j):
        v = V[:, j] - Q @ (Q.T @ V[:, j])
        return v - Q @ (Q.T @ v)  # twice: orthogonal to working precision

    for j in support:
        r = residual(j)
        if np.linalg.norm(r) > 1e-9 * norms[j]:
            chosen.append(j)
            Q = np.column_stack([Q, r / np.linalg.norm(r)])
        if len(chosen) == N:
            return chosen
    while len(chosen) < N:
        R = V - Q @ (Q.T @ V)
        size = np.linalg.norm(R, axis=0)
        size[chosen] = -1.0
        j = int(np.argmax(size))
        if size[j] <= 1e-12 * norms.max():
            return None
        r = residual(j)
        chosen.append(j)
        Q = np.column_stack([Q, r / np.linalg.norm(r)])
    return chosen


def polytope_upper_bound(E, Te, X, u) -> tuple[bool, str]:
    """Exact check that the absolute convex hull of the exact vertices X is mapped into itself by every
    T_e / u: T_e x_j / u = sum_i lambda_i x_i with sum |lambda_i| <= 1 on a basis of the LP's support."""
    Vf = np.array([[to_float(x) for x in col] for col in X]).T
    N, M = Vf.shape
    if M < N or np.linalg.matrix_rank(Vf, tol=0) < N:
        return False, f"the polytope spans fewer than {N} dimensions"
    lp = WhitenedLP(E, X)
    inv_u = 1 / E.scalar(u)
    for e, T in enumerate(Te):
        ys = [[t * inv_u for t in E.matvec(T, x)] for x in X]
        lams, _ = lp.solve_many(ys)
        if lams is None:
            return False, f"LP failed for T_{e}"
        for j, (y, lam) in enumerate(zip(ys, lams)):
            support = [i for i in np.argsort(-np.abs(lam)) if abs(lam[i]) > 1e-13][:N]
            B = basis_containing(lp.Wt, support)
            if B is None:
                return False, "no basis"
            sol = E.solve(E.columns([X[b] for b in B]), y)
            if sol is None or sum(abs(t) for t in sol) > 1:
                return False, f"T_{e} x_{j} / u is not inside the polytope in exact arithmetic"
    return True, f"{M} vertices in dimension {N}"


def exact_eigenvector(E, P, Pf: np.ndarray):
    """The leading eigenvector of the rational matrix P: the float one, improved by three steps of inverse
    iteration in exact arithmetic (the polytopes are extremely thin in some directions, so the seed must
    be accurate far beyond double precision), scaled to max |x| = 1, rounded to dyadics."""
    w, V = np.linalg.eig(Pf)
    i = int(np.argmax(np.abs(w)))
    mu = E.scalar(float(w[i].real))
    v = [E.scalar(float(x)) for x in np.real(V[:, i])]
    A = E.shifted(P, mu)
    for _ in range(3):  # each step multiplies the error by |rho - mu| / |lambda_2 - mu| ~ 1e-16
        v = E.solve(A, v) or v
        scale = max(v, key=abs)
        v = [E.dyadic(x / scale, BITS) for x in v]
    return v


def exact_polytope(E, Te, words, mu, max_vertices: int = 150, tol: float = 1e-10):
    """Vertices (exact) of the invariant polytope of {T_e / mu}: seeded with the exact leading
    eigenvectors of the products in ``words`` and their cyclic images, grown by the images that a float LP
    finds outside.  None if it does not close within max_vertices."""
    N = len(E.entries(Te[0]))
    inv_mu = 1 / E.scalar(mu)
    seeds = []
    for word in words:
        P = E.identity(N)
        for e in word:
            P = E.matmul(Te[e], P)
        x = exact_eigenvector(E, P, float_matrix(E, P))
        seeds.append(x)
        for e in word[:-1]:
            x = [E.dyadic(t * inv_mu, BITS) for t in E.matvec(Te[e], x)]
            seeds.append(x)
    verts = list(seeds)
    frontier = list(seeds)
    while frontier:
        # one LP for all of the round's images against the polytope so far: those inside stay inside
        images = [[t * inv_mu for t in E.matvec(T, x)] for x in frontier for T in Te]
        lp = WhitenedLP(E, verts) if len(verts) >= N else None
        norms = lp.solve_many(images)[1] if lp is not None else np.full(len(images), np.inf)
        new: list = []
        for y, norm in zip(images, norms):
            if norm <= 1 + tol:
                continue
            if new and len(verts) >= N:
                lp = lp or WhitenedLP(E, verts)
            if new and lp is not None and lp.solve(y)[1] <= 1 + tol:
                continue  # inside once this round's earlier vertices are added
            y = [E.dyadic(t, BITS) for t in y]
            verts.append(y)
            new.append(y)
            lp = None  # rebuilt, whitened anew, with the new vertex
            if len(verts) > max_vertices:
                return None
        frontier = new
    return verts
