"""Hostile and careless input (issue 14): every one a clean ArgumentError in Python and exit 2
with one line on the command line, checked before anything large is allocated."""

from __future__ import annotations

import subprocess
import sys

import numpy as np
import pytest

import rbla_sweep as rs


def cli(*args: str) -> subprocess.CompletedProcess[str]:
    return subprocess.run([sys.executable, "-m", "rbla_sweep.cli", *args], capture_output=True, text=True, timeout=120)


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
])
def test_api_mistakes_are_argument_errors(call, field):
    with pytest.raises(rs.ArgumentError, match=field):
        call()


@pytest.mark.parametrize("end", [10**11, 5 * 10**17])
def test_a_huge_chunk_is_refused_before_it_is_allocated(end):
    parts = rs.space.core_levels(rs.sweep.plan(1000))
    ctx = rs._core.SweepContext(rs.vehicle(), [rs.Cycle.builtin("udds").arrays()])
    big = [(t, [lv[:1] * 60 for lv in levels]) for t, levels in parts[:1]]  # 60 levels a dimension: 6e17 designs
    assert sum(rs._core.grid_size(big)) > end
    with pytest.raises(rs.ArgumentError, match="designs a chunk"):
        rs._core.grid_chunk(big, ctx, 0, end)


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
    ctx = rs._core.SweepContext(rs.vehicle(), [rs.Cycle.builtin("udds").arrays()])
    with pytest.raises(rs.ArgumentError):
        rs._core.fatigue_batch(np.array([0], dtype=np.uint8), np.zeros((1, 3)), ctx)


def test_a_run_removes_what_dead_runs_left(tmp_path):
    out = tmp_path / "o"
    out.mkdir()
    dead = subprocess.run([sys.executable, "-c", "import os; print(os.getpid())"], capture_output=True, text=True)
    stale = out / f".designs.parquet.tmp-{int(dead.stdout)}.parquet"
    stale.write_bytes(b"half a file")
    other = subprocess.Popen([sys.executable, "-c", "import time; time.sleep(120)"])
    try:
        live = out / f".designs.parquet.tmp-{other.pid}.parquet"  # a live process's: kept
        live.write_bytes(b"in progress")
        rs.grid(300, out=out, fatigue=False)
        assert not stale.exists() and live.exists()
    finally:
        other.kill()
        other.wait()


@pytest.mark.slow
def test_a_folder_in_use_is_refused_and_a_dead_runs_lock_taken_over(tmp_path):
    from rbla_sweep.io import LOCK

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
    assert sorted(p.name for p in out.iterdir()) == ["complete.json", "designs.parquet", "pareto.parquet"]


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
    assert r.returncode == 2 and field in r.stderr and "Traceback" not in r.stderr, r.stderr


@pytest.mark.parametrize("text, field", [
    ('policy = 5\n', "policy"), ('stress_model = true\n', "stress_model"), ('policy = ["a"]\n', "policy"),
    ('cycle = 5\n', "cycle"), ('n = true\n', "n"), ('objectives = []\n', "objectives"), ('method = ""\n', "method"),
])
def test_a_spec_with_wrong_types_is_refused(tmp_path, text, field):
    r = cli("grid", "--spec", _spec(tmp_path, text), "--out", str(tmp_path / "o"))
    assert r.returncode == 2 and field in r.stderr and "Traceback" not in r.stderr, r.stderr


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
    assert r.returncode == 2 and "worst" in r.stderr and "Traceback" not in r.stderr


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


