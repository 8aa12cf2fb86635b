"""Fleets, calibration and the sized space given careless input: arguments checked before a
folder is taken, the objective's sense wherever a best is taken, a vehicle's own limits
held the same by every command."""

from __future__ import annotations

import json
from pathlib import Path

import polars as pl
import pytest

import rbla_sweep as rs

from command import cli, refused

MASS_FIRST = [("rbla_mass_kg", "min"), ("fuel_saved_pct", "max")]


def _finished(folder) -> dict[str, float]:
    """Each file of a finished run folder with when it was written: what a refused run
    must leave as it was."""
    return {str(p.relative_to(folder)): p.stat().st_mtime_ns for p in sorted(folder.rglob("*"))}


@pytest.fixture(scope="module")
def mass_first(tmp_path_factory):
    out = tmp_path_factory.mktemp("fleet") / "f"
    r = rs.fleet("midsize-sedan,city-bus", evals=3000, objectives=MASS_FIRST, out=out)
    return out, r


def test_a_fleet_whose_first_objective_is_a_min_one_spreads_its_lightest_saving_design(mass_first):
    """F01: the row's design is the first objective's best in its sense among the designs
    that save; the knee and the summary rank by the saving, not by the mass."""
    out, r = mass_first
    for row, front in zip(r.table.iter_rows(named=True), r.fronts.partition_by("vehicle_index", maintain_order=True)):
        saving = front.filter(pl.col("fuel_saved_pct") > 0)
        assert saving.height > 0
        assert row["objective"] == "rbla_mass_kg" and row["sense"] == "min" and row["saving"] == "fuel_saved_pct"
        assert row["rbla_mass_kg"] == pytest.approx(saving["rbla_mass_kg"].min())
        knee = (saving["fuel_saved_pct"] / saving["rbla_mass_kg"]).max()
        assert row["knee_saved_per_kg"] == pytest.approx(knee) and row["knee_saved_per_kg"] != 1.0
    best = r.summary["gain_most"]
    assert r.summary["saving"] == "fuel_saved_pct" and [b["fuel_saved_pct"] for b in best] == sorted(
        (b["fuel_saved_pct"] for b in best), reverse=True)


def test_a_mass_first_fleet_prints_reports_and_plots(mass_first, tmp_path):
    """F14, F15: its summary prints and its report is written."""
    out, _ = mass_first
    r = cli("report", str(out), "-o", str(tmp_path / "r.html"))
    assert r.returncode == 0, r.stderr
    assert rs.fleet_figure(out).axes[0].get_ylabel()


@pytest.mark.slow
def test_a_fleet_where_no_vehicle_saves_has_its_columns_null(tmp_path):
    """F13, F24: the design's columns are there, null, and report and plot fleet (by
    spring type) still run."""
    out = tmp_path / "f"
    # steel ropes, which last only on drums larger than any these cars' stores need
    r = cli("fleet", "--vehicles", "midsize-sedan,thesis-sedan", "--evals", "300", "--param",
            "rope_material=steel_6x36_iwrc", "--out", str(out))
    assert r.returncode == 0, r.stderr
    table = pl.read_parquet(out / "fleet.parquet")
    assert table["fuel_saved_pct"].null_count() == table.height  # the case: nothing saves
    for col, kind in [("spring_type", pl.String), ("material", pl.String), ("rbla_mass_kg", pl.Float64),
                      ("recovered_share", pl.Float64), ("fuel_saved_pct", pl.Float64), ("make", pl.String)]:
        assert table.schema[col] == kind, col
    assert cli("report", str(out), "-o", str(tmp_path / "r.html")).returncode == 0
    assert cli("plot", "fleet", str(out), "--color", "spring_type", "-o", str(tmp_path / "p.png")).returncode == 0


def test_vehicles_named_in_a_fleet_say_who_they_are():
    """F23: a preset named keeps its class; a measured car its make, model, class and mpg."""
    from rbla_sweep.search.fleet import members

    ms, _ = members("midsize-sedan,city-bus,testcar:520")
    assert [m.vehicle_class for m in ms[:2]] == ["light-duty", "heavy-duty"]
    car = ms[2]
    assert car.make == "TOYOTA" and car.model and car.vehicle_class and car.measured_udds_mpg > 0


