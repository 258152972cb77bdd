"""Basis functions phi = T^inf delta (generalized LR paper, Section 3.2; Figures 1 and 3), support width,
effective support sigma(tau) (Figure 4) and polynomial / circle reproduction."""

from __future__ import annotations

from fractions import Fraction
from math import prod

import numpy as np

from .linear import is_global, limit_shift, require_linear, support_width


def basis_function(s, levels: int = 10):
    """The basis function φ = T^∞ δ of a linear scheme (generalized LR paper, Section 3.2; Figures 1 and 3).

    Parameters
    ----------
    s : Scheme
        A linear scheme (``kappa`` is refused).
    levels : int, default 10
        Subdivision steps applied to the Kronecker delta; the samples are ``2**-levels`` apart.

    Returns
    -------
    u : ndarray
        Abscissae, increasing, centred so that the delta's control point sits at u = 0; they account for
        the 1/4 shift of each smoothing stage of odd k (docs/conventions.md, abscissae). The samples of the
        closed polygon are unwrapped around the centre of the support (a mask may start at any index).
    phi : ndarray
        The refined delta at ``u``.

    Raises
    ------
    ValueError
        For a non-linear scheme.
    """
    require_linear(s, "a basis function")
    width = support_width(s)
    n = 64 if is_global(s) else int(width) + 6
    c = n // 2
    delta = np.zeros((n, 1))
    delta[c] = 1.0
    phi = s.subdivide(delta, levels=levels, closed=True)[:, 0]
    h = 2.0**-levels
    u = np.arange(len(phi)) * h + limit_shift(s) * (1 - h) - c
    if is_global(s):
        cu = 0.0
    else:  # wrap around the support's centre (a mask may start at any index)
        w = np.abs(phi) @ np.exp(2j * np.pi * u / n)
        cu = np.round(2 * np.angle(w) * n / (2 * np.pi)) / 2
    u = (u - cu + n / 2) % n - n / 2 + cu
    order = np.argsort(u)
    return u[order], phi[order]


def effective_support(s, tau: float = 0.01, levels: int = 10) -> float:
    """The effective support σ(τ) (generalized LR paper, Section 3.2; Figure 4).

    σ(τ) is the least width such that ``|phi(u - c)| <= tau`` for all ``|u| > sigma/2``, with c the centre
    of the basis function's own support, so that σ does not depend on where a mask's indices start
    (Chaikin's 1, 3, 3, 1 at any offset: 3 - 2 sqrt(0.02) = 2.717 at τ = 0.01, as L k = 1); σ(0) is the
    support width. For τ > 0 the crossing is interpolated linearly between the samples of
    :func:`basis_function`.

    Parameters
    ----------
    s : Scheme
        A linear scheme.
    tau : float, default 0.01
        The threshold, τ >= 0.
    levels : int, default 10
        Levels of the sampled basis function.

    Returns
    -------
    float

    Raises
    ------
    ValueError
        For τ < 0 or a non-linear scheme.
    """
    tau = float(tau)
    if tau < 0:
        raise ValueError(f"tau must be non-negative, got {tau}")
    if tau == 0:
        return support_width(s)
    u, phi = basis_function(s, levels)
    a = np.abs(phi)
    above = np.flatnonzero(a > tau)
    if above.size == 0:
        return 0.0
    nz = np.flatnonzero(a)
    centre = 0.5 * (u[nz[0]] + u[nz[-1]]) if not is_global(s) else 0.0
    reach = 0.0
    for i, step in ((above[-1], 1), (above[0], -1)):  # outermost samples above tau, both sides
        j = i + step
        if 0 <= j < len(u):
            f = (a[i] - tau) / (a[i] - a[j])
            x = u[i] + f * (u[j] - u[i])
        else:
            x = u[i]
        reach = max(reach, abs(x - centre))
    return 2.0 * reach


def exact_symbol(s):
    """(coefficients as Fractions, offset) of the scheme's symbol when it is known exactly, else None."""
    if hasattr(s, "exact_symbol"):
        return s.exact_symbol()
    exact = getattr(s, "exact", None)
    if exact is not None and hasattr(exact, "coeffs"):
        return list(exact.coeffs), exact.offset
    return None


def _derivative_at_one(t, j: int) -> float:
    p = t.powers.astype(float)
    fall = np.ones_like(p)
    for l in range(j):
        fall *= p - l
    return float(np.real(np.sum(t.coeffs * fall)))


def _exact_derivative_at_one(c: list, offset: int, j: int) -> Fraction:
    total = Fraction(0)
    for i, x in enumerate(c):
        if x:
            total += x * prod(offset + i - l for l in range(j))
    return total


def reproduction_degree(s, tol: float = 1e-9) -> int:
    """The largest d such that the scheme reproduces every polynomial of degree <= d, from its symbol.

    The criterion of Dyn, Hormann, Sabin and Shen (2008): the symbol t has the factor (1+z)^(d+1) and
    ``t^(j)(1) = 2 prod_{l<j} (tau - l)`` for j <= d, with τ = t'(1)/2; in exact rational arithmetic when the
    symbol is known exactly (L, C, DD, masks: DD n = 8 reproduces degree 15), else to ``tol``.

    Parameters
    ----------
    s : Scheme
        A linear scheme.
    tol : float, default 1e-9
        Relative tolerance of the derivative conditions (schemes without an exact symbol only).

    Returns
    -------
    int
        -1 if not even constants are reproduced.
    """
    require_linear(s, "polynomial reproduction")
    from .linear import factored_symbol

    m, _ = factored_symbol(s)
    ex = exact_symbol(s)
    if ex is not None:
        c, offset = ex
        tau_q = _exact_derivative_at_one(c, offset, 1) / 2
        d = -1
        for j in range(m):
            if _exact_derivative_at_one(c, offset, j) != 2 * prod((tau_q - l for l in range(j)), start=Fraction(1)):
                break
            d = j
        return d
    t = s.symbol()
    tau = _derivative_at_one(t, 1) / 2.0
    d = -1
    for j in range(m):
        want = 2.0 * prod(tau - l for l in range(j))
        got = _derivative_at_one(t, j)
        if abs(got - want) > tol * max(1.0, abs(want)):
            break
        d = j
    return d


def circle_reproduction_error(s, n: int = 9, levels: int = 5, closed: bool = True, seed: int = 0) -> float:
    """The largest radius error of the scheme's output on unevenly spaced points of the unit circle.

    Parameters
    ----------
    s : Scheme
        Any scheme (the κ-schemes reproduce circles: about 1e-15).
    n : int, default 9
        Number of points.
    levels : int, default 5
        Subdivision steps.
    closed : bool, default True
        A closed polygon around the circle, or an open arc of 4 radians.
    seed : int, default 0
        Seed of the random spacing.

    Returns
    -------
    float
        ``max | |Q_i| - 1 |`` over the output points.
    """
    r = np.random.default_rng(seed)
    t = np.sort(r.uniform(0, 2 * np.pi if closed else 4.0, n))
    P = np.c_[np.cos(t), np.sin(t)]
    Q = s.subdivide(P, levels=levels, closed=closed)
    return float(np.abs(np.linalg.norm(Q, axis=1) - 1).max())
