"""The sweep: grid sizing, index decoding, determinism, Pareto correctness, output files
and bad input."""

from __future__ import annotations

import json
import os
import subprocess
import sys

import numpy as np
import polars as pl
import pyarrow.parquet as pq
import pytest

import rbla_sweep as rs
from rbla_sweep.space.dimensions import DEFAULT_SPACE, build_grid, parse_param, resolve_spaces
from rbla_sweep.io.files import read_metadata
from rbla_sweep.sweep.run import DEFAULT_OBJECTIVES
from rbla_sweep.sweep.tally import pareto_mask

from command import cli, refused


@pytest.mark.parametrize("n", [1_000, 10_000, 100_000, 1_000_000, 10_000_000])
def test_grid_size_within_ten_percent(n):
    levels = rs.sweep.run.plan(n)
    assert set(levels) == set(rs.SPRING_TYPES)
    total = sum(int(np.prod([len(v) for v in lv.values()])) for lv in levels.values())
    # 1,000 designs over five types of up to eleven dimensions: levels of 1 or 2 step the
    # grid by factors of two (the elastomer's 256 of its 200)
    assert abs(total / n - 1) <= (0.10 if n >= 10_000 else 0.20)


def test_fixed_and_explicit_levels_are_respected():
    params = dict([parse_param("ratio_la=0.1:2:12", DEFAULT_SPACE), parse_param("material=music_wire_a228", DEFAULT_SPACE)])
    levels = build_grid(50_000, resolve_spaces(params))
    assert "elastomer" not in levels  # no rubber of music wire
    for lv in levels.values():
        assert len(lv["ratio_la"]) == 12 and lv["ratio_la"][0] == pytest.approx(0.1)
        assert lv["ratio_la"][-1] == pytest.approx(2.0)
        assert lv["material"] == ["music_wire_a228"]


def test_spring_type_selection_and_its_errors():
    only = dict([parse_param("spring_type=torsion,spiral", DEFAULT_SPACE)])
    assert set(rs.sweep.run.plan(10_000, only)) == {"torsion", "spiral"}
    with pytest.raises(rs.ArgumentError, match="drum_radius_m: no selected spring type"):
        rs.sweep.run.plan(1000, {**only, **dict([parse_param("drum_radius_m=0.05", DEFAULT_SPACE)])})
    rubber = dict([parse_param("spring_type=elastomer", DEFAULT_SPACE), parse_param("material=music_wire_a228", DEFAULT_SPACE)])
    with pytest.raises(rs.ArgumentError, match="does not suit elastomer"):
        rs.sweep.run.plan(1000, rubber)
    with pytest.raises(rs.ArgumentError, match="unknown spring type"):
        parse_param("spring_type=leaf", DEFAULT_SPACE)


def test_design_ids_decode_to_the_same_design():
    r = rs.grid(3000, params=dict([parse_param("ratio_rb=0.5:2:3", DEFAULT_SPACE)]))
    df = r.designs
    assert df is not None and df["design_id"].to_list() == list(range(df.height))
    # types follow each other in id order; within a type the last dimension varies fastest
    assert df["spring_type"].unique(maintain_order=True).to_list() == list(rs.SPRING_TYPES)
    levels = r.metadata["grid"]["levels"]["extension"]
    before, last = [name for name in rs._core.spring_parameters("extension") if len(levels[name]) > 1][-2:]
    n_last = len(levels[last])
    assert df[last][0] != df[last][1] and df[before][0] == df[before][n_last - 1] != df[before][n_last]
    # every row equals evaluating that design on its own
    for t, space in rs.TYPE_SPACES.items():
        mine = df.filter(pl.col("spring_type") == t)
        row = mine.row(int(mine.height * 0.37), named=True)
        one = rs.evaluate_design({"spring_type": t, **{k: row[k] for k in space}})
        for k in ("kappa", "theta_max", "preload_nm", "rbla_mass_kg", "e_la_j", "mpg", "spring_length_m"):
            assert row[k] == pytest.approx(one[k], rel=1e-12), (t, k)
        assert row["feasible"] == one["feasible"] and row["violations"] == one["violations"]


