"""Headless output of 3-D sessions: `subdiv render` draws the tube (coloured by curvature or torsion) from
the session's camera, and VTP exports of space curves carry curvature and torsion."""

import numpy as np
import pytest

from subdivstudio.analysis import curves
from subdivstudio.app.model import Session
from subdivstudio.app.render import render_session
from subdivstudio.app.session_io import examples, write_vtp


def helix_session(**view):
    P, closed = examples()["helix"]
    s = Session(P, closed=closed, scheme=("variational", {"order": 3}), levels=4)
    if view:
        s.set_view(**view)
    return s


def coloured(img):
    c = img.astype(int)
    return (c.max(axis=2) - c.min(axis=2)) > 60


def test_render_draws_the_tube_in_its_colours_and_from_the_stored_camera():
    by_kappa = render_session(helix_session(show_scalar_bar=False), size=(400, 400))
    by_tau = render_session(helix_session(show_scalar_bar=False, colour_by="torsion"), size=(400, 400))
    assert by_kappa.shape == (400, 400, 3) and coloured(by_kappa).sum() > 1500
    # same geometry, other colours: the helix's torsion is nearly constant, a red of the diverging map
    assert abs(int(coloured(by_kappa).sum()) - int(coloured(by_tau).sum())) < 0.5 * coloured(by_kappa).sum()
    red = by_tau[coloured(by_tau)].astype(int)
    assert np.median(red[:, 0] - red[:, 2]) > 40
    s = helix_session(show_scalar_bar=False, perspective=False)
    s.load_view_camera3d([0, 0, 30, 0, 0, 1.9, 0, 1, 0, 1.3])  # from above: a circle
    top = coloured(render_session(s, size=(400, 400)))
    ys, xs = np.nonzero(top)
    r = np.hypot(xs - xs.mean(), ys - ys.mean())
    assert np.percentile(r, 90) < 1.3 * np.percentile(r, 50)  # a ring, not a helix seen sideways
    assert abs(xs.mean() - 200) < 15 and abs(ys.mean() - 200) < 15


def test_vtp_of_a_space_curve_carries_curvature_and_torsion(tmp_path):
    import pyvista as pv
    from subdivstudio.app.pipeline import measure

    s = helix_session()
    Q = s.scheme().subdivide(s.points, levels=4, closed=False)
    c = measure(Q, False)
    path = tmp_path / "h.vtp"
    write_vtp(path, c.Q, False, {"curvature": c.kappa, "torsion": c.tau})
    m = pv.read(path)
    assert np.allclose(m.points, Q) and np.array_equal(m.point_data["torsion"], curves.torsion(Q, closed=False))
    assert np.array_equal(m.point_data["curvature"], np.abs(curves.curvature(Q, closed=False)))


def test_subdiv_refine_to_vtp_adds_torsion_for_3d_input(tmp_path):
    import pyvista as pv
    from tests.app.test_cli import subdiv

    P, _ = examples()["trefoil knot"]
    inp = tmp_path / "k.csv"
    inp.write_text("x,y,z\n" + "\n".join(",".join(map(repr, map(float, p))) for p in P))
    subdiv("refine", "--scheme", "L", "--k", 2, "--levels", 3, inp, "-o", tmp_path / "k.vtp")
    m = pv.read(tmp_path / "k.vtp")
    assert m.n_points == 12 * 8
    assert np.allclose(m.point_data["torsion"], curves.torsion(np.asarray(m.points, float), closed=True), atol=1e-9)


def test_a_non_planar_session_with_the_kappa_scheme_says_why_it_is_not_drawn():
    P, closed = examples()["trefoil knot"]
    with pytest.raises(ValueError, match="planar"):
        render_session(Session(P, closed=closed, scheme=("kappa", {"k": 2})), size=(200, 200))
