"""Calibration to a vehicle's own measurements (rbla_sweep.calibration.calibrate, `rbla-sweep
calibrate`): the Camry's traces within the issue's bounds, a synthetic trace's known
parameters found again, the same inputs giving the same file, and clear refusals."""

from __future__ import annotations

import json
import subprocess
import sys
from pathlib import Path

import numpy as np
import pytest

import rbla_sweep as rs
from rbla_sweep.calibration import calibrate as calibration
from rbla_sweep.calibration import measurements
from rbla_sweep.calibration.measurements import TRACE_CAR, read_trace, shipped_trace
from rbla_sweep.problem.vehicles import load_vehicle, resolve_vehicle

ROOT = Path(__file__).resolve().parent.parent
D3 = ROOT / "python" / "rbla_sweep" / "data" / "measured"
TRACE_FILES = [D3 / "61811012_hot_udds.csv", D3 / "61811013_hwfet_x2.csv"]


def _cli(*args: str, cwd: Path) -> subprocess.CompletedProcess:
    return subprocess.run([sys.executable, "-m", "rbla_sweep.cli.parser", *args], capture_output=True, text=True, cwd=cwd,
                          timeout=300)


def _synthetic(tmp_path: Path, vehicle: dict, name: str = "synthetic.csv", cycle: str = "udds", scale: float = 1.0,
               speed_scale: float = 1.0) -> Path:
    """A trace of ``vehicle`` burning what the model says on ``cycle``, as ANL D3 names
    its columns (the flow per sample the step's fuel over its length)."""
    c = rs.Cycle.builtin(cycle)
    step_j = rs.baseline(vehicle, c, per_step=True)["step_fuel_j"]
    j_per_cm3 = vehicle["fuel_kwh_per_gal"] * 3.6e6 / 3785.411784
    flow = np.r_[step_j / np.diff(c.time_s) / j_per_cm3, 0.0] * scale
    lines = ["Time[s],Eng_FuelFlow_Direct_DI[ccps],Dyno_Spd[mph]"]
    lines += [f"{float(t)!r},{float(q)!r},{float(v) * speed_scale / 0.44704!r}" for t, q, v in zip(c.time_s, flow, c.speed_mps)]
    p = tmp_path / name
    p.write_text("\n".join(lines) + "\n")
    return p


def test_the_camry_is_within_the_issue_bounds_on_its_own_traces():
    c = rs.calibrate(TRACE_CAR, traces=[shipped_trace("hot_udds"), shipped_trace("hwfet_x2")])
    by = {m["name"]: m for m in c.measurements}
    assert set(by) == {"hot_udds", "hwfet_x2"}
    for m in by.values():
        assert m["start_error_pct"] > 5  # the fleet's calibration: the car too thirsty
        assert abs(m["error_pct"]) < 3  # fitted on both
        assert abs(m["left_out_error_pct"]) < 5  # predicted by a fit on the other alone
    assert c.vehicle["friction_mep_pa"] < c.start["friction_mep_pa"]
    for m in by.values():  # the curve counts too: its windows closer after the fit
        assert 0 < m["curve_rms_pct"] < m["start_curve_rms_pct"]


def test_a_synthetic_trace_gives_back_its_vehicle(tmp_path):
    car = resolve_vehicle(TRACE_CAR)
    truth = {**car, "friction_mep_pa": 95e3}
    c = rs.calibrate(TRACE_CAR, traces=[_synthetic(tmp_path, truth)])
    assert abs(c.measurements[0]["start_error_pct"]) > 5
    assert abs(c.measurements[0]["error_pct"]) < 0.5
    fitted = c.vehicle["friction_mep_pa"]
    assert abs(fitted - 95e3) < 0.5 * abs(car["friction_mep_pa"] - 95e3)  # moved most of the way to the truth
    assert "left_out_error_pct" not in c.measurements[0]  # one trace: nothing to leave out


