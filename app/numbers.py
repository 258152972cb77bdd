"""Lists of numbers typed by a user (β, a custom mask): read with ``fractions.Fraction`` (so 1/8 is one
eighth exactly) or, decimals, ``float``; never evaluated; and written back so that reading the text
again gives the same floats."""

from __future__ import annotations

import math
import re
from fractions import Fraction

MAX_DENOMINATOR = 4096  # 1/8, 9/16, 1/3 are shown as fractions, other numbers in decimal
BRIEF = 8  # a message lists at most this many numbers of a list (a mask may have 289)
ENTRY_CHARS = 24  # and quotes at most this much of one entry typed
_DECIMAL = re.compile(r"[+-]?(?:\d+(?:\.\d*)?|\.\d+)(?:[eE][+-]?\d+)?")


def _number(text: str) -> float:
    """One entry: a decimal is read by ``float`` (correctly rounded, as ``float(Fraction(text))``, but
    without forming 10**exponent, which for an exponent like 1e10000000 takes seconds); a fraction p/q by
    ``Fraction``.
    OverflowError when it is too large for a float64."""
    if "/" in text:
        return float(Fraction(text))
    if not _DECIMAL.fullmatch(text):
        raise ValueError(text)
    x = float(text)
    if not math.isfinite(x):
        raise OverflowError(text)
    return x


def parse_numbers(text: str, what: str, example: str) -> list[float]:
    """Numbers separated by commas, semicolons or spaces: integers, decimals, 1e-3, or fractions p/q.
    ValueError (saying which entry is wrong) for anything else."""
    parts = [p for p in text.replace(";", ",").replace(",", " ").split() if p]
    if not parts:
        raise ValueError(f"enter the numbers of {what} separated by commas, e.g. {example}")
    out = []
    for i, whole in enumerate(parts):
        p = whole if len(whole) <= ENTRY_CHARS else whole[: ENTRY_CHARS - 1] + "…"  # as the message quotes it
        try:
            out.append(_number(whole))
        except ZeroDivisionError:
            raise ValueError(f"entry {i + 1} of {what} ({p}) divides by zero") from None
        except OverflowError:
            raise ValueError(f"entry {i + 1} of {what} ({p}) is too large for a float64") from None
        except ValueError:
            raise ValueError(f"entry {i + 1} of {what} ({p!r}) is not a number (write e.g. 3, -0.5 or 9/16)") from None
    return out


def format_number(x: float) -> str:
    """``x`` as a short fraction when it is one exactly (0.125 -> '1/8'), else its shortest decimal."""
    x = float(x)
    f = Fraction(x).limit_denominator(MAX_DENOMINATOR)
    if f.denominator != 1 and float(f) == x:
        return f"{f.numerator}/{f.denominator}"
    return repr(int(x)) if x.is_integer() and abs(x) < 1e15 else repr(x)


def format_numbers(values) -> str:
    return ", ".join(format_number(v) for v in values)


def brief_numbers(values) -> str:
    """``values`` for a message: all of them when there are at most BRIEF, else the first and last few
    and how many there are ('1/8, 1/2, 3/4, 1/2, …, 1/2, 1/8 (271 numbers)')."""
    values = list(values)
    if len(values) <= BRIEF:
        return format_numbers(values)
    return f"{format_numbers(values[: BRIEF // 2])}, …, {format_numbers(values[-2:])} ({len(values)} numbers)"
