"""Bounds on the joint spectral radius from all products of length <= L, formed level by level as one
stacked array (batched matrix products and eigenvalues): the same bounds, words and ties as
:func:`analysis.jsr.product_bounds`, for the many small cells of an atlas."""

from __future__ import annotations

import numpy as np

from .jsr import ProductBounds, _check_set, _is_power


def product_bounds(T, max_len: int = 8) -> ProductBounds:
    """rho_low = max rho(P)^(1/|P|) over the products P (not powers) of length <= max_len, the shortest
    first word attaining it, rho_high = min over lengths p of max ||P||_1^(1/p), and the ties (one word
    per rotation class within 1e-10 of rho_low)."""
    T = _check_set(T)
    q, N = len(T), T[0].shape[0]
    A = np.stack(T)
    stack = np.eye(N)[None]
    words: list[tuple[int, ...]] = [()]
    word: tuple[int, ...] = (0,)
    best, high = 0.0, np.inf
    radii = {}
    for p in range(1, max_len + 1):
        stack = (A[None] @ stack[:, None]).reshape(-1, N, N)  # index k q + e: T_e times product k
        words = [w + (e,) for w in words for e in range(q)]
        rho = np.abs(np.linalg.eigvals(stack)).max(axis=1) ** (1.0 / p)
        for W, r in zip(words, rho.tolist()):
            if not _is_power(W):
                radii[W] = r
                if r > best * (1 + 1e-12):
                    best, word = r, W
        high = min(high, float(np.abs(stack).sum(axis=1).max()) ** (1.0 / p))
    ties, seen = [], set()
    for W, r in sorted(radii.items(), key=lambda kv: len(kv[0])):
        rot = min(W[i:] + W[:i] for i in range(len(W)))
        if r >= best * (1 - 1e-10) and rot not in seen:
            seen.add(rot)
            ties.append(W)
    return ProductBounds(best, word, high, max_len, ties)
