"""The example scripts run as the README says."""

from __future__ import annotations

import json
import subprocess
import sys
from pathlib import Path

import pytest

import rbla_sweep as rs

ROOT = Path(__file__).parent.parent


@pytest.mark.slow
def test_thesis_study_runs():
    r = subprocess.run([sys.executable, str(ROOT / "examples" / "thesis_study.py"), "20000"],
                       capture_output=True, text=True, timeout=300)
    assert r.returncode == 0, r.stderr
    lines = [line for line in r.stdout.splitlines() if "%" in line]
    assert lines[0].startswith("thesis: +8.39 %") and len(lines) >= 9
    gain = {line[:44].strip(): float(line[44:].split("%")[0]) for line in lines[1:] if not line.startswith(" ")}
    # the printed design, evaluated as printed under the thesis' own checks, gives the
    # thesis' +8.4% within a few tenths, and fails the stress check
    assert abs(gain["printed design, lockup, thesis checks"] - 8.39) < 0.5
    assert "violations: stress" in next(x for x in lines if x.startswith("printed design, lockup, thesis"))
    # the optimiser's best beats the sample's on the same problem
    assert gain["one spring, lockup (the thesis' device)"] < gain["one spring, lockup, optimised"]

@pytest.mark.slow
def test_camry_example_draws_both_traces(tmp_path):
    out = tmp_path / "camry.png"
    r = subprocess.run([sys.executable, str(ROOT / "examples" / "camry.py"), str(out)],
                       capture_output=True, text=True, timeout=300)
    assert r.returncode == 0, r.stderr
    assert out.stat().st_size > 10_000
    lines = [x.split() for x in r.stdout.splitlines() if x.startswith(("  hot_udds", "  hwfet_x2"))]
    assert [x[0] for x in lines] == ["hot_udds", "hwfet_x2"]
    for x in lines:  # fleet's, own on both, own on the other alone: the calibration issue's bounds
        fleet, both, other = (float(c.rstrip("%")) for c in x if c.endswith("%"))
        assert abs(fleet) > 5 and abs(both) < 3 and abs(other) < 5


@pytest.mark.slow
def test_fit_script_evaluates_the_shipped_calibration():
    r = subprocess.run([sys.executable, str(ROOT / "examples" / "fit_fuel.py"), "--evaluate"],
                       capture_output=True, text=True, timeout=300)
    assert r.returncode == 0, r.stderr
    rows = {x.split()[0]: x for x in r.stdout.splitlines() if x.split() and x.split()[0] in ("udds", "hwfet", "us06")}
    assert set(rows) == {"udds", "hwfet", "us06"}
    assert r.stdout.count("skipped:") == 2  # the two rows without a real engine speed per vehicle speed


@pytest.mark.slow
def test_fit_script_folds_keep_each_vehicle_in_one_fold():
    import importlib.util

    spec = importlib.util.spec_from_file_location("fit_fuel", ROOT / "examples" / "fit_fuel.py")
    fit_fuel = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(fit_fuel)
    from rbla_sweep.problem.car_list import test_cars

    cars = test_cars()
    parts = fit_fuel.folds(cars, 3)
    assert sum(p.height for p in parts) == cars.height and all(p.height > 100 for p in parts)
    ids = [set(p["test_vehicle_id"]) for p in parts]
    assert not (ids[0] & ids[1]) and not (ids[0] & ids[2]) and not (ids[1] & ids[2])
    again = fit_fuel.folds(cars, 3)  # the same folds every run
    assert all(a.equals(b) for a, b in zip(parts, again))
    r = subprocess.run([sys.executable, str(ROOT / "examples" / "fit_fuel.py"), "--folds", "1"],
                       capture_output=True, text=True, timeout=300)
    assert r.returncode == 2 and "--folds: a whole number, at least 2 (got '1')" in r.stderr


@pytest.mark.slow
def test_heavy_duty_study_prints_every_vehicle_and_draws_the_fronts(tmp_path):
    out = tmp_path / "heavy.png"
    r = subprocess.run([sys.executable, str(ROOT / "examples" / "heavy_duty.py"), "--evals", "4000", "--grid", "3000",
                        str(out)], capture_output=True, text=True, timeout=600)
    assert r.returncode == 0, r.stderr
    rows = [x.split() for x in r.stdout.splitlines()[1:] if x and not x.startswith("wrote")]
    assert [(x[0], x[1]) for x in rows] == [
        ("city-bus", "manhattan"), ("city-bus", "orange_county_bus"), ("refuse-truck", "ny_garbage_truck"),
        ("refuse-truck", "orange_county_refuse"), ("box-truck", "cshvr"), ("box-truck", "nyc_composite"),
        ("midsize-sedan", "udds"), ("default-car", "udds")]
    assert out.stat().st_size > 10_000


