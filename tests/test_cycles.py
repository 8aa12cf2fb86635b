"""Built-in cycles against PROVENANCE.md, and user CSV files."""

from __future__ import annotations

import hashlib
from importlib import resources

import numpy as np
import pytest

import rbla_sweep as rs

# (samples, duration s, distance km, braking KE J/kg, stops) from PROVENANCE.md
PUBLISHED = {
    "udds": (1370, 1369, 11.990, 2098.4, 17),
    "ftp75": (1875, 1874, 17.769, 3090.8, 22),
    "hwfet": (766, 765, 16.507, 1164.9, 1),
    "us06": (601, 600, 12.888, 2711.7, 5),
    "sc03": (601, 600, 5.761, 1187.5, 6),
    "nycc": (599, 598, 1.898, 585.7, 18),
    "la92": (1436, 1435, 15.797, 3583.0, 16),
    "wltc_class3b": (1801, 1800, 23.266, 3578.2, 8),
    "nedc": (1181, 1180, 11.013, 1226.7, 13),
}


# heavy_duty/PROVENANCE.md: (samples, step s, distance km, stops, braking KE J/kg/km, SHA-256 prefix)
HEAVY = {
    "cbd_bus": (575, 1.0, 3.23, 14, 173, "ef41fc8959142877"),
    "cshvr": (1781, 1.0, 10.81, 18, 170, "36c833ab0e20acd3"),
    "hhddt_cruise": (20831, 0.1, 37.13, 6, 43, "8da3d29d58b57e0a"),
    "manhattan": (1090, 1.0, 3.32, 20, 282, "3719ed7439c00854"),
    "new_york_bus": (601, 1.0, 0.99, 11, 381, "87ed146fa8ac7f3d"),
    "ny_garbage_truck": (586, 1.0, 0.61, 9, 145, "7ebf3a6c93bea96e"),
    "nyc_composite": (1030, 1.0, 4.03, 19, 235, "57291ec3d7e258b5"),
    "orange_county_bus": (1910, 1.0, 10.53, 31, 218, "e4d3efa121ff9739"),
    "orange_county_refuse": (11622, 0.1, 4.30, 9, 183, "fdafdfc343399c54"),
    "udds_hdv": (1061, 1.0, 8.94, 14, 137, "ed631d8fbf35f7f5"),
    "william_h_martin_refuse": (15831, 0.1, 9.93, 21, 172, "b767a4c4a244f07c"),
}


def test_all_cycles_shipped():
    assert rs.cycles() == sorted([*PUBLISHED, *HEAVY])


def test_heavy_duty_cycles_against_their_provenance():
    """Each heavy-duty trace as its PROVENANCE.md (shipped in the package) describes it."""
    text = resources.files("rbla_sweep").joinpath("data/cycles/heavy_duty/PROVENANCE.md").read_text()
    table = {r["name"]: r for r in rs.cycle_table().iter_rows(named=True)}
    for name, (samples, step, km, stops, ke_km, sha) in HEAVY.items():
        data = resources.files("rbla_sweep").joinpath(f"data/cycles/heavy_duty/{name}.csv").read_bytes()
        assert hashlib.sha256(data).hexdigest().startswith(sha) and sha in text
        r = table[name]
        assert r["kind"] == "heavy-duty" and (r["samples"], r["step_s"], r["stops"]) == (samples, step, stops)
        assert round(r["distance_km"], 2) == km and round(r["braking_j_per_kg_km"]) == ke_km
    udds = table["udds"]
    assert udds["kind"] == "light-duty" and round(udds["braking_j_per_kg_km"]) == 175  # as the heavy file says


def test_cycles_command_lists_kind_and_braking(capsys):
    from rbla_sweep.cli.parser import main

    assert main(["cycles"]) == 0
    lines = {ln.split()[0]: ln for ln in capsys.readouterr().out.splitlines()[1:]}
    assert set(lines) == set(rs.cycles())
    assert "heavy-duty" in lines["william_h_martin_refuse"] and "0.1s" in lines["william_h_martin_refuse"]
    assert "light-duty" in lines["udds"] and "175 J/kg/km" in lines["udds"]


@pytest.mark.parametrize("name", sorted(PUBLISHED))
def test_cycle_statistics(name):
    c = rs.Cycle.builtin(name)
    samples, duration, km, ke, stops = PUBLISHED[name]
    assert len(c) == samples
    assert c.duration_s == duration
    assert round(c.distance_m / 1000, 3) == km
    assert round(c.braking_ke_per_kg, 1) == ke
    v = c.speed_mps
    assert int(np.sum((v[:-1] > 0) & (v[1:] == 0))) == stops


def test_udds_step_counts(udds):
    dv = np.diff(udds.speed_mps)
    assert (int((dv > 0).sum()), int((dv < 0).sum()), int((dv == 0).sum())) == (544, 475, 350)
    assert round(udds.speed_mps.max() * 3.6, 2) == 91.25