@pytest.fixture(scope="module")
def finished_kinds(tmp_path_factory):
    """A finished folder of each kind: a sweep's, a search's, a fleet's."""
    root = tmp_path_factory.mktemp("kinds")
    for kind, args in [("sweep", ["grid", "--n", "2000"]), ("optimize", ["optimize", "--evals", "1000"]),
                       ("fleet", ["fleet", "--vehicles", "midsize-sedan", "--evals", "300"])]:
        assert cli(*args, "--out", str(root / kind), "--quiet").returncode == 0
    return root


RATIO = ["--param", "ratio_la=1e-300:1e300"]  # F12: outside what the model computes
# F07: the vehicle's own axle larger than its wheel allows (AX: a vehicle TOML saying so)
REFUSALS = [(run + extra, fragment) for run in (["grid", "--n", "2000"], ["sample", "--n", "2000"], ["optimize", "--evals", "2000"])
            for extra, fragment in ((RATIO, "--param ratio_la"), (["--vehicle", "AX"], "vehicle.min_axle_gear_m"))] + [
    (["fleet", "--vehicles", "midsize-sedan", "--evals", "300", *RATIO], "--param ratio_la"),
    (["fleet", "--vehicles", "AX", "--evals", "300"], "vehicle.min_axle_gear_m")]


@pytest.mark.parametrize("kind", ["sweep", "optimize", "fleet"])
@pytest.mark.parametrize("args, fragment", REFUSALS)
@pytest.mark.slow
def test_a_refused_run_leaves_a_finished_folder_as_it_was(tmp_path, finished_kinds, kind, args, fragment):
    """F12, F07, F10: refused before the folder is taken, naming what the user gave, over
    a finished folder of each kind (asked to overwrite it)."""
    import shutil

    axle = tmp_path / "ax.toml"
    axle.write_text('preset = "midsize-sedan"\nname = "ax"\nmin_axle_gear_m = 10\n')
    out = tmp_path / "fin"
    shutil.copytree(finished_kinds / kind, out)
    before = _finished(out)
    r = cli(*[str(axle) if a == "AX" else a for a in args], "--out", str(out), "--overwrite", "--quiet")
    refused(r, fragment)
    assert _finished(out) == before


@pytest.mark.parametrize("args, fragment", [
    (["--param", "ratio_la=1e-300:1e300"], "--param ratio_la"),
    (["--param", "spring_type=torsion", "--param", "material=music_wire_a228", "--param", "n_springs=2",
      "--param", "wire_d_m=0.005", "--param", "spring_index=8", "--param", "active_coils=20",
      "--param", "axle_gear_rb_m=0.1", "--param", "axle_gear_la_m=0.1", "--param", "ratio_rb=2",
      "--param", "ratio_la=2"], "every dimension is fixed"),
])
@pytest.mark.parametrize("command", [["optimize", "--evals", "2000"], ["fleet", "--vehicles", "midsize-sedan", "--evals", "300"]])
@pytest.mark.slow
def test_a_refused_search_leaves_a_finished_folder_as_it_was(tmp_path, command, args, fragment):
    """F10: a search's arguments are checked before the folder is taken (a fleet's for
    every vehicle)."""
    out = tmp_path / "fin"
    assert cli(*command, "--out", str(out), "--quiet").returncode == 0
    before = _finished(out)
    refused(cli(*command, *args, "--out", str(out), "--quiet"), fragment)
    assert _finished(out) == before


def test_a_package_shorter_than_the_shortest_cord_sizes_the_cords_to_it(tmp_path):
    """F11: grid and optimize agree on a short package: cords as long as it holds."""
    p = rs.problem(vehicle={"preset": "midsize-sedan", "package_length_m": 0.05})
    cords = p.type_spaces()["elastomer"]["cord_length_m"]
    assert cords.lo <= cords.hi == 0.05
    r = rs.optimize(2000, problem=p, fatigue=False)
    assert r.summary["evaluations"] <= 2000


def test_the_bounds_advice_never_asks_for_less_than_one_of_a_count():
    """F26: a count at one is at its own floor, not the space's; widened, a count stays
    whole and at least one."""
    from rbla_sweep.space.bounds import Edge

    one = Edge(1, 3966, log=True, integer=True)
    assert one.side(1) is None and one.side(3966) == "upper"
    assert Edge(3, 40, integer=True).widened("lower") == (1, 40)
    assert Edge(1, 8, integer=True).widened("upper") == (1, 16)


