"""Input checks shared by every scheme: every problem is an error a person can act on, a TypeError for a
wrong type (schemes.inputs) and a ValueError for a wrong value.

Caps (``docs/limits.md``): every parameter is checked against a documented cap *before* any work, so no
request can hang or exhaust memory before it is refused."""

from __future__ import annotations

import os

import numpy as np

from .inputs import count, type_error

#: Default memory budget for one subdivision, in bytes (override with SUBDIV_MEMORY_BUDGET or
#: :func:`set_memory_budget`).  It bounds the *peak* memory of ``subdivide`` (each scheme declares how
#: many output-sized arrays it holds at once, measured in tests/schemes/test_hostile.py).
_DEFAULT_BUDGET = 2 * 1024**3
_budget = None

#: Parameter caps, checked before any work (docs/limits.md says why each is where it is).
CAPS = {
    "k": 64,  # smoothing stages of the L, C, DD and kappa schemes
    "n": 16,  # DD: the 2n-point rule (degree 2n-1 interpolation)
    "order": 16,  # variational: E_order = sum |Delta^order p|^2
    "window": 16,  # local variational: 2r+2 old points per window
    "beta": 65,  # implicit: number of beta coefficients (beta_-32 .. beta_32)
    "levels": 40,  # subdivision levels (the memory budget is usually the tighter limit)
}


def memory_budget() -> int:
    """Bytes that one ``subdivide`` call may use at its peak (result and working arrays).

    Returns
    -------
    int
        The value of :func:`set_memory_budget`, else the environment variable ``SUBDIV_MEMORY_BUDGET``, else
        2 GiB.

    Raises
    ------
    ValueError
        If ``SUBDIV_MEMORY_BUDGET`` is not a positive number of bytes.
    """
    if _budget is not None:
        return _budget
    env = os.environ.get("SUBDIV_MEMORY_BUDGET")
    if env:
        try:
            value = int(float(env))
        except (ValueError, OverflowError):
            raise ValueError(f"SUBDIV_MEMORY_BUDGET must be a number of bytes, got {env!r}") from None
        if value <= 0:
            raise ValueError(f"SUBDIV_MEMORY_BUDGET must be positive, got {env!r}")
        return value
    return _DEFAULT_BUDGET


def set_memory_budget(nbytes) -> None:
    """Set the memory budget of :func:`memory_budget` for this process.

    Parameters
    ----------
    nbytes : int or None
        A positive number of bytes; None restores the default.

    Raises
    ------
    ValueError
        If ``nbytes`` is not a positive number of bytes.
    """
    global _budget
    if nbytes is not None:
        try:
            nbytes = int(nbytes)
        except (TypeError, ValueError, OverflowError):
            raise ValueError(f"memory budget must be a number of bytes, got {nbytes!r}") from None
        if nbytes <= 0:
            raise ValueError(f"memory budget must be positive, got {nbytes}")
    _budget = nbytes


def check_budget(n_points: int, dim: int, copies: float = 4.0) -> None:
    """Refuse a result of ``n_points`` points in ``dim`` coordinates when ``copies`` output-sized float64
    arrays (the scheme's measured peak) would exceed the budget."""
    need = int(n_points) * dim * 8 * copies
    if need > memory_budget():
        raise ValueError(
            f"the result would have {n_points:,} points and need about {_fmt_bytes(need)}, "
            f"over the memory budget of {_fmt_bytes(memory_budget())}; use fewer levels or raise "
            "the budget (schemes.set_memory_budget or SUBDIV_MEMORY_BUDGET)"
        )


def _fmt_bytes(n: float) -> str:
    for unit in ("B", "KiB", "MiB", "GiB", "TiB", "PiB"):
        if n < 1024 or unit == "PiB":
            return f"{n:.1f} {unit}"
        n /= 1024
    return f"{n:.1f} PiB"


def nonneg_int(value, name: str, cap: int | None = None) -> int:
    """A non-negative integer, at most ``cap`` (default: the parameter's entry in :data:`CAPS`, if any).
    Python and numpy integers only: a float (even 2.0), a string or a bool is a TypeError (``k=True`` is
    a slip, not k = 1), as numpy refuses a float count."""
    value = count(value, name)
    if value < 0:
        raise ValueError(f"{name} must be a non-negative integer, got {value}")
    cap = CAPS.get(name) if cap is None else cap
    if cap is not None and value > cap:
        raise ValueError(f"{name} = {value} is over the cap of {cap} (see docs/limits.md)")
    return value


