"""Hostile and careless input: every one a clean ArgumentError in Python and exit 2 with one
line on the command line, checked before anything large is allocated. Run folders and
readers: test_run_folders.py; fleets, calibration and a vehicle's limits:
test_fleet_input.py; generated input: test_generated_input.py."""

from __future__ import annotations

import re
import subprocess
import sys

import numpy as np
import pytest

import rbla_sweep as rs

from command import cli, refused


@pytest.mark.parametrize("call, field", [
    (lambda: rs.grid(1e13), "n"),
    (lambda: rs.grid(2**64), "n"),
    (lambda: rs.grid(True), "n"),
    (lambda: rs.sample(1e30, method="random"), "n"),
    (lambda: rs.grid(1e3, chunk_size=10**12), "chunk_size"),
    (lambda: rs.grid(1e3, chunk_size=True), "chunk_size"),
    (lambda: rs.sample(1e3, seed=True), "seed"),
    (lambda: rs.grid(1e3, params={"wire_d_m": 5}), "wire_d_m"),
    (lambda: rs.grid(1e3, params={"ratio_rb": rs.Dimension(values=())}), "ratio_rb"),
    (lambda: rs.grid(1e3, params={"spring_type": rs.Dimension(values=("x",))}), "spring_type"),
    (lambda: rs.grid(300, params={"cord_d_m": rs.Dimension(0.01, 0.02, count=50_000)}), "params"),
    (lambda: rs.sample(100, method="halton"), "method"),
    (lambda: rs.sample(100, seed=-1), "seed"),
    (lambda: rs.sample(2**33, method="sobol"), r"2\^32"),
    (lambda: rs.optimize(50), "evals"),
    (lambda: rs.optimize("x"), "evals"),
    (lambda: rs.optimize(1000, seed=-1), "seed"),
    (lambda: rs.optimize(1000, objectives=[("nope", "max"), ("rbla_mass_kg", "min")]), "objectives"),
    (lambda: rs.optimize(1000, model="x"), "model"),
    (lambda: rs.optimize(1000, algorithm="x"), "algorithm"),
    (lambda: rs.optimize(1000, algorithm="pymoo-nsga3", objectives=[("mpg_gain_pct", "max")]), "objectives"),
])
def test_api_mistakes_are_argument_errors(call, field):
    with pytest.raises(rs.ArgumentError, match=field):
        call()


@pytest.mark.parametrize("end", [10**11, 5 * 10**17])
def test_a_huge_chunk_is_refused_before_it_is_allocated(end):
    parts = rs.space.dimensions.core_levels(rs.sweep.run.plan(1000))
    ctx = rs._core.SweepContext(rs.vehicle("thesis-sedan"), [rs.Cycle.builtin("udds").arrays()])
    big = [(t, [lv[:1] * 25 for lv in levels]) for t, levels in parts[:1]]  # 25 levels in 13 dimensions: 1.5e18 designs
    space = rs._core.DesignSpace.grid(big)
    assert sum(space.sizes) > end
    with pytest.raises(rs.ArgumentError, match="designs a chunk"):
        space.chunk(ctx, 0, end)


@pytest.mark.parametrize("args, field", [
    (["grid", "--n", "1e308"], "n"),
    (["grid", "--n", "9" * 400], "n"),
    (["sample", "--n", "1e30", "--method", "random"], "n"),
    (["grid", "--n", "300", "--param", "cord_d_m=0.01:0.02:1e6"], "cord_d_m"),
    (["grid", "--n", "300", "--param", "wire_d_m=0.001:0.002:nan"], "wire_d_m"),
    (["grid", "--n", "300", "--param", "wire_d_m=0.001:0.002:inf"], "wire_d_m"),
    (["grid", "--n", "300", "--param", "n_springs=1.5:1.6"], "n_springs"),
    (["grid", "--n", "300", "--param", "ratio_rb=1,1,1"], "ratio_rb"),
])
def test_cli_mistakes_exit_2_with_one_line(tmp_path, args, field):
    r = cli(*args, "--out", str(tmp_path / "o"))
    assert r.returncode == 2, r.stderr
    lines = r.stderr.strip().splitlines()
    assert len(lines) == 1 and field in lines[0] and "Traceback" not in r.stderr
    assert not (tmp_path / "o").exists() or not any((tmp_path / "o").iterdir())


