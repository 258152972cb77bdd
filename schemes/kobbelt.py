"""The mathematics of Kobbelt's variational subdivision (CAGD 13, 1996), shared by the global, implicit
and local schemes: roughness measures alpha, Euler-Lagrange coefficients beta (eq. 3), solvability
(Theorem 3), the factorization beta(z) = alpha(z) alpha(1/z) (Theorem 4), the closed refinement in the
Fourier domain (Section 8) and the open energy minimization (Section 6) as a banded solve."""

from __future__ import annotations

from math import comb

import numpy as np
from scipy import fft as sfft
from scipy.linalg import LinAlgError, solveh_banded

from .laurent import Laurent


def difference_alpha(k: int) -> np.ndarray:
    """alpha(z) = (z - 1)^k, the characteristic polynomial of Delta^k (Section 5, eq. 7)."""
    return np.array([comb(k, j) * (-1) ** (k - j) for j in range(k + 1)], dtype=float)


def beta_from_alpha(alpha) -> np.ndarray:
    """``beta_{-k..k}`` with ``beta_i = sum_j alpha_j alpha_{j+i}`` (eq. 3)."""
    a = np.asarray(alpha)
    return np.correlate(a, a, "full")


def check_beta(beta) -> np.ndarray:
    """A symmetric coefficient list of odd length with zero sum (Section 4), as float64, with at most
    ``validate.CAPS["beta"]`` coefficients."""
    from .validate import CAPS

    try:
        size = len(beta)
    except TypeError:
        raise ValueError(f"beta must be a list of numbers, got {beta!r}") from None
    if size > CAPS["beta"]:
        raise ValueError(f"beta has {size} coefficients, over the cap of {CAPS['beta']} (see docs/limits.md)")
    try:
        b = np.array(beta)
        if b.dtype.kind not in "biufO":
            raise TypeError(b.dtype)
        b = b.astype(float)
    except (TypeError, ValueError, OverflowError):
        raise ValueError("beta must be a list of finite real numbers") from None
    if b.ndim != 1 or b.size < 3 or b.size % 2 == 0:
        raise ValueError(f"beta must list beta_-k .. beta_k (odd length >= 3), got {b.size} values")
    if not np.all(np.isfinite(b)):
        raise ValueError("beta must be finite numbers")
    scale = float(np.abs(b).max())
    if scale == 0:
        raise ValueError("beta must not be all zero")
    if np.abs(b - b[::-1]).max() > 1e-12 * scale:
        raise ValueError(f"beta must be symmetric (beta_-i = beta_i), got {b.tolist()}")
    if abs(b.sum()) > 1e-12 * scale * b.size:
        raise ValueError(f"beta must sum to zero for affine invariance (Section 4), sums to {b.sum():g}")
    while b[0] == 0 and b.size > 3:
        b = b[1:-1]
    return b


def beta_on_circle(beta: np.ndarray, z: np.ndarray) -> np.ndarray:
    """beta(z) for ``|z| = 1`` (real, since beta is symmetric)."""
    K = (len(beta) - 1) // 2
    theta = np.angle(z)
    i = np.arange(1, K + 1)
    return beta[K] + 2.0 * np.cos(np.outer(theta, i)) @ beta[K + 1 :]


def _beta_pair_on_grid(beta: np.ndarray, M: int):
    """(beta(w^j), beta(-w^j)), j = 0..M-1, by the Chebyshev recurrence for cos(i theta) (one cos call)."""
    K = (len(beta) - 1) // 2
    c1 = np.cos(2 * np.pi * np.arange(M) / M)
    bp = np.full(M, beta[K])
    bm = np.full(M, beta[K])
    prev, cur = np.ones(M), c1
    for i in range(1, K + 1):
        bp += 2 * beta[K + i] * cur
        bm += (2 * beta[K + i] * (-1) ** i) * cur  # cos(i (theta + pi)) = (-1)^i cos(i theta)
        prev, cur = cur, 2 * c1 * cur - prev
    return bp, bm


