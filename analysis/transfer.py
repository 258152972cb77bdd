"""Hölder exponents of Kobbelt's E_k schemes from their true, bi-infinite symbol (no truncated mask).

Kobbelt (1996), Section 5: iterated minimization of ``E_k = sum |Delta^k p_i|^2`` has the symbol
a(omega) = 2 c^(2k) / (c^(2k) + s^(2k)), c = cos(omega/2), s = sin(omega/2) (docs/architecture.md, notes on the
mathematics).  It is non-negative, so the basis function has a non-negative Fourier transform and its
Hölder exponent is its L1-Fourier exponent (the sign of every term in the 2M-th differences at 0 is the
same).  With a = 2 c^(2k) R, R = 1/(c^(2k) + s^(2k)) >= 1, that exponent is

    alpha_k = 2k - log2 rho(T),   (T f)(omega) = R(omega/2) f(omega/2) + R(omega/2 + pi) f(omega/2 + pi),

the transition operator of the factored symbol (Villemoes 1994; Cohen & Daubechies 1996); for the
B-spline (R = 1) it gives 2k - 1.  R(omega/2 + pi) = R(omega/2), and on even functions written in
w = cos^2(omega/2) in [0, 1] the operator reads

    (T phi)(w) = [phi((1 + sqrt w)/2) + phi((1 - sqrt w)/2)] / p(sqrt w),
    p(u) = ((1 + u)/2)^k + ((1 - u)/2)^k,

whose right side is a function of w (both brackets are even in u).  T is a positive operator with an
analytic weight (Ruelle-Perron-Frobenius: a simple leading eigenvalue rho with a positive eigenfunction),
so the Collatz-Wielandt inequalities give a proof: for any phi > 0 on [0, 1],

    mu_lo phi <= T phi <= mu_hi phi on [0, 1]   implies   mu_lo <= rho <= mu_hi,

because T^n 1 is then within the constant factor max phi / min phi of mu^n.  phi is found by Chebyshev
collocation (the eigenfunction's only singularities are the poles w = -tan^2((2j+1) pi / 2k) of 1/p,
so it converges geometrically); the two inequalities, multiplied by p(sqrt w), are polynomial
inequalities with rational coefficients, proved in exact arithmetic by :func:`analysis.exact.positive_on`.
"""

from __future__ import annotations

import math
import time
from dataclasses import dataclass
from fractions import Fraction
from math import comb

import numpy as np
from numpy.polynomial import chebyshev as cheb

from . import exact


def _barycentric(nodes: np.ndarray, x: np.ndarray) -> np.ndarray:
    """Interpolation matrix at x for values at the Chebyshev points (second kind) ``nodes``."""
    n = len(nodes)
    wts = np.ones(n)
    wts[1::2] = -1
    wts[[0, -1]] *= 0.5
    d = x[:, None] - nodes[None, :]
    hit = np.abs(d) < 1e-15
    d[hit] = 1.0
    M = wts / d
    M /= M.sum(axis=1, keepdims=True)
    rows = hit.any(axis=1)
    M[rows] = hit[rows].astype(float)
    return M


def _p_of_u(k: int, u):
    return ((1 + u) / 2) ** k + ((1 - u) / 2) ** k


def default_degree(k: int, digits: float = 14.0) -> int:
    """Chebyshev degree for ~10^-digits accuracy: from the Bernstein ellipse through the nearest pole
    w = -tan^2(pi/2k) of the eigenfunction (x = 2w - 1)."""
    if k <= 1:
        return 8
    x = 1 + 2 * math.tan(math.pi / (2 * k)) ** 2
    rho_b = x + math.sqrt(x * x - 1)
    return int(math.ceil(digits * math.log(10) / math.log(rho_b))) + 12