@pytest.mark.parametrize("keep", ["all", "pareto"])
def test_the_files_declare_required_the_columns_never_null(tmp_path, keep):
    rs.grid(3000, model="thesis", vehicle="thesis-sedan", keep=keep, out=tmp_path)
    for name in (next((tmp_path / "designs").glob("part-*.parquet")).relative_to(tmp_path), "pareto.parquet"):
        schema = pq.read_schema(tmp_path / name)
        assert str(schema.field("spring_type").type) == "large_string"  # as pyarrow wrote it before
        required = {f.name for f in schema if not f.nullable}
        assert {"design_id", "spring_type", "violations", "kappa", "mpg_gain_pct", "e_la_j", "n_la_engagements"} <= required
        # a parameter some types lack, the physical model's columns under the thesis model
        # and the fatigue pass's stay nullable (the first two hold nulls here)
        assert not required & {"wire_d_m", "fuel_saved_pct", "fatigue_life_km"}
        df = pl.read_parquet(tmp_path / name)
        assert all(df[c].null_count() == 0 for c in required)
        assert df["wire_d_m"].null_count() > 0 and df["fuel_saved_pct"].null_count() == df.height
    # a null where the file declares none is refused, not written
    from rbla_sweep.io.files import write_parquet

    rows = pl.read_parquet(tmp_path / "designs")
    write_parquet(tmp_path / "x.parquet", rows, {}, ["kappa"])
    assert pl.read_parquet(tmp_path / "x.parquet").equals(rows)
    with pytest.raises(pl.exceptions.PolarsError, match="nullable is false but array contained 1 NULLs"):
        write_parquet(tmp_path / "y.parquet", rows.with_columns(kappa=pl.Series([None] + [1.0] * (rows.height - 1))),
                      {}, ["kappa"])


@pytest.mark.parametrize("kind", ["grid", "sample"])
def test_an_evaluator_pickles_as_its_description_and_builds_its_space_again(kind):
    """A Dask task carries the Evaluator: the core's space it built stays behind, and the
    copy builds the same one (the same rows)."""
    import pickle

    from rbla_sweep.sweep.run import Evaluator, core_ranges

    spaces = resolve_spaces(None)
    parts = rs.space.dimensions.core_levels(rs.sweep.run.plan(2000)) if kind == "grid" else core_ranges(spaces, 2000)
    ev = Evaluator(kind, parts, *(("sobol", 3) if kind == "sample" else ()))
    ctx = rs.problem(model="thesis", vehicle="thesis-sedan", space="thesis").context
    here = pl.DataFrame(ev(0, 500, ctx))
    copy = pickle.loads(pickle.dumps(ev))
    assert ev._space is not None and copy._space is None
    assert pl.DataFrame(copy(0, 500, ctx)).equals(here) and sum(copy.space.sizes) == sum(ev.space.sizes)


@pytest.mark.parametrize("model", ["thesis", "physical"])
def test_the_core_hands_over_its_table_as_arrow(model):
    """A chunk comes from the core as an Arrow table (the PyCapsule interface): the run's
    columns in order under the core's names, its name columns as codes into the names it
    gives, null exactly in the columns it declares nullable; any Arrow reader takes it."""
    import pyarrow as pa

    from rbla_sweep import _core
    from rbla_sweep.io.columns import frame

    p = rs.problem(model=model, vehicle="thesis-sedan" if model == "thesis" else "midsize-sedan", cycle="udds,hwfet",
                   space="thesis")
    parts = rs.space.dimensions.core_levels(rs.sweep.run.plan(3000))
    space = _core.DesignSpace.grid(parts)
    n = sum(space.sizes)
    table = space.chunk(p.context)
    assert len(table) == n and table.column_names == _core.table_columns(p.names)
    batch = pa.record_batch(table)  # pyarrow reads the same capsule polars does
    assert batch.schema.names == table.column_names and batch.num_rows == n
    assert batch.schema.field("spring_type").type == pa.uint8() and set(table.names) == {
        "spring_type", "material", "rope_material", "theta_limit", "violations"}
    df = frame(table)
    assert all(df[k].dtype == pl.String for k in table.names)
    assert df["spring_type"].to_list() == [_core.SPRING_TYPES[c] for c in batch.column("spring_type").to_pylist()]
    bits = batch.column("violation_bits").to_numpy()
    checks = [",".join(c for i, c in enumerate(_core.CHECKS) if b >> i & 1) for b in bits]
    assert df["violations"].to_list() == checks and (df["feasible"].to_numpy() == (bits == 0)).all()
    required = set(_core.required_columns(p.names, model))
    assert all(df[c].null_count() == 0 for c in required)
    nullable = [c for c in df.columns if c not in required]
    assert all(batch.schema.field(c).nullable == (c not in required) for c in df.columns)
    assert "wire_d_m" in nullable and df["wire_d_m"].null_count() > 0
    assert ("fuel_saved_pct_hwfet" in nullable) == (model == "thesis")
    # the first cycle's columns under both of their names hold the same values
    assert df["e_la_j"].equals(df["e_la_j_udds"], check_names=False)
    # a selection: those columns alone, in the table's order
    some = frame(space.chunk(p.context, 0, n, columns=["mpg_gain_pct", "design_id", "spring_type"]))
    assert some.columns == ["design_id", "spring_type", "mpg_gain_pct"] and some.equals(df.select(some.columns))


