"""Input checks shared by every scheme: every problem is a ValueError a person can act on."""
from __future__ import annotations

import numbers
import os

import numpy as np

#: Default memory budget for one subdivision result, in bytes (override with SUBDIV_MEMORY_BUDGET or
#: :func:`set_memory_budget`).
_DEFAULT_BUDGET = 2 * 1024 ** 3
_budget = None


def memory_budget() -> int:
    """Bytes that one ``subdivide`` call may allocate for its output (working copies included)."""
    if _budget is not None:
        return _budget
    env = os.environ.get("SUBDIV_MEMORY_BUDGET")
    if env:
        try:
            return int(float(env))
        except ValueError:
            raise ValueError(f"SUBDIV_MEMORY_BUDGET must be a number of bytes, got {env!r}") from None
    return _DEFAULT_BUDGET


def set_memory_budget(nbytes) -> None:
    """Set the memory budget in bytes (None restores the default)."""
    global _budget
    if nbytes is not None:
        nbytes = int(nbytes)
        if nbytes <= 0:
            raise ValueError(f"memory budget must be positive, got {nbytes}")
    _budget = nbytes


def check_budget(n_points: int, dim: int, copies: float = 4.0) -> None:
    need = int(n_points * dim * 8 * copies)
    if need > memory_budget():
        raise ValueError(
            f"the result would have {n_points:,} points and need about {_fmt_bytes(need)}, "
            f"over the memory budget of {_fmt_bytes(memory_budget())}; use fewer levels or raise "
            "the budget (schemes.set_memory_budget or SUBDIV_MEMORY_BUDGET)")


def _fmt_bytes(n: float) -> str:
    for unit in ("B", "KiB", "MiB", "GiB", "TiB", "PiB"):
        if n < 1024 or unit == "PiB":
            return f"{n:.1f} {unit}"
        n /= 1024
    return f"{n:.1f} PiB"


def nonneg_int(value, name: str) -> int:
    if isinstance(value, bool) or not isinstance(value, numbers.Integral):
        if isinstance(value, numbers.Real) and float(value).is_integer():
            value = int(value)
        else:
            raise ValueError(f"{name} must be a non-negative integer, got {value!r}")
    value = int(value)
    if value < 0:
        raise ValueError(f"{name} must be a non-negative integer, got {value}")
    return value


def pos_int(value, name: str) -> int:
    value = nonneg_int(value, name)
    if value < 1:
        raise ValueError(f"{name} must be a positive integer, got {value}")
    return value


def points(P, min_points: int, closed: bool, scheme: str, dims=(1, 2, 3)) -> np.ndarray:
    """Validate a control polygon: a finite float64 array of shape (n, d)."""
    try:
        A = np.array(P, dtype=float)
    except (TypeError, ValueError) as exc:
        raise ValueError(f"points must be numbers in an (n, d) array: {exc}") from None
    if A.ndim != 2:
        raise ValueError(f"points must be an (n, d) array, got shape {A.shape}")
    if A.shape[1] not in dims:
        raise ValueError(f"{scheme}: points must have {' or '.join(map(str, dims))} coordinates, "
                         f"got {A.shape[1]}")
    bad = ~np.isfinite(A)
    if bad.any():
        i, j = np.argwhere(bad)[0]
        raise ValueError(f"points must be finite: point {i} has {A[i, j]} in coordinate {j}")
    if A.shape[0] < min_points:
        kind = "closed" if closed else "open"
        raise ValueError(f"{scheme} needs at least {min_points} points for a {kind} polygon, "
                         f"got {A.shape[0]}")
    return A


def no_coincident(P: np.ndarray, closed: bool, scheme: str) -> None:
    """Rules that divide by an edge length need distinct consecutive points."""
    E = np.diff(np.vstack([P, P[:1]]) if closed else P, axis=0)
    L = np.sqrt((E * E).sum(axis=1))
    scale = max(float(np.abs(P).max()), np.finfo(float).tiny)
    bad = np.flatnonzero(L <= 1e-14 * scale)
    if bad.size:
        i = int(bad[0])
        raise ValueError(f"{scheme}: points {i} and {(i + 1) % len(P)} coincide; remove repeated points "
                         "(this rule divides by edge lengths)")