@pytest.mark.parametrize("text, why", [
    ("time_s,time_s,speed_mps\n0,0,0\n1,1,1\n", "given twice"),
    ("time_s,speed_kmh,speed_mps\n0,0,0\n1,1,1\n", "two speed columns"),
    ("time_s,speed_mps,grade_deg\n0,0,1\n1,1,1\n", "unknown column"),
    ("time_s,speed_mps\n0,0\n1,1e20\n", "faster than a road vehicle"),
    ("time_s,speed_mps\n0,0\n1,299792458\n", "faster than a road vehicle"),
    ("time_s,speed_mps\n0,0\n1e300,1\n", "beyond"),
    ("time_s,speed_mps\n0,0\n1e-300,1\n", "a step of"),
    ("time_s,speed_mps\n0,5\n1,5\n2,0\n", "never speeds up"),
])
@pytest.mark.slow
def test_a_cycle_no_road_vehicle_drives_is_refused(tmp_path, text, why):
    bad = tmp_path / "c.csv"
    bad.write_text(text)
    r = cli("grid", "--n", "300", "--cycle", str(bad), "--out", str(tmp_path / "o"))
    assert r.returncode == 2 and why in r.stderr and "Traceback" not in r.stderr, r.stderr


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
    r = cli("grid", "--n", "300", "--param", "wire_d_m=1e-300:1e-299", "--out", str(tmp_path / "o"), "--quiet")
    assert r.returncode == 2 and "wire_d_m=1e-300" in r.stderr and "kappa[" not in r.stderr, r.stderr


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


# Issue 31, cases 6 and 7: one set of vehicle checks however the vehicle arrives
@pytest.mark.parametrize("column, value, field", [
    ("target_a_lbf", 1e300, "coastdown_a_n"),
    ("test_weight_lb", 1e300, "mass_kg"),
    ("hot_udds_mpg", 1e-300, "base_mpg"),
])
def test_a_test_car_row_is_held_to_the_vehicle_checks(column, value, field):
    from rbla_sweep.car_list import test_cars

    row = test_cars().row(0, named=True)
    with pytest.raises(rs.ArgumentError, match=rf"vehicle\.{field}: must lie in .*from the row's {column}"):
        rs.test_car_vehicle({**row, column: value})


@pytest.mark.slow
def test_a_test_car_file_row_out_of_range_exits_2(tmp_path):
    import polars as pl

    from rbla_sweep.car_list import test_cars

    path = tmp_path / "cars.csv"
    test_cars().head(1).with_columns(pl.lit(1e300).alias("target_a_lbf")).write_csv(path)
    r = cli("simulate", "--vehicle", f"testcar:{path}:0")
    assert r.returncode == 2 and "target_a_lbf" in r.stderr and "Traceback" not in r.stderr


@pytest.mark.parametrize("key, value", [("friction_power_exponent", -1e4), ("rated_rpm", 1e7), ("mass_kg", 1e8),
                                        ("wheel_radius_m", 0.001), ("fuel_kwh_per_gal", 0.01)])
@pytest.mark.slow
def test_a_vehicle_value_outside_its_physical_range_is_refused(tmp_path, key, value):
    path = tmp_path / "car.toml"
    path.write_text(f'preset = "midsize-sedan"\n{key} = {value!r}\n')
    r = cli("grid", "--n", "300", "--vehicle", str(path), "--out", str(tmp_path / "o"))
    assert r.returncode == 2 and f"vehicle.{key}" in r.stderr and "Traceback" not in r.stderr
    assert not (tmp_path / "o").exists()
    with pytest.raises(rs.ArgumentError, match=f"vehicle.{key}"):
        rs.baseline({"preset": "midsize-sedan", key: value}, "udds")


THESIS = dict(model="thesis", vehicle="thesis-sedan", fatigue=False)


def test_a_run_into_a_folder_of_another_kind_leaves_only_its_own_files(tmp_path):
    """Issue 31, case 3: optimize into a finished sweep's folder (and back) leaves no file of
    the earlier run for report, plot, inspect or --from to present as this one."""
    out = tmp_path / "o"
    rs.grid(2000, out=out, keep="pareto", **THESIS)
    rs.optimize(500, out=out, **THESIS)
    assert sorted(p.name for p in out.iterdir()) == ["complete.json", "history.parquet", "optimized.parquet"]
    assert rs.io.front_file(out).name == "optimized.parquet"
    rs.grid(2000, out=out, keep="pareto", **THESIS)
    assert sorted(p.name for p in out.iterdir()) == ["complete.json", "designs.parquet", "pareto.parquet"]


