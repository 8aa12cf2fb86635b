"""Fleets (rbla_sweep.fleet): one optimize per vehicle, one row each, the fronts one file per
vehicle; the same table however the run is stopped and resumed; a Test Car List file's rows
that cannot be built listed, not fatal."""

from __future__ import annotations

import json

import numpy as np
import polars as pl
import pytest

import rbla_sweep as rs
from rbla_sweep.search.fleet import members

from command import cli

TWO = "midsize-sedan,city-bus"
EVALS = 6_000  # enough for a front of the sedan in the sized space


@pytest.fixture(scope="module")
def two():
    return rs.fleet(TWO, evals=EVALS)


def test_a_row_per_vehicle_from_its_own_front(two):
    t = two.table
    assert t["vehicle"].to_list() == ["midsize-sedan", "city-bus"] and t["vehicle_index"].to_list() == [0, 1]
    assert t["cycles"].to_list() == ["udds", "manhattan,orange_county_bus"]  # the bus's duty cycles
    assert set(two.fronts["vehicle"].unique()) == {"midsize-sedan", "city-bus"}
    for row in t.iter_rows(named=True):
        front = two.fronts.filter(pl.col("vehicle") == row["vehicle"])
        col = row["objective"]
        assert row["front"] == front.height > 0
        assert row[col] == pytest.approx(front[col].max(), rel=1e-12)  # the best design of the first objective
        assert row["best_by_rbla_mass_kg"]["rbla_mass_kg"] == pytest.approx(front["rbla_mass_kg"].min(), rel=1e-12)
        # the knee: the most saved per kg among the designs that save
        saving = front.filter(pl.col(col) > 0)
        assert row["knee_saved_per_kg"] == pytest.approx((saving[col] / saving["rbla_mass_kg"]).max(), rel=1e-12)
        assert 0 <= row["recovered_share"] <= 1 and row["knee"][col] <= row[col]
    # the baseline and the braking energy from the vehicle's own cycles
    sedan = t.row(0, named=True)
    assert sedan["baseline_mpg"] == pytest.approx(rs.baseline("midsize-sedan", "udds")["mpg"], rel=1e-12)
    per_kg = rs.cycle_table().filter(pl.col("name") == "udds")["braking_j_per_kg_km"][0]
    assert sedan["braking_j_per_km"] == pytest.approx(per_kg * rs.vehicle("midsize-sedan")["mass_kg"], rel=1e-12)


def test_each_vehicle_is_its_own_optimize(two):
    alone = rs.optimize(EVALS, vehicle="city-bus", fatigue=False)
    bus = two.fronts.filter(pl.col("vehicle") == "city-bus")
    assert bus.select(alone.pareto.columns).equals(alone.pareto)


@pytest.mark.slow
def test_stopped_and_resumed_gives_the_same_table(tmp_path, two):
    def stop_after_one(done, total):
        if done == 1:
            raise KeyboardInterrupt

    with pytest.raises(KeyboardInterrupt):
        rs.fleet(TWO, evals=EVALS, out=tmp_path, progress=stop_after_one)
    assert not (tmp_path / "fleet.parquet").exists() and not (tmp_path / "complete.json").exists()
    first = tmp_path / "fronts" / "vehicle-000000.parquet"
    kept = first.stat().st_mtime_ns
    got = rs.fleet(TWO, evals=EVALS, out=tmp_path, resume=True)
    assert first.stat().st_mtime_ns == kept  # read, not searched again
    assert got.table.equals(two.table)
    on_disk = pl.read_parquet(tmp_path / "fleet.parquet")
    assert on_disk.equals(two.table)
    # one file per vehicle, each with the columns of its own cycles
    parts = [pl.read_parquet(p) for p in sorted((tmp_path / "fronts").glob("*.parquet"))]
    assert pl.concat(parts, how="diagonal_relaxed").equals(two.fronts)
    assert json.loads((tmp_path / "complete.json").read_text())["files"] == ["fleet.parquet", "fronts/"]
    # other settings: the written fronts are not taken for this run's
    other = rs.fleet(TWO, evals=EVALS, seed=1, out=tmp_path, resume=True)
    assert first.stat().st_mtime_ns != kept and not other.table.equals(two.table)
    # a smaller fleet in the same folder leaves no front of the larger one behind
    rs.fleet("midsize-sedan", evals=EVALS, out=tmp_path)
    assert [p.name for p in (tmp_path / "fronts").iterdir()] == ["vehicle-000000.parquet"]