def leading_eigen(k: int, degree: int | None = None):
    """(rho, c): the leading eigenvalue of T for E_k and the Chebyshev coefficients (in x = 2w - 1) of a
    positive eigenfunction, max 1, by collocation at degree+1 Chebyshev points."""
    D = degree or default_degree(k)
    t = np.cos(np.pi * np.arange(D + 1) / D)
    w = (1 + t) / 2
    u = np.sqrt(w)
    A = (_barycentric(w, (1 + u) / 2) + _barycentric(w, (1 - u) / 2)) / _p_of_u(k, u)[:, None]
    vals, vecs = np.linalg.eig(A)
    i = int(np.argmax(vals.real))
    v = np.real(vecs[:, i])
    v = v / v[np.argmax(np.abs(v))]
    c = cheb.chebfit(t, v, D)
    return float(vals[i].real), c


def apply_T(k: int, c: np.ndarray, w: np.ndarray) -> np.ndarray:
    """(T phi)(w) in floating point, phi given by Chebyshev coefficients in x = 2w - 1."""
    u = np.sqrt(w)
    f = lambda x: cheb.chebval(2 * x - 1, c)  # noqa: E731
    return (f((1 + u) / 2) + f((1 - u) / 2)) / _p_of_u(k, u)


def float_bounds(k: int, c: np.ndarray, samples: int = 4001) -> tuple[float, float]:
    """min and max of T phi / phi on a fine grid of [0, 1] (Collatz-Wielandt, sampled: a careful
    estimate, not a proof; :func:`exact_certificate` is the proof)."""
    w = np.linspace(0.0, 1.0, samples)
    phi = cheb.chebval(2 * w - 1, c)
    if phi.min() <= 0:
        raise ValueError(f"E_{k}: the computed eigenfunction is not positive (degree too low?)")
    q = apply_T(k, c, w) / phi
    return float(q.min()), float(q.max())


def _chebyshev_to_monomial_exact(c) -> list:
    """sum_n c_n T_n(2w - 1) as exact rational coefficients in w (lowest power first)."""
    x = [-1, 2]  # 2w - 1
    T_prev, T_cur = [1], x
    out = exact.pscale([1], exact.fr(float(c[0])))
    if len(c) > 1:
        out = exact.padd(out, exact.pscale(x, exact.fr(float(c[1]))))
    for n in range(2, len(c)):
        T_prev, T_cur = T_cur, exact.padd(exact.pscale(exact.pmul(x, T_cur), 2), exact.pscale(T_prev, -1))
        out = exact.padd(out, exact.pscale(T_cur, exact.fr(float(c[n]))))
    return out


def _even_part_in_w(poly_u: list) -> list:
    """The even part of a polynomial in u, as a polynomial in w = u^2."""
    return poly_u[0::2]


def certificate_polynomials(k: int, c):
    """Exact polynomials in w: phi(w), N(w) = phi((1+sqrt w)/2) + phi((1-sqrt w)/2) and
    H(w) = phi(w) p(sqrt w), so that T phi = N / p and mu phi <= T phi  <=>  N - mu H >= 0."""
    phi = _chebyshev_to_monomial_exact(c)
    # phi((1+u)/2) + phi((1-u)/2) = 2 * even part in u of sum_j phi_j ((1+u)/2)^j
    acc = [Fraction(0)] * len(phi)
    for j, a in enumerate(phi):
        if a:
            for i in range(0, j + 1, 2):
                acc[i] += a * comb(j, i) / Fraction(2**j)
    N = exact.pscale(_even_part_in_w(acc), 2)
    p_w = [Fraction(2 * comb(k, i), 2**k) for i in range(0, k + 1, 2)]
    H = exact.pmul(phi, p_w)
    return phi, N, H


def exact_certificate(k: int, c, mu_lo: Fraction, mu_hi: Fraction) -> tuple[bool, int]:
    """Prove mu_lo <= rho(T) <= mu_hi in exact arithmetic: phi > 0, N - mu_lo H > 0 and mu_hi H - N > 0
    on [0, 1].  Returns (proved, Taylor-model pieces used)."""
    phi, N, H = certificate_polynomials(k, c)
    total = 0
    for poly in (phi, exact.padd(N, exact.pscale(H, -mu_lo)), exact.padd(exact.pscale(H, mu_hi), exact.pscale(N, -1))):
        ok, pieces = exact.positive_on(poly)
        total += pieces
        if not ok:
            return False, total
    return True, total


