"""The papers' tables, recomputed: Table 1 of the generalized LR paper (C-schemes) and Table 1 of
Kobbelt's paper (variational schemes), each beside the printed values."""
from __future__ import annotations

from subdivstudio import schemes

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

#: Table 1 of Kobbelt's paper: order k -> (steps r combined, proven differentiability C^n)
KOBBELT_TABLE1 = {2: (2, 2), 3: (11, 4), 4: (2, 5), 5: (7, 7), 6: (3, 8), 7: (6, 10), 8: (4, 11),
                  9: (6, 13), 10: (4, 14), 11: (6, 16)}


def glr_table1(ks=range(5), progress=None, cancel=None) -> list[dict]:
    rows = []
    for k in ks:
        s = schemes.make("C", k=k)
        h = holder(s, progress=progress, cancel=cancel)
        paper = GLR_TABLE1.get(k)
        rows.append({
            "k": k, "support": int(support_width(s)), "theorem7": round(theorem7_bound(k), 3),
            "paper_lower": paper and paper[2], "paper_upper": paper and paper[3],
            "lower": h.lower, "upper": h.upper, "exact": h.exact, "continuity": h.continuity,
            "paper_continuity": paper and paper[4], "method": h.method,
        })
    return rows


def kobbelt_table1(orders=range(2, 7), tol: float = 1e-8, progress=None, cancel=None) -> list[dict]:
    """Hölder regularity of the E_k schemes from their bi-infinite masks, truncated at ``tol`` after the
    factor ((1+z)/2)^(2k) is taken out analytically.  Kobbelt's column is a proven lower bound on the
    differentiability.  Ours is exact (invariant polytope) for the truncated mask, and a numerical
    estimate for the true, infinite mask; ``truncation_change`` is how much it moves when the mask is
    truncated at tol/100 instead."""
    rows = []
    for k in orders:
        s = schemes.make("variational", order=k)
        h = holder(s, max_len=6, rioul_L=10, tol=tol, progress=progress, cancel=cancel)
        h2 = holder(s, max_len=6, rioul_L=10, tol=tol / 100, cancel=cancel)
        paper = KOBBELT_TABLE1.get(k)
        status = ("exact for the truncated mask (invariant polytope); estimate for the infinite mask"
                  if h.exact else "interval for the truncated mask; estimate for the infinite mask")
        rows.append({
            "order": k, "paper_steps": paper and paper[0], "paper_class": paper and f"C{paper[1]}",
            "m": h.m, "lower_estimate": h.lower, "upper_estimate": h.upper,
            "truncation_change": max(abs(h.lower - h2.lower), abs(h.upper - h2.upper)),
            "estimated_class": f"C{h.continuity}", "status": status,
        })
    return rows
