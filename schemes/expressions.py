"""Arithmetic expressions of named parameters, for masks such as ``"-w, 0, 1/2+w, 1, 1/2+w, 0, -w"``.

The text is parsed with :mod:`ast` and only these nodes are accepted: numbers, names, ``+ - * /``, ``**``
with an integer exponent, unary ``+``/``-`` and parentheses.  Nothing is ever passed to ``eval``: the tree
is walked by :func:`_value` below.  Numbers are read from their own text as exact rationals (``0.1`` is
1/10, ``1e-3`` is 1/1000, integers of any size stay exact).  Evaluated at exact parameter values (int,
:class:`fractions.Fraction`, or a string such as ``"1/16"``) an expression is an exact Fraction; at a
float value it is computed in floating point.
"""

from __future__ import annotations

import ast
import math
import numbers
from fractions import Fraction

from .rational import _decimal_text

#: the longest expression text, the largest |integer exponent| and the largest total degree (exponents
#: multiplied through nested powers) accepted: bounds on the work and the size of exact results
MAX_TEXT = 2000
MAX_EXPONENT = 64
MAX_DEGREE = 4096

_BINOPS = {ast.Add: "+", ast.Sub: "-", ast.Mult: "*", ast.Div: "/", ast.Pow: "**"}


def _fail(text: str, why: str):
    raise ValueError(
        f"cannot read the expression {text!r}: {why}; an expression may use numbers, "
        "parameter names, + - * /, ** with an integer exponent, and parentheses"
    )


def exact_number(value, what: str = "a parameter value"):
    """``value`` as an exact Fraction (int, Fraction, decimal or fraction text) or a finite float;
    TypeError for other types, ValueError for text that is not a number or for inf/nan."""
    if isinstance(value, bool) or not isinstance(value, (numbers.Real, str)):
        raise TypeError(
            f"{what} must be a real number or a string such as '1/16', got {type(value).__name__} {value!r}"
        )
    if isinstance(value, str):
        try:
            return Fraction(value.strip())
        except (ValueError, ZeroDivisionError):
            raise ValueError(f"{what} {value!r} is not a number (write e.g. 0.1, 1/16 or -3)") from None
    if isinstance(value, (int, Fraction)):
        return Fraction(value)
    if isinstance(value, numbers.Rational):
        return Fraction(int(value.numerator), int(value.denominator))
    v = float(value)
    if not math.isfinite(v):
        raise ValueError(f"{what} must be finite, got {v!r}")
    return v


def _literal(src: str, value, text: str) -> Fraction:
    """The exact value of a number literal, its decimal exponent capped (``rational.MAX_EXPONENT``)
    before any integer is formed: ``1e999999999`` is refused at once, not computed as 10**999999999."""
    try:
        return _decimal_text(src.replace("_", ""))
    except ValueError as exc:
        if "exponent" in str(exc):
            _fail(text, str(exc))
    return Fraction(value)