def test_fleet_summary_json_names_the_saving(mass_first):
    out, _ = mass_first
    summary = rs.read_metadata(out / "fleet.parquet", "summary")
    assert summary["objective"] == ["rbla_mass_kg", "min"] and summary["saving"] == "fuel_saved_pct"
    json.dumps(summary)


def _trace(path, scale):
    udds = rs.Cycle.builtin("udds")
    path.write_text("time_s,speed_mps\n" + "".join(f"{t:g},{float(v) * scale!r}\n" for t, v in zip(udds.time_s, udds.speed_mps)))


def test_a_fleet_resume_keys_on_the_trace_not_its_path(tmp_path):
    """F02: a cycle file changed between runs is searched again, not resumed."""
    trace, out = tmp_path / "mine.csv", tmp_path / "f"
    _trace(trace, 1.0)
    first = rs.fleet("midsize-sedan", evals=300, cycle=str(trace), out=out)
    _trace(trace, 0.5)
    again = rs.fleet("midsize-sedan", evals=300, cycle=str(trace), out=out, resume=True)
    afresh = rs.fleet("midsize-sedan", evals=300, cycle=str(trace))
    assert again.table["baseline_mpg"][0] != first.table["baseline_mpg"][0]
    assert again.fronts.drop("vehicle_index", "vehicle").equals(afresh.fronts.drop("vehicle_index", "vehicle"))


def test_a_fleet_resume_searches_again_a_front_that_lost_a_column(tmp_path):
    """F18: a front whose key is right but whose columns are not is searched again."""
    out = tmp_path / "f"
    first = rs.fleet("midsize-sedan", evals=300, out=out)
    front = out / "fronts" / "vehicle-000000.parquet"
    meta = rs.io.files.read_metadata(front)
    rs.io.files.write_parquet(front, pl.read_parquet(front).drop("rbla_mass_kg"), rs.io.files.file_metadata(meta))
    again = rs.fleet("midsize-sedan", evals=300, out=out, resume=True)
    assert again.table.drop("vehicle_index").equals(first.table.drop("vehicle_index"))


# calibration: inputs held to physics

CAMRY = "testcar:520"
D3 = Path(rs.__file__).parent / "data" / "measured" / "61811012_hot_udds.csv"


def _camry_csv(tmp_path, name, speed, fuel, extra=None):
    """The Camry's shipped hot UDDS under other column names, its speed in m/s (and with
    ``extra``, a second fuel column of a quarter the first's flow)."""
    d = pl.read_csv(D3)
    q = d["Eng_FuelFlow_Direct_DI[ccps]"]
    out = pl.DataFrame({"t": d["Time[s]"], speed: d["Dyno_Spd[mph]"] * 0.44704, fuel: q,
                        **({extra: 0.25 * q} if extra else {})})
    out.write_csv(tmp_path / name)
    return tmp_path / name


@pytest.mark.parametrize("unit", ["speed_kmh", "speed_mph"])
def test_a_trace_whose_speed_is_mapped_in_the_wrong_unit_is_refused(tmp_path, unit):
    """F04: m/s read as km/h or mph: refused, naming the unit it fits in."""
    path = _camry_csv(tmp_path, "ms.csv", "v", "f")
    with pytest.raises(rs.ArgumentError, match="read as speed_mps.*--columns NAME=speed_mps") as e:
        rs.calibrate(CAMRY, traces=[path], columns={"t": "time_s", "v": unit, "f": "fuel_ccps"})
    assert str(path) in str(e.value)  # F28: the path as given
    c = rs.calibrate(CAMRY, traces=[path], columns={"t": "time_s", "v": "speed_mps", "f": "fuel_ccps"}, left_out=False)
    assert abs(c.measurements[0]["error_pct"]) < 5


def test_columns_named_as_their_roles_are_taken_and_every_fuel_column_summed(tmp_path):
    """F05: two fuel flows (a dual-injection engine's direct and port) are summed."""
    one = rs.calibration.measurements.read_trace(_camry_csv(tmp_path, "one.csv", "speed_mps", "fuel_ccps"),
                                     {"t": "time_s"})
    two = rs.calibration.measurements.read_trace(_camry_csv(tmp_path, "two.csv", "speed_mps", "Eng_FuelFlow_Direct_DI[ccps]",
                                                extra="Eng_FuelFlow_Port[ccps]"), {"t": "time_s"})
    assert two.step_fuel_cm3.sum() == pytest.approx(1.25 * one.step_fuel_cm3.sum())


