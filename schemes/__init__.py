"""Subdivision Studio's engine: univariate subdivision schemes on polygons (numpy/scipy only).

    s = schemes.make("kappa", k=4)
    Q = s.subdivide(P, levels=6, closed=True)

Schemes: generalized Lane-Riesenfeld ("L", "C", "DD", "kappa") and Kobbelt's variational schemes
("variational", "implicit").  See DESIGN.md for the contract.
"""
from __future__ import annotations

if __name__ != "subdivstudio.schemes":  # one copy of every module: this folder is subdivstudio.schemes
    raise ImportError(f"schemes/ is the package subdivstudio.schemes; import it by that name (after pip install -e .), "
                      f"not as {__name__!r}")

from .base import Cancelled, Scheme
from .laurent import Laurent
from .mask import Mask, from_mask  # noqa: F401  (any linear binary scheme from its mask)
from .validate import memory_budget, set_memory_budget

_FAMILIES = {
    "L": ("k",),
    "C": ("k",),
    "DD": ("n", "k"),
    "kappa": ("k",),
    "variational": ("order", "window"),
    "implicit": ("beta",),
    "mask": ("coeffs", "offset"),
}

__all__ = ["make", "available", "from_mask", "Mask", "Scheme", "Cancelled", "Laurent", "memory_budget", "set_memory_budget"]


def available() -> list[str]:
    """The scheme names :func:`make` accepts."""
    return list(_FAMILIES)


def make(name: str, **params) -> Scheme:
    """Build a scheme by name: ``make("L", k=3)``, ``make("DD", n=3, k=1)``, ``make("variational",
    order=3)``, ``make("implicit", beta=[1, 0, -9, 16, -9, 0, 1])`` ...

    ``schemes.make(s.name, **s.params)`` rebuilds ``s``."""
    if name not in _FAMILIES:
        raise ValueError(f"unknown scheme {name!r}; valid names: {', '.join(available())}")
    unknown = set(params) - set(_FAMILIES[name])
    if unknown:
        raise ValueError(f"scheme {name!r} takes {', '.join(_FAMILIES[name])}; "
                         f"unknown parameter(s): {', '.join(sorted(unknown))}")
    if name in ("L", "C", "DD", "kappa"):
        from .glr import make_lr
        return make_lr(name, **params)
    if name == "variational":
        from .variational import make_variational
        return make_variational(**params)
    if name == "mask":
        return from_mask(params.get("coeffs", ()), params.get("offset", 0))
    from .implicit import make_implicit
    return make_implicit(**params)
