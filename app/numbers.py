"""Lists of numbers typed by a user (β, a custom mask): read with ``fractions.Fraction`` (so 1/8 is one
eighth exactly), never evaluated; and written back so that reading the text again gives the same floats."""
from __future__ import annotations

from fractions import Fraction

MAX_DENOMINATOR = 4096        # 1/8, 9/16, 1/3 are shown as fractions, other numbers in decimal


def parse_numbers(text: str, what: str, example: str) -> list[float]:
    """Numbers separated by commas, semicolons or spaces: integers, decimals, 1e-3, or fractions p/q.
    ValueError (saying which entry is wrong) for anything else."""
    parts = [p for p in text.replace(";", ",").replace(",", " ").split() if p]
    if not parts:
        raise ValueError(f"enter the numbers of {what} separated by commas, e.g. {example}")
    out = []
    for i, p in enumerate(parts):
        try:
            out.append(float(Fraction(p)))
        except ZeroDivisionError:
            raise ValueError(f"entry {i + 1} of {what} ({p}) divides by zero") from None
        except OverflowError:
            raise ValueError(f"entry {i + 1} of {what} ({p}) is too large for a float64") from None
        except ValueError:
            raise ValueError(f"entry {i + 1} of {what} ({p!r}) is not a number (write e.g. 3, -0.5 or 9/16)") \
                from None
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