def test_the_private_batch_functions_take_no_nonsense():
    ctx = rs._core.SweepContext(rs.vehicle("thesis-sedan"), [rs.Cycle.builtin("udds").arrays()])
    with pytest.raises(rs.ArgumentError):
        rs._core.fatigue_batch(np.array([0], dtype=np.uint8), np.zeros((1, 3)), ctx)


def test_a_run_removes_what_dead_runs_left(tmp_path):
    out = tmp_path / "o"
    out.mkdir()
    dead = subprocess.run([sys.executable, "-c", "import os; print(os.getpid())"], capture_output=True, text=True)
    stale = out / f".designs.parquet.tmp-{int(dead.stdout)}.parquet"
    stale.write_bytes(b"half a file")
    stale_parts = out / f".designs.tmp-{int(dead.stdout)}"  # a run's parts, never renamed to designs/
    stale_parts.mkdir()
    (stale_parts / "part-0000000000000.parquet").write_bytes(b"a part")
    other = subprocess.Popen([sys.executable, "-c", "import time; time.sleep(120)"])
    try:
        live = out / f".designs.parquet.tmp-{other.pid}.parquet"  # a live process's: kept
        live.write_bytes(b"in progress")
        rs.grid(300, out=out, fatigue=False)
        assert not stale.exists() and not stale_parts.exists() and live.exists()
    finally:
        other.kill()
        other.wait()


@pytest.mark.slow
def test_a_folder_in_use_is_refused_and_a_dead_runs_lock_taken_over(tmp_path):
    from rbla_sweep.io.files import LOCK

    out = tmp_path / "o"
    out.mkdir()
    other = subprocess.Popen([sys.executable, "-c", "import time; time.sleep(120)"])
    try:
        (out / LOCK).write_text(str(other.pid))
        r = cli("grid", "--n", "300", "--out", str(out), "--quiet")
        assert r.returncode == 2 and f"pid {other.pid}" in r.stderr and str(out) in r.stderr
        assert sorted(p.name for p in out.iterdir()) == [LOCK]
    finally:
        other.kill()
        other.wait()
    # its process is gone: the next run takes the folder over, and leaves no lock
    r = cli("grid", "--n", "300", "--out", str(out), "--quiet")
    assert r.returncode == 0, r.stderr
    assert sorted(p.name for p in out.iterdir()) == ["complete.json", "designs", "pareto.parquet"]


def _spec(tmp_path, text: str):
    p = tmp_path / "s.toml"
    p.write_text(text)
    return str(p)


@pytest.mark.parametrize("args, field", [
    (["grid", "--n", "300", "--workers", "inf"], "workers"),
    (["grid", "--n", "300", "--shard-size", "9" * 400, "--workers", "1"], "shard-size"),
    (["grid", "--n", "300", "--out", ""], "out"),
    (["grid", "--n", "300", "--spec", ""], "spec"),
    (["grid", "--n", "300", "--model", "thesis", "--objectives", "fuel_saved_pct:max,rbla_mass_kg:min"], "fuel_saved_pct"),
    (["grid", "--n", "300", "--objectives", "rbla_mass_kg:min,rbla_mass_kg:min"], "objectives"),
])
def test_more_cli_mistakes_exit_2(tmp_path, args, field):
    r = cli(*args) if "--out" in args else cli(*args, "--out", str(tmp_path / "o"))
    refused(r, field)


@pytest.mark.parametrize("text, field", [
    ('policy = 5\n', "policy"), ('stress_model = true\n', "stress_model"), ('policy = ["a"]\n', "policy"),
    ('cycle = 5\n', "cycle"), ('n = true\n', "n"), ('objectives = []\n', "objectives"), ('method = ""\n', "method"),
])
def test_a_spec_with_wrong_types_is_refused(tmp_path, text, field):
    r = cli("grid", "--spec", _spec(tmp_path, text), "--out", str(tmp_path / "o"))
    refused(r, field)


@pytest.mark.parametrize("key, value", [("mass_kg", True), ("n_wheels", 0.5), ("coastdown_c_n_per_mps2", float("nan")),
                                        ("mass_kg", 1e308), ("name", 5), ("mass_kg", "heavy")])
