"""What the viewport's curve is coloured by, over which range, and how the colour bar labels it.

* the quantity (``view["colour_by"]``): the signed curvature κ, its size |κ|, its derivative κ′ = dκ/ds
  (Figure 9's two plots), or the length of the edge leaving each point (Figure 8);
* the range (``view["colour_range"]``): the curve's whole range, or a robust one between the
  ``ROBUST_PERCENTILES`` of its values, whose clipped ends the bar marks with ≤ and ≥;
* a signed quantity whose range holds 0 gets a diverging map centred on zero (symmetric limits, the zero
  marked on the bar), so that inflections show: with a sequential map κ = 0 was one colour among others;
* labels with as many digits as the range needs (:func:`tick_labels`): circle8 under S_κ read 1.00 five
  times over a variation of 1e-6; a range narrow beside its size is labelled as offsets from its centre.

Every number here is of the full curve (``CurveResult.colour_ranges``, app.pipeline), not of the
decimated copy the viewport draws."""

from __future__ import annotations

import math

import numpy as np
from matplotlib.colors import LinearSegmentedColormap

QUANTITIES = {"kappa": "curvature κ", "abs_kappa": "|κ|", "kappa_prime": "κ′ = dκ/ds", "edge": "edge length"}
SIGNED = {"kappa", "kappa_prime"}
RANGES = {"full": "whole range", "robust": "robust (1st–99th percentile)"}
ROBUST_PERCENTILES = (1.0, 99.0)
SEQUENTIAL = "plasma"
#: blue below zero, dark at zero, red above: a light middle (RdBu) made the curve vanish on the white
#: background where κ = 0, exactly where an inflection is
DIVERGING = LinearSegmentedColormap.from_list(
    "kappa_diverging", ["#8fbfff", "#2166c4", "#262626", "#cc3311", "#ffab8a"]
)
FLAT = 1e-9  # a range narrower than this (relative) is rounding: the colour is one
PERCENTILE_SAMPLES = 200_000  # percentiles of longer curves from an evenly strided sample


def point_values(kappa, kappa_prime, edges, closed, quantity: str) -> np.ndarray:
    """The quantity at each point of a curve: κ, |κ|, κ′, or the length of the edge leaving the point
    (an open curve's last point: the edge arriving at it)."""
    if quantity == "kappa":
        return np.asarray(kappa, dtype=float)
    if quantity == "abs_kappa":
        return np.abs(kappa)
    if quantity == "kappa_prime":
        return np.asarray(kappa_prime, dtype=float)
    if quantity == "edge":
        e = np.asarray(edges, dtype=float)
        n = len(kappa)
        if not len(e):
            return np.zeros(n)
        return e[np.minimum(np.arange(n), len(e) - 1)]
    raise ValueError(f"colour by: expected one of {', '.join(QUANTITIES)}, got {quantity!r}")


def ranges(values) -> tuple:
    """(min, max, robust low, robust high) of the finite ``values`` (percentiles ROBUST_PERCENTILES of at
    most PERCENTILE_SAMPLES evenly strided values); None when none is finite."""
    v = np.asarray(values, dtype=float)
    v = v[np.isfinite(v)]
    if not v.size:
        return None
    step = max(1, v.size // PERCENTILE_SAMPLES)
    lo, hi = np.percentile(v[::step], ROBUST_PERCENTILES)
    return float(v.min()), float(v.max()), float(lo), float(hi)


def limits(stats, quantity: str, mode: str = "full") -> tuple:
    """(lo, hi, clipped low, clipped high, diverging) of the colours: the whole range or the robust one
    (clipped ends said), made symmetric about zero for a signed quantity whose range holds zero; a flat
    range is widened by ±0.5 (a circle's κ) so that it has a direction."""
    if stats is None:
        return -1.0, 1.0, False, False, False
    vmin, vmax, plo, phi = stats
    lo, hi = (plo, phi) if mode == "robust" else (vmin, vmax)
    clip_lo, clip_hi = mode == "robust" and lo > vmin, mode == "robust" and hi < vmax
    diverging = quantity in SIGNED and lo < 0 < hi
    if diverging:
        m = max(-lo, hi)
        clip_lo, clip_hi = clip_lo and -m > vmin, clip_hi and m < vmax
        lo, hi = -m, m
    if hi - lo < FLAT * max(1.0, abs(lo), abs(hi)):
        lo, hi = lo - 0.5, hi + 0.5
    return lo, hi, clip_lo, clip_hi, diverging


def _fixed(v: float, decimals: int) -> str:
    text = f"{v:.{decimals}f}"
    return "0" if float(text) == 0 else text


def tick_labels(lo: float, hi: float, n: int = 5) -> tuple:
    """(labels, offset) for ``n`` evenly spaced values from ``lo`` to ``hi``: each label with as many
    decimals as the spacing needs (adjacent labels always differ); where that would be more than 7
    significant digits (a narrow range far from zero), labels of the values minus ``offset`` (the range's
    centre, rounded), in scientific notation, and ``offset`` the text to say beside the title (else "")."""
    values = np.linspace(lo, hi, n)
    step = (hi - lo) / max(n - 1, 1)
    size = max(abs(lo), abs(hi))
    if step <= 0 or not math.isfinite(step):
        return [f"{v:.3g}" for v in values], ""
    decimals = max(0, math.ceil(-math.log10(step)) + 2)
    digits = (math.floor(math.log10(size)) + 1 if size >= 1 else 1) + decimals
    if digits <= 7 and (size == 0 or size >= 1e-3 or decimals <= 6):
        labels = [_fixed(v, decimals) for v in values]
        if len(set(labels)) == len(labels):
            return labels, ""
    if size < 1e-3 or size / step < 1e3:  # small numbers: scientific, no offset
        sig = max(2, math.ceil(math.log10(size / step)) + 2) if size > 0 else 2
        return [f"{v:.{sig - 1}e}" if abs(v) > 1e-3 * step else "0" for v in values], ""
    centre = 0.5 * (lo + hi)
    for places in range(1, 18):  # the shortest offset within half the range of the centre
        offset = float(f"{centre:.{places}g}")
        if abs(offset - centre) <= 0.5 * (hi - lo):
            break
    labels = [f"{v - offset:+.2e}" if abs(v - offset) > 1e-3 * step else "0" for v in values]
    return labels, f"{offset:.{places}g}"


def colour_of(curve, view) -> tuple:
    """(quantity, values at the drawn points, app.colouring.limits) of the view's colouring of ``curve``
    (a decimated copy: its ranges are the full curve's)."""
    quantity = view.get("colour_by", "kappa")
    edges = curve.point_edges if curve.point_edges is not None else curve.edges
    values = point_values(curve.kappa, curve.kappa_prime, edges, curve.closed, quantity)
    stats = (curve.colour_ranges or {}).get(quantity) if curve.colour_ranges else ranges(values)
    return quantity, values, limits(stats, quantity, view.get("colour_range", "full"))
