"""Upper bounds on the Hölder exponent from the cycles of omega -> 2 omega (mod 2 pi).

If {omega_1, ..., omega_p} is a cycle of the doubling map other than {0}, the basis function satisfies
``phi^(2^(p n) omega_1 + 2 pi l) = phi^(omega_1 + 2 pi l) * prod_i (a(omega_i)/2)^n``, and a C^alpha
basis function has ``|phi^(xi)| = O(|xi|^-alpha)``; so (Cohen & Daubechies 1996; Daubechies, Ten Lectures, 7.1)

    ``alpha <= -(1/p) sum_i log2 |a(omega_i) / 2|``.

For a closed polygon this is an exact statement about the scheme's own output: for the 2-cycle
{2 pi/3, 4 pi/3} the equilateral triangle's samples are an eigenvector of every closed linear scheme,
the DFT coefficient at that frequency is multiplied by a/2 per level, and its n-th difference by
sqrt(3)^n: a C^n limit needs ``2^n |a/2| <= 1`` (docs/architecture.md, notes on the mathematics).  For Kobbelt's E_k,
a/2 = 1/(1 + 3^k) there and the bound is log2(1 + 3^k).
The bound needs phi^(omega_1 + 2 pi l) != 0 for some l; it holds for interpolatory schemes (the sum
over l is 1) and for the B-spline-like schemes of the papers.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

from .linear import factored_symbol, is_global, require_linear


def half_symbol_modulus(s, omega) -> np.ndarray:
    """``|a(e^(i omega))| / 2`` of a linear scheme (1 at omega = 0), evaluated in the factored form
    ``|cos(omega/2)|^m |r(e^(i omega))| / 2`` so that the zero at pi loses no digits.  Kobbelt's global
    schemes: the rational symbol 2 beta(-z)/(beta(z) + beta(-z)) itself, not a truncation."""
    require_linear(s, "the symbol")
    omega = np.atleast_1d(np.asarray(omega, dtype=float))
    z = np.exp(1j * omega)
    if is_global(s):
        from subdivstudio.schemes.kobbelt import beta_on_circle
        from subdivstudio.schemes.laurent import Laurent

        b = s.beta
        K = (len(b) - 1) // 2
        m, rest = Laurent(b * (-1.0) ** np.abs(np.arange(-K, K + 1)), -K).factor_half_one_plus_z(1e-9)
        r = 2.0 * rest(z) / (beta_on_circle(b, z) + beta_on_circle(b, -z))
    else:
        m, r_l = factored_symbol(s)
        r = r_l(z)
    return np.abs(np.cos(omega / 2)) ** m * np.abs(r) / 2.0


def doubling_cycles(max_period: int = 8) -> list[tuple]:
    """Every cycle of omega -> 2 omega mod 2 pi with primitive period p <= max_period, other than {0}, as
    tuples of integers j (omega = 2 pi j / (2^p - 1)) starting at the smallest, with the period."""
    out = []
    for p in range(1, max_period + 1):
        q = 2**p - 1
        seen = set()
        for j in range(1, q):
            if j in seen:
                continue
            orbit = [j]
            x = (2 * j) % q
            while x != j:
                orbit.append(x)
                x = (2 * x) % q
            seen.update(orbit)
            if len(orbit) == p:
                out.append((p, tuple(orbit)))
    return out


@dataclass
class CycleBound:
    """The best cycle bound on the Hölder exponent of a linear scheme (:func:`cycle_bound`).

    Attributes
    ----------
    bound : float
        The smallest upper bound on the Hölder exponent over the cycles scanned (inf if every cycle meets a
        zero of the symbol).
    period : int
        The period of the cycle attaining it.
    omegas : tuple
        That cycle, in units of π.
    factor : float
        ``|prod a(omega_i)/2|^(1/p)`` over the cycle.
    scanned : int
        Number of cycles scanned.
    """

    bound: float  # the best (smallest) upper bound on the Hölder exponent
    period: int
    omegas: tuple  # the cycle attaining it, in units of pi
    factor: float  # |prod a(omega_i)/2|^(1/p)
    scanned: int  # cycles scanned

    def as_dict(self) -> dict:
        return {
            "bound": self.bound,
            "period": self.period,
            "omegas_over_pi": list(self.omegas),
            "factor": self.factor,
            "scanned": self.scanned,
        }


def cycle_bound(s, max_period: int = 8) -> CycleBound:
    """The smallest cycle bound over all cycles of ω -> 2ω of period <= ``max_period`` (module docstring).

    Parameters
    ----------
    s : Scheme
        A linear scheme (Kobbelt's global schemes use their rational symbol, not a truncation).
    max_period : int, default 8
        Longest cycle period scanned.

    Returns
    -------
    CycleBound
        For E_k the best cycle is the equilateral triangle's {2π/3, 4π/3}, with bound log2(1 + 3^k).
    """
    cycles = doubling_cycles(max_period)
    best = CycleBound(math.inf, 0, (), 0.0, len(cycles))
    for p, js in cycles:
        q = 2**p - 1
        om = 2 * np.pi * np.array(js) / q
        vals = half_symbol_modulus(s, om)
        if np.any(vals <= 1e-300):
            continue
        b = -float(np.sum(np.log2(vals))) / p
        if b < best.bound - 1e-12:
            best = CycleBound(b, p, tuple(2 * j / q for j in js), float(np.prod(vals) ** (1 / p)), len(cycles))
    return best


def ek_triangle_bound(k: int) -> float:
    """log2(1 + 3^k): the 2-cycle {2 pi/3, 4 pi/3} bound for E_k in closed form."""
    return math.log2(1 + 3**k)