def test_heavy_baselines_print_every_heavy_cycle_and_the_10_hz_traces_at_both_rates():
    r = subprocess.run([sys.executable, str(ROOT / "examples" / "heavy_baselines.py")],
                       capture_output=True, text=True, timeout=300)
    assert r.returncode == 0, r.stderr
    lines = r.stdout.splitlines()
    matrix = [x.split() for x in lines[1:12]]
    assert len(matrix) == 11 and all(len(x) == 4 and all(float(m.rstrip("*")) > 0 for m in x[1:]) for x in matrix)
    ten = [x.split() for x in lines[-3:]]
    assert [x[0] for x in ten] == ["orange_county_refuse", "william_h_martin_refuse", "hhddt_cruise"]
    for x in ten:  # the bounds: baselines within 10 %, the mass's cost within 1.5x
        assert abs(float(x[4].rstrip("%"))) < 10 and 1 / 1.5 < float(x[7]) < 1.5


@pytest.mark.slow
def test_fleet_study_reads_finished_fleets_and_draws_them(tmp_path):
    fleet = tmp_path / "fleet"
    rs.fleet("thesis-sedan,compact-car,midsize-sedan,box-truck,city-bus", evals=6_000, out=fleet)
    out = tmp_path / "fleet.png"
    r = subprocess.run([sys.executable, str(ROOT / "examples" / "fleet_study.py"), "--cars", str(fleet),
                        "--presets", str(fleet), str(out)], capture_output=True, text=True, timeout=600)
    assert r.returncode == 0, r.stderr
    assert "5 test cars, best fuel_saved_pct: median" in r.stdout and "all three" in r.stdout
    assert out.stat().st_size > 10_000


def test_compare_outputs_lists_what_a_build_adds_at_any_depth_and_fails_what_it_changes(tmp_path):
    """benches/compare_outputs.py: a field added to the vehicle or a check to the summary's
    counts is listed, not failed; a changed value fails."""
    import importlib.util

    spec = importlib.util.spec_from_file_location("compare_outputs", ROOT / "benches" / "compare_outputs.py")
    compare_outputs = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(compare_outputs)
    before = {"rbla_sweep": {"vehicle": {"mass_kg": 1.0}}, "rbla_sweep_summary": {"failing_checks": {"stress": 3}}}
    after = {"rbla_sweep": {"vehicle": {"mass_kg": 1.0, "axle_room_m": None}},
             "rbla_sweep_summary": {"failing_checks": {"stress": 3, "fleet_angle": 0}}}
    assert compare_outputs._added(before, after) == ["rbla_sweep.vehicle.axle_room_m",
                                                     "rbla_sweep_summary.failing_checks.fleet_angle"]
    assert compare_outputs._common(before, after) == before
    changed = {**after, "rbla_sweep": {"vehicle": {"mass_kg": 2.0}}}
    assert compare_outputs._common(before, changed) != before
    # whole folders: the same rows with a metadata entry added agree
    import polars as pl
    import pyarrow.parquet as pq

    rows = pl.DataFrame({"x": [1.0, float("nan")]}).to_arrow()
    for name, meta in (("a", before), ("b", after)):
        (tmp_path / name).mkdir()
        pq.write_table(rows.replace_schema_metadata({k: json.dumps(v) for k, v in meta.items()}),
                       tmp_path / name / "pareto.parquet")
    assert compare_outputs.compare(tmp_path / "a", tmp_path / "b") == []
    assert compare_outputs.compare(tmp_path / "b", tmp_path / "a") != []  # an entry lost fails


@pytest.mark.slow
def test_refined_grid_finds_more_than_its_coarse_grid():
    r = subprocess.run([sys.executable, str(ROOT / "examples" / "refine_grid.py"), "--coarse", "2e4", "--centres", "3",
                        "--rounds", "2"], capture_output=True, text=True, timeout=600)
    assert r.returncode == 0, r.stderr
    lines = r.stdout.splitlines()
    best = [float(line.split("best ")[1].split(" %")[0]) for line in lines]
    share = [float(line.split("% feasible")[0].rsplit(" ", 1)[1]) for line in lines]
    assert lines[0].startswith("coarse grid:") and len(lines) == 3
    # each round keeps the best so far and lays lattices where designs pass
    assert best[0] < best[1] <= best[2] and share[0] < share[2]
