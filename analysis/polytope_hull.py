"""The invariant-polytope test of :func:`analysis.jsr.invariant_polytope` with the polytope held by its
facets (Qhull, :class:`scipy.spatial.ConvexHull`) instead of one linear program per point.

The polytope is P = absconv{x_j} (Guglielmi & Protasov 2013), seeded with the leading eigenvector of the
candidate product and its cyclic images, scaled so that the product's spectral radius is 1.  With the
facets a_f . x <= b_f of conv{+-x_j}, the Minkowski norm of y is max_f a_f . y / b_f, one matrix product
for a whole batch of images.  Every round adds all images A_i x of the last round's new vertices that lie
outside (norm > 1 + tol) and recomputes the hull; when a round adds none, every A_i maps P into itself,
||A_i||_P <= 1 + tol, and JSR = rho(product)^(1/length) is certified numerically (floating point, like
the LP version).  Used only where the hull is cheap: full-dimensional polytopes in dimension <= 8; in any
other case :func:`certify` returns None and the caller uses the LP version.
"""

from __future__ import annotations

import numpy as np

MAX_DIMENSION = 8


def _leading(T, word):
    P = np.eye(T[0].shape[0])
    for e in word:
        P = T[e] @ P
    w, X = np.linalg.eig(P)
    order = np.argsort(-np.abs(w))
    lam = w[order[0]]
    simple = len(w) == 1 or abs(w[order[1]]) < abs(lam) * (1 - 1e-9)
    real = abs(lam.imag) <= 1e-9 * abs(lam)
    v = np.real(X[:, order[0]])
    return lam, v / np.abs(v).max(), simple and real


def _facets(V):
    """(G, keep): conv{+-V columns} = {x : G x <= 1} and the columns of V that are its vertices, or None
    when Qhull cannot build it."""
    from scipy.spatial import ConvexHull
    from scipy.spatial import QhullError

    pts = np.hstack([V, -V]).T
    try:
        hull = ConvexHull(pts)
    except (QhullError, ValueError):
        return None
    A, b = hull.equations[:, :-1], -hull.equations[:, -1]
    if np.any(b <= 0):
        return None
    k = V.shape[1]
    return A / b[:, None], sorted({int(i) % k for i in hull.vertices})


def certify(T, words, tol: float = 1e-10, max_vertices: int = 400, max_rounds: int = 40):
    """(certified, rho, vertices, norm_bound) for the candidate products ``words`` (the first one sets
    rho), or None when the facet form does not apply (dimension > 8, a polytope of lower dimension, a
    complex or non-dominant leading eigenvalue, or a Qhull failure).  ``norm_bound`` = rho max_i
    ||A_i||_P is an upper bound on the JSR in any case (P is a norm's unit ball: it spans R^N)."""
    T = [np.asarray(t, dtype=float) for t in T]
    N = T[0].shape[0]
    if not 2 <= N <= MAX_DIMENSION:
        return None
    lam, _, ok = _leading(T, words[0])
    if not ok:
        return None
    rho = abs(lam) ** (1.0 / len(words[0]))
    A = [t / rho for t in T]
    seeds = []
    for word in words:
        _, v, ok = _leading(T, word)
        if not ok:
            return None
        x = v
        seeds.append(x)
        for e in word[:-1]:
            x = A[e] @ x
            seeds.append(x)
    V = np.array(seeds).T
    if np.linalg.matrix_rank(V, tol=1e-9 * np.abs(V).max()) < N:
        # grow until the seeds span R^N (images of the seeds), else leave it to the LP version
        for _ in range(N):
            V = np.hstack([V] + [a @ V for a in A])
            if np.linalg.matrix_rank(V, tol=1e-9 * np.abs(V).max()) == N:
                break
        else:
            return None
        V = _prune(V)
    frontier = V
    for _ in range(max_rounds):
        F = _facets(V)
        if F is None:
            return None
        G, keep = F
        V = V[:, keep]
        Y = np.hstack([a @ frontier for a in A])
        out = (G @ Y).max(axis=0) > 1 + tol
        if not out.any():
            return True, rho, V.shape[1], rho * (1 + tol)
        frontier = Y[:, out]
        if V.shape[1] + frontier.shape[1] > max_vertices:
            break
        V = np.hstack([V, frontier])
    norm = max(float((G @ (a @ V)).max()) for a in A)
    return False, rho, V.shape[1], rho * max(1.0, norm)


def _prune(V):
    """The columns of V that are vertices of conv{+-V} (the others add nothing)."""
    from scipy.spatial import ConvexHull
    from scipy.spatial import QhullError

    k = V.shape[1]
    try:
        hull = ConvexHull(np.hstack([V, -V]).T)
    except (QhullError, ValueError):
        return V
    keep = sorted({i % k for i in hull.vertices})
    return V[:, keep]