def test_a_vehicle_with_wrong_types_is_refused(key, value):
    with pytest.raises(rs.ArgumentError, match=key):
        rs.evaluate_design(vehicle={key: value})


def test_a_cycle_named_like_a_run_column_is_refused(tmp_path):
    from importlib import resources

    worst = tmp_path / "worst.csv"
    worst.write_text(resources.files("rbla_sweep").joinpath("data/cycles/udds.csv").read_text())
    r = cli("grid", "--n", "300", "--cycle", f"udds,{worst}", "--out", str(tmp_path / "o"))
    refused(r, "worst")


def test_control_characters_in_a_message_are_escaped(tmp_path):
    bad = tmp_path / "c.csv"
    bad.write_text("time_s,\x1b[31mspeed\x1b]0;owned\x07\n0,0\n1,1\n")
    r = cli("grid", "--n", "300", "--cycle", str(bad), "--out", str(tmp_path / "o"))
    assert r.returncode == 2 and "\x1b" not in r.stderr and "\x07" not in r.stderr and "\\x1b" in r.stderr


LAUNCH = dict(mass_kg=907.2, wheel_radius_m=0.3048, inertia_kgm2=2.0, stiffness_n_per_m=5000.0, drum_radius_m=0.05,
              ratio=2.0, deflection_m=1.0)


@pytest.mark.parametrize("call, field", [
    (lambda: rs.integrate_launch(**LAUNCH, steps=-1), "steps"),
    (lambda: rs.integrate_launch(**LAUNCH, steps=True), "steps"),
    (lambda: rs.pure_launch(**{**LAUNCH, "mass_kg": 10**400}), "mass_kg"),
    (lambda: rs.pure_launch(**{**LAUNCH, "ratio": True}), "ratio"),
    (lambda: rs.trace_mechanism("udds", mass_kg=10**400, wheel_radius_m=0.3, kappa=1.0, theta_max=1.0, ratio_rb=1.0,
                                ratio_la=1.0, inertia_rb=1.0, inertia_la=1.0), "mass_kg"),
])
def test_python_api_numbers_are_checked(call, field):
    with pytest.raises(rs.ArgumentError, match=field):
        call()


@pytest.mark.parametrize("flag, text, why", [
    # a cycle no road vehicle drives
    ("--cycle", "time_s,time_s,speed_mps\n0,0,0\n1,1,1\n", "given twice"),
    ("--cycle", "time_s,speed_kmh,speed_mps\n0,0,0\n1,1,1\n", "two speed columns"),
    ("--cycle", "time_s,speed_mps,grade_deg\n0,0,1\n1,1,1\n", "unknown column"),
    ("--cycle", "time_s,speed_mps\n0,0\n1,1e20\n", "faster than a road vehicle"),
    ("--cycle", "time_s,speed_mps\n0,0\n1,299792458\n", "faster than a road vehicle"),
    ("--cycle", "time_s,speed_mps\n0,0\n1e300,1\n", "beyond"),
    ("--cycle", "time_s,speed_mps\n0,0\n1e-300,1\n", "a step of"),
    ("--cycle", "time_s,speed_mps\n0,5\n1,5\n2,0\n", "never speeds up"),
    # a sweep's settings file
    ("--spec", 'n = 100\ncolour = "red"\n', "unknown key"),
    ("--spec", 'n = \n', "not valid TOML"),
    ("--spec", '[params]\nbogus = "1:2"\n', "unknown parameter"),
    ("--spec", '[params]\nratio_rb = "3:1"\n', "reversed"),
    ("--spec", 'method = "sobol"\n', "is a sample"),
])
@pytest.mark.slow
def test_a_bad_input_file_is_refused_before_anything_is_written(tmp_path, flag, text, why):
    bad = tmp_path / ("c.csv" if flag == "--cycle" else "bad.toml")
    bad.write_text(text)
    r = cli("grid", "--n", "300", flag, str(bad), "--out", str(tmp_path / "o"))
    refused(r, why)
    assert not (tmp_path / "o").exists() or not any((tmp_path / "o").iterdir())