def test_the_rows_read_as_one_table_in_polars_pyarrow_and_duckdb(tmp_path):
    import duckdb

    r = rs.grid(3000, model="thesis", vehicle="thesis-sedan", out=tmp_path, chunk_size=1000, fatigue=False)
    assert r.designs is None and len(list((tmp_path / "designs").glob("part-*.parquet"))) == 3
    want = rs.grid(3000, model="thesis", vehicle="thesis-sedan", fatigue=False).designs
    assert want is not None and pl.read_parquet(tmp_path / "designs").equals(want)
    assert pl.from_arrow(pq.read_table(tmp_path / "designs")).equals(want)
    got = duckdb.sql(f"select design_id, spring_type, mpg_gain_pct from read_parquet('{tmp_path}/designs/*.parquet') "
                     "order by design_id").pl()
    assert got.cast({"design_id": pl.UInt64}).equals(want.select("design_id", "spring_type", "mpg_gain_pct"))
    assert rs.read_metadata(tmp_path / "designs")["grid"]["designs"] == want.height


def test_the_rows_files_of_a_folder_in_either_layout(tmp_path):
    from rbla_sweep.io.files import rows_files

    assert rows_files(tmp_path) == []
    (tmp_path / "designs").mkdir()
    for name in ("part-0000000131072.parquet", "part-0000000000000.parquet", ".part-0000000262144.parquet.tmp-1"):
        (tmp_path / "designs" / name).write_bytes(b"")
    assert [p.name for p in rows_files(tmp_path)] == ["part-0000000000000.parquet", "part-0000000131072.parquet"]
    (tmp_path / "designs.parquet").write_bytes(b"")  # a run by a version before the parts
    assert rows_files(tmp_path) == [tmp_path / "designs.parquet"]


def test_chunk_size_does_not_change_results():
    a = rs.grid(5000, chunk_size=1 << 17)
    b = rs.grid(5000, chunk_size=777)
    assert a.designs is not None and b.designs is not None
    assert a.designs.equals(b.designs)
    assert a.pareto.equals(b.pareto)


@pytest.mark.slow
def test_thread_count_does_not_change_results(tmp_path):
    outs = []
    for threads in ("1", "2"):
        env = {**os.environ, "RAYON_NUM_THREADS": threads}
        d = tmp_path / threads
        subprocess.run([sys.executable, "-m", "rbla_sweep.cli.parser", "grid", "--n", "4000", "--out", str(d), "--quiet"],
                       check=True, env=env)
        outs.append((pl.read_parquet(d / "designs"), pl.read_parquet(d / "pareto.parquet")))
    assert outs[0][0].equals(outs[1][0]) and outs[0][1].equals(outs[1][1])


def brute_front(pts: np.ndarray, maximise: list[bool]) -> np.ndarray:
    p = np.where(maximise, -pts, pts)  # all minimised
    keep = np.ones(len(p), dtype=bool)
    for i in range(len(p)):
        dominated = np.all(p <= p[i], axis=1) & np.any(p < p[i], axis=1)
        keep[i] = not dominated.any()
    return keep


@pytest.mark.parametrize("seed", range(5))
def test_pareto_mask_matches_brute_force(seed):
    rng = np.random.default_rng(seed)
    pts = rng.integers(0, 6, size=(300, 3)).astype(float)  # many ties and duplicates
    pts[rng.integers(0, 300, 5), 1] = np.nan
    df = pl.DataFrame({c: pts[:, i] for i, (c, _) in enumerate(DEFAULT_OBJECTIVES)})
    got = pareto_mask(df, DEFAULT_OBJECTIVES)
    finite = np.isfinite(pts).all(axis=1)
    want = np.zeros(300, dtype=bool)
    want[finite] = brute_front(pts[finite], [s == "max" for _, s in DEFAULT_OBJECTIVES])
    assert np.array_equal(got, want)


