"""Parameter expressions (schemes.expressions) and parameter families (schemes.family)."""

from fractions import Fraction as F

import numpy as np
import pytest

from subdivstudio import schemes
from subdivstudio.schemes.expressions import Expression, split_list

FOUR = "-w, 0, 1/2+w, 1, 1/2+w, 0, -w"


def test_exact_arithmetic_and_literals_at_their_decimal_value():
    e = Expression("(1/2 + w)**2 - 0.1*w + 1e-3 - -w")
    assert e.names == ("w",)
    w = F(1, 16)
    assert e(w=w) == (F(1, 2) + w) ** 2 - F(1, 10) * w + F(1, 1000) + w
    assert Expression("2**-3")() == F(1, 8)
    big = 10**40 + 1
    assert Expression(f"{big} * x")(x=3) == 3 * big  # integers of any size stay exact
    assert Expression("w")(w="1/3") == F(1, 3)
    v = Expression("1/2 + w")(w=0.1)
    assert isinstance(v, float) and v == 0.5 + 0.1


@pytest.mark.parametrize(
    "text",
    [
        "__import__('os')",
        "w.real",
        "abs(w)",
        "w if w else 1",
        "w ** 0.5",
        "w ** w",
        "[w]",
        "w < 1",
        "'a'",
        "True",
        "lambda: 1",
        "w; 1",
        "2 ** 999",
        "",
        "1 +",
        "w @ w",
        "w // 2",
        "w % 2",
        "-" * 1990 + "w",
        "((w**64)**64)**64",
        "(" * 300 + "w" + ")" * 300,
    ],
)
def test_anything_else_is_a_clear_value_error(text):
    with pytest.raises(ValueError, match="cannot read the expression"):
        Expression(text)


def test_evaluation_errors_name_the_problem():
    with pytest.raises(ValueError, match="divides by zero at w=0"):
        Expression("1/w")(w=0)
    with pytest.raises(ValueError, match="needs a value for mu"):
        Expression("w + mu")(w=1)
    with pytest.raises(TypeError):
        Expression("w")(w=1j)
    with pytest.raises(TypeError):
        Expression("w")(w=True)
    with pytest.raises(ValueError, match="finite"):
        Expression("w")(w=float("nan"))
    with pytest.raises(ValueError, match="not a number"):
        Expression("w")(w="abc")
    with pytest.raises(ValueError, match="empty item"):
        split_list("1,,2")


def test_family_members_are_the_four_point_scheme_and_its_neighbours():
    f = schemes.family(FOUR, offset=-3)
    assert f.parameters == ("w",)
    assert f.coefficients(w="1/16") == [F(-1, 16), 0, F(9, 16), 1, F(9, 16), 0, F(-1, 16)]
    dd = schemes.make("DD", n=2, k=0)
    P = np.random.default_rng(1).normal(size=(9, 2))
    assert np.allclose(f(w=F(1, 16)).subdivide(P, 4), dd.subdivide(P, 4), atol=1e-13)
    # w = 0 is the linear B-spline (midpoints)
    Q = f(w=0).step(P)
    assert np.allclose(Q[1::2], (P + np.roll(P, -1, axis=0)) / 2) and np.allclose(Q[0::2], P)
    # float values compute in floats, exact ones in Fractions
    assert all(isinstance(x, float) for x in f.coefficients(w=0.1))
    assert all(isinstance(x, F) for x in f.coefficients(w=F(1, 10)))
    assert f.exact_member(w=F(1, 10))[0][0] == F(-1, 10)


def test_family_errors_and_two_parameters():
    f = schemes.family("a, b, 1-a-b, 1, 1-a-b, b, a", offset=-3)
    assert f.parameters == ("a", "b")
    with pytest.raises(ValueError, match="needs a value for b"):
        f(a=0)
    with pytest.raises(ValueError, match="unknown: c"):
        f(a=0, b=0, c=1)
    with pytest.raises(ValueError, match="sum"):
        schemes.family("w, 1, w", offset=-1)(w=1)  # phases 2w and 1: no factor (1+z)
    g = schemes.family("1/3, 2/3, 1, 2/3+t, 1/3-t", offset=-2, arity=3, defaults={"t": 0})
    assert g(t=0).arity == 3 and g().params["arity"] == 3
