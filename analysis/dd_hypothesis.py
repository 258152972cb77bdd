"""The Dubuc–Deslauriers hypothesis of the generalized Lane–Riesenfeld paper (conclusion): "for the
generalized Dubuc–Deslauriers schemes, the smoothness of the limit curves increases with the number of
smoothing stages for any n, although the tools developed in Section 4.3 are insufficient to prove this
hypothesis".

For each 2n-point smoothing operator and k = 0..k_max smoothing stages the Hölder exponent is computed
with an interval (:func:`cell`): the exact-arithmetic certificate of :func:`analysis.certificates.certify`
where the difference matrices are small enough, otherwise the invariant-polytope result of
:func:`analysis.regularity.holder` (a float LP certificate).  Each cell says which.  Along each row the
step k -> k + 1 is *established* when the lower end of k + 1 exceeds the upper end of k
(:func:`increases`); what that proves is the finite statement for the cells computed, with the
certificate each cell carries, and nothing about k beyond the table.
"""

from __future__ import annotations

import time
from dataclasses import asdict, dataclass

from .progress import check, report

VERIFIED, NUMERICAL = "verified in exact arithmetic", "certified numerically"


@dataclass
class Cell:
    """One (n, k) entry: the exponent interval, its C^n class and how it was obtained."""

    n: int
    k: int
    lower: float
    upper: float
    certificate: str
    method: str
    seconds: float

    @property
    def continuity(self) -> int:
        import math

        return int(math.ceil(self.lower - 1e-9)) - 1

    def as_dict(self) -> dict:
        d = asdict(self)
        d["continuity"] = self.continuity
        return d


def cell(n: int, k: int, exact_max_dimension: int = 14) -> Cell:
    """The Hölder interval of ``DD(n, k)``; exact certificate when its difference matrices have dimension
    at most ``exact_max_dimension`` and the exact check succeeds, else the float certificate."""
    from subdivstudio import schemes
    from .certificates import certify
    from .regularity import holder

    s = schemes.make("DD", n=n, k=k)
    t0 = time.perf_counter()
    h = holder(s)
    lo, hi, how, label = h.lower, h.upper, h.method, NUMERICAL
    if exact_max_dimension > 0:
        try:
            c = certify(s, max_dimension=exact_max_dimension)
        except ValueError:
            c = None
        if c is not None and c.verified:
            lo, hi, how, label = c.lower, c.upper, c.note, VERIFIED
    return Cell(n, k, float(lo), float(hi), label, how, time.perf_counter() - t0)


def table(
    n_values=range(2, 7), k_values=range(0, 7), exact_max_dimension: int = 14, progress=None, cancel=None
) -> list[Cell]:
    """Every cell of the hypothesis table; ``progress(fraction, message)`` after each cell, ``cancel()``
    checked before each (:mod:`analysis.progress`)."""
    cells = []
    pairs = [(n, k) for n in n_values for k in k_values]
    for i, (n, k) in enumerate(pairs):
        check(cancel, "the Dubuc-Deslauriers table")
        cells.append(cell(n, k, exact_max_dimension))
        report(progress, (i + 1) / len(pairs), f"DD n = {n}, k = {k}")
    return cells


def increases(cells: list[Cell]) -> dict:
    """Per n, for each computed k -> k + 1: ``"increases"`` (lower(k+1) > upper(k)), ``"decreases"``
    (upper(k+1) < lower(k)) or ``"undecided"`` (the intervals overlap)."""
    by: dict = {}
    for c in cells:
        by.setdefault(c.n, {})[c.k] = c
    out = {}
    for n, row in sorted(by.items()):
        steps = {}
        for k in sorted(row):
            if k + 1 in row:
                a, b = row[k], row[k + 1]
                steps[k] = "increases" if b.lower > a.upper else "decreases" if b.upper < a.lower else "undecided"
        out[n] = steps
    return out