def test_a_column_given_two_roles_is_refused():
    """F25."""
    with pytest.raises(rs.ArgumentError, match="'spd' is given two roles"):
        rs.calibration.measurements.parse_columns("t=time_s,spd=speed_mps,spd=speed_kmh")


def test_figures_in_other_units_or_implausible_are_refused(tmp_path):
    """F03: a car's figures in L/100 km (or 1e-300) are refused, not fitted."""
    from rbla_sweep.problem.car_list import test_cars

    cols = ["ftp_bag1_mpg", "ftp_bag2_mpg", "ftp_bag3_mpg", "hwfet_mpg", "us06_mpg"]
    row = test_cars()[520]
    row.with_columns((235.215 / pl.col(c)).alias(c) for c in cols).write_csv(tmp_path / "l.csv")
    row.with_columns(pl.lit(1e-300).alias(c) for c in cols).write_csv(tmp_path / "t.csv")
    with pytest.raises(rs.ArgumentError, match="read as L/100 km"):
        rs.calibrate(f"testcar:{tmp_path / 'l.csv'}:0", figures=True)
    with pytest.raises(rs.ArgumentError, match="check that it is the car's mpg"):
        rs.calibrate(f"testcar:{tmp_path / 't.csv'}:0", figures=True)


def test_a_trace_that_never_moves_and_a_huge_prior_are_refused(tmp_path):
    """F16, F17."""
    still = tmp_path / "still.csv"
    still.write_text("time_s,speed_mps,fuel_gps\n0,0,0\n1,0,0.004\n2,0,0.004\n")
    with pytest.raises(rs.ArgumentError, match="never moves"):
        rs.calibrate(CAMRY, traces=[still])
    with pytest.raises(rs.ArgumentError, match="prior: must be a number from 0 to 1000"):
        rs.calibrate(CAMRY, figures=True, prior=1e200)


def test_a_vehicle_name_cannot_add_keys_to_its_toml(tmp_path):
    """F06: the name is a TOML string, whatever it holds; the file reads back whole."""
    import dataclasses

    c = rs.calibrate(CAMRY, figures=["bag2", "hwfet"], left_out=False)
    evil = dataclasses.replace(c, vehicle={**c.vehicle, "name": 'x\nduty_cycles = ["manhattan"]\nmax_rbla_mass_kg = 0.001'})
    p = evil.write(tmp_path / "evil.toml")
    v = rs.problem(vehicle=str(p))
    assert v.names == ["udds"] and v.vehicle["max_rbla_mass_kg"] is None and "\n" in v.vehicle["name"]


@pytest.mark.parametrize("call, field", [
    (lambda: rs.fleet(5, evals=300), "vehicles"),
    (lambda: rs.calibrate(CAMRY, traces=[5]), "trace"),
    (lambda: rs.calibrate(CAMRY, traces="/x/udds.csv"), "traces: a list"),
    (lambda: rs.calibrate(CAMRY, figures="bag1"), "figures: a list"),
    (lambda: rs.problem(safety_factor="2"), "safety_factor"),
])
def test_api_kinds_are_checked(call, field):
    """F19, F29: a wrong kind is the package's error; a string is never a list."""
    with pytest.raises(rs.ArgumentError, match=field):
        call()


def test_a_problems_vehicle_cannot_change_under_it():
    """F09: the vehicle a problem's context and metadata are built from is read-only."""
    p = rs.problem()
    with pytest.raises(rs.ArgumentError, match="read-only"):
        p.vehicle["mass_kg"] = 5000
    assert rs.problem(vehicle={**p.vehicle, "mass_kg": 1700.0}).vehicle["mass_kg"] == 1700.0


# one physics of what a vehicle can do

