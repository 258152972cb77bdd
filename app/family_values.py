"""The values of a parameter family's named parameters in the studio (no Qt): the family a typed mask
makes, and the exact rational values a slider stands for.

A slider of ``steps`` steps over ``[lo, hi]`` (exact rationals) stands for the values
``lo + (hi - lo) i / steps``, i = 0 .. steps, kept as exact text (``"1/16"``): the member's mask is then
exact, and the analysis of a dyadic value is that of its exact mask (schemes.family)."""

from __future__ import annotations

from fractions import Fraction

from subdivstudio import schemes
from subdivstudio.schemes.expressions import exact_number

#: values tried, in order, for a parameter a newly typed family introduces: the first whose member the
#: engine accepts (converges) is taken
FIRST_VALUES = ("0", "1/16", "1/8", "-1/16", "1/4", "1/2", "1")
#: a slider's steps and its default half width about the value it starts at
STEPS = 512
HALF_WIDTH = Fraction(1, 4)


def exact(value) -> Fraction:
    """A parameter value (number or text) as an exact Fraction (floats at their binary value)."""
    v = exact_number(value, "the parameter value")
    return v if isinstance(v, Fraction) else Fraction(v)


def text(value: Fraction) -> str:
    """The exact text of a value: ``"1/16"``, ``"-3"``."""
    return str(Fraction(value))


def family_choice(mask_text: str, offset: int, arity: int, old_values: dict, numbers_error=None) -> dict:
    """The scheme parameters of the family ``mask_text`` (expressions of named parameters): the values
    of ``old_values`` for the names it keeps, and for a new name the first of FIRST_VALUES whose member
    the engine accepts.  ValueError (saying why the text is neither numbers nor a family) otherwise."""
    try:
        fam = schemes.family(mask_text, offset, arity)
    except (ValueError, TypeError) as exc:
        if numbers_error is not None:
            raise ValueError(f"{numbers_error}; read as expressions of parameters: {exc}") from None
        raise ValueError(str(exc)) from None
    kept = {n: old_values[n] for n in fam.parameters if n in old_values}
    new = [n for n in fam.parameters if n not in kept]
    first_error = None
    for v in FIRST_VALUES if new else (None,):
        values = {**kept, **{n: v for n in new}}
        params = {"coeffs": fam.text, "offset": fam.offset, "arity": fam.arity, "values": values}
        try:
            schemes.make("family", **params)
        except ValueError as exc:
            first_error = first_error or exc
            continue
        return params
    tried = f"{', '.join(new)} = {', '.join(FIRST_VALUES)}"
    read = f"{numbers_error}; read as a family of the parameter(s) {', '.join(new)}: " if numbers_error else ""
    raise ValueError(f"{read}{first_error} (tried {tried})")


def slider_value(lo: Fraction, hi: Fraction, steps: int, i: int) -> Fraction:
    """The exact value of step ``i`` of a slider over [lo, hi]."""
    return Fraction(lo) + (Fraction(hi) - Fraction(lo)) * int(i) / int(steps)


def slider_index(lo: Fraction, hi: Fraction, steps: int, value) -> int:
    """The step nearest ``value`` (clamped to 0 .. steps)."""
    lo, hi, v = Fraction(lo), Fraction(hi), exact(value)
    if hi == lo:
        return 0
    return max(0, min(int(steps), round((v - lo) * int(steps) / (hi - lo))))


def default_range(value) -> tuple:
    """[value - HALF_WIDTH, value + HALF_WIDTH] with dyadic ends (the slider's steps then hit the
    value itself)."""
    v = exact(value)
    lo = Fraction(round((v - HALF_WIDTH) * 64), 64)
    return lo, lo + 2 * HALF_WIDTH


def parse_range(lo_text: str, hi_text: str) -> tuple:
    """(lo, hi) exact from the range fields; ValueError unless lo < hi."""
    lo, hi = exact(lo_text.strip() or "nan"), exact(hi_text.strip() or "nan")
    if not lo < hi:
        raise ValueError(f"the slider's range needs from < to, got {lo} .. {hi}")
    return lo, hi
