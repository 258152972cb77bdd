"""`subdiv refine` and `subdiv analyze mask` with --arity and --param (issue 29), run as a user would, held
to independent computations: scipy's upfirdn for the refinement of an arity-3 mask, the four-point
scheme's closed form for a family member, and the B-spline exponents and effective supports."""

import json

import numpy as np
import pytest
from scipy.signal import upfirdn

from subdivstudio import schemes
from tests.app.test_cli import subdiv

FOUR = "-w,0,1/2+w,1,1/2+w,0,-w"


def _square(tmp_path):
    inp = tmp_path / "in.csv"
    P = np.array([[1.0, 0.2], [0.1, 1.0], [-1.0, 0.0], [0.0, -1.3], [0.7, -0.6]])
    inp.write_text("x,y\n" + "\n".join(f"{x!r},{y!r}" for x, y in P.tolist()))
    return inp, P


def test_refine_an_arity_3_mask_is_upfirdn_with_up_3(tmp_path):
    inp, P = _square(tmp_path)
    out = tmp_path / "out.csv"
    subdiv(
        "refine",
        "--scheme",
        "mask",
        "--mask",
        "1,3,6,7,6,3,1",
        "--offset",
        -3,
        "--arity",
        3,
        "--levels",
        1,
        inp,
        "-o",
        out,
    )
    Q = np.loadtxt(out, delimiter=",", skiprows=1)
    a = np.array([1, 3, 6, 7, 6, 3, 1]) / 9
    n = len(P)
    pad = np.r_[P[-3:], P, P[:3]]  # periodic padding, then the window of the closed polygon
    full = np.column_stack([upfirdn(a, pad[:, j], up=3) for j in range(2)])
    # Q_i = sum_p a_(i - 3p) P_p with a_j at index j + 3 and P_p at padded index p + 3: Q_i = full[i + 12]
    ref = full[12 : 12 + 3 * n]
    assert len(Q) == 3 * n and np.allclose(Q, ref, atol=1e-14)


def test_refine_a_family_member_is_the_four_point_rule(tmp_path):
    inp, P = _square(tmp_path)
    out = tmp_path / "out.json"
    subdiv(
        "refine",
        "--scheme",
        "mask",
        f"--mask={FOUR}",
        "--offset",
        -3,
        "--param",
        "w=1/32",
        "--levels",
        1,
        inp,
        "-o",
        out,
    )
    d = json.loads(out.read_text())
    assert d["scheme"]["name"] == "family" and d["scheme"]["params"]["values"] == {"w": "1/32"}
    Q = np.array(d["points"])
    w = 1 / 32
    odd = -w * (np.roll(P, 1, 0) + np.roll(P, -2, 0)) + (0.5 + w) * (P + np.roll(P, -1, 0))
    assert np.allclose(Q[0::2], P, atol=1e-15) and np.allclose(Q[1::2], odd, atol=1e-15)
    # the same member from the engine rebuilds from its params
    s = schemes.make("family", **d["scheme"]["params"])
    assert np.allclose(s.subdivide(P, levels=1), Q, atol=1e-15)


def test_refine_says_what_a_mask_with_names_needs(tmp_path):
    inp, _ = _square(tmp_path)
    r = subdiv("refine", "--scheme", "mask", f"--mask={FOUR}", "--offset", -3, inp, "-o", "-", check=False)
    assert r.returncode == 1 and "--param w=" in r.stderr and r.stderr.count("\n") == 1
    r = subdiv("refine", "--scheme", "mask", f"--mask={FOUR}", "--param", "w", inp, "-o", "-", check=False)
    assert r.returncode == 1 and "NAME=VALUE" in r.stderr


@pytest.mark.parametrize("degree", [1, 2, 3])
def test_analyze_mask_of_arity_3_bsplines(degree):
    c = schemes.make("ternary-bspline", degree=degree).exact_coeffs
    coeffs = ",".join(str(x * 3**degree) for x in c)  # integers: the engine scales the phases to 1
    d = json.loads(subdiv("analyze", "mask", coeffs, "--offset", -(degree + 1), "--arity", 3, "--json").stdout)
    assert d["arity"] == 3 and d["sum_rules"] == degree + 1
    assert d["holder"]["lower"] == d["holder"]["upper"] == degree  # C^(d-1), Hölder exponent d
    assert d["holder"]["certificate"] == "verified in exact arithmetic"
    assert d["support"]["width"] == degree + 1
    # the ternary B-spline's basis function is the binary one's: the same effective supports (L, k = d - 1)
    from subdivstudio.analysis import basis

    sigma = basis.effective_support(schemes.make("L", k=degree - 1), 0.01, levels=10)
    assert d["effective_support"]["0.01"] == pytest.approx(sigma, abs=2e-3)


def test_analyze_mask_with_a_parameter():
    d = json.loads(subdiv("analyze", "mask", FOUR, "--offset", -3, "--param", "w=1/16", "--json").stdout)
    assert d["params"]["values"] == {"w": "1/16"} and d["one_plus_z_factors"] == 4
    assert d["reproduction_degree"] == 3 and d["holder"]["lower"] == pytest.approx(2.0, abs=1e-12)
    d = json.loads(
        subdiv(
            "analyze",
            "mask",
            "-1/18+mu/6,-1/18-mu/6,0,7/18-mu/2,13/18+mu/2,1,13/18+mu/2,7/18-mu/2,0,-1/18-mu/6,-1/18+mu/6",
            "--offset",
            -5,
            "--arity",
            3,
            "--param",
            "mu=1/11",
            "--json",
        ).stdout
    )
    from subdivstudio.analysis import mary

    ref = mary.holder(schemes.make("ternary-4point", mu="1/11"))
    assert d["arity"] == 3 and d["holder"]["lower"] == pytest.approx(ref.lower, rel=1e-12)
    assert d["reproduction_degree"] == mary.reproduction_degree(schemes.make("ternary-4point", mu="1/11"))
