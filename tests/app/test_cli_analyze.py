"""The new analyze subcommands (app/cli_analyze.py), run as a user would; JSON is strict."""

import csv
import io
import json

import pytest

from tests.app.test_cli import subdiv


def _strict(text):
    return json.loads(text, parse_constant=lambda c: pytest.fail(f"non-strict JSON constant {c}"))


def test_kobbelt_table_json_and_csv():
    d = _strict(subdiv("analyze", "kobbelt-table1", "--k-max", 6, "--json").stdout)
    rows = d["rows"]
    assert [r["k"] for r in rows] == [2, 3, 4, 5, 6]
    assert [r["verdict"] for r in rows] == [
        "holds",
        "holds",
        "disproved by the verified interval",
        "disproved by the cycle bound",
        "disproved by the cycle bound",
    ]
    assert round(rows[2]["lower"], 6) == 5.687544 and all(r["verified"] for r in rows)
    out = subdiv("analyze", "kobbelt-table1", "--k-max", 3, "--csv").stdout
    cs = list(csv.DictReader(io.StringIO(out)))
    assert [c["paper_class"] for c in cs] == ["2", "4"] and cs[0]["certificate"] == "verified in exact arithmetic"
    text = subdiv("analyze", "kobbelt-table1", "--k-max", 4).stdout
    assert "disproved by the verified interval" in text and "C^(2k-2) conjecture" in text


def test_mask_json():
    d = _strict(subdiv("analyze", "mask", "1,4,6,4,1", "--offset", "-2", "--json").stdout)
    assert d["one_plus_z_factors"] == 4 and d["reproduction_degree"] == 1
    assert d["holder"]["lower"] == d["holder"]["upper"] == 3.0
    assert d["shrinkage"]["lambda1"] is None and d["support"]["width"] == 4.0


def test_bad_mask_one_line():
    r = subdiv("analyze", "mask", "1,2,3", check=False)
    assert r.returncode != 0 and "no factor (1+z)" in r.stderr and "Traceback" not in r.stderr


def test_estimate_kappa_beside_C():
    rows = _strict(subdiv("analyze", "estimate", "--scheme", "kappa", "--k", 1, 2, "--json").stdout)
    assert [round(r["parametric"], 2) for r in rows] == [2.0, 3.0]
    assert [round(r["C_for_comparison"]["parametric"], 2) for r in rows] == [2.63, 3.24]


def test_certify_json():
    rows = _strict(subdiv("analyze", "certify", "--scheme", "C", "--k", 1, "--json").stdout)
    from subdivstudio import schemes
    from subdivstudio.analysis import regularity

    h = regularity.holder(schemes.make("C", k=1)).upper  # the float polytope's value
    assert rows[0]["verified"] and rows[0]["width"] < 1e-9 and rows[0]["lower"] <= h <= rows[0]["upper"]


@pytest.mark.parametrize(
    "args",
    [
        ("mask", "-1,0,9,16,9,0,-1", "--offset", "-3"),
        ("mask", "--", "-1,0,9,16,9,0,-1", "--offset", "-3"),
        ("mask", "-1/16,0,9/16,1,9/16,0,-1/16", "--offset=-3"),
    ],
)
def test_four_point_mask_starting_with_a_minus_sign(args):
    d = _strict(subdiv("analyze", *args, "--json").stdout)
    assert d["mask"]["exact"] == ["-1/16", "0", "9/16", "1", "9/16", "0", "-1/16"] and d["mask"]["offset"] == -3
    assert d["one_plus_z_factors"] == 4 and d["reproduction_degree"] == 3
    assert d["holder"]["lower"] == pytest.approx(2.0, abs=1e-12) and d["holder"]["continuity"] == 1


def test_non_dyadic_mask_and_one_vocabulary():
    d = _strict(subdiv("analyze", "mask", "1,3,4,3,1", "--offset", "-2", "--json").stdout)
    assert d["one_plus_z_factors"] == 2 and d["convergent"] is True and d["holder"]["continuity"] == 1
    assert "exact" not in d["holder"] and d["holder"]["certificate"] == "certified numerically (LP tolerance 1e-10)"
    rows = _strict(subdiv("analyze", "holder", "--scheme", "C", "--k", 1, "--json").stdout)
    assert "exact" not in rows[0] and rows[0]["certified"] and not rows[0]["verified"]
    (row,) = _strict(subdiv("analyze", "holder", "--scheme", "L", "--k", 3, "--json").stdout)
    assert row["verified"] and row["certificate"] == "verified in exact arithmetic"  # r(z) = 2 exactly


def test_refine_with_any_mask(tmp_path):
    import numpy as np
    from subdivstudio import schemes

    src = tmp_path / "square.csv"
    src.write_text("0,0\n1,0\n1,1\n0,1\n")
    out = subdiv(
        "refine", "--scheme", "mask", "--mask", "1,4,6,4,1", "--offset", "-2", "--levels", 3, str(src), "-o", "-"
    ).stdout
    Q = np.loadtxt(io.StringIO(out), delimiter=",", skiprows=1)
    P = np.array([[0, 0], [1, 0], [1, 1], [0, 1]], float)
    ref = schemes.from_mask([1, 4, 6, 4, 1], -2).subdivide(P, levels=3)
    assert Q.shape == (32, 2) and np.abs(Q - ref).max() < 1e-12
    cubic = schemes.make("L", k=2).subdivide(P, levels=3)  # the same cubic B-spline points, shifted
    assert min(np.abs(np.roll(cubic, j, axis=0) - Q).max() for j in range(32)) < 1e-12
    r = subdiv("refine", "--scheme", "mask", str(src), "-o", "-", check=False)
    assert r.returncode == 1 and "--scheme mask needs --mask" in r.stderr


def test_each_analysis_has_its_own_help():
    text = subdiv("analyze", "mask", "--help").stdout
    assert "--offset" in text and "--sum-rule-tol" in text and "--k-max" not in text
    assert "--engine" in subdiv("analyze", "certify", "--help").stdout
