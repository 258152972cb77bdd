"""Subdivision Studio's engine: univariate subdivision schemes on polygons (numpy/scipy only).

    s = schemes.make("kappa", k=4)
    Q = s.subdivide(P, levels=6, closed=True)

Schemes: generalized Lane-Riesenfeld ("L", "C", "DD", "kappa"), Kobbelt's variational schemes
("variational", "implicit"), any mask ("mask", of any arity), the ternary families ("ternary-bspline",
"ternary-4point"), the non-stationary exponential schemes ("exp-bspline", "exp-4point"), and parameter
families (:func:`family`).  See docs/architecture.md for the contract and docs/atlas.md.
"""

from __future__ import annotations

if __name__ != "subdivstudio.schemes":  # one copy of every module: this folder is subdivstudio.schemes
    raise ImportError(
        f"schemes/ is the package subdivstudio.schemes; import it by that name (after pip install -e .), "
        f"not as {__name__!r}"
    )

from .base import Cancelled, Scheme
from .laurent import Laurent
from .mask import Mask, from_mask  # noqa: F401  (any linear binary scheme from its mask)
from .family import Family, family  # noqa: F401  (masks with named parameters)
from .validate import memory_budget, set_memory_budget

_FAMILIES = {
    "L": ("k",),
    "C": ("k",),
    "DD": ("n", "k"),
    "kappa": ("k",),
    "variational": ("order", "window"),
    "implicit": ("beta",),
    "mask": ("coeffs", "offset", "arity"),
    "ternary-bspline": ("degree",),
    "ternary-4point": ("mu",),
    "exp-bspline": ("v0", "theta", "n"),
    "exp-4point": ("v0", "theta", "n"),
    "family": ("coeffs", "offset", "arity", "values"),
}

__all__ = [
    "make",
    "available",
    "from_mask",
    "family",
    "Family",
    "Mask",
    "Scheme",
    "Cancelled",
    "Laurent",
    "memory_budget",
    "set_memory_budget",
]


def available() -> list[str]:
    """The scheme names :func:`make` accepts.

    Returns
    -------
    list of str
        ``["L", "C", "DD", "kappa", "variational", "implicit", "mask", "ternary-bspline",
        "ternary-4point", "exp-bspline", "exp-4point", "family"]``.
    """
    return list(_FAMILIES)


def make(name: str, **params) -> Scheme:
    """Build a scheme by name.

    Parameters
    ----------
    name : str
        One of :func:`available`: ``"L"``, ``"C"``, ``"DD"``, ``"kappa"`` are the generalized
        Lane-Riesenfeld schemes ``T F = S^k Z(F, S F)`` (generalized LR paper, eq. 4) with the smoothing
        operators S_L (uniform B-splines of degree k+1), S_C (the four-point rule), the Dubuc-Deslauriers
        2n-point rule and the circle-preserving S_κ (eq. 14); ``"variational"`` is Kobbelt's minimization of
        ``E_k = sum ||Delta^order p_i||^2`` (Kobbelt, eq. 7), with ``window`` his local schemes (Section 7);
        ``"implicit"`` the scheme of a symmetric β (eq. 3, solvable by Theorem 3); ``"mask"`` any linear
        scheme from its mask (:func:`from_mask`, binary or of any ``arity``); ``"ternary-bspline"``
        (``degree``) and ``"ternary-4point"`` (Hassan-Ivrissimtzis-Dodgson-Sabin, tension ``mu``), see
        :mod:`schemes.mary`; ``"exp-bspline"`` and ``"exp-4point"`` (non-stationary, ``v0``, ``theta`` or
        ``n``), see :mod:`schemes.nonstationary`; ``"family"`` one member of a parameter family
        (:func:`family`: ``coeffs`` the mask's expressions as text, ``offset``, ``arity``, ``values`` the
        parameters' values).
    **params
        ``k`` (smoothing stages, L, C, DD, kappa), ``n`` (DD), ``order`` and ``window`` (variational),
        ``beta`` (implicit), ``coeffs`` and ``offset`` (mask).

    Returns
    -------
    Scheme
        ``make(s.name, **s.params)`` rebuilds it.

    Raises
    ------
    ValueError
        For an unknown name or parameter, or a parameter out of its range (the message names it and what
        is expected; the caps are in docs/limits.md).

    Examples
    --------
    >>> from subdivstudio import schemes
    >>> s = schemes.make("DD", n=3, k=1)
    >>> s.subdivide([[0, 0], [1, 0], [1, 1], [0, 1]], levels=3).shape
    (32, 2)
    >>> schemes.make(s.name, **s.params) == s
    True
    """
    if name not in _FAMILIES:
        raise ValueError(f"unknown scheme {name!r}; valid names: {', '.join(available())}")
    unknown = set(params) - set(_FAMILIES[name])
    if unknown:
        raise ValueError(
            f"scheme {name!r} takes {', '.join(_FAMILIES[name])}; unknown parameter(s): {', '.join(sorted(unknown))}"
        )
    if name in ("L", "C", "DD", "kappa"):
        from .glr import make_lr

        return make_lr(name, **params)
    if name == "variational":
        from .variational import make_variational

        return make_variational(**params)
    if name == "mask":
        return from_mask(params.get("coeffs", ()), params.get("offset", 0), arity=params.get("arity", 2))
    if name.startswith("ternary-"):
        from .mary import ternary_bspline, ternary_four_point

        return ternary_bspline(**params) if name == "ternary-bspline" else ternary_four_point(**params)
    if name == "family":
        from .family import make_member

        return make_member(**params)
    if name.startswith("exp-"):
        from .nonstationary import make_nonstationary

        return make_nonstationary(name, **params)
    from .implicit import make_implicit

    return make_implicit(**params)