def test_front_merged_by_chunks_equals_front_of_all():
    r = rs.grid(20_000, chunk_size=3000, model="thesis", vehicle="thesis-sedan")  # DEFAULT_OBJECTIVES are its
    assert r.designs is not None
    feas = r.designs.filter(pl.col("feasible"))
    whole = feas.filter(pareto_mask(feas, DEFAULT_OBJECTIVES)).sort("design_id")
    assert whole["design_id"].to_list() == r.pareto["design_id"].to_list()
    assert r.pareto["feasible"].all()


def test_output_files_and_metadata(tmp_path):
    r = rs.grid(3000, out=tmp_path / "o", keep="feasible")
    d = pl.read_parquet(tmp_path / "o" / "designs")
    p = pl.read_parquet(tmp_path / "o" / "pareto.parquet")
    assert d["feasible"].all() and d.height == r.summary["feasible"]
    assert p.height == r.summary["front"]
    needed = {"design_id", "spring_type", "feasible", "violations", "kappa", "theta_max", "ratio_rb", "ratio_la",
              "drum_radius_m", "spring_mass_kg", "rbla_mass_kg", "e_rb_j", "e_la_j", "gain", "mpg", "mpg_gain_pct",
              "spring_length_m"}
    assert needed <= set(d.columns) and d["design_id"].dtype == pl.Int64
    meta = read_metadata(tmp_path / "o" / "pareto.parquet")
    # the defaults: the physical model on the Test Car List's Altima
    assert meta["cycle"] == "udds" and meta["vehicle"]["name"] == "NISSAN ALTIMA SR/PLATINUM (FRB174)"
    assert meta["model"]["model"] == "physical"
    assert meta["version"] == rs.__version__ and meta["grid"]["designs"] == r.summary["designs"]
    assert not [f for f in os.listdir(tmp_path / "o") if f.startswith(".")]




@pytest.mark.slow
def test_cli_says_what_it_runs(tmp_path):
    r = cli("grid", "--n", "300", "--out", str(tmp_path / "o"))
    assert r.returncode == 0, r.stderr
    assert "physical model, vehicle testcar:NISSAN ALTIMA SR/PLATINUM, cycle udds" in " ".join(r.stderr.split())


@pytest.mark.slow
def test_cli_json_summary(tmp_path):
    r = cli("grid", "--n", "20000", "--space", "thesis", "--out", str(tmp_path / "o"), "--json", "--param", "spring_type=elastomer")
    assert r.returncode == 0, r.stderr
    s = json.loads(r.stdout)
    assert abs(s["designs"] / 20000 - 1) <= 0.1 and s["front"] >= 1
    # each objective's best design carries its value in every objective: the lightest one's saving
    lightest = s["best"]["rbla_mass_kg (min)"]
    assert lightest["fuel_saved_pct"] > 0 and lightest["rbla_mass_kg"] <= s["best"]["fuel_saved_pct (max)"]["rbla_mass_kg"]


@pytest.mark.parametrize(
    ("args", "fragment"),
    [
        (["--n", "0"], "n"),
        (["--n", "lots"], "not a number"),
        (["--param", "bogus=1:2"], "unknown parameter"),
        (["--param", "spring_type=helium"], "unknown spring type"),
        (["--param", "ratio_rb=2:1"], "reversed"),
        (["--param", "ratio_rb="], "cannot parse"),
        (["--param", "ratio_rb=1:inf"], "empty or reversed"),
        (["--keep", "some"], "invalid choice"),
        (["--param", "ratio_rb=1:2:0"], "level count"),
        (["--param", "ratio_rb"], "expected NAME"),
        (["--objectives", "mpg:max,rbla_mass_kg:up"], "sense"),
        (["--cycle", "nowhere"], "unknown built-in"),
        (["--safety-factor", "0.5"], "safety_factor"),
        (["--safety-factor", "x"], "--safety-factor"),
        (["--stress-model", "gut"], "invalid choice"),
        (["--param", "spring_type=torsion", "--param", "cord_d_m=0.01"], "no selected spring type"),
        (["--param", "spring_type=elastomer", "--param", "material=music_wire_a228"], "does not suit"),
        (["--param", "material=natural_rubber", "--param", "spring_type=spiral"], "does not suit"),
    ],
)
@pytest.mark.slow
def test_cli_bad_input_exits_2(tmp_path, args, fragment):
    out = tmp_path / "o"
    r = cli("grid", "--out", str(out), *args)
    assert r.returncode == 2, r.stdout + r.stderr
    assert fragment in r.stderr and "Traceback" not in r.stderr
    assert len(r.stderr.strip().splitlines()) == 1
    assert not out.exists() or not any(out.iterdir())