def test_a_run_over_a_user_trace_is_read_again_on_that_trace(tmp_path):
    """Issue 31, case 4: a run over a user's file named like a built-in cycle (udds.csv) is
    inspected on the trace it ran, not the built-in, and still after the file is gone."""
    udds = rs.Cycle.builtin("udds")
    path = tmp_path / "udds.csv"
    speeds = udds.speed_mps * 1.2
    path.write_text("time_s,speed_mps\n" + "".join(f"{t:g},{float(v)!r}\n" for t, v in zip(udds.time_s, speeds)))
    out = tmp_path / "run"
    rs.grid(2000, cycle=str(path), out=out, keep="feasible", model="thesis", vehicle="thesis-sedan", fatigue=False)
    import polars as pl

    design_id = int(pl.read_parquet(out / "designs.parquet")["design_id"][0])
    x = rs.inspect(out, design_id=design_id)
    assert np.array_equal(x.trace["speed_mps"].to_numpy(), speeds[1:])
    path.unlink()
    again = rs.inspect(out, design_id=design_id)
    assert again.trace.equals(x.trace)
    meta = rs.read_metadata(out / "designs.parquet")
    assert meta["cycle_records"][0]["fingerprint"] == rs.Cycle.from_arrays("udds", udds.time_s, speeds).fingerprint
    # a built-in cycle is recorded by its fingerprint alone
    rs.grid(2000, out=tmp_path / "b", keep="pareto", **THESIS)
    rec = rs.read_metadata(tmp_path / "b" / "pareto.parquet")["cycle_records"][0]
    assert rec["fingerprint"] == udds.fingerprint and "time_s" not in rec


@pytest.mark.slow
def test_a_cycle_name_that_makes_a_column_twice_is_refused(tmp_path):
    """Issue 31, case 15: udds and a file gain_pct.csv would both make mpg_gain_pct."""
    path = tmp_path / "gain_pct.csv"
    path.write_text("time_s,speed_mps\n0,0\n1,5\n2,10\n3,5\n4,0\n")
    r = cli("grid", "--n", "300", "--cycle", f"udds,{path}", "--out", str(tmp_path / "o"))
    assert r.returncode == 2 and "gain_pct" in r.stderr and "Traceback" not in r.stderr
    with pytest.raises(rs.CycleError, match="gain_pct"):
        rs.optimize(300, cycle=["udds", str(path)])


def test_a_search_with_only_discrete_parameters_free_or_a_zero_width_range_runs(tmp_path):
    """Issue 31, cases 13 and 14: one objective and nothing continuous to polish; a range of
    zero width fixes its parameter, as grid and sample take it."""
    fixed = {"spring_type": rs.Dimension(values=("torsion",)), **{
        k: rs.Dimension(values=(v,)) for k, v in [("wire_d_m", 0.005), ("spring_index", 8.0), ("active_coils", 20.0),
                                                 ("axle_gear_rb_m", 0.1), ("axle_gear_la_m", 0.1)]},
        "ratio_rb": rs.Dimension(values=(1.0, 2.0)), "ratio_la": rs.Dimension(values=(1.0, 2.0))}
    r = rs.optimize(300, params=fixed, objectives=[("mpg_gain_pct", "max")], **THESIS)
    assert r.summary["polish"] == []
    r = rs.optimize(300, params={"ratio_la": rs.Dimension(0.5, 0.5)}, **THESIS)
    assert (r.pareto["ratio_la"] == 0.5).all()


