"""The two compiled kernels: several subdivision levels of a closed polygon fused block by block.

Both compute rows ``[a, b)`` of the polygon after ``m`` levels straight from the control polygon: for each
block of at most ``block`` output rows they work out, level by level downwards, which index range of each
coarser level the block depends on (its stencil's halo included), gather that range of the control polygon
(indices wrap), and refine it upwards in small buffers that stay in cache.  Only the final rows are written
to memory, once; the coarser levels never leave the cache.  Indices at every level are plain integers
(a range may begin below 0 or end beyond the level's size): a closed polygon is periodic, so only the
gather at level 0 wraps.  Buffers are sized from the ranges of each block (and grown if a block needs
more), so no index can leave its buffer.

Plain Python functions here; :mod:`schemes.kernels` compiles them with numba (:mod:`schemes.jit`), and the
engine's numpy forms (``LinearLRScheme.numpy_step_closed``, ``driver.step_closed``) are the reference they
are tested against.
"""

from __future__ import annotations

import numpy as np

from .jit import helper


# linear schemes: T F = S^k Z(F, S F) as one polyphase convolution per level ---------------------------


@helper(fastmath={"contract"})
def _phase(src, base, w, cnt, acc):
    """acc[q] = sum_t w[t] src[base + q - t] for q < cnt (base >= len(w) - 1): one phase of a step.  The
    loop over q is innermost and reads contiguous slices, four taps per pass, so it vectorises."""
    a = acc[:cnt]
    s = src[base : base + cnt]
    w0 = w[0]
    for q in range(cnt):
        a[q] = w0 * s[q]
    L = w.size
    t = 1
    while t + 3 < L:
        s1 = src[base - t : base - t + cnt]
        s2 = src[base - t - 1 : base - t - 1 + cnt]
        s3 = src[base - t - 2 : base - t - 2 + cnt]
        s4 = src[base - t - 3 : base - t - 3 + cnt]
        w1, w2, w3, w4 = w[t], w[t + 1], w[t + 2], w[t + 3]
        for q in range(cnt):
            a[q] += w1 * s1[q] + w2 * s2[q] + w3 * s3[q] + w4 * s4[q]
        t += 4
    while t < L:
        s1 = src[base - t : base - t + cnt]
        w1 = w[t]
        for q in range(cnt):
            a[q] += w1 * s1[q]
        t += 1


@helper()
def _gather(X0, lo, count, buf):
    """buf[c, i] = X0[c, (lo + i) mod n]: the control polygon's range [lo, lo + count), wrapped."""
    d, n = X0.shape
    for c in range(d):
        idx = lo % n
        for i in range(count):
            buf[c, i] = X0[c, idx]
            idx += 1
            if idx == n:
                idx = 0