class Expression:
    """A parsed expression: ``Expression("1/2 + w").names == ("w",)``; ``e(w=Fraction(1, 16))`` is
    Fraction(9, 16)."""

    __slots__ = ("text", "_tree", "names")

    def __init__(self, text: str):
        if not isinstance(text, str):
            raise TypeError(f"an expression is text, got {type(text).__name__}")
        text = text.strip()
        if not text:
            _fail(text, "it is empty")
        if len(text) > MAX_TEXT:
            _fail(text[:40] + "...", f"it is longer than {MAX_TEXT} characters")
        try:
            tree = ast.parse(text, mode="eval")
        except SyntaxError as exc:
            _fail(text, f"it is not an arithmetic expression ({exc.msg})")
        names: list[str] = []
        try:
            self._tree = self._check(tree.body, text, names)
        except RecursionError:
            _fail(text[:40] + "...", "it is nested too deeply")
        if _degree(self._tree) > MAX_DEGREE:
            _fail(text, f"its powers multiply to a degree above {MAX_DEGREE}")
        self.text = text
        self.names = tuple(names)

    def _check(self, node, text, names):
        """Validate the tree; returns it with number literals replaced by exact Fractions."""
        if isinstance(node, ast.Constant):
            if isinstance(node.value, bool) or not isinstance(node.value, (int, float)):
                _fail(text, f"{node.value!r} is not a number")
            src = ast.get_source_segment(text, node) or repr(node.value)
            return ("num", _literal(src, node.value, text))
        if isinstance(node, ast.Name):
            if node.id not in names:
                names.append(node.id)
            return ("name", node.id)
        if isinstance(node, ast.UnaryOp) and isinstance(node.op, (ast.USub, ast.UAdd)):
            inner = self._check(node.operand, text, names)
            return ("neg", inner) if isinstance(node.op, ast.USub) else inner
        if isinstance(node, ast.BinOp) and type(node.op) in _BINOPS:
            left = self._check(node.left, text, names)
            if isinstance(node.op, ast.Pow):
                k = self._integer(node.right, text)
                return ("pow", left, k)
            return (_BINOPS[type(node.op)], left, self._check(node.right, text, names))
        what = {
            ast.Call: "function calls",
            ast.Attribute: "attributes",
            ast.Subscript: "indexing",
            ast.Compare: "comparisons",
            ast.BoolOp: "and/or",
            ast.Tuple: "commas",
        }.get(type(node))
        _fail(
            text, f"{what or type(node).__name__} are not allowed" if what else f"{type(node).__name__} is not allowed"
        )

    def _integer(self, node, text) -> int:
        sign = 1
        while isinstance(node, ast.UnaryOp) and isinstance(node.op, (ast.USub, ast.UAdd)):
            sign = -sign if isinstance(node.op, ast.USub) else sign
            node = node.operand
        if not (isinstance(node, ast.Constant) and type(node.value) is int):
            _fail(text, "the exponent of ** must be an integer literal such as 2 or -1")
        k = sign * node.value
        if abs(k) > MAX_EXPONENT:
            _fail(text, f"the exponent {k} is larger than {MAX_EXPONENT} in size")
        return k

    def __call__(self, **values):
        missing = [n for n in self.names if n not in values]
        if missing:
            raise ValueError(f"the expression {self.text!r} needs a value for {', '.join(missing)}")
        env = {n: exact_number(values[n], f"parameter {n}") for n in self.names}
        try:
            v = _value(self._tree, env)
        except ZeroDivisionError:
            raise ValueError(
                f"the expression {self.text!r} divides by zero at " + ", ".join(f"{n}={env[n]}" for n in self.names)
            ) from None
        except RecursionError:
            raise ValueError(f"the expression {self.text[:40]!r}... is nested too deeply to evaluate") from None
        except OverflowError:
            raise ValueError(
                f"the expression {self.text!r} overflows a float at " + ", ".join(f"{n}={env[n]!r}" for n in self.names)
            ) from None
        if isinstance(v, float) and not math.isfinite(v):
            raise ValueError(
                f"the expression {self.text!r} is not finite at " + ", ".join(f"{n}={env[n]!r}" for n in self.names)
            )
        return v

    def __repr__(self) -> str:
        return f"Expression({self.text!r})"


def _degree(node) -> int:
    """A bound on the degree of the expression as a polynomial in its names and literals."""
    kind = node[0]
    if kind in ("num", "name"):
        return 1
    if kind == "neg":
        return _degree(node[1])
    if kind == "pow":
        return _degree(node[1]) * abs(node[2])
    if kind in ("+", "-"):
        return max(_degree(node[1]), _degree(node[2]))
    return _degree(node[1]) + _degree(node[2])


def _value(node, env):
    kind = node[0]
    if kind == "num":
        return node[1]
    if kind == "name":
        return env[node[1]]
    if kind == "neg":
        return -_value(node[1], env)
    if kind == "pow":
        base = _value(node[1], env)
        if node[2] < 0 and base == 0:
            raise ZeroDivisionError
        return base ** node[2]
    a, b = _value(node[1], env), _value(node[2], env)
    if kind == "+":
        return a + b
    if kind == "-":
        return a - b
    if kind == "*":
        return a * b
    if b == 0:
        raise ZeroDivisionError
    return a / b


def split_list(text: str) -> list[str]:
    """The comma- (or semicolon-) separated items of a mask text, stripped; ValueError on an empty item."""
    if not isinstance(text, str):
        raise TypeError(f"a mask text is a string, got {type(text).__name__}")
    items = [p.strip() for p in text.replace(";", ",").split(",")]
    if items and items[-1] == "":
        items.pop()
    if not items or any(p == "" for p in items):
        raise ValueError(
            f"a mask is a comma-separated list such as '-w, 0, 1/2+w, 1, 1/2+w, 0, -w'; {text!r} has an empty item"
        )
    return items