@dataclass
class EkExponent:
    """The Hölder exponent of Kobbelt's E_k scheme with its error bound (:func:`holder_ek`).

    Attributes
    ----------
    k : int
        The order of the differences minimized.
    estimate : float
        ``2k - log2`` of the collocation eigenvalue.
    lower, upper : float
        The exponent's interval from the Collatz-Wielandt bounds ``rho_upper``, ``rho_lower`` on ρ(T).
    rho_lower, rho_upper : Fraction
        Rational bounds on the spectral radius of the transition operator.
    verified : bool
        The bounds are proved in exact rational arithmetic.
    degree : int
        Chebyshev degree of the collocation.
    pieces : int
        Dyadic pieces the exact positivity proof used.
    seconds : float
        Time the computation took.
    """

    k: int
    estimate: float  # 2k - log2 of the collocation eigenvalue
    lower: float  # Hölder exponent interval from the Collatz-Wielandt bounds
    upper: float
    rho_lower: Fraction
    rho_upper: Fraction
    verified: bool  # the interval is proved in exact rational arithmetic
    degree: int
    pieces: int
    seconds: float

    @property
    def width(self) -> float:
        return self.upper - self.lower

    @property
    def continuity(self) -> int:
        """n with the limit curves C^n: the largest integer below the exponent's lower bound."""
        return int(math.ceil(self.lower)) - 1

    @property
    def label(self) -> str:
        return (
            "verified in exact arithmetic"
            if self.verified
            else "Collatz-Wielandt bounds sampled on a grid (not a proof)"
        )

    def as_dict(self) -> dict:
        return {
            "k": self.k,
            "estimate": self.estimate,
            "lower": self.lower,
            "upper": self.upper,
            "width": self.width,
            "rho_lower": float(self.rho_lower),
            "rho_upper": float(self.rho_upper),
            "verified": self.verified,
            "certificate": self.label,
            "degree": self.degree,
            "pieces": self.pieces,
            "seconds": self.seconds,
            "continuity": self.continuity,
        }


def holder_ek(k: int, degree: int | None = None, verify: bool = True, margin: float = 2e-13) -> EkExponent:
    """The Hölder exponent of E_k (Kobbelt 1996, Section 5, Table 1) from the true bi-infinite symbol.

    The exponent is ``2k - log2 rho(T)`` for the transition operator T of the factored symbol (see the module
    docstring). The float Collatz-Wielandt range [q_min, q_max] of the collocation eigenfunction is widened by
    ``margin`` (relative) and, with ``verify``, proved in exact arithmetic (widened tenfold up to three times
    if a proof fails).

    Parameters
    ----------
    k : int
        The order of the differences, k >= 1.
    degree : int, optional
        Chebyshev degree of the collocation (default: :func:`default_degree`).
    verify : bool, default True
        Prove the bounds in exact arithmetic.
    margin : float, default 2e-13
        Relative widening of the float bounds before the proof.

    Returns
    -------
    EkExponent
        For k = 2: 2.512791571389 (Kobbelt proves C^2).

    Raises
    ------
    ValueError
        For k < 1.
    """
    k = int(k)
    if k < 1:
        raise ValueError(f"E_k needs k >= 1, got {k}")
    t0 = time.perf_counter()
    D = degree or default_degree(k)
    rho, c = leading_eigen(k, D)
    qlo, qhi = float_bounds(k, c)
    verified, pieces = False, 0
    for attempt in range(4):
        m = margin * 10**attempt
        mu_lo, mu_hi = exact.fr(qlo * (1 - m)), exact.fr(qhi * (1 + m))
        if not verify:
            break
        verified, pieces = exact_certificate(k, c, mu_lo, mu_hi)
        if verified:
            break
    lo_hi = exact.log2_bounds(mu_hi)
    hi_lo = exact.log2_bounds(mu_lo)
    return EkExponent(
        k,
        2 * k - math.log2(rho),
        2 * k - lo_hi[1],
        2 * k - hi_lo[0],
        mu_lo,
        mu_hi,
        verified,
        D,
        pieces,
        time.perf_counter() - t0,
    )