def pos_int(value, name: str, cap: int | None = None) -> int:
    value = nonneg_int(value, name, cap)
    if value < 1:
        raise ValueError(f"{name} must be a positive integer, got {value}")
    return value


def real_array(P) -> np.ndarray:
    """P as a float64 array of real numbers, any shape.  Complex, string or other non-numeric values are
    a TypeError (never silently cut to the real part); integers too large for float64 and ragged
    nestings a ValueError."""
    if P is None or isinstance(P, (str, bytes, bytearray, dict, set, frozenset)):
        raise type_error(P)
    raw = P if isinstance(P, np.ndarray) else None
    if raw is not None and raw.dtype.kind not in "biufO":
        raise TypeError(
            f"points must be real numbers, got an array of {raw.dtype} (complex or non-numeric values are not points)"
        )
    budget_rows = memory_budget() // 8
    if raw is not None and raw.size > budget_rows:
        raise ValueError(f"points: {raw.size:,} coordinates are over the memory budget")
    try:
        A = np.array(P, dtype=float)
    except OverflowError:
        raise ValueError("points must be finite: a coordinate is too large for a float64") from None
    except TypeError as exc:
        raise TypeError(f"points must be real numbers in an (n, d) array: {exc}") from None
    except ValueError as exc:
        if "could not convert" in str(exc):  # a string where a number belongs
            raise TypeError(f"points must be real numbers in an (n, d) array: {exc}") from None
        raise ValueError(f"points must be real numbers in an (n, d) array: {exc}") from None
    return A


def points(P, min_points: int, closed: bool, scheme: str, dims=(1, 2, 3)) -> np.ndarray:
    """Validate a control polygon: a finite, real float64 array of shape (n, d) (see :func:`real_array`
    for the types refused)."""
    A = real_array(P)
    if A.ndim != 2:
        raise ValueError(f"points must be an (n, d) array, got shape {A.shape}")
    if A.shape[1] not in dims:
        raise ValueError(f"{scheme}: points must have {' or '.join(map(str, dims))} coordinates, got {A.shape[1]}")
    bad = ~np.isfinite(A)
    if bad.any():
        i, j = np.argwhere(bad)[0]
        raise ValueError(f"points must be finite: point {i} has {A[i, j]} in coordinate {j}")
    if A.shape[0] < min_points:
        kind = "closed" if closed else "open"
        raise ValueError(f"{scheme} needs at least {min_points} points for a {kind} polygon, got {A.shape[0]}")
    return A


def normalise(P: np.ndarray):
    """(P / 2^e, e) with the largest coordinate of P / 2^e in [1/2, 1): scaling by a power of two is exact,
    so a scheme run on the normalised points and scaled back by 2^e is scale-equivariant to rounding for
    any input from the smallest subnormal to the largest float (no intermediate over- or underflows)."""
    top = float(np.abs(P).max()) if P.size else 0.0
    if top == 0.0:
        return P, 0
    e = int(np.frexp(top)[1])
    return np.ldexp(P, -e), e


def denormalise(Q: np.ndarray, e: int, scheme: str) -> np.ndarray:
    """Q * 2^e; a result beyond the float64 range is an error (never inf or a silently flushed zero)."""
    if e == 0:
        return Q
    own = isinstance(Q, np.ndarray) and Q.dtype == np.float64 and Q.flags.writeable and Q.base is None
    with np.errstate(over="ignore", under="ignore"):
        R = np.ldexp(Q, e, out=Q) if own else np.ldexp(Q, e)  # in place: no second output-sized array
    if not np.all(np.isfinite(R)):
        top = float(np.abs(Q).max())  # inf when Q was scaled in place (it owns its data)
        mag = np.log10(top) + e * np.log10(2.0) if np.isfinite(top) and top > 0 else np.inf
        near = f"near 1e{mag:.0f}" if np.isfinite(mag) else "beyond 1.8e308, the largest float64"
        raise ValueError(
            f"{scheme}: the refined curve leaves the float64 range (coordinates {near}); scale the points down"
        )
    return R


def no_coincident(P: np.ndarray, closed: bool, scheme: str) -> None:
    """Rules that divide by an edge length need distinct consecutive points."""
    E = np.diff(np.vstack([P, P[:1]]) if closed else P, axis=0)
    L = np.sqrt((E * E).sum(axis=1))
    scale = max(float(np.abs(P).max()), np.finfo(float).tiny)
    bad = np.flatnonzero(L <= 1e-14 * scale)
    if bad.size:
        i = int(bad[0])
        raise ValueError(
            f"{scheme}: points {i} and {(i + 1) % len(P)} coincide; remove repeated points "
            "(this rule divides by edge lengths)"
        )
