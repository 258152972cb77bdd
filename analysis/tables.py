"""The papers' tables, recomputed: Table 1 of the generalized LR paper (C-schemes) and Table 1 of
Kobbelt's paper (variational schemes), each beside the printed values."""

from __future__ import annotations

from subdivstudio import schemes

from .kobbelt_conjecture import KOBBELT_TABLE1, conjecture_table  # noqa: F401
from .linear import support_width
from .regularity import holder, theorem7_bound

#: Table 1 of the generalized LR paper: k -> (support, Theorem 7, numerical lower, numerical upper, C^n)
GLR_TABLE1 = {
    0: (6, 2.0, 2.0, 2.0, 1),
    1: (9, 2.541, 2.622, 2.625, 2),
    2: (12, 3.046, 3.232, 3.239, 3),
    3: (15, 3.524, 3.833, 3.844, 3),
    4: (18, 3.983, 4.425, 4.441, 4),
}


def glr_table1(ks=range(5), progress=None, cancel=None) -> list[dict]:
    """Table 1 of the generalized LR paper (the C-schemes' Hölder regularity), recomputed beside the printed
    values.

    Parameters
    ----------
    ks : iterable of int, default range(5)
        The numbers of smoothing stages k.
    progress, cancel : callable, optional
        As for :func:`subdivstudio.analysis.regularity.holder`.

    Returns
    -------
    list of dict
        One row per k: ``support``, ``theorem7``, the paper's ``paper_lower``, ``paper_upper`` and
        ``paper_continuity`` (None beyond k = 4), and this project's ``lower``, ``upper``, ``exact``,
        ``continuity`` and ``method``.
    """
    rows = []
    for k in ks:
        s = schemes.make("C", k=k)
        h = holder(s, progress=progress, cancel=cancel)
        paper = GLR_TABLE1.get(k)
        rows.append(
            {
                "k": k,
                "support": int(support_width(s)),
                "theorem7": round(theorem7_bound(k), 3),
                "paper_lower": paper and paper[2],
                "paper_upper": paper and paper[3],
                "lower": h.lower,
                "upper": h.upper,
                "certified": h.certified,
                "certificate": h.label,
                "continuity": h.continuity,
                "paper_continuity": paper and paper[4],
                "method": h.method,
            }
        )
    return rows


def kobbelt_table1(
    k_max: int = 11, verify: bool = True, crosscheck_max: int = 0, progress=None, cancel=None
) -> list[dict]:
    """Kobbelt's Table 1 (k = 2..k_max) beside exact-arithmetic intervals for the true, bi-infinite symbol.

    Parameters
    ----------
    k_max : int, default 11
        Last k.
    verify : bool, default True
        Prove each interval in exact arithmetic.
    crosscheck_max : int, default 0
        Add the polytope cross-check for k <= crosscheck_max.
    progress, cancel : callable, optional
        As for :func:`subdivstudio.analysis.kobbelt_conjecture.conjecture_table`.

    Returns
    -------
    list of dict
        The rows of :func:`subdivstudio.analysis.kobbelt_conjecture.conjecture_table`, with the cycle bound and
        the verdict on his C^(2k-2) conjecture.
    """
    return conjecture_table(k_max, verify=verify, crosscheck_max=crosscheck_max, progress=progress, cancel=cancel)
