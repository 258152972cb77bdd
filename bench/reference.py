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


def copy_floor(P, k, levels):
    """Copy the bytes of every stage once: the memory-traffic floor of any stage-by-stage scheme."""
    F = np.asarray(P, float)
    for _ in range(levels):
        G = np.repeat(F, 2, axis=0)
        for _ in range(k):
            G = G.copy()
        F = G
    return F
