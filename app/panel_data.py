"""Exactly what each panel plots, as a CSV table: κ(s) and κ′(s) of the whole curve (not the decimated
copy drawn), the edge lengths by index (Figure 8), c/√a against the smoothing stages (Figure 10), the
basis function, the shrinkage |λ₁|^k, and the comparison's second curve.  Arc length from the limit point
of control point 0 (docs/conventions.md)."""

from __future__ import annotations

import numpy as np

from .fileio import atomic_write


def _curvature(results, _extra):
    c = results.curve
    return ["s", "kappa", "kappa_prime"], np.c_[c.arc, c.kappa, c.kappa_prime]


def _edges(results, _extra):
    c = results.curve
    return ["edge", "length"], np.c_[np.arange(len(c.edges)), c.edges]


def _ratios(results, _extra):
    r = results.ratios
    if r is None:
        raise ValueError(f"the c/√a panel has no data: {results.ratios_reason}")
    return ["smoothing_stages", "c_over_sqrt_a_normalized"], np.c_[np.arange(len(r)), r]


def _basis(results, _extra):
    b = results.scheme.basis if results.scheme is not None else None
    if b is None:
        raise ValueError(f"the basis panel has no data: {results.scheme.reason or 'not computed yet'}")
    u, phi = b
    return ["u", "phi"], np.c_[u, phi]


def _shrinkage(results, _extra):
    sh = results.scheme.shrinkage if results.scheme is not None else None
    if not sh:
        raise ValueError("the regularity panel's shrinkage has no data for this scheme")
    ns = sorted(sh)
    columns = np.column_stack([np.arange(len(sh[ns[0]])), *[sh[n] for n in ns]])
    return ["k"] + [f"lambda1_power_k_n{n}" for n in ns], columns


def _compare(results, comp):
    if comp is None or comp.plotted is None:
        raise ValueError("no comparison is shown")
    c = comp.plotted
    return ["s", "kappa", "kappa_prime"], np.c_[c.arc, c.kappa, c.kappa_prime]


TABLES = {
    "CurvaturePanel": _curvature,
    "EdgePanel": _edges,
    "RatioPanel": _ratios,
    "BasisPanel": _basis,
    "RegularityPanel": _shrinkage,
    "ComparePanel": _compare,
}


def panel_table(name: str, results, extra=None) -> tuple:
    """(header, rows) of what panel ``name`` plots for ``results`` (``extra``: the comparison)."""
    if results is None or (name in ("CurvaturePanel", "EdgePanel") and results.curve is None):
        raise ValueError("there is no curve to export")
    return TABLES[name](results, extra)


def table_csv(header, rows) -> str:
    """CSV text: the header line, then each row at full precision (17 significant digits; nan as nan)."""
    lines = [",".join(header)]
    lines += [",".join(f"{v:.17g}" for v in row) for row in np.asarray(rows, dtype=float)]
    return "\n".join(lines) + "\n"


def write_panel_csv(path, name: str, results, extra=None):
    header, rows = panel_table(name, results, extra)
    return atomic_write(path, table_csv(header, rows))
