"""`subdiv analyze open-ends | geometric | dd-table`: JSON with the numbers of the analysis modules."""

import json
import subprocess
import sys

import pytest


def run(*args):
    r = subprocess.run(
        [sys.executable, "-m", "subdivstudio", "analyze", *args], capture_output=True, text=True, timeout=300
    )
    assert r.returncode == 0, r.stderr
    return r.stdout


def test_open_ends_json_for_e3():
    d = json.loads(run("open-ends", "--scheme", "variational", "--order", "3", "--json"))
    assert d["verdict"] == "agrees"
    assert d["interior_lower"] == pytest.approx(4.088235321924, abs=1e-9)
    assert d["end_exponent"] == pytest.approx(d["end_exponent_decay"], abs=1e-3)


def test_open_ends_text_names_the_l_scheme_finding():
    out = run("open-ends", "--scheme", "L", "--k", "3")
    assert "rougher at the end" in out and "C2" in out


def test_geometric_json_for_kappa_k1():
    d = json.loads(run("geometric", "--scheme", "kappa", "--k", "1", "--json"))
    assert 2.6 < d["low"] <= d["high"] < 2.63 and "measured" in d["status"]


def test_dd_table_json_small():
    d = json.loads(run("dd-table", "--n-max", "2", "--k-max", "1", "--exact-dimension", "4", "--json"))
    assert [(c["n"], c["k"]) for c in d["cells"]] == [(2, 0), (2, 1)]
    assert d["verdict"] == {"2": {"0": "increases"}}
    assert d["cells"][1]["lower"] == pytest.approx(2.625118607, abs=1e-8)


def test_dd_table_refuses_a_bad_range():
    r = subprocess.run(
        [sys.executable, "-m", "subdivstudio", "analyze", "dd-table", "--n-max", "1"],
        capture_output=True,
        text=True,
        timeout=60,
    )
    assert r.returncode != 0 and "dd-table needs" in r.stderr and r.stderr.count("\n") == 1