@pytest.mark.slow
def test_writes_that_fail_and_columns_only_the_front_has(tmp_path):
    out = tmp_path / "o"
    assert cli("grid", "--n", "300", "--out", str(out), "--quiet").returncode == 0
    r = cli("plot", "pareto", str(out), "--x", "fatigue_life_km", "-o", str(tmp_path / "f.png"))
    assert r.returncode == 0, r.stderr  # the front has the column, the cloud of designs does not
    (tmp_path / "d.png").mkdir()
    r = cli("plot", "pareto", str(out), "-o", str(tmp_path / "d.png"))
    assert r.returncode == 2 and "Traceback" not in r.stderr, r.stderr
    with pytest.raises(rs.ArgumentError, match="coast-down coefficients"):
        rs.evaluate_design(vehicle={"coastdown_a_n": 100.0})


@pytest.mark.slow
def test_a_design_outside_the_model_is_named_by_its_parameters(tmp_path):
    r = cli("grid", "--n", "300", "--space", "thesis", "--param", "wire_d_m=1e-300:1e-299", "--out", str(tmp_path / "o"), "--quiet")
    assert r.returncode == 2 and re.search(r"--param wire_d_m: [0-9.]+e-300", r.stderr) and "kappa[" not in r.stderr, r.stderr


@pytest.mark.parametrize("call, field", [
    (lambda: rs.grid(1000, safety_factor=10**400), "safety_factor"),
    (lambda: rs.grid(1000, safety_factor="x"), "safety_factor"),
    (lambda: rs.optimize(1000, safety_factor=10**400), "safety_factor"),
    (lambda: rs.evaluate_design(safety_factor="x"), "safety_factor"),
    (lambda: rs.simulate_mechanism("udds", mass_kg=950.0, base_mass_kg=907.2, wheel_radius_m=0.3, kappa=10**400,
                                   theta_max=60.0, ratio_rb=3.0, ratio_la=3.0, inertia_rb=2.0, inertia_la=2.0), "kappa"),
    (lambda: rs.simulate_mechanism("udds", mass_kg=950.0, base_mass_kg=True, wheel_radius_m=0.3, kappa=1.0,
                                   theta_max=60.0, ratio_rb=3.0, ratio_la=3.0, inertia_rb=2.0, inertia_la=2.0), "base_mass_kg"),
])
def test_overflow_and_wrong_types_are_argument_errors(call, field):
    with pytest.raises(rs.ArgumentError, match=field):
        call()


# one set of vehicle checks however the vehicle arrives
@pytest.mark.parametrize("column, value, field", [
    ("target_a_lbf", 1e300, "coastdown_a_n"),
    ("test_weight_lb", 1e300, "mass_kg"),
    ("hot_udds_mpg", 1e-300, "base_mpg"),
])
def test_a_test_car_row_is_held_to_the_vehicle_checks(column, value, field):
    from rbla_sweep.problem.car_list import test_cars

    row = test_cars().row(0, named=True)
    with pytest.raises(rs.ArgumentError, match=rf"vehicle\.{field}: must lie in .*from the row's {column}"):
        rs.test_car_vehicle({**row, column: value})


@pytest.mark.slow
def test_a_test_car_file_row_out_of_range_exits_2(tmp_path):
    import polars as pl

    from rbla_sweep.problem.car_list import test_cars

    path = tmp_path / "cars.csv"
    test_cars().head(1).with_columns(pl.lit(1e300).alias("target_a_lbf")).write_csv(path)
    r = cli("simulate", "--vehicle", f"testcar:{path}:0")
    refused(r, "target_a_lbf")


@pytest.mark.parametrize("key, value", [("friction_power_exponent", -1e4), ("rated_rpm", 1e7), ("mass_kg", 1e8),
                                        ("wheel_radius_m", 0.001), ("fuel_kwh_per_gal", 0.01)])
@pytest.mark.slow
def test_a_vehicle_value_outside_its_physical_range_is_refused(tmp_path, key, value):
    path = tmp_path / "car.toml"
    path.write_text(f'preset = "midsize-sedan"\n{key} = {value!r}\n')
    r = cli("grid", "--n", "300", "--vehicle", str(path), "--out", str(tmp_path / "o"))
    refused(r, f"vehicle.{key}")
    assert not (tmp_path / "o").exists()
    with pytest.raises(rs.ArgumentError, match=f"vehicle.{key}"):
        rs.baseline({"preset": "midsize-sedan", key: value}, "udds")