@pytest.mark.slow
def test_a_value_pinned_at_its_bound_is_flagged(tmp_path):
    car = resolve_vehicle(TRACE_CAR)
    truth = {**car, "friction_mep_pa": 20e3, "accessory_w": 150.0}  # both below their physical ranges
    c = rs.calibrate(TRACE_CAR, traces=[_synthetic(tmp_path, truth)], prior=0.0)
    pinned = {p["name"]: p["at_bound"] for p in c.parameters}
    assert pinned["friction_mep_pa"] == "lower"
    assert pinned["marginal_efficiency"] in (None, "upper")
    r = _cli("calibrate", "--vehicle", TRACE_CAR, "--trace", str(tmp_path / "synthetic.csv"), "--prior", "0",
             "--out", "car.toml", cwd=tmp_path)
    assert r.returncode == 0, r.stderr
    assert "pinned at its lower bound" in next(x for x in r.stdout.splitlines() if "friction_mep_pa" in x)


@pytest.mark.slow
def test_the_file_is_the_same_bytes_each_time_and_reads_back_as_the_vehicle(tmp_path):
    args = ["calibrate", "--vehicle", TRACE_CAR, "--trace", str(TRACE_FILES[0]), "--trace", str(TRACE_FILES[1]), "--quiet"]
    r1 = _cli(*args, "--out", "a.toml", cwd=tmp_path)
    r2 = _cli(*args, "--out", "b.toml", cwd=tmp_path)
    assert r1.returncode == 0 and r2.returncode == 0, r1.stderr + r2.stderr
    assert r1.stdout == "" and r2.stdout == ""
    a, b = (tmp_path / "a.toml").read_bytes(), (tmp_path / "b.toml").read_bytes()
    assert a == b
    text = a.decode()
    assert "\n[road_load]\n" in text and "\n[engine]\n" in text and "\n[transmission]\n" in text  # grouped
    assert "\nidle_rpm" not in text.split("\n[", 1)[0]  # no engine key among the vehicle's own
    v = load_vehicle(tmp_path / "a.toml")
    record = v["calibration"]
    assert [d["sha256"] for d in record["data"]] == [
        __import__("hashlib").sha256(f.read_bytes()).hexdigest() for f in TRACE_FILES]
    assert set(record["parameters"]) >= {"friction_mep_pa", "accessory_w"}
    fitted = rs.calibrate(TRACE_CAR, traces=TRACE_FILES, left_out=False).vehicle
    for cycle in ("udds", "hwfet"):
        assert rs.baseline(tmp_path / "a.toml", cycle)["fuel_j"] == rs.baseline(fitted, cycle)["fuel_j"]
    # a run takes it wherever a vehicle goes, and records it
    g = rs.grid(2e3, vehicle=str(tmp_path / "a.toml"), keep="pareto", fatigue=False)
    assert g.summary["designs"] > 0
    r = _cli("grid", "--n", "2e3", "--vehicle", "a.toml", "--quiet", "--out", "run", cwd=tmp_path)
    assert r.returncode == 0, r.stderr
    assert (tmp_path / "run" / "complete.json").exists()


def test_column_roles_and_units_are_read_as_given(tmp_path):
    d3 = read_trace(TRACE_FILES[0])
    t, q, mph = np.loadtxt(TRACE_FILES[0], delimiter=",", skiprows=1).T
    f = tmp_path / "own.csv"
    rows = "\n".join(f"{float(a)!r},{float(v) * 1.609344!r},{float(x) * measurements.GASOLINE_G_PER_CM3!r}"
                     for a, v, x in zip(t, mph, q))
    f.write_text("t,v,m\n" + rows + "\n")
    own = read_trace(f, columns="t=time_s,v=speed_kmh,m=fuel_gps")
    assert own.step_fuel_cm3.sum() == pytest.approx(d3.step_fuel_cm3.sum(), rel=1e-9)
    assert own.cycle.distance_m == pytest.approx(d3.cycle.distance_m, rel=1e-9)
    assert own.source["columns"] == {"m": "fuel_gps", "t": "time_s", "v": "speed_kmh"}
    assert read_trace(f, columns={"t": "time_s", "v": "speed_kmh", "m": "fuel_gps"}).source == own.source


