"""Compiled kernels for closed polygons: several levels fused block by block (:mod:`schemes.fused`),
compiled safely (:mod:`schemes.jit`, ``docs/kernels.md``).  Optional: without numba, with
``SUBDIV_NO_NUMBA=1``, or when a kernel cannot be built, the engine uses its numpy forms, which the tests
hold the kernels to (1e-12)."""

from __future__ import annotations

import math

import numpy as np

from . import fused, jit
from .jit import AVAILABLE, cache_dir, freeze

__all__ = [
    "AVAILABLE",
    "BLOCK",
    "cache_dir",
    "cached",
    "freeze",
    "load_cached",
    "usable",
    "warm_up",
    "status",
    "linear_subdivide_closed",
    "kappa_subdivide_closed",
]

BLOCK = 4096  # output rows per block: every coarser level of a block stays in L1/L2

_I, _F1, _F2 = "int64", "float64[::1]", "float64[:, ::1]"
LINEAR = jit.Kernel(fused.polyphase_levels, f"void({_F2}, {_F1}, {_I}, {_F1}, {_I}, {_I}, {_I}, {_I}, {_F2}, {_I})")
KAPPA = jit.Kernel(
    fused.kappa_levels,
    f"float64({_F2}, {_I}, {_I}, {_I}, {_I}, {_F2}, {_I}, float64)",
    fastmath=True,
    error_model="numpy",
)
_KERNELS = {"linear": LINEAR, "kappa": KAPPA}


def warm_up() -> dict:
    """Compile (or load from the cache) every kernel now, in the calling thread; returns :func:`status`.
    The studio calls it before it creates any window, then :func:`freeze`.  Removes the cache directories
    of other kernel versions unused for a month (:func:`schemes.jit.prune`)."""
    for kern in _KERNELS.values():
        kern.get()
    if AVAILABLE:
        jit.prune()
    return status()


def load_cached() -> bool:
    """Make every kernel ready from the disk cache, compiling none (:func:`schemes.jit.load`); True when all
    are.  The studio calls it on its GUI thread once a child process has filled the cache, after
    :func:`freeze`; a kernel that does not load stays on its numpy form."""
    return all([jit.load(kern) for kern in _KERNELS.values()])


def cached() -> bool:
    """Whether every kernel can be loaded from the disk cache (so :func:`warm_up` takes well under a
    second): False without numba, with the cache off, or before the first compile on this machine."""
    return AVAILABLE and all(kern.state == "ready" or jit.cached(kern.py_func.__name__) for kern in _KERNELS.values())


def usable() -> bool:
    """Whether every kernel is compiled (else the engine uses the numpy forms where one is missing)."""
    return all(kern.state == "ready" for kern in _KERNELS.values())


def status() -> dict:
    """What is in use: per kernel "ready (cache)", "ready (compiled)", "cold" or "off"; the cache dir."""
    out: dict[str, object] = {
        name: kern.state + (f" ({kern.source})" if kern.state == "ready" else "") for name, kern in _KERNELS.items()
    }
    out["cache"] = str(cache_dir()) if AVAILABLE else None
    out["frozen"] = jit.frozen()
    return out


def _run(kern, args, n_out: int, levels: int, tick):
    """Call the kernel on the output rows in one piece, or in ``levels`` pieces with tick(i) after
    piece i (progress and cancel for long requests: i/levels of the output is done)."""
    parts = levels if tick is not None else 1
    edges = [min(n_out, n_out * i // parts // BLOCK * BLOCK) for i in range(parts)] + [n_out]
    total = 0.0
    for i in range(parts):
        if edges[i + 1] > edges[i]:
            total += kern(*args(edges[i], edges[i + 1])) or 0.0
        if tick is not None:
            tick(i + 1)
    return total


def linear_subdivide_closed(F, even, odd, levels: int, tick=None):
    """``levels`` steps ``(T f)_{2q+e} = sum_t w_e[t] f_{q - r_e - t}`` of the closed polygon F (n, d);
    ``even``/``odd`` are (w_e, r_e).  None if the kernel is not available (use the numpy form)."""
    kern = LINEAR.get()
    if kern is None:
        return None
    X0 = np.ascontiguousarray(np.asarray(F, dtype=float).T)
    we, wo = np.ascontiguousarray(even[0], dtype=float), np.ascontiguousarray(odd[0], dtype=float)
    re, ro = int(even[1]), int(odd[1])
    out = np.empty((X0.shape[1] << levels, X0.shape[0]))
    _run(kern, lambda a, b: (X0, we, re, wo, ro, levels, a, b, out, BLOCK), len(out), levels, tick)
    return out


def kappa_subdivide_closed(F, k: int, levels: int, tick=None):
    """``levels`` steps of the kappa-scheme with k stages on the closed planar polygon F (n, 2), any
    magnitude from 1e-280 to 1e280 (the kernel scales by a power of two inside, exact); None if the kernel
    is not available, the magnitude is outside that range, or the result is not finite (the numpy form
    then says why)."""
    kern = KAPPA.get()
    if kern is None:
        return None
    F = np.ascontiguousarray(F, dtype=float)
    big = float(np.abs(F).max())
    if not 1e-280 < big < 1e280:
        return None
    scale = float(np.ldexp(1.0, -int(np.frexp(big)[1])))
    out = np.empty((len(F) << levels, 2))
    total = _run(kern, lambda a, b: (F, int(k), levels, a, b, out, 2 * BLOCK, scale), len(out), levels, tick)
    if not math.isfinite(total / scale):  # some row is inf/NaN or, rarely, the sum alone overflowed
        if not np.isfinite(out).all():
            return None
    return out