@pytest.mark.slow
def test_a_failed_search_write_leaves_no_file_and_names_the_one_it_could_not_write(tmp_path):
    """Issue 31, case 10: a directory where optimized.parquet goes."""
    out = tmp_path / "o"
    (out / "optimized.parquet").mkdir(parents=True)
    r = cli("optimize", "--evals", "300", "--model", "thesis", "--vehicle", "thesis-sedan", "--out", str(out))
    assert r.returncode == 2 and "optimized.parquet" in r.stderr and "Traceback" not in r.stderr
    assert sorted(p.name for p in out.iterdir()) == ["optimized.parquet"]


@pytest.mark.parametrize("make", ["deep", "dev_zero", "bom"])
@pytest.mark.slow
def test_files_a_user_gives_are_read_safely(tmp_path, make):
    """Issue 31, cases 16, 19 and 20: a deeply nested TOML, a link to /dev/zero, and a spec
    with a UTF-8 byte-order mark (which cycles already accept)."""
    spec = tmp_path / "s.toml"
    if make == "deep":
        spec.write_text("n = 300\nx = " + "[" * 5000 + "]" * 5000 + "\n")
    elif make == "dev_zero":
        spec.symlink_to("/dev/zero")
    else:
        spec.write_bytes(b"\xef\xbb\xbfn = 300\n")
    r = cli("grid", "--spec", str(spec), "--out", str(tmp_path / "o"), "--quiet")
    if make == "bom":
        assert r.returncode == 0, r.stderr
    else:
        assert r.returncode == 2 and str(spec) in r.stderr and "Traceback" not in r.stderr
    for what in ("--cycle", "--vehicle"):
        if make == "dev_zero":
            link = tmp_path / ("z.csv" if what == "--cycle" else "z.toml")
            link.symlink_to("/dev/zero")
            r = cli("grid", "--n", "300", what, str(link), "--out", str(tmp_path / "p"))
            assert r.returncode == 2 and "not a regular file" in r.stderr, r.stderr


@pytest.mark.parametrize("key", ["²", "٣"])
def test_a_test_car_row_number_is_ascii_digits(key):
    """Issue 31, case 17: Unicode digits are names, not row numbers ('²' raised, '٣' was
    silently row 3)."""
    from rbla_sweep.vehicles import resolve_vehicle

    with pytest.raises(rs.ArgumentError, match="no car"):
        resolve_vehicle(f"testcar:{key}")


@pytest.mark.parametrize("csv, message", [("a,b\n1,2\n", "no column 'make'"), ("make,model\n1,2\n", "no car")])
def test_a_test_car_file_without_names_is_refused(tmp_path, csv, message):
    """Issue 31, case 17: a file without make and model, or with numbers for names."""
    from rbla_sweep.vehicles import resolve_vehicle

    path = tmp_path / "cars.csv"
    path.write_text(csv)
    with pytest.raises(rs.ArgumentError, match=message):
        resolve_vehicle(f"testcar:{path}:NOPE CAR")


def test_a_misspelt_car_in_a_huge_list_skips_the_similarity_search(tmp_path, monkeypatch):
    """Issue 31, case 19: difflib over a million names took 51 s; beyond 20,000 names only
    the substring hint is tried (the similarity search must not run)."""
    import difflib

    from rbla_sweep import car_list
    from rbla_sweep.vehicles import resolve_vehicle

    path = tmp_path / "cars.csv"
    path.write_text("make,model\n" + "".join(f"MAKE{i},M{i}\n" for i in range(car_list._CLOSE_MATCH_NAMES + 1)))

    def refuse(*_, **__):
        raise AssertionError("a similarity search over every name")

    monkeypatch.setattr(difflib, "get_close_matches", refuse)
    with pytest.raises(rs.ArgumentError, match="no car"):
        resolve_vehicle(f"testcar:{path}:NOPE CAR")


