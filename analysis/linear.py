"""Helpers shared by the analyses of linear schemes: symbols, supports and abscissae."""

from __future__ import annotations


def require_linear(s, what: str):
    if not getattr(s, "linear", False):
        raise ValueError(
            f"{what} needs a linear scheme; {s!r} is non-linear (use the curve measures "
            "in subdivstudio.analysis.curves instead)"
        )
    if getattr(s, "arity", 2) != 2:
        raise ValueError(
            f"{what} here is for binary schemes; {s!r} has arity {s.arity} (use "
            "subdivstudio.analysis.mary: holder, support, basis_function, reproduction_degree)"
        )


def is_global(s) -> bool:
    """Kobbelt's global schemes have an infinite (exponentially decaying) mask."""
    return hasattr(s, "factored_symbol")


def factored_symbol(s, tol: float = 1e-10):
    """(m, r) with t(z) = ((1+z)/2)^m r(z) and m maximal."""
    require_linear(s, "the symbol")
    if is_global(s):
        return s.factored_symbol(tol)
    if hasattr(s, "exact_factored_symbol"):
        return s.exact_factored_symbol()
    return s.symbol().factor_half_one_plus_z(tol)


def limit_shift(s) -> float:
    """Where index 0 of the limit sits, in coarse units: k/2 for the generalized LR schemes (each
    smoothing stage shifts the grid by a quarter spacing, Section 1), 0 for interpolatory schemes."""
    return s.limit_shift() if hasattr(s, "limit_shift") else 0.0


def support_width(s) -> float:
    """Width of the support of the basis function: hi - lo of the step's mask (k+2 for L, 3k+6 for C);
    infinite for the global variational schemes."""
    require_linear(s, "the support width")
    if is_global(s):
        return float("inf")
    t = s.symbol()
    return float(t.degree - t.offset)
