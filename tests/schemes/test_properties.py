"""Property-based robustness (hypothesis): for any input, every scheme returns finite points or raises a
ValueError that names the problem.  Inputs: random polygons of 1..5 (and a few more) points with
coincident points, collinear runs, near-cusps, and coordinates from 1e-12 to 1e12; open and closed."""

import numpy as np
import pytest
from hypothesis import HealthCheck, given, settings
from hypothesis import strategies as st

from subdivstudio import schemes

EXAMPLES = 300  # random inputs per scheme (docs/degenerate-geometry.md)

SCHEMES = [
    ("L", {"k": 0}),
    ("L", {"k": 3}),
    ("C", {"k": 0}),
    ("C", {"k": 2}),
    ("DD", {"n": 3, "k": 1}),
    ("kappa", {"k": 0}),
    ("kappa", {"k": 1}),
    ("kappa", {"k": 4}),
    ("variational", {"order": 2}),
    ("variational", {"order": 4}),
    ("variational", {"order": 3, "window": 1}),
    ("implicit", {"beta": [1, 0, -9, 16, -9, 0, 1]}),
]

scales = st.sampled_from([1e-12, 1e-6, 1.0, 1e6, 1e12])


@st.composite
def polygons(draw):
    n = draw(st.integers(1, 7))
    scale = draw(scales)
    base = np.array(draw(st.lists(st.tuples(st.floats(-1, 1), st.floats(-1, 1)), min_size=n, max_size=n)))
    kind = draw(st.sampled_from(["random", "coincident", "collinear", "cusp", "tiny-edge"]))
    P = base.copy()
    if kind == "coincident" and n >= 2:
        i = draw(st.integers(0, n - 2))
        P[i + 1] = P[i]
    elif kind == "collinear" and n >= 3:
        t = np.sort(base[:, 0])
        P = np.c_[t, 0.5 * t + 0.1]
    elif kind == "cusp" and n >= 3:
        i = draw(st.integers(1, n - 2))
        P[i + 1] = P[i - 1] + 1e-9 * (P[i] - P[i - 1])  # the polygon folds back
    elif kind == "tiny-edge" and n >= 2:
        i = draw(st.integers(0, n - 2))
        P[i + 1] = P[i] + 1e-13
    offset = draw(st.sampled_from([0.0, 1.0, -3e3]))
    return (P + offset) * scale, kind


@pytest.mark.parametrize("name,params", SCHEMES)
@settings(max_examples=EXAMPLES, deadline=None, suppress_health_check=[HealthCheck.too_slow])
@given(data=polygons(), closed=st.booleans(), levels=st.integers(0, 3))
def test_finite_or_value_error(name, params, data, closed, levels):
    P, kind = data
    s = schemes.make(name, **params)
    try:
        Q = s.subdivide(P, levels=levels, closed=closed)
    except ValueError as exc:
        assert str(exc), "a ValueError must say what is wrong"
        return
    assert Q.dtype == np.float64 and np.all(np.isfinite(Q))
    assert len(Q) == s.output_count(len(P), levels, closed)


def test_memory_budget_refuses_before_allocating():
    P = np.random.default_rng(0).random((10_000, 2))
    with pytest.raises(ValueError, match=r"10,485,760,000 points and need about .* memory budget"):
        schemes.make("C", k=2).subdivide(P, levels=20)
    schemes.set_memory_budget(10_000)
    try:
        with pytest.raises(ValueError, match="memory budget of 9.8 KiB"):
            schemes.make("L", k=1).subdivide(P[:10], levels=6)
    finally:
        schemes.set_memory_budget(None)