def polyphase_levels(X0, we, re, wo, ro, m, a, b, out, block):
    """Rows [a, b) (even) of m levels of ``(T f)_{2q+e} = sum_t w_e[t] f_{q - r_e - t}`` on the closed
    polygon X0 (d, n), written to out (n 2^m, d)."""
    d = X0.shape[0]
    left = max(re + we.size - 1, ro + wo.size - 1)  # a step at q reads f[q - left .. q + right]
    right = max(-re, -ro)
    qlo = np.empty(m + 1, np.int64)
    qhi = np.empty(m + 1, np.int64)
    cap = 0
    src = dst = E = O = np.empty((d, 0))
    for ba in range(a, b, block):
        bb = min(ba + block, b)
        qlo[m], qhi[m] = ba // 2, bb // 2
        need = qhi[m] - qlo[m]
        for j in range(m, 1, -1):  # level j - 1 must hold [qlo_j - left, qhi_j + right)
            qlo[j - 1] = (qlo[j] - left) // 2
            qhi[j - 1] = (qhi[j] + right + 1) // 2
            need = max(need, 2 * (qhi[j - 1] - qlo[j - 1]))
        lo0, hi0 = qlo[1] - left, qhi[1] + right
        need = max(need, hi0 - lo0)
        if need > cap:
            cap = need
            src, dst, E, O = np.empty((d, cap)), np.empty((d, cap)), np.empty((d, cap)), np.empty((d, cap))
        _gather(X0, lo0, hi0 - lo0, src)
        s0 = lo0  # level index of src[:, 0]
        for j in range(1, m + 1):
            cnt = qhi[j] - qlo[j]
            for c in range(d):
                _phase(src[c], qlo[j] - re - s0, we, cnt, E[c])
                _phase(src[c], qlo[j] - ro - s0, wo, cnt, O[c])
            if j < m:
                for c in range(d):
                    Dc, Ec, Oc = dst[c], E[c], O[c]
                    for q in range(cnt):
                        Dc[2 * q] = Ec[q]
                        Dc[2 * q + 1] = Oc[q]
                s0 = 2 * qlo[j]
                src, dst = dst, src
            else:
                for q in range(cnt):
                    for c in range(d):
                        out[ba + 2 * q, c] = E[c, q]
                        out[ba + 2 * q + 1, c] = O[c, q]


# kappa-schemes: T F = S_kappa^k Z(F, S_kappa F) --------------------------------------------------------

_TINY = 1e-300


@helper(fastmath=True, error_model="numpy", inline="always")
def _kappa_point(ra, ca, rb, cb, b0, b1, c0, c1):
    """S_kappa between b and c (eq. 14), branch-free, with one square root and one division, from the two
    triangles' crosses ca, cb and norm products ra, rb (see :func:`_kappa_stage`): with sin alpha = ca/ra,
    sin beta = cb/rb and s = (sin alpha + sin beta)/2 = U/D (U = ca rb + cb ra, D = 2 ra rb),
    s/(1 + sqrt(1 - s^2)) = U/(D + sqrt((D - U)(D + U))).  A sine whose vectors vanish counts as 0, as in
    the numpy form.  D^2 scales as the 8th power of the edges: the caller scales the polygon by a power of
    two to magnitudes <= 1 (exact), so it cannot overflow."""
    ga, gb = ra > _TINY, rb > _TINY
    ca = ca if ga else 0.0
    cb = cb if gb else 0.0
    ra = ra if ga else 1.0
    rb = rb if gb else 1.0
    D = max(2.0 * ra * rb, _TINY)
    U = min(D, max(-D, ca * rb + cb * ra))
    h = 0.5 * U / (D + np.sqrt((D - U) * (D + U)))
    return 0.5 * (b0 + c0) - h * (c1 - b1), 0.5 * (b1 + c1) + h * (c0 - b0)


@helper(fastmath=True, error_model="numpy")
def _kappa_stage(x, y, off, u, v, count, w):
    """u[j], v[j] = S_kappa of the points p_j .. p_{j+3}, p_i = (x, y)[off + i], for j < count.

    Eq. 14 between b = p_{j+1} and c = p_{j+2} uses the sines at a = p_j of the triangle (a, b, c) and at
    e = p_{j+3} of (b, c, e): cross(c - a, b - a) / (|c - a| |b - a|) and cross(c - e, b - e) /
    (|c - e| |b - e|).  Both are quantities of a triangle (p_i, p_{i+1}, p_{i+2}): its cross
    T_i = cross(p_{i+2} - p_i, p_{i+1} - p_i) (the second cross is T_{j+1}), its chord |p_{i+2} - p_i| and
    its edge |p_{i+1} - p_i|.  So they are computed once per point, into the scratch rows of w (3, >= count
    + 2), rather than twice per output: two square roots per point, and one more in :func:`_kappa_point`.
    Both loops read contiguous slices: they vectorise."""
    xs = x[off : off + count + 3]
    ys = y[off : off + count + 3]
    edge = w[0, : count + 2]
    chord = w[1, : count + 1]
    cross = w[2, : count + 1]
    for i in range(count + 1):
        ex, ey = xs[i + 1] - xs[i], ys[i + 1] - ys[i]
        cx, cy = xs[i + 2] - xs[i], ys[i + 2] - ys[i]
        edge[i] = np.sqrt(ex * ex + ey * ey)
        chord[i] = np.sqrt(cx * cx + cy * cy)
        cross[i] = cx * ey - cy * ex
    ex, ey = xs[count + 2] - xs[count + 1], ys[count + 2] - ys[count + 1]
    edge[count + 1] = np.sqrt(ex * ex + ey * ey)
    for j in range(count):
        u[j], v[j] = _kappa_point(
            chord[j] * edge[j],
            cross[j],
            chord[j + 1] * edge[j + 2],
            cross[j + 1],
            xs[j + 1],
            ys[j + 1],
            xs[j + 2],
            ys[j + 2],
        )