@pytest.mark.slow
def test_cli_bad_cycle_file_and_unwritable_out(tmp_path):
    bad = tmp_path / "bad.csv"
    bad.write_text("time_s,speed_mps\n0,0\n1,nan\n")
    r = cli("grid", "--n", "100", "--out", str(tmp_path / "o"), "--cycle", str(bad))
    assert r.returncode == 2 and "NaN" in r.stderr
    blocker = tmp_path / "file"
    blocker.write_text("x")
    r = cli("grid", "--n", "100", "--out", str(blocker / "sub"))
    refused(r, "out")


def test_a_design_worse_than_no_rbla_makes_no_front():
    from rbla_sweep.sweep.tally import eligible

    r = rs.grid(20_000, fatigue=False)
    assert (r.pareto["mpg_gain_pct"] > 0).all()
    # it is still a row of the table, just not on the front
    assert (r.designs.filter(pl.col("feasible"))["mpg_gain_pct"] <= 0).any()
    objs = [("fuel_saved_pct_combined", "max"), ("rbla_mass_kg", "min")]
    values = np.array([[1.0, 10.0], [0.0, 5.0], [-2.0, 1.0], [np.nan, 1.0]])
    assert eligible(values, objs).tolist() == [True, False, False, False]
    assert eligible(values, [("fuel_j", "min"), ("rbla_mass_kg", "min")]).tolist() == [True, True, True, False]


@pytest.mark.parametrize("kw", [dict(space="thesis"), dict(model="physical", vehicle="compact-car", cycle="udds,hwfet",
                                                             space="thesis"),
                                dict(model="physical", vehicle="midsize-sedan", cycle="udds,us06", space="thesis",
                                     objectives=[("fuel_saved_pct_worst", "max"), ("rbla_mass_kg", "min")])])
@pytest.mark.slow
def test_a_front_only_run_tallies_narrow_tables_and_gives_the_same_front(monkeypatch, kw):
    """keep="pareto" builds each chunk's table with the tally's columns only and the front's
    rows whole: the front and the summary are those of the whole tables."""
    from rbla_sweep.sweep import chunks

    narrow = rs.sample(100_000, keep="pareto", chunk_size=16_384, **kw)
    monkeypatch.setattr(chunks, "tally_columns", lambda objs: None)
    whole = rs.sample(100_000, keep="pareto", chunk_size=16_384, **kw)
    # and every design through the drive cycles (keep="all" simulates the infeasible too)
    every = rs.sample(100_000, keep="all", chunk_size=16_384, **kw)
    drop = ("wall_s", "designs_per_s")
    for other in (whole, every):
        assert narrow.pareto.height > 0 and narrow.pareto.equals(other.pareto)
        assert {k: v for k, v in narrow.summary.items() if k not in drop} == {
            k: v for k, v in other.summary.items() if k not in drop}


@pytest.mark.parametrize("model", ["thesis", "physical"])
def test_feasible_only_chunks_run_the_cycles_for_the_feasible_designs_alone(model):
    """DesignSpace.chunk(feasible_only=True): the feasible rows bit for bit those of a chunk that
    simulates every design, the infeasible ones' outcomes NaN with no engagements, their
    design columns and checks unchanged."""
    from rbla_sweep import _core
    from rbla_sweep.io.columns import outcome_names
    from rbla_sweep.problem.cycles import resolve_cycles
    from rbla_sweep.space.dimensions import core_levels
    from rbla_sweep.sweep.run import plan
    from rbla_sweep.problem.vehicles import resolve_vehicle

    cycles = resolve_cycles("udds,hwfet")
    veh = "thesis-sedan" if model == "thesis" else "midsize-sedan"
    ctx = _core.SweepContext(resolve_vehicle(veh), [c.arrays() for c in cycles], model=model)
    parts = core_levels(plan(20_000))
    space = _core.DesignSpace.grid(parts)
    total = sum(space.sizes)
    every = pl.DataFrame(space.chunk(ctx))
    some = pl.DataFrame(space.chunk(ctx, feasible_only=True))
    ok = every["feasible"].to_numpy()
    assert 0 < ok.sum() < total
    for k in _core.DESIGN_COLUMNS + ["design_id", "violations", "spring_type", "theta_limit"]:
        assert some[k].equals(every[k]), k
    outcomes = outcome_names([c.name for c in cycles])
    assert {"e_la_j", "e_la_j_udds", "e_la_j_hwfet", "n_la_engagements_hwfet", "gain_worst"} <= set(outcomes)
    for k in outcomes:
        a, b = every[k].to_numpy(), some[k].to_numpy()  # a null (the thesis model's) as NaN
        np.testing.assert_array_equal(b[ok], a[ok], err_msg=k)
        if k.startswith("n_"):
            assert (b[~ok] == 0).all(), k
        else:
            assert np.isnan(b[~ok]).all(), k