def test_shipped_files_match_provenance_hashes():
    text = resources.files("rbla_sweep").joinpath("data/cycles/PROVENANCE.md").read_text()
    for name in PUBLISHED:
        data = resources.files("rbla_sweep").joinpath(f"data/cycles/{name}.csv").read_bytes()
        assert f"{hashlib.sha256(data).hexdigest()}  {name}.csv" in text


def test_from_csv_units(tmp_path):
    p = tmp_path / "mine.csv"
    p.write_text("time_s,speed_kmh\n0,0\n1,36\n3,0\n")
    c = rs.Cycle.from_csv(p)
    assert c.name == "mine" and c.speed_mps.tolist() == [0.0, 10.0, 0.0]
    p.write_text("time_s,speed_mph\n0,0\n1,10\n")
    assert rs.Cycle.from_csv(p).speed_mps[1] == pytest.approx(4.4704)


@pytest.mark.parametrize(
    ("text", "fragment"),
    [
        ("time_s,speed_mps\n0,0\n1,2\n1,3\n", "line 4"),
        ("time_s,speed_mps\n0,0\n2,1\n1,3\n", "does not increase"),
        ("time_s,speed_mps\n0,0\n1,-0.5\n", "-0.5"),
        ("time_s,speed_mps\n0,0\n1,nan\n", "NaN"),
        ("time_s,speed_mps\n0,0\n1,inf\n", "inf"),
        ("time_s,speed_mps\n0,0\n1,fast\n", "'fast'" if False else "fast"),
        ("time_s,speed_mps\n0,0\n", "at least two"),
        ("speed_mps\n0\n1\n", "missing column time_s"),
        ("time_s,velocity\n0,0\n1,1\n", "unknown column \"velocity\""),
        ("time_s,grade_rad\n0,0\n1,0\n", "missing speed column"),
        ("", "missing column"),
    ],
)
def test_bad_csv_rejected_with_row_and_value(tmp_path, text, fragment):
    p = tmp_path / "bad.csv"
    p.write_text(text)
    with pytest.raises(rs.CycleError, match=fragment) as e:
        rs.Cycle.from_csv(p)
    assert isinstance(e.value, ValueError)


def test_missing_file_and_unknown_builtin(tmp_path):
    with pytest.raises(rs.CycleError, match="cannot be read"):
        rs.Cycle.from_csv(tmp_path / "nope.csv")
    with pytest.raises(rs.CycleError, match="unknown built-in"):
        rs.Cycle.builtin("jc08")


def test_from_arrays_validates():
    with pytest.raises(rs.CycleError, match="does not increase"):
        rs.Cycle.from_arrays("x", [0, 1, 1], [0, 1, 0])
    with pytest.raises(rs.CycleError, match="time_s has 3 samples but speed_mps has 2"):
        rs.Cycle.from_arrays("x", [0, 1, 2], [0, 1])


def test_a_measured_trace_is_read_with_a_column_mapping(tmp_path):
    from rbla_sweep.calibration.measurements import shipped_trace

    trace = shipped_trace("hot_udds")
    cycle, fuel_j = trace.cycle, trace.step_fuel_j(rs.vehicle("midsize-sedan"))  # 33.7 kWh per gallon
    assert cycle.distance_m / 1609.344 == pytest.approx(7.48, abs=0.01)  # PROVENANCE.md
    assert len(fuel_j) == len(cycle) - 1 and (fuel_j >= 0).all()
    # 38.7 mpg as PROVENANCE.md integrates it (33.7 kWh per gallon)
    assert cycle.distance_m / 1609.344 / (fuel_j.sum() / (33.7 * 3.6e6)) == pytest.approx(38.7, abs=0.1)
    f = tmp_path / "trace.csv"
    f.write_text("Time[s],Fuel[ccps],Dyno_Spd[mph]\n0,0.1,0\n1,0.2,2.5\n2,0.3,5\n")
    c = rs.Cycle.from_csv(f, columns={"Time[s]": "time_s", "Dyno_Spd[mph]": "speed_mph"})
    assert c.speed_mps[-1] == pytest.approx(5 * 0.44704)
    with pytest.raises(rs.CycleError, match="Speed"):
        rs.Cycle.from_csv(f, columns={"Time[s]": "time_s", "Speed": "speed_mph"})
    with pytest.raises(rs.CycleError, match="velocity"):
        rs.Cycle.from_csv(f, columns={"Time[s]": "time_s", "Dyno_Spd[mph]": "velocity"})
    with pytest.raises(rs.CycleError, match="unknown column"):
        rs.Cycle.from_csv(f)  # without the mapping, its own names are unknown
    with pytest.raises(rs.CycleError, match="columns"):
        rs.Cycle.from_csv(f, columns=["Time[s]"])
