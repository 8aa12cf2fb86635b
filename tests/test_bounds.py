"""The report of the best designs on a bound of the space (summary["bounds"]), and the
recovered share of the braking energy a cycle offers."""

from __future__ import annotations

import json

import numpy as np
import polars as pl
import pytest

import rbla_sweep as rs
from rbla_sweep.problem import sizing
from rbla_sweep.space.bounds import Edge, bounds_report, warnings
from rbla_sweep.cli.parser import main
from rbla_sweep.io.files import read_metadata

D = rs.Dimension
ELASTOMER = {"spring_type": D(values=("elastomer",))}
# the default car's best cord design of a 20,000-design grid of the thesis space, all but
# its cord count fixed
CORD = {"cord_d_m": 0.04, "cord_length_m": 2.0, "drum_radius_m": 0.0254, "axle_gear_rb_m": 0.1016,
        "axle_gear_la_m": 0.0508, "ratio_rb": 0.6309573444801932, "ratio_la": 0.46415888336127786}


def test_a_grid_whose_best_design_must_sit_on_an_upper_bound_says_so():
    r = rs.grid(3_000, params={"n_springs": D(1, 2, integer=True)}, space="thesis", fatigue=False)
    best = r.summary["bounds"]["fuel_saved_pct (max)"]
    on = {e["parameter"]: e for e in best["at_bounds"]}
    # two cords are better than one, and 1:2 holds every whole number: a real bound
    assert on["n_springs"]["side"] == "upper" and on["n_springs"]["value"] == 2
    assert "upper bound of n_springs (2)" in best["message"] and "--param n_springs=1:4" in best["message"]
    assert all(e["parameter"] != "n_springs" for e in best["too_coarse"])


def test_a_grid_whose_best_design_is_interior_says_nothing():
    fixed = {k: D(values=(v,)) for k, v in CORD.items()}
    r = rs.grid(100, params={**ELASTOMER, **fixed, "n_springs": D(1, 200, integer=True, count=9)},
                objectives=[("fuel_saved_pct", "max")], space="thesis", fatigue=False)
    best = r.summary["bounds"]["fuel_saved_pct (max)"]
    assert r.pareto.row(0, named=True)["n_springs"] not in (1, 200)
    assert best["at_bounds"] == [] and best["message"] is None and warnings(r.summary["bounds"]) == []


def test_two_levels_of_a_range_are_too_coarse_to_tell():
    r = rs.grid(100, params={**ELASTOMER, **{k: D(values=(v,)) for k, v in CORD.items() if k != "cord_d_m"},
                             "n_springs": D(values=(26,)), "cord_d_m": D(0.01, 0.04, count=2)},
                objectives=[("fuel_saved_pct", "max")], space="thesis", fatigue=False)
    best = r.summary["bounds"]["fuel_saved_pct (max)"]
    assert [e["parameter"] for e in best["too_coarse"]] == ["cord_d_m"] and best["message"] is None


def test_binding_checks_are_named():
    fixed = {k: D(values=(v,)) for k, v in CORD.items()}
    r = rs.grid(100, params={**ELASTOMER, **fixed, "n_springs": D(values=(26,))}, space="thesis", fatigue=False)
    checks = {c["check"] for c in r.summary["bounds"]["fuel_saved_pct (max)"]["binding_checks"]}
    assert "stress" in checks  # the cords are stretched to their allowable strain


@pytest.mark.parametrize(("x", "side"), [(1.0, "lower"), (1.009, "lower"), (1.5, None), (1.99, "upper"), (2.0, "upper")])
def test_a_sampled_range_is_on_a_bound_within_one_percent(x, side):
    assert Edge(1.0, 2.0).side(x) == side
    # log-spaced: 1 % of log(100) from either end
    assert Edge(1.0, 100.0, log=True).side(1.04) == "lower" and Edge(1.0, 100.0, log=True).side(10.0) is None


def test_the_report_is_in_the_summary_json_and_metadata(tmp_path, capsys):
    out = tmp_path / "run"
    assert main(["grid", "--n", "20000", "--space", "thesis", "--param", "n_springs=1:2", "--out", str(out), "--json"]) == 0
    said = json.loads(capsys.readouterr().out)
    assert said["bounds"]["fuel_saved_pct (max)"]["message"].startswith("the best fuel_saved_pct design")
    assert read_metadata(out / "pareto.parquet")["bounds"] == said["bounds"]
    assert main(["grid", "--n", "20000", "--space", "thesis", "--param", "n_springs=1:2", "--out", str(out)]) == 0
    assert "warning: the best fuel_saved_pct design is at the upper bound of n_springs" in " ".join(
        capsys.readouterr().err.split())