@pytest.mark.parametrize("call, field", [
    (lambda: rs.optimize(300, start=123), "start"),
    (lambda: rs.optimize(300, out=5), "out"),
    (lambda: rs.grid(300, out=5), "out"),
    (lambda: rs.optimize(300, cycle=5), "cycle"),
    (lambda: rs.optimize(300, progress=5), "progress"),
    (lambda: rs.optimize(300, objectives="fuel_saved_pct:max"), "objectives"),
    (lambda: rs.optimize(300, objectives={"a": "max"}), "objectives"),
    (lambda: rs.optimize(300, params={"ratio_la": rs.Dimension(0.1, 1, count=-3)}), "ratio_la"),
    (lambda: rs.optimize(300, params={"ratio_la": rs.Dimension(values=("a", "b"))}), "ratio_la"),
    (lambda: rs.grid(300, params={"material": rs.Dimension(values=("music_wire_a228", "music_wire_a228"))}), "twice"),
    (lambda: rs.evaluate_design({"spring_type": ["torsion"]}), "spring_type"),
    (lambda: rs.test_car_vehicle(rs.test_cars().row(0, named=True), [1, 2]), "calibration"),
    (lambda: rs.test_car_vehicle({**rs.test_cars().row(0, named=True), "test_weight_lb": 10**400}), "test_weight_lb"),
    (lambda: rs.grid(300, cycle=rs.Cycle("x", np.array([0.0, 2.0, 1.0]), np.zeros(3), np.zeros(3))), "time"),
])
def test_api_mistakes_of_the_newer_surfaces_are_the_packages_errors(call, field):
    """Issue 31, case 18: TypeError, ValueError and OverflowError no more."""
    with pytest.raises(rs.RblaError, match=field):
        call()


def test_a_zero_width_range_with_a_count_is_one_level():
    """Issue 31, case 20: ``ratio_la=0.5:0.5:3`` made the same level three times."""
    _, d = rs.space.parse_param("ratio_la=0.5:0.5:3", rs.DEFAULT_SPACE)
    assert d.levels() == [0.5]


