"""Bounds on the joint spectral radius from all products of length <= L, formed level by level as one
stacked array (batched matrix products and eigenvalues).  :func:`analysis.jsr.product_bounds` is this
function: the binary regularity, the m-ary analysis and the atlas's many small cells all use it."""

from __future__ import annotations

import numpy as np

from .progress import check, report

#: products whose eigenvalues are computed in one batch (a cancel check between batches), for matrices of
#: at most BATCHED_EIG_N rows; larger ones one at a time
CHUNK = 4096
BATCHED_EIG_N = 32


def product_bounds(T, max_len: int = 8, progress=None, cancel=None):
    """rho_low = max rho(P)^(1/|P|) over the products P (not powers) of length <= max_len, the shortest
    first word attaining it, rho_high = min over lengths p of max ||P||_1^(1/p), and the ties (one word
    per rotation class within 1e-10 of rho_low).  Products of length p are indexed k q + e, the word of
    product k followed by e: the order of :func:`analysis.jsr.product_bounds`' words.

    Parameters
    ----------
    T : sequence of ndarray, shape (N, N)
        The matrices (any number q).
    max_len : int, default 8
        Longest product.
    progress, cancel : callable, optional
        ``progress(fraction, message)`` after each length; ``cancel()`` returning True stops the search
        (:class:`analysis.progress.Cancelled`), checked between batches of CHUNK products.

    Returns
    -------
    analysis.jsr.ProductBounds
    """
    from .jsr import ProductBounds, _check_set, _is_power

    T = _check_set(T)
    q, N = len(T), T[0].shape[0]
    A = np.stack(T)
    stack = np.eye(N)[None]
    words: list[tuple[int, ...]] = [()]
    word: tuple[int, ...] = (0,)
    best, high = 0.0, np.inf
    radii = {}
    total = sum(q**p for p in range(1, max_len + 1))
    done = 0
    for p in range(1, max_len + 1):
        check(cancel, "joint spectral radius")
        if N <= BATCHED_EIG_N:
            stack = (A[None] @ stack[:, None]).reshape(-1, N, N)  # index k q + e: T_e times product k
        else:  # large matrices: one BLAS product each (the stacked product was slower at N = 202)
            stack = np.stack([A[e] @ M for M in stack for e in range(q)])
        words = [w + (e,) for w in words for e in range(q)]
        rho = np.empty(len(stack))
        for i in range(0, len(stack), CHUNK if N <= BATCHED_EIG_N else 1):
            check(cancel, "joint spectral radius")
            if N == 0:
                rho[i:] = 0.0
            elif N <= BATCHED_EIG_N:
                rho[i : i + CHUNK] = np.abs(np.linalg.eigvals(stack[i : i + CHUNK])).max(axis=1)
            else:  # large matrices: one LAPACK call each (the stacked eigvals was slower at N = 202)
                rho[i] = np.abs(np.linalg.eigvals(stack[i])).max()
        rho **= 1.0 / p
        for W, r in zip(words, rho.tolist()):
            if not _is_power(W):
                radii[W] = r
                if r > best * (1 + 1e-12):
                    best, word = r, W
        high = min(high, float(np.abs(stack).sum(axis=1).max()) ** (1.0 / p))
        done += len(stack)
        report(progress, done / total, f"products of length {p}")
    ties, seen = [], set()
    for W, r in sorted(radii.items(), key=lambda kv: len(kv[0])):
        rot = min(W[i:] + W[:i] for i in range(len(W)))
        if r >= best * (1 - 1e-10) and rot not in seen:
            seen.add(rot)
            ties.append(W)
    return ProductBounds(best, word, high, max_len, ties)