def test_an_optimize_reports_its_bounds():
    r = rs.optimize(3_000, seed=2, params={**ELASTOMER, "n_springs": D(1, 2, integer=True)}, space="thesis", fatigue=False)
    best = r.summary["bounds"]["fuel_saved_pct (max)"]
    assert any(e["parameter"] == "n_springs" and e["side"] == "upper" for e in best["at_bounds"])


def test_a_best_design_stopped_by_the_vehicles_own_limit_is_named_and_not_warned(tmp_path, capsys):
    # an elastomer grid of the sized space with one rope over 2 parts, on the default car
    # given an axle that takes gears of 64 mm and more: its best LA axle gear is the smallest
    # that axle takes
    from rbla_sweep.problem.vehicles import save_vehicle

    reeved = {**ELASTOMER, "rope_parts": D(values=(2,)), "ropes": D(values=(1,))}
    car = save_vehicle({**rs.problem().vehicle, "min_axle_gear_m": 0.064}, tmp_path / "car.toml", "the default car")
    r = rs.grid(1e5, space="sized", params=reeved, fatigue=False, vehicle=str(car))
    best = r.summary["bounds"]["fuel_saved_pct (max)"]
    floor = 0.064
    own = {e["parameter"]: e for e in best["at_vehicle_limits"]}
    assert own["axle_gear_la_m"]["limit"] == "min_axle_gear_m" and own["axle_gear_la_m"]["value"] == floor
    assert best["at_bounds"] == [] and best["message"] is None
    assert main(["grid", "--n", "1e5", "--space", "sized", "--param", "spring_type=elastomer", "--param", "rope_parts=2",
                 "--param", "ropes=1", "--vehicle", str(car), "--keep", "pareto", "--out", str(tmp_path / "g")]) == 0
    said = " ".join(capsys.readouterr().err.split())
    assert "stopped by the vehicle's own limits: min_axle_gear_m" in said and "min_axle_gear_m (axle_gear_la_m 0.064)" in said
    assert "warning: the best fuel_saved_pct" not in said
    # the same range given by the user is the user's bound, not the vehicle's
    gear = D(floor, 0.326, log=True)
    r = rs.grid(1e5, space="sized", params={**reeved, "axle_gear_rb_m": gear, "axle_gear_la_m": gear}, fatigue=False,
                vehicle=str(car))
    best = r.summary["bounds"]["fuel_saved_pct (max)"]
    assert "lower bound of" in best["message"] and "axle_gear_la_m (0.064)" in best["message"]
    assert best["at_vehicle_limits"] == []


def test_an_edge_of_the_vehicles_own_is_reported_apart():
    front = pl.DataFrame({"design_id": [0], "spring_type": ["elastomer"], "axle_gear_rb_m": [0.064], "gain": [0.1]})
    edges = {"elastomer": {"axle_gear_rb_m": Edge(0.064, 0.326, log=True, levels=5, limits=("min_axle_gear_m", None))}}
    r = bounds_report(front, [("gain", "max")], edges)["gain (max)"]
    assert r["at_bounds"] == [] and r["message"] is None
    assert [(e["parameter"], e["side"], e["limit"]) for e in r["at_vehicle_limits"]] == [
        ("axle_gear_rb_m", "lower", "min_axle_gear_m")]
    # the other end is the space's
    r = bounds_report(front.with_columns(axle_gear_rb_m=pl.lit(0.326)), [("gain", "max")], edges)["gain (max)"]
    assert r["at_vehicle_limits"] == [] and "upper bound of axle_gear_rb_m" in r["message"]


