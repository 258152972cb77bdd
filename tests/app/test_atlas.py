"""The regularity atlas (app.atlas, subdiv atlas): exact grids, the exponents at dyadic w against the
binary analysis, the cache (re-run, finer grid, a killed run), the process pool, Dask and the CLI."""

import json
from fractions import Fraction as F

import pytest

from subdivstudio import schemes
from subdivstudio.analysis import regularity
from subdivstudio.app import atlas
from subdivstudio.app.cli import main

FOUR = "-w, 0, 1/2+w, 1, 1/2+w, 0, -w"


def test_parse_param_is_exact():
    name, v = atlas.parse_param("w=-0.1:0.3:401")
    assert name == "w" and len(v) == 401 and v[0] == F(-1, 10) and v[-1] == F(3, 10)
    assert v[100] == 0 and v[225] == F(1, 8) and v[350] == F(1, 4)
    assert atlas.parse_param("mu=1/15,1/9") == ("mu", [F(1, 15), F(1, 9)])
    for bad in ("w", "w=1:2", "w=1:2:x", "w=1:2:0", "2w=1", "w=a:b:3"):
        with pytest.raises(ValueError):
            atlas.parse_param(bad)


def test_dyadic_cells_match_the_binary_analysis_and_pool_equals_serial(tmp_path):
    fam = schemes.family(FOUR, offset=-3)
    grid = [atlas.parse_param("w=-1/16:1/8:7")]  # steps of 1/32: every value dyadic
    serial = atlas.run(fam, grid, workers=1, cache=False)
    pool = atlas.run(fam, [(grid[0][0], grid[0][1][:4])], workers=2, cache_dir=tmp_path)
    strip = [{k: c[k] for k in ("lower", "upper", "label")} for c in serial.cells[:4]]
    assert strip == [{k: c[k] for k in ("lower", "upper", "label")} for c in pool.cells]
    for w, cell in zip(grid[0][1], serial.cells):
        # the binary analysis' own products (jsr.product_bounds, length 8) of the float mask
        h = regularity.holder(schemes.from_mask([float(x) for x in fam.coefficients(w=w)], -3), certify=False)
        assert cell["label"] == regularity.VERIFIED  # dyadic masks: verified in exact arithmetic
        assert cell["lower"] <= h.upper <= cell["upper"] and cell["upper"] - cell["lower"] < 1e-9
        assert h.lower - 1e-9 <= cell["lower"]
    assert serial.thresholds()["C1"][0][0] == pytest.approx(0, abs=1e-12)


def test_cache_reuses_cells_on_a_rerun_a_finer_grid_and_after_a_kill(tmp_path):
    fam = schemes.family(FOUR, offset=-3)
    coarse = [atlas.parse_param("w=0:1/4:5")]
    first = atlas.run(fam, coarse, workers=1, cache_dir=tmp_path)
    assert first.stats["cache_hits"] == 0
    again = atlas.run(fam, coarse, workers=1, cache_dir=tmp_path)
    assert again.stats["cache_hits"] == 5 and again.stats["computed"] == 0
    assert [c["upper"] for c in again.cells] == [c["upper"] for c in first.cells]
    fine = atlas.run(fam, [atlas.parse_param("w=0:1/4:9")], workers=1, cache_dir=tmp_path)
    assert fine.stats["cache_hits"] == 5 and fine.stats["hit_rate"] == pytest.approx(5 / 9)

    class Kill(Exception):
        pass

    calls = []

    def die(done, total):
        calls.append(done)
        if done >= 3 and len(calls) > 1:
            raise Kill

    grid = [atlas.parse_param("w=0.01:0.02:6")]
    with pytest.raises(Kill):
        atlas.run(fam, grid, workers=1, cache_dir=tmp_path, progress=die)
    resumed = atlas.run(fam, grid, workers=1, cache_dir=tmp_path)
    assert resumed.stats["cache_hits"] == 3 and resumed.stats["computed"] == 3
    # a family written differently with the same members shares the cells (keyed by the exact mask)
    same = schemes.family("-2*w/2, 0, (1+2*w)/2, 1, 1/2+w, 0, -w", offset=-3)
    assert atlas.run(same, coarse, workers=1, cache_dir=tmp_path).stats["cache_hits"] == 5


def test_dask_local_cluster_gives_the_pools_results(tmp_path):
    distributed = pytest.importorskip("dask.distributed", reason="the optional 'dask' extra")
    fam = schemes.family(FOUR, offset=-3)
    grid = [atlas.parse_param("w=0.02:0.2:7")]
    local = atlas.run(fam, grid, workers=1, cache=False)  # equal to the pool's (test above)
    with (
        distributed.LocalCluster(n_workers=2, threads_per_worker=1, processes=False, dashboard_address=None) as cluster,
        distributed.Client(cluster) as client,
    ):
        remote = atlas.run(fam, grid, scheduler=client, cache=False)
        by_address = atlas.run(fam, grid[:1], scheduler=cluster.scheduler_address, cache=False)
    for a, b, c in zip(local.cells, remote.cells, by_address.cells):
        assert (
            (a["lower"], a["upper"], a["label"])
            == (b["lower"], b["upper"], b["label"])
            == (c["lower"], c["upper"], c["label"])
        )
    assert remote.stats["backend"] == "dask"


def test_two_parameter_atlas_and_the_cli(tmp_path, capsys):
    out = tmp_path / "out"
    rc = main(
        [
            "atlas",
            "a, b, 1/2-a, 1-2*b, 1/2-a, b, a",
            "--offset",
            "-3",
            "--param",
            "a=-1/16:0:3",
            "--param",
            "b=0:1/8:3",
            "--out",
            str(out),
            "--workers",
            "1",
            "--cache-dir",
            str(tmp_path / "c"),
            "--json",
        ]
    )
    assert rc == 0
    summary = json.loads(capsys.readouterr().out)
    assert summary["cells"] == 9
    data = json.loads((out / "atlas.json").read_text())
    cells = {(c["a_exact"], c["b_exact"]): c for c in data["cells"]}
    assert cells[("0", "1/8")]["lower"] == pytest.approx(3)  # the cubic B-spline
    assert cells[("-1/16", "0")]["upper"] == pytest.approx(2)  # the DD four-point scheme
    assert (out / "atlas.png").read_bytes()[:4] == b"\x89PNG"
    assert (out / "atlas.csv").read_text().splitlines()[0].startswith("a,a_exact,b,b_exact,lower,upper,label")
    for form in (["--mask=-w,0,1/2+w,1,1/2+w,0,-w"], ["-w,0,1/2+w,1,1/2+w,0,-w"]):
        rc = main(
            [
                "atlas",
                *form,
                "--offset",
                "-3",
                "--param",
                "w=1/16",
                "--out",
                str(out),
                "--no-cache",
                "--no-figure",
                "--workers",
                "1",
                "--json",
            ]
        )
        assert rc == 0 and json.loads(capsys.readouterr().out)["cells"] == 1
    assert main(["atlas", FOUR, "--param", "mu=0:1:3", "--out", str(out), "--no-cache"]) == 1
    assert "parameters are w" in capsys.readouterr().err
