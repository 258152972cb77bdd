"""What the studio's regularity panel says about schemes without a Hölder polytope run of their own:

- a non-linear scheme (S_κ): the numerical regularity estimate of :mod:`analysis.estimate` on its fixed
  test polygon, with the same estimate of the linear C-scheme of the same k beside it for comparison, and
  the geometric (arc-length) exponent over the test polygons of :mod:`analysis.geometric`, the quantity
  the generalized LR paper's Section 5 asks about (docs/kappa-geometric.md);
- Kobbelt's variational scheme E_k: his conjecture C^(2k-2) (Kobbelt 1996, Section 5, after Theorem 5)
  against the exponent interval and the cycle bound log2(1 + 3^k) (:mod:`analysis.kobbelt_conjecture`).

Both run on a worker thread (app.qt.updates); nothing here touches Qt."""

from __future__ import annotations

from dataclasses import dataclass

from subdivstudio import schemes
from subdivstudio.analysis import estimate as _estimate
from subdivstudio.analysis import geometric as _geometric
from subdivstudio.analysis import kobbelt_conjecture as kc
from subdivstudio.analysis.progress import check, report

LEVELS = 9  # finest level of the estimate: 0.1-0.4 s per scheme
GEOMETRIC_LEVEL = 10  # finest level of the geometric exponent in the studio (11 in the CLI and docs)


@dataclass
class EstimateComparison:
    """The estimate of a non-linear scheme and, when there is one, of its linear reference scheme."""

    label: str
    estimate: _estimate.Estimate
    reference_label: str | None = None
    reference: _estimate.Estimate | None = None
    geometric: _geometric.GeometricExponent | None = None


def label(s) -> str:
    params = ", ".join(f"{k}={v}" for k, v in s.params.items() if v is not None)
    name = {"kappa": "κ-scheme", "C": "C-scheme"}.get(s.name, s.name)
    return f"{name} {params}".strip()


def reference_scheme(s):
    """The linear scheme to compare a non-linear one with (the C-scheme of the same k for S_κ)."""
    return schemes.make("C", **s.params) if s.name == "kappa" else None


def estimate_comparison(s, levels: int = LEVELS, progress=None, cancel=None) -> EstimateComparison:
    report(progress, 0.0, f"estimate of {label(s)}")
    out = EstimateComparison(label(s), _estimate.estimate(s, levels=levels))
    ref = reference_scheme(s)
    if ref is not None:
        check(cancel, "regularity estimate")
        report(progress, 0.5, f"estimate of {label(ref)}")
        out.reference_label, out.reference = label(ref), _estimate.estimate(ref, levels=levels)
    if s.name == "kappa":
        check(cancel, "regularity estimate")
        report(progress, 0.75, f"geometric exponent of {label(s)}")
        try:
            out.geometric = _geometric.geometric_exponent(s, last=GEOMETRIC_LEVEL)
        except ValueError:
            out.geometric = None
    report(progress, 1.0, "done")
    return out


def format_estimate(est) -> str:
    return f"{est.parametric:.3f} ± {est.parametric_spread:.3f}"


def estimate_line(c: EstimateComparison) -> str:
    e = c.estimate
    text = (
        f"{c.label} (no symbol): estimated parametric exponent ≈ {format_estimate(e)} (m = {e.order}, levels "
        f"{e.levels[0]}–{e.levels[1]} of a test polygon; ± = spread of the rates)"
    )
    if c.reference is not None:
        text += f"; {c.reference_label}: {format_estimate(c.reference)}"
    g = c.geometric
    if g is not None:
        text += (
            f"\ngeometric exponent (arc length, measured on {len(g.per_polygon)} test polygons): "
            f"{g.low:.3f}–{g.high:.3f}" + (f" (G^{max(int(g.low - 1e-9), 0)})" if g.low > 1 else "")
        )
    return text


def kobbelt_applies(s) -> bool:
    return s.name == "variational" and s.params.get("window") is None


def kobbelt_line(k: int, verify: bool = True) -> str:
    """One sentence: the conjecture's verdict for E_k with the numbers it rests on."""
    r = kc.row(k, verify=verify)
    target = r["conjectured"]
    if r["verdict"] == kc.DISPROVED:
        why = f"cycle bound log2(1+3^{k}) = {r['cycle_bound']:.4f} < {target}"
    elif r["verdict"] in (kc.CONTRADICTED, kc.PROVED_BELOW):
        why = f"exponent {r['exponent']:.4f} (≤ {r['upper']:.4f}) < {target}"
    elif r["verdict"] == kc.HOLDS:
        why = f"exponent {r['exponent']:.4f} (≥ {r['lower']:.4f}) > {target}"
    else:
        why = f"exponent in [{r['lower']:.4f}, {r['upper']:.4f}]"
    cert = r["certificate"]
    return f"Kobbelt conjectured C^{target} for E_{k}: {why}: {r['verdict']} ({cert})"
