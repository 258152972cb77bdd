"""Plain numpy versions of each scheme, written the obvious way (np.roll stencils, np.linalg.norm, one
stage at a time): the yardstick of ``make bench``.  Tests check that the engine gives the same points."""

import numpy as np


def zipper(f, g):
    out = np.empty((2 * len(f), f.shape[1]))
    out[0::2], out[1::2] = f, g
    return out


def linear_smooth(F, mask, offset):
    return sum(m * np.roll(F, -(offset + j), axis=0) for j, m in enumerate(mask))


def linear_subdivide(P, mask, offset, k, levels):
    F = np.asarray(P, float)
    for _ in range(levels):
        G = zipper(F, linear_smooth(F, mask, offset))
        for _ in range(k):
            G = linear_smooth(G, mask, offset)
        F = G
    return F


def _sin(x, y):
    cr = x[:, 0] * y[:, 1] - x[:, 1] * y[:, 0]
    return cr / (np.linalg.norm(x, axis=1) * np.linalg.norm(y, axis=1))


def kappa_smooth(F):
    a, b, c, e = np.roll(F, 1, 0), F, np.roll(F, -1, 0), np.roll(F, -2, 0)
    s = np.clip(0.5 * (_sin(c - a, b - a) + _sin(c - e, b - e)), -1, 1)
    t = s / (1 + np.sqrt(1 - s * s))
    d = (c - b) / 2
    perp = np.stack([-d[:, 1], d[:, 0]], axis=1)
    return (b + c) / 2 + t[:, None] * perp


def kappa_subdivide(P, k, levels):
    F = np.asarray(P, float)
    for _ in range(levels):
        G = zipper(F, kappa_smooth(F))
        for _ in range(k):
            G = kappa_smooth(G)
        F = G
    return F


def upfirdn_subdivide(P, tau, levels):
    """What a user would reach for: ``scipy.signal.upfirdn`` with the step's mask (``tau`` the response
    Laurent polynomial, ``(T f)_i = sum_p tau_{i-2p} f_p``), one level at a time, periodic padding."""
    from scipy.signal import upfirdn

    c, o = tau.coeffs, tau.offset
    F = np.asarray(P, float)
    pad = (len(c) + abs(o)) // 2 + 2
    for _ in range(levels):
        n = len(F)
        y = upfirdn(c, F[np.arange(-pad, n + pad) % n], up=2, axis=0)
        F = y[2 * pad - o : 2 * pad - o + 2 * n]
    return F


def output_floor(P, levels):
    """The true floor of a level-by-level refinement: allocate each level's output and write it once."""
    F = np.asarray(P, float)
    for _ in range(levels):
        G = np.empty((2 * len(F), F.shape[1]))
        G[0::2] = F
        G[1::2] = F
        F = G
    return F


def final_floor(P, levels):
    """Allocate the final output alone and write it once (the floor of a scheme that fuses its levels)."""
    return np.repeat(np.asarray(P, float), 2**levels, axis=0)