@pytest.mark.parametrize("alter", ["truncate", "rewrite", "remove_designs"])
@pytest.mark.slow
def test_readers_refuse_a_folder_whose_files_are_not_its_runs(tmp_path, alter):
    """Issue 31, case 12: a partial copy (a file cut short), a file rewritten with other
    columns or metadata, a file gone: report, plot and inspect refuse it in one line."""
    import polars as pl

    out = tmp_path / "o"
    rs.grid(2000, out=out, keep="feasible", **THESIS)
    pareto = out / "pareto.parquet"
    if alter == "truncate":
        pareto.write_bytes(pareto.read_bytes()[: pareto.stat().st_size // 2])
    elif alter == "rewrite":
        pl.read_parquet(pareto).drop("spring_type").write_parquet(pareto)
    else:
        (out / "designs.parquet").unlink()
    for args in (["report", str(out), "-o", str(tmp_path / "r.html")], ["plot", "pareto", str(out), "-o", str(tmp_path / "f.png")],
                 ["inspect", str(out), "--design-id", "0"]):
        r = cli(*args)
        assert r.returncode == 2 and str(out) in r.stderr and "Traceback" not in r.stderr, (args, r.stderr)
    assert not (tmp_path / "r.html").exists() and not (tmp_path / "f.png").exists()


def test_a_file_without_run_metadata_is_named():
    import tempfile
    from pathlib import Path

    import polars as pl

    path = Path(tempfile.mkdtemp()) / "x.parquet"
    pl.DataFrame({"a": [1]}).write_parquet(path)
    with pytest.raises(rs.ArgumentError, match="not a run's file"):
        rs.read_metadata(path)
    path.write_bytes(b"PAR1 not really")
    with pytest.raises(rs.ArgumentError, match="not a run's file"):
        rs.read_metadata(path)


@pytest.mark.slow
def test_json_lines_are_valid_json_and_plots_warn_of_nothing(tmp_path):
    """Issue 31, case 20: NaN and Infinity are not JSON; an empty front's picture and a
    name the font lacks say nothing on stderr of a run that succeeded."""
    import json

    out = tmp_path / "o"
    r = cli("grid", "--n", "300", "--param", "spring_type=compression", "--out", str(out), "--json")
    assert r.returncode == 0, r.stderr
    json.loads(r.stdout, parse_constant=lambda c: pytest.fail(f"{c} in --json"))
    r = cli("inspect", str(out), "--design-id", "0", "--json")
    assert r.returncode == 0, r.stderr
    json.loads(r.stdout, parse_constant=lambda c: pytest.fail(f"{c} in --json"))
    r = cli("plot", "pareto", str(out), "-o", str(tmp_path / "p.png"))
    assert r.returncode == 0 and "Warning" not in r.stderr, r.stderr
    car = tmp_path / "car.toml"
    car.write_text('preset = "midsize-sedan"\nname = "\\u4e2d\\u6587 \\U0001F697"\n')
    named = tmp_path / "named"
    assert cli("grid", "--n", "3000", "--vehicle", str(car), "--out", str(named), "--quiet").returncode == 0
    r = cli("plot", "pareto", str(named), "-o", str(tmp_path / "q.png"))
    assert r.returncode == 0 and "Warning" not in r.stderr, r.stderr


def test_the_shipped_designs_are_read_only_and_sizes_are_not_bools():
    with pytest.raises(TypeError):
        rs.THESIS_DESIGN["wire_d_m"] = 0.01  # type: ignore[index]
    with pytest.raises(TypeError):
        rs.DEFAULT_DESIGNS["torsion"]["wire_d_m"] = 0.01  # type: ignore[index]
    with pytest.raises(rs.ArgumentError, match="wire_d_m"):
        rs.evaluate_design({"spring_type": "torsion", "wire_d_m": True})


@pytest.mark.slow
def test_optimize_refuses_the_sweep_settings_of_a_spec(tmp_path):
    spec = tmp_path / "s.toml"
    spec.write_text('n = 5000\nmethod = "lhs"\n')
    r = cli("optimize", "--spec", str(spec), "--evals", "300", "--out", str(tmp_path / "o"))
    assert r.returncode == 2 and "method, n" in r.stderr and "Traceback" not in r.stderr


def _user_udds(tmp_path, name="udds.csv", scale=1.2):
    udds = rs.Cycle.builtin("udds")
    path = tmp_path / name
    path.write_text("time_s,speed_mps\n" + "".join(f"{t:g},{float(v) * scale!r}\n" for t, v in zip(udds.time_s, udds.speed_mps)))
    return path


@pytest.mark.slow
def test_a_run_over_a_user_trace_can_be_reported(tmp_path):
    """Issue 31, case 4: a run over mytrace.csv was refused by report ("unknown built-in
    cycle")."""
    out = tmp_path / "run"
    rs.grid(20_000, cycle=str(_user_udds(tmp_path, "mytrace.csv")), out=out, keep="pareto", **THESIS)
    r = cli("report", str(out), "-o", str(tmp_path / "r.html"))
    assert r.returncode == 0, r.stderr
    assert (tmp_path / "r.html").stat().st_size > 10_000


@pytest.mark.slow
def test_a_start_over_the_built_in_udds_is_evaluated_again_on_a_user_trace_of_that_name(tmp_path):
    """Issue 31, case 1: a user trace saved as udds.csv was taken for the built-in udds."""
    import polars as pl

    start = tmp_path / "start"
    rs.grid(20_000, out=start, keep="pareto", **THESIS)
    user = str(_user_udds(tmp_path))
    r = rs.optimize(500, start=start, cycle=user, seed=1, **THESIS)
    best = -np.inf
    for row in pl.read_parquet(start / "pareto.parquet").iter_rows(named=True):
        design = {k: row[k] for k in rs._core.spring_parameters(row["spring_type"])}
        again = rs.evaluate_design({"spring_type": row["spring_type"], **design}, cycle=user, model="thesis",
                                   vehicle="thesis-sedan")
        if again["feasible"]:
            best = max(best, again["mpg_gain_pct"])
    assert r.summary["best_start"]["mpg_gain_pct"] == best
