"""What subdivide accepts (schemes/inputs.py): objects with ``.points`` and their line connectivity, and
batches (m, n, d) of polygons, each checked against the same scheme on its own polygons."""

import numpy as np
import pytest

from subdivstudio import schemes


class Mesh:
    """Duck-typed like a pyvista.PolyData: points (n, 3) and VTK cell arrays."""

    def __init__(self, points, lines=(), faces=()):
        self.points = np.asarray(points, float)
        self.lines = np.asarray(lines, dtype=np.int64)
        self.faces = np.asarray(faces, dtype=np.int64)


def ring(n, seed=4):
    t = np.sort(np.random.default_rng(seed).random(n)) * 2 * np.pi
    return np.c_[np.cos(t), 0.5 * np.sin(t), np.zeros(n)]


@pytest.mark.parametrize(
    "name,params", [("C", {"k": 1}), ("kappa", {"k": 2}), ("variational", {"order": 2}), ("L", {"k": 3})]
)
def test_a_closed_polyline_a_loop_of_segments_and_a_polygon_face_are_closed(name, params):
    s = schemes.make(name, **params)
    P = ring(9)
    ref = s.subdivide(P, levels=3, closed=True)
    n = len(P)
    shuffled = np.random.default_rng(0).permutation(n)  # the points stored in another order
    inv = np.argsort(shuffled)
    stored = P[shuffled]
    polyline = Mesh(stored, lines=np.r_[n + 1, inv, inv[0]])
    segments = Mesh(stored, lines=np.concatenate([[2, inv[i], inv[(i + 1) % n]] for i in range(n)]))
    face = Mesh(stored, faces=np.r_[n, inv])
    for mesh in (polyline, segments, face):
        Q = s.subdivide(mesh, levels=3)
        assert Q.shape == ref.shape and np.abs(Q - ref).max() < 1e-12


def test_an_open_polyline_and_an_open_chain_of_segments_are_open():
    s = schemes.make("C", k=1)
    P = ring(8)[:6]
    ref = s.subdivide(P, levels=2, closed=False)
    reversed_segments = np.concatenate([[2, i + 1, i] for i in range(5)][::-1])
    for mesh in (Mesh(P, lines=np.r_[6, np.arange(6)]), Mesh(P, lines=reversed_segments)):
        Q = s.subdivide(mesh, levels=2)
        assert Q.shape == ref.shape
        assert min(np.abs(Q - ref).max(), np.abs(Q[::-1] - ref).max()) < 1e-12  # a chain may run backwards
    # no connectivity: the points as given, closed unless said otherwise; an explicit closed wins
    assert np.array_equal(s.subdivide(Mesh(P), levels=2), s.subdivide(P, levels=2, closed=True))
    assert np.array_equal(
        s.subdivide(Mesh(P, lines=np.r_[6, np.arange(6)]), levels=2, closed=True), s.subdivide(P, levels=2, closed=True)
    )


def test_connectivity_that_is_not_one_polyline_is_refused():
    P = ring(8)
    s = schemes.make("C", k=1)
    with pytest.raises(ValueError, match="2 polylines; give one at a time"):
        s.subdivide(Mesh(P, lines=[4, 0, 1, 2, 3, 4, 4, 5, 6, 7]))
    with pytest.raises(ValueError, match="more than one piece"):
        s.subdivide(Mesh(P, lines=[2, 0, 1, 2, 1, 2, 2, 4, 5, 2, 5, 6]))
    with pytest.raises(ValueError, match="branch"):
        s.subdivide(Mesh(P, lines=[2, 0, 1, 2, 0, 2, 2, 0, 3]))
    with pytest.raises(ValueError, match="not a VTK cell array"):
        s.subdivide(Mesh(P, lines=[9, 0, 1]))


@pytest.mark.parametrize(
    "name,params,closed",
    [
        ("C", {"k": 1}, True),
        ("DD", {"n": 3, "k": 1}, False),
        ("kappa", {"k": 2}, True),
        ("variational", {"order": 3}, False),
        ("implicit", {"beta": [1, -4, 6, -4, 1]}, True),
    ],
)
def test_a_batch_is_each_polygon_subdivided(name, params, closed):
    rng = np.random.default_rng(7)
    s = schemes.make(name, **params)
    B = np.stack([ring(10, seed)[:, :2] * rng.uniform(0.5, 3) + rng.normal(size=2) for seed in range(4)])
    Q = s.subdivide(B, 3, closed=closed)
    assert Q.shape == (4, s.output_count(10, 3, closed), 2) and Q.dtype == np.float64
    for i in range(4):
        assert np.array_equal(Q[i], s.subdivide(B[i], 3, closed=closed))
    assert np.array_equal(s.step(B, closed=closed)[2], s.step(B[2], closed=closed))


def test_a_batch_refuses_a_bad_polygon_by_its_index_and_wrong_shapes_by_their_shape():
    s = schemes.make("kappa", k=1)
    B = np.stack([ring(6)[:, :2]] * 3)
    B[1, 2] = B[1, 3]
    with pytest.raises(ValueError, match=r"polygon 1 of the batch of 3: .*points 2 and 3 coincide"):
        s.subdivide(B, 2)
    with pytest.raises(ValueError, match="needs at least 3 points"):
        s.subdivide(np.zeros((5, 2, 2)), 1)
    with pytest.raises(
        ValueError, match=r"an \(n, d\) array or a batch \(m, n, d\) of polygons, got shape \(2, 3, 4, 2\)"
    ):
        s.subdivide(np.zeros((2, 3, 4, 2)), 1)
    with pytest.raises(ValueError, match=r"got shape \(6,\)"):
        s.subdivide(np.zeros(6), 1)
    with pytest.raises(ValueError, match="memory budget"):
        schemes.make("L", k=1).subdivide(np.zeros((10**4, 8, 2)), 14)
    assert s.subdivide(np.zeros((0, 6, 2)), 2).shape == (0, 24, 2)


def test_batch_progress_runs_over_the_whole_batch():
    seen = []
    schemes.make("C", k=1).subdivide(np.stack([ring(6)[:, :2]] * 2), 2, progress=lambda f, m: seen.append((f, m)))
    assert [f for f, _ in seen] == [0.25, 0.5, 0.75, 1.0]
    assert seen[-1][1] == "polygon 2/2: level 2/2"
