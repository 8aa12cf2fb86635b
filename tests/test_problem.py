"""One problem for every entry point: the defaults applied in one place, the same for each
public function, a Problem taken where keywords are, and an unknown keyword refused by name."""

from __future__ import annotations

import polars as pl
import pytest

import rbla_sweep as rs
from rbla_sweep import defaults


def test_every_entry_point_has_the_same_defaults(tmp_path):
    """With no vehicle and no model, each public entry point runs the same vehicle and model
    (inspect once fell back to the thesis sedan and the thesis model, baseline to the
    midsize sedan)."""
    want = rs.problem()
    name = want.vehicle["name"]
    assert (want.model, want.names) == (defaults.MODEL, [defaults.CYCLE])
    g = rs.grid(300, fatigue=False)
    s = rs.sample(300, fatigue=False)
    o = rs.optimize(300, fatigue=False)
    for meta in (g.metadata, s.metadata, o.metadata):
        assert meta["vehicle"]["name"] == name and meta["model"]["model"] == defaults.MODEL
    d = rs.evaluate_design({"spring_type": "torsion"})
    x = rs.inspect({"spring_type": "torsion"})
    assert d["vehicle"] == x.design["vehicle"] == name
    assert d["fuel_j"] == x.design["fuel_j"] and d["fuel_j"] > 0  # the physical model's column
    assert rs.baseline()["vehicle"] == name


def test_a_problem_is_taken_instead_of_its_keywords():
    p = rs.problem(vehicle="thesis-sedan", model="thesis", cycle="udds,hwfet")
    r = rs.grid(2000, problem=p, fatigue=False, keep="pareto")
    assert r.summary["cycles"] == ["udds", "hwfet"] and r.metadata["model"]["model"] == "thesis"
    same = rs.grid(2000, vehicle="thesis-sedan", model="thesis", cycle="udds,hwfet", fatigue=False, keep="pareto")
    assert r.pareto.equals(same.pareto)
    with pytest.raises(rs.ArgumentError, match="problem: given, so model"):
        rs.grid(2000, problem=p, model="physical")
    with pytest.raises(rs.ArgumentError, match="problem: a rs.problem"):
        rs.optimize(300, problem={"vehicle": "thesis-sedan"})
    # its context is built lazily, and once
    q = rs.problem(vehicle="thesis-sedan", model="thesis")
    assert "context" not in vars(q)
    c = q.context
    assert q.context is c


@pytest.mark.parametrize("kw, field", [({"model": "x"}, "model"), ({"policy": "x"}, "policy"),
                                       ({"stress_model": "x"}, "stress_model"), ({"safety_factor": 0.5}, "safety_factor"),
                                       ({"space": "x"}, "space"), ({"vehicle": "x"}, "vehicle")])
def test_a_problem_checks_every_argument(kw, field):
    with pytest.raises(rs.RblaError, match=field):
        rs.problem(**kw)


def test_sweeps_and_searches_write_the_same_run_metadata(tmp_path):
    import rbla_sweep as rs

    rs.grid(2000, out=tmp_path / "g", keep="pareto", fatigue=False)
    rs.optimize(3000, out=tmp_path / "o", fatigue=False)
    g = rs.read_metadata(tmp_path / "g" / "pareto.parquet")
    o = rs.read_metadata(tmp_path / "o" / "optimized.parquet")
    shared = {"tool", "version", "cycle", "cycles", "cycles_from", "cycle_records", "vehicle", "model", "space",
              "baseline", "objectives", "fatigue"}
    assert shared <= set(g) and shared <= set(o)
    for k in shared - {"objectives"}:
        assert g[k] == o[k], k  # one problem, one function building what they say of it
    assert g["baseline"]["udds"]["mpg"] > 0


def test_a_vehicle_given_alone_runs_its_duty_cycles_at_every_entry_point():
    """Given only a heavy vehicle, every entry point runs its duty cycles (inspect its
    first), and a search's best design evaluated again on the run's problem is its row."""
    p = rs.problem(vehicle="city-bus")
    assert p.names == ["manhattan", "orange_county_bus"] and p.cycles_from == "the vehicle's duty cycles"
    o = rs.optimize(2000, vehicle="city-bus", fatigue=False)
    g = rs.grid(500, vehicle="city-bus", fatigue=False, keep="pareto")
    assert o.summary["cycles"] == g.summary["cycles"] == p.names
    best = o.pareto.sort("fuel_saved_pct", descending=True).row(0, named=True)
    design = {k: best[k] for k in ("spring_type", *rs._core.spring_parameters(best["spring_type"]))}
    again = rs.evaluate_design(design, vehicle="city-bus")
    assert again["cycle"] == "manhattan"
    for k in ("fuel_saved_pct", "rbla_mass_kg", "fuel_saved_pct_manhattan", "fuel_saved_pct_orange_county_bus"):
        assert again[k] == best[k], k  # bit for bit
    assert rs.evaluate_design(design, problem=p) == again
    x = rs.inspect(design, vehicle="city-bus")
    assert x.trace.height == rs.Cycle.builtin("manhattan").time_s.size - 1
    assert x.design["fuel_saved_pct"] == rs.inspect(design, problem=p).design["fuel_saved_pct"]


@pytest.mark.parametrize("call", [
    lambda: rs.grid(300, vehicel="city-bus"),
    lambda: rs.sample(300, vehicel="city-bus"),
    lambda: rs.optimize(300, vehicel="city-bus"),
    lambda: rs.evaluate_design(vehicel="city-bus"),
    lambda: rs.inspect({"spring_type": "torsion"}, vehicel="city-bus"),
    lambda: rs.evaluate(pl.DataFrame({"spring_type": ["torsion"]}), vehicel="city-bus"),
    lambda: rs.fleet("city-bus", evals=300, vehicel="city-bus"),
])
def test_an_unknown_keyword_is_refused_by_name(call):
    with pytest.raises(rs.ArgumentError, match="vehicel: not a keyword"):
        call()


def test_a_fleet_takes_every_problem_keyword_but_the_vehicle():
    with pytest.raises(rs.ArgumentError, match="vehicle: not a keyword of a fleet"):
        rs.fleet("city-bus", evals=300, vehicle="refuse-truck")
