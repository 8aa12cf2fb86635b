"""Samples (sobol, lhs, random) and TOML sweep specs."""

from __future__ import annotations

import json

import numpy as np
import polars as pl
import pytest

import rbla_sweep as rs
from rbla_sweep.space.dimensions import DEFAULT_SPACE

from command import cli


@pytest.mark.parametrize("method", rs.sweep.run.METHODS)
@pytest.mark.slow
def test_sample_is_reproducible_and_seeded(method):
    a = rs.sample(3000, method=method, seed=7)
    b = rs.sample(3000, method=method, seed=7, chunk_size=451)
    c = rs.sample(3000, method=method, seed=8)
    assert a.designs is not None and b.designs is not None and c.designs is not None
    assert a.designs.height == 3000 and a.designs.equals(b.designs)
    assert not a.designs["ratio_rb"].equals(c.designs["ratio_rb"])


@pytest.mark.parametrize("method", rs.sweep.run.METHODS)
def test_sample_values_lie_in_their_ranges(method):
    d = rs.sample(4000, method=method, seed=1).designs
    assert d is not None
    # the designs are shared equally between the types, each type's own parameters only
    assert d.group_by("spring_type").len().sort("spring_type")["len"].to_list() == [800] * 5
    for t, space in rs.problem().type_spaces().items():  # the default problem's space
        mine = d.filter(pl.col("spring_type") == t)
        for name, dim in space.items():
            if name in ("material", "rope_material"):
                assert set(mine[name].unique()) <= set(dim.values or ()), (t, name)
            elif dim.integer:
                assert set(mine[name].unique()) <= set(range(int(dim.lo), int(dim.hi) + 1)), (t, name)
            else:
                col = mine[name].to_numpy()
                assert col.min() >= dim.lo * (1 - 1e-12) and col.max() <= dim.hi * (1 + 1e-12), (t, name)
        others = set(rs.DEFAULT_SPACE) - set(space) - {"spring_type", "n_springs", "material"}
        for name in others & set(d.columns):
            assert mine[name].null_count() == mine.height, (t, name)
    # log-spaced dimensions are sampled uniformly in log: the median is near the geometric mean
    ratio = rs.problem().type_spaces()["extension"]["ratio_rb"]
    med = np.median(np.log(d["ratio_rb"].to_numpy()))
    assert abs(med - 0.5 * (np.log(ratio.lo) + np.log(ratio.hi))) < 0.25


def test_lhs_fills_every_stratum():
    d = rs.sample(1000, method="lhs", seed=2).designs
    assert d is not None
    ext = d.filter(pl.col("spring_type") == "extension")  # its own 200-point hypercube
    u = (ext["spring_index"].to_numpy() - 4.0) / 8.0
    assert np.array_equal(np.sort(np.floor(u * 200).astype(int)), np.arange(200))


def test_sample_rows_equal_single_design_evaluation():
    d = rs.sample(500, method="sobol", seed=3).designs
    assert d is not None
    for t, space in rs.TYPE_SPACES.items():
        row = d.filter(pl.col("spring_type") == t).row(17, named=True)
        one = rs.evaluate_design({"spring_type": t, **{k: row[k] for k in space}})
        for k in ("kappa", "theta_max", "preload_nm", "rbla_mass_kg", "e_la_j", "mpg", "safety_factor"):
            assert row[k] == pytest.approx(one[k], rel=1e-12), (t, k)
        assert row["violations"] == one["violations"] and row["theta_limit"] == one["theta_limit"]


def test_fixed_dimensions_in_a_sample():
    params = dict([rs.space.dimensions.parse_param("ratio_la=0.5", DEFAULT_SPACE), rs.space.dimensions.parse_param("material=chrome_silicon_a401", DEFAULT_SPACE)])
    d = rs.sample(500, method="random", params=params).designs
    assert d is not None
    assert d["ratio_la"].unique().to_list() == [0.5] and d["material"].unique().to_list() == ["chrome_silicon_a401"]
    # rubber cords cannot be made of steel: that type drops out of the sweep
    assert "elastomer" not in d["spring_type"].unique().to_list()


@pytest.mark.slow
def test_spec_file_drives_a_run_and_flags_override(tmp_path):
    spec = tmp_path / "sweep.toml"
    spec.write_text(
        'n = 3000\nmethod = "lhs"\nseed = 5\nkeep = "feasible"\n'
        'objectives = ["mpg_gain_pct:max", "rbla_mass_kg:min"]\n'
        '[params]\nratio_la = "0.2:2"\nmaterial = ["music_wire_a228"]\nn_springs = 4\n'
    )
    r = cli("sample", "--spec", str(spec), "--out", str(tmp_path / "o"), "--json", "--n", "2000")
    assert r.returncode == 0, r.stderr
    s = json.loads(r.stdout)
    assert s["designs"] == 2000  # the flag wins over n = 3000
    meta = rs.read_metadata(tmp_path / "o" / "designs")
    assert meta["sample"]["method"] == "lhs" and meta["sample"]["seed"] == 5 and meta["keep"] == "feasible"
    d = pl.read_parquet(tmp_path / "o" / "designs")
    assert d["feasible"].all() and d["n_springs"].unique().to_list() == [4]
    assert d["ratio_la"].min() >= 0.2 and d["ratio_la"].max() <= 2.0


@pytest.mark.slow
def test_grid_from_spec(tmp_path):
    spec = tmp_path / "g.toml"
    spec.write_text('n = 4000\n[params]\nratio_rb = "0.5:2:4"\n')
    r = cli("grid", "--spec", str(spec), "--out", str(tmp_path / "o"), "--json")
    assert r.returncode == 0, r.stderr
    meta = rs.read_metadata(tmp_path / "o" / "pareto.parquet")
    assert all(len(lv["ratio_rb"]) == 4 for lv in meta["grid"]["levels"].values())


@pytest.mark.slow
def test_missing_spec_file_exits_2(tmp_path):
    r = cli("sample", "--spec", str(tmp_path / "none.toml"))
    assert r.returncode == 2 and "cannot be read" in r.stderr


@pytest.mark.slow
def test_large_sobol_sample_has_no_repeated_designs():
    # sobol_burley, tried first, repeats after 2^16 points; this sequence must not
    d = rs.sample(200_000, method="sobol", seed=0, keep="all").designs
    assert d is not None
    assert d.select("spring_type", "ratio_rb", "ratio_la", "axle_gear_rb_m").unique().height == 200_000