def closed_symbol_grid(beta: np.ndarray, M: int) -> np.ndarray:
    """a(w^j), j = 0..M-1, w = exp(2 pi i / M): a(z) = 2 beta(-z) / (beta(z) + beta(-z)), the symbol of the
    closed refinement on M = 2n points (the Fourier form of eq. 4).  Theorem 3: ValueError where the
    denominator vanishes (diametric roots of alpha on the unit circle)."""
    bp, bm = _beta_pair_on_grid(beta, M)
    den = bp + bm
    scale = np.abs(beta).sum()
    bad = np.flatnonzero(np.abs(den) <= 1e-10 * scale)
    if bad.size:
        j = int(bad[0])
        raise ValueError(
            f"the implicit scheme cannot refine a closed polygon of {M // 2} points: beta(z) + beta(-z) = 0 "
            f"at z = exp(2 pi i {j}/{M}), i.e. alpha has diametric roots +-z on the unit circle "
            "(Kobbelt, Theorem 3)"
        )
    return 2.0 * bm / den


def refine_closed_spectral(P: np.ndarray, beta: np.ndarray, levels: int) -> np.ndarray:
    """``levels`` closed refinements in the Fourier domain (Section 8): the spectrum of the refined polygon
    is the periodically extended spectrum times the symbol, so one FFT and one inverse FFT suffice."""
    if levels == 0:
        return P.copy()
    X = sfft.fft(P, axis=0, workers=-1)
    for _ in range(levels):
        M = 2 * len(X)
        a = closed_symbol_grid(beta, M)
        X = np.concatenate([X, X]) * a[:, None]
    N = len(X)
    Q = sfft.irfft(X[: N // 2 + 1], n=N, axis=0, workers=-1)  # the refined polygon is real
    Q[:: 2**levels] = P  # the old points exactly (they agree to rounding anyway)
    return Q


def refine_open_energy(P: np.ndarray, alpha: np.ndarray) -> np.ndarray:
    """One open refinement (Section 6): the new points minimize ``sum_i |sum_j alpha_j q_{i+j}|^2`` over the
    windows that lie inside the refined polygon, with q_{2i} = p_i.  The normal equations are banded
    (half-bandwidth floor(K/2)) and solved by a banded Cholesky factorization, O(n K^2)."""
    a = np.asarray(alpha, dtype=float)
    K = a.size - 1
    n = len(P)
    Nq = 2 * n - 1
    R = Nq - K  # rows: windows inside the polygon
    nu = n - 1  # unknowns: the odd points
    if R < nu or nu < 1:
        raise ValueError(f"an open polygon needs at least {max(K, 2)} points for this energy, got {n}")
    nb = min(K // 2, nu - 1)
    l = np.arange(nu)
    ab = np.zeros((nb + 1, nu))
    for b in range(nb + 1):
        for j in range(K - 2 * b + 1):
            i = 2 * l + 1 - j
            ok = (i >= 0) & (i <= R - 1) & (l + b < nu)
            ab[b] += np.where(ok, a[j] * a[j + 2 * b], 0.0)
    qe = np.zeros((Nq, P.shape[1]))
    qe[0::2] = P
    rhs = np.empty((nu, P.shape[1]))
    for c in range(P.shape[1]):
        y = np.correlate(qe[:, c], a, "valid")
        rhs[:, c] = -np.convolve(y, a)[1::2]
    try:
        X = solveh_banded(ab, rhs, lower=True)
    except LinAlgError:
        raise ValueError(
            f"the open energy has no unique minimum for {n} points (too few points for "
            f"a roughness measure of length {K + 1})"
        ) from None
    qe[1::2] = X
    return qe


def _deflate(c: np.ndarray, root: float):
    """Divide the polynomial c (highest power first) by (z - root) as often as it divides exactly."""
    m = 0
    scale = np.abs(c).max()
    while c.size > 1:
        q, r = np.polydiv(c, [1.0, -root])
        if abs(r[-1]) > 1e-9 * scale:
            break
        c, m = q, m + 1
    return c, m


def factor_beta(beta, roots: str = "outside"):
    """Theorem 4: (alpha, c) with beta(z) = c * alpha(z) * alpha(1/z) and alpha monic of degree k.

    The roots of beta pair up as (z, 1/z); alpha takes one of each pair: ``roots="outside"`` the ones with
    ``|z| >= 1`` (the paper's example: the four-point beta gives alpha = (2+sqrt3) - (3+sqrt12) z + sqrt3 z^2
    + z^3), ``"inside"`` the others.  Roots on the unit circle (z = 1 included) are split evenly.
    alpha is returned lowest power first; it is complex where no real factorization exists."""
    b = check_beta(beta)
    K = (b.size - 1) // 2
    c = b[::-1].copy()  # polynomial z^K beta(z), highest power first
    c, m1 = _deflate(c, 1.0)
    c, mm1 = _deflate(c, -1.0)
    rest = np.roots(c) if c.size > 1 else np.zeros(0)
    mag = np.abs(rest)
    on = np.abs(mag - 1) < 1e-7
    pick = list(rest[(mag > 1) & ~on] if roots == "outside" else rest[(mag < 1) & ~on])
    circ = rest[on]
    circ = circ[np.argsort(np.angle(circ))]
    pick += list(circ[np.angle(circ) > 0]) if circ.size else []
    pick += [1.0] * (m1 // 2) + [-1.0] * (mm1 // 2)
    if len(pick) != K:
        raise ValueError(
            "beta has unit-circle roots of odd multiplicity: no factorization "
            "beta = c alpha(z) alpha(1/z) with a polynomial alpha of degree k"
        )
    alpha = np.poly(np.array(pick, dtype=complex))[::-1]
    if np.abs(alpha.imag).max() < 1e-10:
        alpha = alpha.real
    z0 = np.exp(0.3j)  # fix the common factor at a sample point
    A = np.polyval(alpha[::-1], z0) * np.polyval(alpha[::-1], 1 / z0)
    scale = Laurent(b, -K)(z0) / A
    scale = scale.real if abs(scale.imag) < 1e-10 * abs(scale) else scale
    return alpha, scale


def bi_infinite_symbol(beta, tol: float = 1e-14, grid: int = 4096):
    """The symbol a(z) = 2 beta(-z)/(beta(z) + beta(-z)) of the global scheme on bi-infinite data, as
    (m, r): a(z) = ((1+z)/2)^m r(z) with the factor (1+z)^m taken out analytically (from beta(-z)) and r
    a Laurent series truncated where its coefficients fall below ``tol`` (relative to the largest).
    Factoring before truncation keeps the sum rules exact (docs/architecture.md, notes on the mathematics)."""
    b = check_beta(beta)
    K = (b.size - 1) // 2
    bm = Laurent(b * (-1.0) ** np.abs(np.arange(-K, K + 1)), -K)  # beta(-z)
    m, rho = bm.factor_half_one_plus_z(tol=1e-9)
    z = np.exp(2j * np.pi * np.arange(grid) / grid)
    den = beta_on_circle(b, z) + beta_on_circle(b, -z)
    if np.abs(den).min() <= 1e-12 * np.abs(b).sum():
        raise ValueError("beta(z) + beta(-z) vanishes on the unit circle: the scheme is unstable (Theorem 3)")
    vals = 2.0 * rho(z) / den
    coef = np.fft.fft(vals).real / grid  # r_j for j = -grid/2 .. grid/2 - 1 (wrapped)
    coef = np.fft.fftshift(coef)
    powers = np.arange(grid) - grid // 2
    keep = np.flatnonzero(np.abs(coef) > tol * np.abs(coef).max())
    lo, hi = keep[0], keep[-1]
    r = Laurent(coef[lo : hi + 1], int(powers[lo]))
    return m, r