def test_the_next_chunk_is_evaluated_while_this_one_is_tallied():
    """chunks._ahead: chunks in order, the next one's evaluation under way while the caller
    works on this one; a caller that stops early stops the pipeline."""
    import threading

    from rbla_sweep.sweep.chunks import _ahead

    started = {s: threading.Event() for s in (0, 10, 20)}

    def evaluate(start):
        started[start].set()
        return {"start": start}

    seen = []
    for start, raw in _ahead(evaluate, range(0, 30, 10)):
        assert raw == {"start": start}
        if start < 20:  # the next chunk starts without waiting for this one's consumer
            assert started[start + 10].wait(timeout=60)
        seen.append(start)
    assert seen == [0, 10, 20]
    calls = []
    for start, _ in _ahead(lambda s: calls.append(s) or {}, range(5)):
        break
    assert calls[:1] == [0] and len(calls) <= 2
    assert list(_ahead(evaluate, range(0))) == []


def test_each_types_best_ignores_nan_and_breaks_ties_by_design_id():
    """Tally's best design per spring type in the first objective: a NaN never wins (nor
    hides the best of its chunk), a tie goes to the smaller design_id, within and across
    chunks, for either sense."""
    from rbla_sweep.sweep.tally import Tally

    def chunk(ids, types, x):
        return pl.DataFrame({"design_id": ids, "spring_type": types, "feasible": [True] * len(ids),
                             "violation_bits": np.zeros(len(ids), dtype=np.uint32), "x": x,
                             "rbla_mass_kg": [1.0] * len(ids)})

    for sense, want in (("max", {"torsion": 4, "spiral": 5}), ("min", {"torsion": 1, "spiral": 5})):
        t = Tally([("x", sense), ("rbla_mass_kg", "min")])
        t.add(chunk([1, 2, 3, 4], ["torsion", "torsion", "torsion", "torsion"], [1.0, float("nan"), 1.0, 3.0]))
        t.add(chunk([5, 6, 7, 8], ["spiral", "torsion", "spiral", "spiral"], [2.0, 3.0, float("nan"), 2.0]))
        assert {k: r["design_id"] for k, r in t.best_by_type.items()} == want, sense


def test_the_rows_store_names_as_dictionaries_and_compress_a_grids_levels(tmp_path):
    import pyarrow.parquet as pq

    def chunks(path, column):
        meta = pq.ParquetFile(path).metadata
        i = meta.schema.names.index(column)
        return [meta.row_group(g).column(i) for g in range(meta.num_row_groups)]

    rs.grid(3000, keep="all", out=tmp_path / "grid", fatigue=False)
    rs.sample(3000, keep="all", out=tmp_path / "sample", fatigue=False)
    grid, sample = (next((tmp_path / k / "designs").glob("part-*.parquet")) for k in ("grid", "sample"))
    for path in (grid, sample):  # the names: dictionaries
        for column in ("spring_type", "material"):
            assert all("RLE_DICTIONARY" in c.encodings and c.compression == "SNAPPY" for c in chunks(path, column))
    # a grid's few levels of a parameter compress to a fraction; a sample's distinct values do not
    def ratio(path):
        return sum(c.total_compressed_size for c in chunks(path, "ratio_rb")) / sum(
            c.total_uncompressed_size for c in chunks(path, "ratio_rb"))
    assert ratio(grid) < 0.3 < ratio(sample)
