"""The heavy presets (from the public parameters of cycles/heavy_duty/PROVENANCE.md): their
baselines against the published ranges, their duty cycles, and a run at 10 Hz."""

from __future__ import annotations

import numpy as np
import pytest

import rbla_sweep as rs
from rbla_sweep.problem.vehicles import DUTY_CYCLES, run_cycles
from reference_fuel import reference_fuel

# (vehicle, cycle): the published range of in-service fuel economy it is held to, mpg
# (docs/heavy-vehicles.md: 40-ft diesel buses about 2-4 mpg, Class 4 step vans about 9-10;
# the bus's suburban OCTA cycle and the step van's NYC composite lie outside by design of
# the cycle, and are held to the range widened by a third)
RANGES = {
    ("city-bus", "manhattan"): (2.0, 4.0),
    ("city-bus", "orange_county_bus"): (2.0, 4.0 * 4 / 3),
    ("box-truck", "cshvr"): (9.0, 10.0 * 1.05),
    ("box-truck", "nyc_composite"): (9.0 * 0.75, 10.0),
}


@pytest.mark.parametrize(("vehicle", "cycle"), sorted(RANGES))
def test_heavy_baselines_lie_in_their_published_ranges(vehicle, cycle):
    lo, hi = RANGES[(vehicle, cycle)]
    assert lo <= rs.baseline(vehicle, cycle)["mpg"] <= hi


@pytest.mark.parametrize("vehicle", sorted(DUTY_CYCLES))
def test_each_heavy_preset_names_built_in_duty_cycles(vehicle):
    v = rs.vehicle(vehicle)
    assert v["duty_cycles"] == list(DUTY_CYCLES[vehicle]) and set(v["duty_cycles"]) <= set(rs.cycles())
    assert run_cycles(v, None) == (list(DUTY_CYCLES[vehicle]), "the vehicle's duty cycles")
    assert run_cycles(v, "udds") == ("udds", "given")
    assert run_cycles(rs.vehicle("midsize-sedan"), None) == ("udds", "default")


def test_a_run_with_no_cycle_uses_the_vehicles_duty_cycles():
    r = rs.grid(2_000, vehicle="box-truck", fatigue=False)
    assert r.summary["cycles"] == ["cshvr", "nyc_composite"]
    assert r.summary["cycles_from"] == "the vehicle's duty cycles"
    assert "fuel_saved_pct_nyc_composite" in r.pareto.columns


def test_a_vehicle_file_names_its_own_duty_cycles(tmp_path):
    p = tmp_path / "van.toml"
    p.write_text('preset = "midsize-sedan"\nduty_cycles = ["nycc", "manhattan"]\n')
    r = rs.grid(1_000, vehicle=str(p), fatigue=False)
    assert r.summary["cycles"] == ["nycc", "manhattan"]
    p.write_text('preset = "midsize-sedan"\nduty_cycles = "nycc"\n')
    with pytest.raises(rs.ArgumentError, match="duty_cycles"):
        rs.grid(1_000, vehicle=str(p))


def test_a_10_hz_cycle_runs_at_its_own_step_as_the_reference_does():
    c = rs.Cycle.builtin("orange_county_refuse")
    assert np.allclose(np.diff(c.time_s), 0.1)
    v = rs.vehicle("refuse-truck")
    b = rs.baseline(v, c, per_step=True)
    fuel, _, _ = reference_fuel(v, c.time_s, c.speed_mps, c.grade_rad, cold_start=False)
    np.testing.assert_allclose(b["step_fuel_j"], fuel, rtol=1e-9, atol=1e-9)
    r = rs.evaluate_design({"spring_type": "elastomer", "n_springs": 16}, vehicle=v, cycle=c)
    assert 0 <= r["recovered_share"] <= 1 and r["e_la_j"] <= r["e_rb_j"]
