"""Parameter families of masks: ``schemes.family("-w, 0, 1/2+w, 1, 1/2+w, 0, -w", offset=-3)``.

Every coefficient is an :class:`schemes.expressions.Expression` of named parameters (parsed with
:mod:`ast`, never ``eval``).  Calling the family with a value for each parameter gives one member, a mask
scheme: exact rational coefficients for exact values (int, Fraction, text such as ``"1/16"``), floats
for float values::

    f = schemes.family("-w, 0, 1/2+w, 1, 1/2+w, 0, -w", offset=-3)
    f.parameters                 # ('w',)
    s = f(w="1/16")              # the four-point scheme with w = 1/16 (the DD 4-point)
    f.coefficients(w=0)          # [0, 0, 1/2, 1, 1/2, 0, 0] as Fractions: the linear B-spline
"""

from __future__ import annotations

from fractions import Fraction

from .expressions import Expression, split_list
from .mary import check_arity


class Family:
    """A mask whose coefficients are expressions of named parameters (see the module docstring)."""

    def __init__(self, coeffs, offset: int = 0, arity: int = 2, defaults: dict | None = None):
        if isinstance(coeffs, str):
            items = split_list(coeffs)
        else:
            try:
                items = [c if isinstance(c, str) else str(c) for c in coeffs]
            except TypeError:
                raise TypeError(f"a family's mask is a string or a list, got {type(coeffs).__name__}") from None
        if len(items) < 2:
            raise ValueError(f"a family's mask needs at least 2 coefficients, got {len(items)}")
        self.expressions = [Expression(t) for t in items]
        if isinstance(offset, bool) or int(offset) != offset:
            raise ValueError(f"the mask offset must be an integer, got {offset!r}")
        self.offset = int(offset)
        self.arity = check_arity(arity)
        names: list[str] = []
        for e in self.expressions:
            names += [n for n in e.names if n not in names]
        self.parameters = tuple(names)
        self.defaults = dict(defaults or {})
        unknown = set(self.defaults) - set(self.parameters)
        if unknown:
            raise ValueError(
                f"defaults for {', '.join(sorted(unknown))}, which the mask does not use "
                f"(its parameters: {', '.join(self.parameters) or 'none'})"
            )
        self.text = ", ".join(e.text for e in self.expressions)
        self.name = "family"
        self.params = {"coeffs": self.text, "offset": self.offset, "arity": self.arity}

    def __repr__(self) -> str:
        extra = f", arity={self.arity}" if self.arity != 2 else ""
        return f"schemes.family({self.text!r}, offset={self.offset}{extra})"

    def values(self, **values) -> dict:
        """The parameter values of a member: ``values`` over the defaults; ValueError for a missing or
        an unknown name."""
        unknown = set(values) - set(self.parameters)
        if unknown:
            raise ValueError(
                f"{self!r} has the parameter(s) {', '.join(self.parameters) or '(none)'}; "
                f"unknown: {', '.join(sorted(unknown))}"
            )
        out = {**self.defaults, **values}
        missing = [n for n in self.parameters if n not in out]
        if missing:
            raise ValueError(
                f"{self!r} needs a value for {', '.join(missing)} (e.g. {', '.join(f'{n}=1/16' for n in missing)})"
            )
        return out

    def coefficients(self, **values) -> list:
        """The member's mask coefficients (Fractions for exact values, floats otherwise), unnormalised."""
        v = self.values(**values)
        c = [e(**{n: v[n] for n in e.names}) for e in self.expressions]
        return [float(x) for x in c] if any(isinstance(x, float) for x in c) else c

    def __call__(self, **values):
        """The member scheme for these parameter values (a mask scheme of the family's arity)."""
        c = self.coefficients(**values)
        from .mask import from_mask

        s = from_mask(c, self.offset, arity=self.arity)
        s.family = self
        s.family_values = {k: (str(x) if isinstance(x, Fraction) else x) for k, x in self.values(**values).items()}
        return s

    def exact_member(self, **values) -> tuple:
        """(coeffs, offset, arity) of the member with every coefficient an exact Fraction (floats at
        their exact binary value), for the analysis and the atlas's cache key."""
        c = [x if isinstance(x, Fraction) else Fraction(x) for x in self.coefficients(**values)]
        return c, self.offset, self.arity


def family(coeffs, offset: int = 0, arity: int = 2, defaults: dict | None = None) -> Family:
    """A parameter family of masks (see the module docstring)."""
    return Family(coeffs, offset, arity, defaults)


def make_member(coeffs="", offset: int = 0, arity: int = 2, values: dict | None = None):
    """``schemes.make("family", coeffs=..., offset=..., arity=..., values={...})``: the member of the
    family at ``values`` as a scheme named ``"family"`` whose ``params`` rebuild it (the mask text, offset,
    arity and the values: exact ones as text such as ``"1/16"``, floats as floats).

    Raises
    ------
    TypeError
        When ``values`` is not a mapping of names to numbers or number text.
    ValueError
        For a mask that does not parse, a missing or unknown parameter, or a member the engine refuses
        (no sum rule, not convergent; the message names the values).
    """
    if values is None:
        values = {}
    if not isinstance(values, dict):
        raise TypeError(f"a family's values are a mapping of names to numbers, got {type(values).__name__}")
    fam = Family(coeffs, offset, arity)
    try:
        s = fam(**values)
    except ValueError as exc:
        at = ", ".join(f"{k}={v}" for k, v in values.items())
        raise ValueError(f"the member{' at ' + at if at else ''} of {fam!r}: {exc}") from None
    s.name = "family"
    s.params = {"coeffs": fam.text, "offset": fam.offset, "arity": fam.arity, "values": dict(s.family_values)}
    return s
