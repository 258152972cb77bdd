"""Mask coefficients as exact rationals: Python integers of any size, decimal text at its decimal value
(``"0.1"`` is 1/10), fractions (``"-1/16"``, :class:`fractions.Fraction`), and floats (Python or numpy)
as the exact dyadic value of the float.  Nothing is evaluated: text is read by a regular expression.
"""

from __future__ import annotations

import math
import numbers
import re
from decimal import Decimal
from fractions import Fraction

import numpy as np

#: the largest decimal exponent read from text (1e400 is beyond every float; forming 10**10000000 to
#: read '1e10000000' exactly would take seconds and megabytes)
MAX_EXPONENT = 400
#: the largest numerator or denominator, in bits, of one coefficient (C(288, 144) has 283 bits)
MAX_BITS = 4096

_DECIMAL = re.compile(r"\s*([+-]?)(\d+(?:\.\d*)?|\.\d+)(?:[eE]([+-]?\d+))?\s*")


def _decimal_text(text: str) -> Fraction:
    """The exact value of a decimal such as ``-1.25e-3``; ValueError if it is not one."""
    m = _DECIMAL.fullmatch(text)
    if not m:
        raise ValueError(text)
    sign, digits, exp = m.groups()
    e = int(exp) if exp else 0
    if abs(e) > MAX_EXPONENT:
        raise ValueError(f"{text.strip()!r}: the exponent is beyond ±{MAX_EXPONENT}")
    whole, _, frac = digits.partition(".")
    n = int((whole or "0") + frac)
    e -= len(frac)
    value = Fraction(n * 10**e) if e >= 0 else Fraction(n, 10**-e)
    return -value if sign == "-" else value


def parse_text_number(text: str) -> Fraction:
    """``"3"``, ``"-0.5"``, ``"1e-3"``, ``"9/16"``, ``"0.5/3"`` as exact rationals (ValueError, or
    ZeroDivisionError for a zero denominator)."""
    parts = text.split("/")
    if len(parts) > 2:
        raise ValueError(text)
    value = _decimal_text(parts[0])
    if len(parts) == 2:
        den = _decimal_text(parts[1])
        if den == 0:
            raise ZeroDivisionError(text)
        value /= den
    return value


def to_fraction(x) -> tuple[Fraction, bool]:
    """(exact value, came from a float) of one coefficient; TypeError for a non-number, ValueError for a
    non-finite float or an unreadable text."""
    if isinstance(x, (bool, np.bool_)):
        raise TypeError(f"a mask coefficient must be a number, got the boolean {x!r}")
    if isinstance(x, str):
        return parse_text_number(x), False
    if isinstance(x, (int, np.integer)):
        return Fraction(int(x)), False
    if isinstance(x, Fraction):
        return x, False
    if isinstance(x, (float, np.floating)):
        if not math.isfinite(float(x)):
            raise ValueError("the mask must be finite numbers (it contains inf or nan)")
        return Fraction(float(x)), True
    if isinstance(x, Decimal):
        if not x.is_finite():
            raise ValueError("the mask must be finite numbers (it contains inf or nan)")
        return Fraction(x), False
    if isinstance(x, numbers.Rational):
        return Fraction(int(x.numerator), int(x.denominator)), False
    if isinstance(x, numbers.Real):  # e.g. an arbitrary-precision real: its float
        return to_fraction(float(x))
    raise TypeError(
        f"a mask coefficient must be a real number or text such as '-1/16', got {type(x).__name__} {x!r:.40}"
    )


def split_text(text: str) -> list[str]:
    """The entries of a mask typed as text: separated by commas, semicolons or spaces."""
    return [p for p in text.replace(";", ",").replace(",", " ").split() if p]


def parse_coefficients(coeffs) -> tuple[list[Fraction], bool]:
    """(exact coefficients, any of them a float) of a mask given as text, a sequence or an array.

    ValueError (TypeError for a wrong type) with the entry that is wrong."""
    if isinstance(coeffs, str):
        items: list = split_text(coeffs)
    elif isinstance(coeffs, np.ndarray):
        if coeffs.ndim != 1:
            raise ValueError(f"a mask needs its coefficients in a flat list, got an array of shape {coeffs.shape}")
        items = coeffs.tolist() if coeffs.dtype.kind in "biuf" else list(coeffs)
        if coeffs.dtype.kind == "f":
            items = [float(x) for x in coeffs]
    else:
        try:
            items = list(coeffs)
        except TypeError:
            raise TypeError(f"a mask is a list of numbers, got {type(coeffs).__name__}") from None
    out, floats = [], False
    for i, x in enumerate(items):
        if isinstance(x, (list, tuple, np.ndarray)):
            raise ValueError("a mask needs its coefficients in a flat list, got a nested list")
        try:
            v, f = to_fraction(x)
        except ZeroDivisionError:
            raise ValueError(f"entry {i + 1} of the mask ({x!r:.30}) divides by zero") from None
        except ValueError as exc:
            if "finite" in str(exc) or "exponent" in str(exc):
                raise ValueError(f"entry {i + 1} of the mask: {exc}") from None
            raise ValueError(
                f"a mask is a list of numbers such as '1,4,6,4,1' or '-1/16,0,9/16,1,9/16,0,"
                f"-1/16'; cannot read entry {i + 1} ({str(x)[:30]!r})"
            ) from None
        if max(abs(v.numerator), v.denominator).bit_length() > MAX_BITS:
            raise ValueError(f"entry {i + 1} of the mask has more than {MAX_BITS} bits")
        out.append(v)
        floats |= f
    return out, floats


def exact_text(x: Fraction, max_chars: int = 24) -> str:
    """A rational as ``p/q`` (or ``p``) when that is short, else its value to 17 significant digits."""
    s = str(Fraction(x))
    if len(s) <= max_chars:
        return s
    x = Fraction(x)
    try:
        return f"{float(x):.17g}"
    except OverflowError:  # beyond the floats (a sum of entries near 1e308): the digits from the integers
        return f"{(Decimal(x.numerator) / Decimal(x.denominator)).normalize():.17g}"