def test_a_test_car_file_with_rows_that_cannot_be_built(tmp_path):
    cars = rs.test_cars().head(3)
    broken = cars.head(1).with_columns(pl.lit("XX").alias("transmission"), pl.lit("BROKEN").alias("make"))
    path = tmp_path / "cars.csv"
    pl.concat([cars.head(2), broken]).write_csv(path)
    ms, skipped = members(str(path))
    assert [m.make for m in ms] == cars.head(2)["make"].to_list() and [m.index for m in ms] == [0, 1]
    assert [s["row"] for s in skipped] == [2] and "transmission 'XX'" in skipped[0]["reason"]
    f = rs.fleet(str(path), evals=1_500)
    assert f.table.height == 2 and f.skipped == skipped
    assert f.table["measured_udds_mpg"].to_list() == cars.head(2)["hot_udds_mpg"].to_list()
    # the shipped list: every buildable row, the rest listed (not run here)
    ms, skipped = members("testcars")
    assert len(ms) + len(skipped) == rs.test_cars().height and len(ms) > 500




@pytest.mark.slow
def test_the_cli(tmp_path):
    r = cli("fleet", "--vehicles", TWO, "--evals", str(EVALS), "--json", "--out", str(tmp_path / "f"))
    assert r.returncode == 0, r.stderr
    s = json.loads(r.stdout)
    assert s["vehicles"] == 2 and s["skipped"] == 0 and s["gain_most"][0]["vehicle"] == "city-bus"
    assert pl.read_parquet(tmp_path / "f" / "fleet.parquet").height == 2
    for color in ("vehicle_class", "spring_type"):
        png = tmp_path / f"{color}.png"
        r = cli("plot", "fleet", str(tmp_path / "f"), "-o", str(png), "--color", color)
        assert r.returncode == 0 and png.stat().st_size > 10_000, r.stderr
    bad = cli("plot", "fleet", str(tmp_path / "f"), "-o", str(tmp_path / "x.png"), "--color", "nope")
    assert bad.returncode == 2 and "nope" in bad.stderr and "Traceback" not in bad.stderr
    for args, said in [(("--vehicles", "nope"), "vehicle"), (("--vehicles", TWO, "--evals", "0"), "evals"),
                       (("--vehicles", TWO, "--objectives", "nope:max"), "nope"),
                       (("--vehicles", str(tmp_path / "missing.csv")), "missing.csv"),
                       (("--vehicles", ",,"), "vehicles")]:
        bad = cli("fleet", *args, "--out", str(tmp_path / "g"))
        assert bad.returncode == 2 and said in bad.stderr and "Traceback" not in bad.stderr, (args, bad.stderr)
    assert not (tmp_path / "g" / "fleet.parquet").exists()


def test_the_table_reads_in_pyarrow_and_duckdb(tmp_path):
    rs.fleet("midsize-sedan", evals=1_500, out=tmp_path, space="thesis")  # a front at 1,500 evaluations
    import pyarrow.parquet as pq

    t = pq.read_table(tmp_path / "fleet.parquet")
    assert t.num_rows == 1 and "knee" in t.column_names
    import duckdb

    got = duckdb.sql(f"select vehicle, knee.rbla_mass_kg from '{tmp_path / 'fleet.parquet'}'").fetchall()
    assert got[0][0] == "midsize-sedan" and np.isfinite(got[0][1])


@pytest.mark.slow
def test_two_dask_workers_give_the_same_table(tmp_path, two):
    pytest.importorskip("distributed")
    r = cli("fleet", "--vehicles", TWO, "--evals", str(EVALS), "--workers", "2", "--quiet", "--out", str(tmp_path))
    assert r.returncode == 0, r.stderr
    assert pl.read_parquet(tmp_path / "fleet.parquet").equals(two.table)


def test_a_fleet_row_says_how_converged_its_answer_is(tmp_path):
    """Each row carries its search's headline convergence (the spread of
    its independent searches, within the tolerance or not), the summary counts them, and a
    resumed front keeps it."""
    f = rs.fleet("midsize-sedan", evals=3000, out=tmp_path / "f")
    alone = rs.optimize(3000, vehicle="midsize-sedan", fatigue=False, breeding_threads=1).summary["headline"]
    row = f.table.row(0, named=True)
    assert row["spread_pct"] == pytest.approx(alone["spread_pct"]) and row["converged"] == alone["converged"]
    assert f.summary["judged"] == 1 and f.summary["converged"] == int(alone["converged"])
    again = rs.fleet("midsize-sedan", evals=3000, out=tmp_path / "f", resume=True)
    assert again.table.select("converged", "spread_pct").equals(f.table.select("converged", "spread_pct"))
