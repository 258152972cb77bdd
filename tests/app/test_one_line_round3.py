"""Item 16 of issue 30, the cases still wrong after round two: each is one line with the right exit
code, said before any work (tests/process_helpers.one_line)."""

import json

import numpy as np
import pytest

from subdivstudio.analysis import kobbelt_conjecture as kc
from subdivstudio.app.model import COMB_SCALE_RANGE, Session
from subdivstudio.app.pipeline import Pipeline, edge_bins
from subdivstudio.app.session_io import SessionError, parse_session
from subdivstudio.schemes.rational import exact_text
from tests.process_helpers import one_line, shell

TINY = [[5e-324, 0.0], [0.0, 5e-324], [-5e-324, 0.0], [0.0, -5e-324]]


def session(tmp_path, name="s.json", **kw):
    d = {"format": "subdivision-studio-session", "version": 1, "points": TINY, "closed": True}
    d.update(scheme={"name": "C", "params": {"k": 2}}, levels=4, **kw)
    (tmp_path / name).write_text(json.dumps(d))
    return name


def test_a_mask_of_1e308_entries_is_one_line_naming_its_sums(tmp_path):
    r = shell("subdiv analyze mask 1e308,1e308,1e308", tmp_path)
    one_line(r, 1, "its even coefficients sum to 2e+308 and its odd ones to 1e+308")
    assert r.stdout == ""
    from fractions import Fraction

    assert exact_text(Fraction(2 * 10**308) + Fraction(1, 3)) == "2e+308"  # beyond the floats, from the integers
    assert exact_text(Fraction(10**30 + 1, 7)) == f"{(10**30 + 1) / 7:.17g}"  # within them as before


def test_subnormal_coordinates_are_said_not_drawable_by_render_and_the_studio(tmp_path):
    one_line(shell(f"subdiv render {session(tmp_path)} -o out.png", tmp_path), 1, "the viewport cannot draw")
    assert not (tmp_path / "out.png").exists()
    res = Pipeline().compute(Session(points=np.array(TINY), scheme=("C", {"k": 2}), levels=4))
    assert res.stale and res.curve is None and "viewport cannot draw" in res.error


def test_edge_lengths_a_few_ulps_apart_still_make_a_histogram():
    edges = np.array([1.0, np.nextafter(1.0, 2.0), 1.0, np.nextafter(np.nextafter(1.0, 2.0), 2.0)])
    with pytest.raises(ValueError, match="Too many bins"):  # what numpy does with 40 bins there
        np.histogram(edges, bins=40)
    counts, bins = edge_bins(edges)
    assert counts.sum() == len(edges) and np.all(np.diff(bins) > 0)
    assert bins[0] <= edges.min() and edges.max() <= bins[-1]
    counts, bins = edge_bins(np.linspace(1, 2, 101))  # an ordinary range: numpy's 40 bins
    assert len(counts) == 40 and np.array_equal(bins, np.histogram(np.linspace(1, 2, 101), 40)[1])


def test_kobbelt_table_over_the_order_cap_is_refused_before_any_row(tmp_path, monkeypatch):
    monkeypatch.setattr(kc, "row", lambda *a, **k: pytest.fail("a row was computed before the refusal"))
    with pytest.raises(ValueError, match="k_max = 30 is over the cap of 16"):
        kc.conjecture_table(30)
    r = shell("subdiv analyze kobbelt-table1 --k-max 30", tmp_path, timeout=60)
    one_line(r, 1, "k_max = 30 is over the cap of 16")


def test_a_comb_scale_of_1e308_is_refused_in_one_line(tmp_path):
    name = session(tmp_path, view={"show_comb": True, "comb_scale": 1e308})
    d = json.loads((tmp_path / name).read_text())
    d["points"] = [[100.0, 0.0], [0.0, 100.0], [-100.0, 0.0], [0.0, -150.0]]  # the teeth overflowed to inf here
    (tmp_path / name).write_text(json.dumps(d))
    r = shell(f"subdiv render {name} -o out.png", tmp_path)
    one_line(r, 1, "view.comb_scale: expected a number from 0.01 to 10")
    assert "RuntimeWarning" not in r.stderr
    with pytest.raises(SessionError, match="comb_scale"):
        parse_session(json.dumps({**d, "view": {"comb_scale": -1.0}}).encode(), "s.json")
    with pytest.raises(ValueError, match="comb_scale"):
        Session().set_view(comb_scale=1e308)
    s = Session()
    s.set_view(comb_scale=COMB_SCALE_RANGE[1])  # the ends are allowed
    assert s.view["comb_scale"] == 10.0