def test_a_cord_count_on_its_edge_is_no_bound_while_the_diameter_can_stand_in():
    # n d² is what a store of cords depends on: the most cords of a middling diameter is the
    # same store as fewer, thicker ones inside the range
    row = {"design_id": [0], "spring_type": ["elastomer"], "n_springs": [480], "cord_d_m": [0.012], "gain": [0.1]}
    edges = {"elastomer": {"n_springs": Edge(1, 480, log=True, integer=True),
                           "cord_d_m": Edge(0.003, 0.05, log=True)}}
    r = bounds_report(pl.DataFrame(row), [("gain", "max")], edges)["gain (max)"]
    assert r["at_bounds"] == [] and r["message"] is None
    # both at their largest: the section can grow no more, a bound
    r = bounds_report(pl.DataFrame({**row, "cord_d_m": [0.05]}), [("gain", "max")], edges)["gain (max)"]
    assert {e["parameter"] for e in r["at_bounds"]} == {"n_springs", "cord_d_m"}
    # the diameter not swept (a grid's one level): the count's edge is the section's
    r = bounds_report(pl.DataFrame(row), [("gain", "max")], {"elastomer": {"n_springs": edges["elastomer"]["n_springs"]}})
    assert [e["parameter"] for e in r["gain (max)"]["at_bounds"]] == ["n_springs"]
    # a steel spring's count has no such partner
    steel = {"design_id": [0], "spring_type": ["torsion"], "n_springs": [480], "wire_d_m": [0.012], "gain": [0.1]}
    r = bounds_report(pl.DataFrame(steel), [("gain", "max")], {"torsion": {
        "n_springs": Edge(1, 480, log=True, integer=True), "wire_d_m": Edge(0.003, 0.05, log=True)}})
    assert [e["parameter"] for e in r["gain (max)"]["at_bounds"]] == ["n_springs"]


def test_an_empty_front_reports_no_design():
    front = pl.DataFrame({"design_id": [], "spring_type": [], "gain": []},
                         schema={"design_id": pl.Int64, "spring_type": pl.String, "gain": pl.Float64})
    assert bounds_report(front, [("gain", "max")], {}) == {"gain (max)": None}


# --- recovered_share: the energy returned at the wheel over the braking work offered there


def _offered(cycle: rs.Cycle, vehicle: dict, mass_kg: np.ndarray, m_rb: np.ndarray, physical: bool) -> np.ndarray:
    """Σ max(0, −F_RB,i) Δx_i, F_RB,i = m_RB a_i + F_road,i (docs/model.md section 4), in numpy."""
    t, v = cycle.time_s, cycle.speed_mps
    dt = np.diff(t)
    a, vbar = np.diff(v) / dt, 0.5 * (v[1:] + v[:-1])
    dx = vbar * dt
    per_kg = 9.80665 * vehicle["rolling_resistance"] * np.ones_like(a) if physical else np.zeros_like(a)
    fixed = 0.5 * vehicle["air_density_kgm3"] * vehicle["drag_coefficient"] * vehicle["frontal_area_m2"] * vbar**2 \
        if physical else np.zeros_like(a)
    f = m_rb[:, None] * a + mass_kg[:, None] * per_kg + fixed
    return np.maximum(0.0, -f) @ dx


@pytest.mark.parametrize(("model", "policy"), [("thesis", "ideal"), ("thesis", "lockup"), ("physical", "lockup"),
                                               ("physical", "ideal")])
def test_recovered_share_is_a_share_of_what_the_cycle_offers(model, policy, udds):
    veh = rs.vehicle("midsize-sedan")  # C_rr and C_d A, no coast-down line
    r = rs.sample(4_000, seed=3, vehicle=veh, model=model, policy=policy, keep="all", fatigue=False)
    d = r.designs.filter(pl.col("e_rb_j") > 0)
    share = d["recovered_share"].to_numpy()
    offered = d["braking_offered_j"].to_numpy()
    assert len(d) > 100 and (share >= 0).all() and (share <= 1).all()
    # no design takes more braking work at the wheel than the cycle offers it
    assert (d["e_rb_wheel_j"].to_numpy() <= offered * (1 + 1e-12)).all()
    returned = d["e_la_net_j" if model == "physical" else "e_la_j"].to_numpy()
    assert np.allclose(share, returned / offered, rtol=1e-12)
    m = d["rbla_mass_kg"].to_numpy() + veh["mass_kg"]
    m_rb = m + d["inertia_rb"].to_numpy() / veh["wheel_radius_m"] ** 2
    assert np.allclose(offered, _offered(udds, veh, m, m_rb, model == "physical"), rtol=1e-9)