@pytest.mark.parametrize("text, columns, match", [
    ("Time[s],Dyno_Spd[mph]\n0,0\n1,2\n2,0\n", None, "no fuel flow column"),
    ("t,v,q\n0,0,0.1\n1,2,0.2\n2,0,0.1\n", "t=time_s,v=speed_mph", "no fuel flow column"),
    ("t,v,q\n0,0,0.1\n1,2,0.2\n2,0,0.1\n", "t=time_s,v=speed_mph,q=fuel_ccps,x=speed_kmh", "no column 'x'"),
    ("t,v,q\n0,0,0.1\n1,2,0.2\n2,0,0.1\n", "t=time_s,v=speed_mph,q=fuel_litres", "role 'fuel_litres'"),
    ("t,v,q\n0,0,0.1\n1,2,-0.2\n2,0,0.1\n", "t=time_s,v=speed_mph,q=fuel_ccps", "negative"),
    ("t,v,q\n0,0,0.1\n1,2,abc\n2,0,0.1\n", "t=time_s,v=speed_mph,q=fuel_ccps", "not numbers"),
    ("t,v,q\n0,0,0\n1,2,0\n2,0,0\n", "t=time_s,v=speed_mph,q=fuel_ccps", "no fuel"),
    ("", None, "trace"),
])
def test_a_bad_trace_is_refused_by_name(tmp_path, text, columns, match):
    f = tmp_path / "bad.csv"
    f.write_text(text)
    with pytest.raises(rs.ArgumentError, match=match):
        read_trace(f, columns)


def test_data_that_does_not_fit_the_vehicle_is_refused(tmp_path):
    car = resolve_vehicle(TRACE_CAR)
    fast = _synthetic(tmp_path, car, "fast.csv", speed_scale=3.0)  # km/h read as mph, and worse
    with pytest.raises(rs.ArgumentError, match="cannot follow it for .* of its time"):
        rs.calibrate(TRACE_CAR, traces=[fast])
    litres = _synthetic(tmp_path, car, "units.csv", scale=1000.0)  # a flow in mm³/s given as cm³/s
    with pytest.raises(rs.ArgumentError, match="check the units"):
        rs.calibrate(TRACE_CAR, traces=[litres])
    twice = _synthetic(tmp_path, car, "twice.csv")
    with pytest.raises(rs.ArgumentError, match="given twice"):
        rs.calibrate(TRACE_CAR, traces=[twice, twice])


def test_a_fit_that_does_not_converge_says_so(tmp_path, monkeypatch):
    monkeypatch.setattr(calibration, "MAX_EVALUATIONS_PER_PARAMETER", 0.1)
    truth = {**resolve_vehicle(TRACE_CAR), "friction_mep_pa": 95e3}
    with pytest.raises(rs.ArgumentError, match="did not converge in"):
        rs.calibrate(TRACE_CAR, traces=[_synthetic(tmp_path, truth)])


def test_test_figures_are_fitted_and_refused_where_they_are_not_a_test_cars():
    c = rs.calibrate("testcar:520", figures=True)
    assert [m["name"] for m in c.measurements] == ["bag1", "bag2", "bag3", "hwfet"]  # the row has no US06
    before = sum(m["start_error_pct"] ** 2 for m in c.measurements)
    assert sum(m["error_pct"] ** 2 for m in c.measurements) < 0.5 * before
    assert all("left_out_error_pct" in m for m in c.measurements)
    assert c.prior == calibration.PRIOR["figure"]
    assert any(p["name"] == "cold_friction_factor" for p in c.parameters)  # bag 1 starts cold
    warm = rs.calibrate("testcar:520", figures=["bag2", "hwfet"], left_out=False)
    assert not any(p["name"] == "cold_friction_factor" for p in warm.parameters)
    with pytest.raises(rs.ArgumentError, match="has no us06 figure"):
        rs.calibrate("testcar:520", figures=["us06"])
    with pytest.raises(rs.ArgumentError, match="'bag4' is not a test figure"):
        rs.calibrate("testcar:520", figures=["bag4"])
    with pytest.raises(rs.ArgumentError, match="test car's"):
        rs.calibrate("midsize-sedan", figures=True)
    with pytest.raises(rs.ArgumentError, match="nothing to fit"):
        rs.calibrate("midsize-sedan")
    with pytest.raises(rs.ArgumentError, match="prior"):
        rs.calibrate("testcar:520", figures=True, prior=-1)


