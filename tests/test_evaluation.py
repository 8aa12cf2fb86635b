"""Designs a user gives, evaluated as a sweep evaluates them (rs.evaluate), and the pymoo
and Optuna adapters over it."""

from __future__ import annotations

import numpy as np
import polars as pl
import pytest

import rbla_sweep as rs


@pytest.fixture(scope="module")
def grid():
    return rs.grid(30_000, keep="all", fatigue=False)


def test_evaluate_gives_the_sweeps_rows_in_the_order_given(grid):
    params = [c for c in grid.designs.columns if c in rs.DEFAULT_SPACE]
    shuffled = grid.designs.sample(n=5000, shuffle=True, seed=3)
    out = rs.evaluate(shuffled.select(params))
    assert out["design_id"].to_list() == list(range(5000))
    for col in ("fuel_saved_pct", "rbla_mass_kg", "violation_bits", "feasible", "spring_type", "material"):
        a, b = out[col], shuffled[col]
        assert (a.fill_nan(None).equals(b.fill_nan(None)) if a.dtype.is_float() else a.equals(b)), col
    assert out.columns == grid.designs.columns


def test_evaluate_takes_arrow_and_a_mapping_and_fills_the_straight_rope(grid):
    rows = grid.designs.filter(pl.col("spring_type") == "elastomer").head(4)
    params = ["spring_type", *rs.TYPE_SPACES["elastomer"]]
    base = rs.evaluate(rows.select(params))
    assert rs.evaluate(rows.select(params).to_arrow()).equals(base)
    assert rs.evaluate(rows.select(params).to_dict(as_series=False)).equals(base)
    straight = rows.select(params).drop("rope_parts", "rope_material", "ropes")
    rope = rs.evaluate(straight)
    assert rope["rope_parts"].to_list() == [1] * 4 and rope["rope_material"].to_list() == ["steel_6x36_iwrc"] * 4
    assert rs.evaluate(rows.select(params), columns=["fuel_saved_pct"])["fuel_saved_pct"].equals(base["fuel_saved_pct"])


@pytest.mark.parametrize("change, field", [
    (lambda d: d.drop("spring_type"), "no column 'spring_type'"),
    (lambda d: d.drop("cord_d_m"), "no column 'cord_d_m'"),
    (lambda d: d.with_columns(pl.lit("coil").alias("spring_type")), "spring_type 'coil'"),
    (lambda d: d.with_columns(pl.lit("unobtainium").alias("material")), "material 'unobtainium'"),
    (lambda d: d.with_columns(pl.lit(float("nan")).alias("cord_d_m")), "finite number"),
    (lambda d: d.with_columns(pl.lit("x").alias("cord_d_m")), "not a number"),
    (lambda d: d.clear(), "no rows"),
    (lambda d: [1, 2], "a polars, pandas or Arrow table"),
])
def test_evaluate_refuses_a_bad_table_naming_the_column(grid, change, field):
    rows = grid.designs.filter(pl.col("spring_type") == "elastomer").head(3).select("spring_type", *rs.TYPE_SPACES["elastomer"])
    with pytest.raises(rs.ArgumentError, match=field):
        rs.evaluate(change(rows))


def test_the_pymoo_problem_is_the_cores_evaluation():
    from rbla_sweep.search.adapters import pymoo_problem

    prob = pymoo_problem("elastomer", objectives=[("fuel_saved_pct", "max"), ("rbla_mass_kg", "min")])
    x = np.random.default_rng(1).random((64, prob.n_var))
    out = prob.evaluate(x, return_as_dictionary=True)
    rows = prob.table(x)
    assert np.allclose(-out["F"][:, 0], rows["fuel_saved_pct"].fill_nan(-1e30).to_numpy())
    assert np.allclose(out["F"][:, 1], rows["rbla_mass_kg"].to_numpy())
    assert out["G"].shape == (64, len(rs.CHECKS))
    assert np.array_equal((out["G"] <= 0).all(axis=1), rows["feasible"].to_numpy())


def test_the_adapters_refuse_what_a_search_refuses():
    from rbla_sweep.search.adapters import optuna_objective, pymoo_problem

    with pytest.raises(rs.ArgumentError, match="spring_type"):
        pymoo_problem("coil")
    with pytest.raises(rs.ArgumentError, match="--param ratio_la"):
        pymoo_problem("elastomer", params={"ratio_la": rs.Dimension(1e-300, 1e300, log=True)})
    with pytest.raises(rs.ArgumentError, match="objectives"):
        optuna_objective("elastomer", objective="nope")


def test_the_optuna_objective_returns_the_designs_own_figure():
    import optuna

    from rbla_sweep.search.adapters import optuna_objective

    optuna.logging.set_verbosity(optuna.logging.WARNING)
    objective = optuna_objective("elastomer")
    study = optuna.create_study(direction="maximize", sampler=optuna.samplers.TPESampler(seed=2))
    study.optimize(objective, n_trials=20)
    best = study.best_trial
    space = rs.problem().type_spaces()["elastomer"]  # what a trial does not suggest has one level
    design = {"spring_type": ["elastomer"], **{k: [best.params.get(k, d.levels(1)[0])] for k, d in space.items()}}
    again = rs.evaluate(design)
    assert again["fuel_saved_pct"][0] == pytest.approx(best.value, rel=1e-9)
    assert set(best.constraints) == set(rs.CHECKS) and again["feasible"][0] == all(c <= 0 for c in best.constraints.values())


def test_a_row_read_back_from_a_runs_files_is_inspected_as_it_ran(tmp_path):
    """Rs.inspect takes a row of optimized.parquet (its figures left out,
    its parameters taken) and a fleet's front by its vehicle_index."""
    r = rs.optimize(4000, out=tmp_path / "o")
    assert r.pareto.height
    row = pl.read_parquet(tmp_path / "o" / "optimized.parquet").row(0, named=True)
    assert rs.inspect(row).design["fuel_saved_pct"] == pytest.approx(row["fuel_saved_pct"], rel=1e-12)
    rs.fleet("midsize-sedan,city-bus", evals=1000, out=tmp_path / "f")
    front = pl.read_parquet(tmp_path / "f" / "fronts" / "vehicle-000001.parquet")
    i = int(front["design_id"][0])
    x = rs.inspect(tmp_path / "f", design_id=i, vehicle_index=1)
    assert x.design["fuel_saved_pct"] == pytest.approx(front["fuel_saved_pct"][0], rel=1e-12)  # on the bus's first cycle
    with pytest.raises(rs.ArgumentError, match="vehicle_index: needed"):
        rs.inspect(tmp_path / "f", design_id=i)
    with pytest.raises(rs.ArgumentError, match="not on vehicle 1's front"):
        rs.inspect(tmp_path / "f", design_id=10**9, vehicle_index=1)


def test_evaluate_design_runs_the_vehicles_duty_cycles_as_every_run_does():
    """Rs.evaluate_design(design, vehicle="city-bus") is on the bus's duty cycles,
    as optimize's rows are, not on UDDS."""
    r = rs.optimize(2000, vehicle="city-bus", fatigue=False)
    row = r.pareto.row(0, named=True)
    again = rs.evaluate_design({k: row[k] for k in ["spring_type", *rs.TYPE_SPACES[row["spring_type"]]]}, vehicle="city-bus")
    assert again["cycle"] == "manhattan" and again["fuel_saved_pct"] == pytest.approx(row["fuel_saved_pct"], rel=1e-12)