def test_a_cycle_the_vehicle_cannot_follow_is_reported_the_same_by_every_command(tmp_path):
    """F08: the refuse truck on orange_county_refuse asks more than its engine gives for a
    share of the time: grid, optimize and fleet say so alike; calibrate fits the model's
    own trace of it (a brief excess), and refuses a trace beyond it much of the time."""
    p = rs.problem(vehicle="refuse-truck", cycle="orange_county_refuse")
    short = p.cannot_follow["orange_county_refuse"]
    assert 0 < short["share"] < 0.05 and short["asked_w"] > short["gives_w"]
    g = rs.grid(3000, problem=p, fatigue=False)
    o = rs.optimize(1000, problem=p, fatigue=False)
    assert g.summary["cannot_follow"] == o.summary["cannot_follow"] == p.cannot_follow
    f = rs.fleet(["refuse-truck"], evals=300, cycle="orange_county_refuse")
    assert f.table["cannot_follow_share"][0] == pytest.approx(short["share"])
    r = cli("grid", "--n", "3000", "--vehicle", "refuse-truck", "--cycle", "orange_county_refuse", "--out", str(tmp_path / "g"))
    assert r.returncode == 0 and "cannot follow orange_county_refuse" in " ".join((r.stdout + r.stderr).split())
    assert not rs.problem(vehicle="midsize-sedan").cannot_follow


def test_fleet_refuses_vehicle_singular_and_no_option_is_a_prefix():
    """F27: --vehicle is refused by fleet, not taken for --vehicles; --veh is not --vehicle."""
    refused(cli("fleet", "--vehicles", "presets", "--vehicle", "city-bus", "--evals", "300"), "--vehicles")
    refused(cli("grid", "--n", "2000", "--veh", "city-bus"), "unrecognized arguments: --veh")


def test_report_on_a_stopped_run_says_it_did_not_finish(tmp_path):
    """F31."""
    (tmp_path / "f" / "fronts").mkdir(parents=True)
    refused(cli("report", str(tmp_path / "f"), "-o", str(tmp_path / "r.html")), "not a finished run")


def test_a_stopped_fleet_stops_the_searches_on_its_threads(monkeypatch):
    """F21: only the main thread sees Ctrl-C; a fleet stopped there stops the searches its
    pool runs at their next call into the core, so leaving the pool does not wait for them."""
    import importlib
    import threading

    import numpy as np

    from rbla_sweep import _core
    from rbla_sweep.space.dimensions import code, resolve_spaces

    p = rs.problem()
    space = resolve_spaces(None, p.type_spaces())["extension"]
    row = np.array([[code(k, d.levels(1)[0]) for k, d in space.items()]])
    started, ended = threading.Event(), {}

    def search(problem, _search):
        if problem is first:  # stopped as Ctrl-C stops the main thread, once the other runs
            started.wait()
            raise KeyboardInterrupt
        started.set()
        for calls in range(200_000):  # a long search, calling the core over and over
            try:
                _core.search_batch([("extension", row)], p.context, [])
            except KeyboardInterrupt:
                ended["calls"] = calls
                return pl.DataFrame()
        return pl.DataFrame()

    first, second = rs.problem(), rs.problem()
    fleet_module = importlib.import_module("rbla_sweep.search.fleet")  # rs.fleet is the function
    monkeypatch.setattr(fleet_module, "_front", search)
    members = [(fleet_module.Member(i, q.vehicle), q, "key") for i, q in enumerate((first, second))]
    with pytest.raises(KeyboardInterrupt):
        list(fleet_module._searched(members, (), None))
    assert "calls" in ended  # stopped by the core, not run to its end
    _core.search_batch([("extension", row)], p.context, [])  # and the core runs again after


def test_a_write_cut_short_by_a_file_size_limit_is_named(tmp_path):
    """R1: a limit on file size (ulimit -f) is a failed write of the file it cut, exit 2,
    nothing left behind."""
    import resource
    import subprocess
    import sys

    def limit():
        resource.setrlimit(resource.RLIMIT_FSIZE, (20 * 1024, 20 * 1024))

    r = subprocess.run([sys.executable, "-m", "rbla_sweep.cli.parser", "optimize", "--evals", "2000", "--out", "o", "--quiet"],
                       cwd=tmp_path, capture_output=True, text=True, preexec_fn=limit, timeout=600)
    refused(r, "cannot write o/optimized.parquet: File too large")
    assert sorted(p.name for p in (tmp_path / "o").iterdir()) == []


def test_a_material_only_the_sized_space_offers_is_refused_in_the_thesis_space():
    """F30."""
    with pytest.raises(rs.ArgumentError, match="--space sized"):
        rs.grid(2000, space="thesis", params={"material": rs.Dimension(values=("hot_coiled_51crv4",))})
