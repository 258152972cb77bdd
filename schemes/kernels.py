"""Compiled kernels for the hot closed-polygon paths (numba, cached on disk).  Optional: without numba,
or with SUBDIV_NO_NUMBA=1, the engine uses its numpy forms.  Tests check both give the same points to
1e-12."""
from __future__ import annotations

import os

import numpy as np

try:
    if os.environ.get("SUBDIV_NO_NUMBA"):
        raise ImportError("disabled by SUBDIV_NO_NUMBA")
    import numba
    _jit = numba.njit(cache=True, nogil=True)
    _pjit = numba.njit(cache=True, nogil=True, parallel=True)
    # the kappa kernels: branch-free arithmetic that LLVM may reorder and vectorise (inputs are finite,
    # validated before; results agree with the numpy form to ~1e-14)
    _fjit = numba.njit(cache=True, nogil=True, fastmath=True, error_model="numpy")
    _pfjit = numba.njit(cache=True, nogil=True, parallel=True, fastmath=True, error_model="numpy")
    _prange = numba.prange
    AVAILABLE = True
except ImportError:                     # pragma: no cover - depends on the installation
    numba = None
    AVAILABLE = False

    def _jit(f):
        return f

    _pjit = _fjit = _pfjit = _jit
    _prange = range


_ready = True     # False while a background warm-up compiles the kernels (the studio's start)


def usable() -> bool:
    """Whether the compiled kernels are available and compiled (else the numpy forms are used)."""
    return AVAILABLE and _ready


def warm_up() -> None:
    """Compile (or load from the disk cache) every kernel on tiny inputs."""
    global _ready
    if AVAILABLE:
        P = np.array([[0.0, 0.0], [1.0, 0.0], [1.0, 1.0], [0.0, 1.0]])
        polyphase_periodic(P, (np.array([0.5, 0.5]), 0), (np.array([0.5, 0.5]), 0))
        kappa_step_closed(P, 1)
    _ready = True


def start_background_warm_up():
    """Compile the kernels off the calling (GUI) thread; until then the engine uses numpy.  The first run
    on a machine compiles for about 3 s; later runs load the cache in a fraction of a second."""
    global _ready
    if not AVAILABLE:
        return None
    import threading
    _ready = False
    t = threading.Thread(target=warm_up, name="subdiv-kernels", daemon=True)
    t.start()
    return t


@_pjit
def _phase(Fp, w, shift, n, out, col, phase):
    """out[2q + phase, col] = sum_t w[t] Fp[q + shift - t] (Fp: one padded coordinate)."""
    for q in _prange(n):
        acc = 0.0
        base = q + shift
        for t in range(w.size):
            acc += w[t] * Fp[base - t]
        out[2 * q + phase, col] = acc


@_jit
def _polyphase(FT, we, re, wo, ro, pad):
    d, n = FT.shape
    out = np.empty((2 * n, d))
    Fp = np.empty(n + 2 * pad)
    for c in range(d):
        for i in range(n + 2 * pad):
            Fp[i] = FT[c, (i - pad) % n]
        _phase(Fp, we, pad - re, n, out, c, 0)
        _phase(Fp, wo, pad - ro, n, out, c, 1)
    return out


def polyphase_periodic(F, even, odd):
    """(T f)_{2q+e} = sum_t w_e[t] f_{q - r_e - t} on a closed polygon."""
    we, re = np.asarray(even[0], float), int(even[1])
    wo, ro = np.asarray(odd[0], float), int(odd[1])
    pad = max(abs(re) + we.size, abs(ro) + wo.size) + 1
    return _polyphase(np.ascontiguousarray(np.asarray(F, dtype=float).T), we, re, wo, ro, pad)


_TINY = 1e-300


@_fjit
def _kappa_point(a0, a1, b0, b1, c0, c1, e0, e1):
    """S_kappa at one point, branch-free: a sine whose chord vanishes counts as 0 (its cross product is
    0 too), as in the numpy form."""
    x0, x1, y0, y1 = c0 - a0, c1 - a1, b0 - a0, b1 - a1
    sa = (x0 * y1 - x1 * y0) / max(np.sqrt((x0 * x0 + x1 * x1) * (y0 * y0 + y1 * y1)), _TINY)
    x0, x1, y0, y1 = c0 - e0, c1 - e1, b0 - e0, b1 - e1
    sb = (x0 * y1 - x1 * y0) / max(np.sqrt((x0 * x0 + x1 * x1) * (y0 * y0 + y1 * y1)), _TINY)
    s = min(1.0, max(-1.0, 0.5 * (sa + sb)))
    h = 0.5 * s / (1.0 + np.sqrt(1.0 - s * s))
    return 0.5 * (b0 + c0) - h * (c1 - b1), 0.5 * (b1 + c1) + h * (c0 - b0)


@_fjit
def _refined(F, r, n):
    """Point r of Z(F, S_kappa F) (indices of the refined polygon taken modulo 2n)."""
    r = r % (2 * n)
    i = r // 2
    if r % 2 == 0:
        return F[i, 0], F[i, 1]
    a, c, e = (i - 1) % n, (i + 1) % n, (i + 2) % n
    return _kappa_point(F[a, 0], F[a, 1], F[i, 0], F[i, 1], F[c, 0], F[c, 1], F[e, 0], F[e, 1])


BLOCK = 4096


@_fjit
def _kappa_stage_soa(x, y, u, v, count):
    """One S_kappa stage on a block held as separate x and y arrays (contiguous loads: vectorisable)."""
    for j in range(count):
        u[j], v[j] = _kappa_point(x[j], y[j], x[j + 1], y[j + 1], x[j + 2], y[j + 2], x[j + 3], y[j + 3])


@_pfjit
def _kappa_step_blocked(F, k):
    """T F = S_kappa^k Z(F, S_kappa F), computed block by block: each block of the output is refined and
    smoothed k times in small buffers (a halo of k points before and 2k after it), so the k stages cost
    one pass over memory instead of k, and the stage loop runs on contiguous x and y arrays."""
    n = F.shape[0]
    N = 2 * n
    nblocks = (N + BLOCK - 1) // BLOCK
    out = np.empty((N, 2))
    for b in _prange(nblocks):
        start = b * BLOCK
        end = min(start + BLOCK, N)
        m = end - start + 3 * k
        x = np.empty(m)
        y = np.empty(m)
        u = np.empty(m)
        v = np.empty(m)
        for j in range(m):
            x[j], y[j] = _refined(F, start - k + j, n)
        length = m
        for _ in range(k):
            _kappa_stage_soa(x, y, u, v, length - 3)
            x, u = u, x
            y, v = v, y
            length -= 3
        for j in range(end - start):
            out[start + j, 0] = x[j]
            out[start + j, 1] = y[j]
    return out


def kappa_step_closed(F, k):
    """T F = S_kappa^k Z(F, S_kappa F) on a closed planar polygon (any n >= 3: indices wrap)."""
    return _kappa_step_blocked(np.ascontiguousarray(F, dtype=float), int(k))