def kappa_levels(F, k, m, a, b, out, block, scale):
    """Rows [a, b) of m levels of the kappa-scheme with k stages on the closed planar polygon F (n, 2),
    written to out (n 2^m, 2); the points are computed multiplied by ``scale`` (a power of two: exact).
    Returns the sum of |x| + |y| over the scaled rows written: finite exactly when every row is (NaN and
    inf propagate through the sum whatever the compiler reorders), so the caller needs no second pass.
    Level j point i depends on the refined points i - k .. i + 2k (each stage reads 4 points and moves the
    index by one), a refined odd point 2i + 1 on points i - 1 .. i + 2."""
    ilo = np.empty(m + 1, np.int64)
    ihi = np.empty(m + 1, np.int64)
    cap = 0
    total = 0.0
    x = y = u = v = cx = cy = np.empty(0)
    w = np.empty((3, 0))
    for ba in range(a, b, block):
        bb = min(ba + block, b)
        lo, hi, need = ba, bb, 0
        for j in range(m, 0, -1):
            ilo[j] = (lo - k) // 2
            ihi[j] = (hi + 2 * k + 1) // 2
            need = max(need, 2 * (ihi[j] - ilo[j]))
            lo, hi = ilo[j] - 1, ihi[j] + 2
        need = max(need, hi - lo)
        if need > cap:
            cap = need
            x, y, u, v, cx, cy = (
                np.empty(cap),
                np.empty(cap),
                np.empty(cap),
                np.empty(cap),
                np.empty(cap),
                np.empty(cap),
            )
            w = np.empty((3, cap))  # _kappa_stage's scratch
        n = F.shape[0]
        idx = lo % n
        for i in range(hi - lo):  # level 0, wrapped
            cx[i], cy[i] = scale * F[idx, 0], scale * F[idx, 1]
            idx += 1
            if idx == n:
                idx = 0
        s0 = lo
        for j in range(1, m + 1):
            cnt = ihi[j] - ilo[j]
            _kappa_stage(cx, cy, ilo[j] - 1 - s0, u, v, cnt, w)  # the odd points of Z(F, S F)
            c0 = ilo[j] - s0
            for q in range(cnt):
                x[2 * q], y[2 * q] = cx[c0 + q], cy[c0 + q]
                x[2 * q + 1], y[2 * q + 1] = u[q], v[q]
            length = 2 * cnt
            for _ in range(k):
                _kappa_stage(x, y, 0, u, v, length - 3, w)
                x, u = u, x
                y, v = v, y
                length -= 3
            start = 2 * ilo[j] + k  # level index of x[0]
            if j < m:
                x, cx = cx, x
                y, cy = cy, y
                s0 = start
            else:
                o = ba - start
                for q in range(bb - ba):
                    px, py = x[o + q], y[o + q]
                    total += abs(px) + abs(py)
                    out[ba + q, 0] = px / scale
                    out[ba + q, 1] = py / scale
    return total
