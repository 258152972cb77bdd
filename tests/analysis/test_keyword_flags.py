"""``closed`` (and the comb's ``scale``, the Frenet frame's ``i``) are keyword-only in the curve
measurements, as in the engine; the old positional form still works, says DeprecationWarning with the
call to write, and gives the same numbers."""

import inspect
import warnings

import numpy as np
import pytest

from subdivstudio import schemes
from subdivstudio.analysis import curves, space_curves

PUBLIC = [
    (mod, name)
    for mod in (curves, space_curves)
    for name, f in vars(mod).items()
    if inspect.isfunction(f) and not name.startswith("_") and "closed" in inspect.signature(f).parameters
]

P2 = schemes.make("C", k=2).subdivide(np.array([[0, 0], [3, 0.5], [4, 3], [1, 4], [-1, 2]], float), 3, closed=True)
t = np.linspace(0, 4 * np.pi, 40)
P3 = np.c_[np.cos(t), np.sin(t), 0.3 * t]  # a helix: torsion everywhere


def test_every_closed_flag_is_keyword_only():
    assert len(PUBLIC) >= 13
    for mod, name in PUBLIC:
        params = inspect.signature(getattr(mod, name)).parameters
        assert params["closed"].kind is inspect.Parameter.KEYWORD_ONLY, f"{mod.__name__}.{name}"
        assert [p.kind for p in params.values()][0] is inspect.Parameter.POSITIONAL_OR_KEYWORD


@pytest.mark.parametrize("mod,name", PUBLIC, ids=[f"{m.__name__.rsplit('.', 1)[1]}.{n}" for m, n in PUBLIC])
@pytest.mark.parametrize("closed", [True, False])
def test_the_positional_form_warns_and_gives_the_same_numbers(mod, name, closed):
    f = getattr(mod, name)
    Q = P3 if f.__module__.endswith("space_curves") else P2
    with warnings.catch_warnings():
        warnings.simplefilter("error")  # the keyword form says nothing
        want = f(Q, closed=closed)
    with pytest.warns(DeprecationWarning, match=rf"write {name}\(Q, closed={closed}\)"):
        got = f(Q, closed)
    same(got, want)


def same(a, b):
    if isinstance(a, tuple):
        assert isinstance(b, tuple) and len(a) == len(b)
        for x, y in zip(a, b):
            same(x, y)
    else:
        np.testing.assert_array_equal(a, b)


def test_the_other_keywords_by_position_and_the_errors_python_gives():
    with pytest.warns(DeprecationWarning, match=r"closed, scale by position"):
        same(curves.comb(P2, False, 0.25), curves.comb(P2, closed=False, scale=0.25))
    with pytest.warns(DeprecationWarning):
        same(space_curves.frenet_frame(P3, False, 5), space_curves.frenet_frame(P3, closed=False, i=5))
    with pytest.raises(TypeError, match="1 positional argument but 3 were given"):
        curves.curvature(P2, True, 1.0)
    with pytest.raises(TypeError, match="multiple values for argument 'closed'"), pytest.warns(DeprecationWarning):
        curves.curvature(P2, True, closed=False)