@pytest.mark.slow
def test_the_command_line_refuses_bad_input_with_status_2(tmp_path):
    for args, match in [
        (["--vehicle", "midsize-sedan"], "nothing to fit"),
        (["--vehicle", "testcar:520", "--figures", "bag1"], "--from-test-car"),
        (["--vehicle", "testcar:520", "--from-test-car", "--figures", ","], "--figures: empty"),
        (["--vehicle", "testcar:520", "--from-test-car", "--trace", str(TRACE_FILES[0])], "not both"),
        (["--trace", str(TRACE_FILES[0]), "--out", "car.json"], "must end in .toml"),
        (["--trace", str(TRACE_FILES[0]), "--out", "missing/car.toml"], "does not exist"),
        (["--trace", str(tmp_path / "missing.csv")], "missing.csv"),
        (["--trace", str(TRACE_FILES[0]), "--prior", "x"], "--prior"),
        (["--trace", str(TRACE_FILES[0]), "--columns", "Time[s]"], "FILE_COLUMN=ROLE (got 'Time[s]')"),
    ]:
        r = _cli("calibrate", *args, cwd=tmp_path)
        assert r.returncode == 2, (args, r.stderr)
        assert match in r.stderr and "Traceback" not in r.stderr, (args, r.stderr)
    assert not list(tmp_path.glob("*.toml"))  # nothing written on a refusal


@pytest.mark.slow
def test_json_and_compare(tmp_path):
    r = _cli("calibrate", "--vehicle", "testcar:520", "--from-test-car", "--figures", "bag2,hwfet", "--json",
             "--compare", "--n", "1e6", "--out", "car.toml", cwd=tmp_path)
    assert r.returncode == 0, r.stderr
    s = json.loads(r.stdout)
    assert [m["name"] for m in s["measurements"]] == ["bag2", "hwfet"]
    assert s["out"] == "car.toml" and (tmp_path / "car.toml").exists()
    for label in ("fleet", "own"):
        picked = s["compare"][label]
        assert picked["design"]["spring_type"] in rs.SPRING_TYPES
        assert set(picked) == {"design", "fuel_saved_pct_fleet", "fuel_saved_pct_own"}


def test_a_vehicle_files_calibration_must_be_a_table(tmp_path):
    f = tmp_path / "car.toml"
    f.write_text('preset = "midsize-sedan"\ncalibration = 3\n')
    with pytest.raises(rs.ArgumentError, match="vehicle.calibration: must be a table"):
        load_vehicle(f)


@pytest.mark.slow
def test_the_test_figure_route_over_the_shipped_cars_meets_the_issue_bounds():
    r = subprocess.run([sys.executable, str(ROOT / "examples" / "calibrate_test_cars.py")], capture_output=True,
                       text=True, timeout=600)
    assert r.returncode == 0, r.stderr
    lines = r.stdout.splitlines()
    assert lines[0].startswith("115 cars")
    own = next(x for x in lines if "its own calibration" in x).split()
    median, p90 = float(own[own.index("|error|") + 1]), float(own[own.index("percentile") + 1])
    worse = float(next(x for x in lines if "worse than" in x).split()[-5])
    assert median <= 3.0 and p90 <= 7.0 and worse <= 5.0, r.stdout


def test_a_hostile_trace_name_is_printed_as_text(tmp_path):
    name = "trace\x1b[31mred.csv"
    f = _synthetic(tmp_path, {**resolve_vehicle(TRACE_CAR), "friction_mep_pa": 95e3}, name)
    r = _cli("calibrate", "--vehicle", TRACE_CAR, "--trace", str(f), "--out", "car.toml", cwd=tmp_path)
    assert r.returncode == 0, r.stderr
    assert "\x1b" not in r.stdout and "trace\\x1b[31mred" in r.stdout
