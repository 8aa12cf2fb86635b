"""Ways in from FASTSim: a FASTSim 3 vehicle file of the FASTSim
repository's own (shipped in data/vehicles/fastsim/, with its provenance and notice) mapped
onto the model, and FASTSim cycle files read without a column map."""

from __future__ import annotations

from pathlib import Path

import numpy as np
import pytest

import rbla_sweep as rs
from rbla_sweep.problem.fastsim import read_fastsim
from rbla_sweep.problem.vehicles import resolve_vehicle

from command import cli, refused

FUSION = Path(rs.__file__).parent / "data" / "vehicles" / "fastsim" / "2012_Ford_Fusion.yaml"


def test_the_fusion_maps_onto_the_preset_built_from_it():
    """midsize-sedan is FASTSim's 2012 Ford Fusion: the file maps onto it (its test mass
    unrounded), and the import says what it assumed."""
    given, assumed = read_fastsim(FUSION)
    assert given["preset"] == "midsize-sedan"
    v, preset = resolve_vehicle(given), rs.vehicle("midsize-sedan")
    differ = {k for k in preset if k not in ("name", "base_mpg") and v[k] != preset[k]}
    assert differ == {"mass_kg"} and v["mass_kg"] == pytest.approx(preset["mass_kg"], abs=0.5)
    assert v["name"] == "2012 Ford Fusion" and any("displacement" in a for a in assumed)
    assert v["source"]["format"] == "FASTSim 3" and v["source"]["fastsim_peak_efficiency"] == 0.36
    assert rs.baseline(v, "udds")["mpg"] == pytest.approx(rs.baseline(preset, "udds")["mpg"], rel=1e-3)


def test_import_vehicle_writes_a_toml_every_command_takes(tmp_path):
    out = tmp_path / "fusion.toml"
    r = cli("import-vehicle", str(FUSION), "-o", str(out))
    assert r.returncode == 0 and "assumed" in r.stdout, r.stderr
    direct, toml = rs.problem(vehicle=f"fastsim:{FUSION}"), rs.problem(vehicle=str(out))
    assert rs.baseline(direct.vehicle, "udds")["mpg"] == rs.baseline(toml.vehicle, "udds")["mpg"]
    refused(cli("import-vehicle", str(FUSION), "-o", str(tmp_path / "missing" / "x.toml")), "does not exist")


@pytest.mark.parametrize("text, fragment", [
    ("name: x\n", "not a FASTSim 3 vehicle file"),
    ("chassis: {}\npt_type:\n  HybridElectricVehicle: {}\n", "only conventional vehicles"),
    ("[: not yaml", "not valid YAML"),
])
def test_a_file_that_does_not_map_is_refused(tmp_path, text, fragment):
    path = tmp_path / "v.yaml"
    path.write_text(text)
    with pytest.raises(rs.ArgumentError, match=fragment):
        read_fastsim(path)


def test_a_fusion_without_its_drag_is_refused_naming_the_key(tmp_path):
    path = tmp_path / "v.yaml"
    path.write_text(FUSION.read_text().replace("drag_coef: 0.393", "drag_coef: -1"))
    with pytest.raises(rs.ArgumentError, match="chassis.drag_coef must be a positive number"):
        read_fastsim(path)


@pytest.mark.slow
def test_the_fusion_runs_optimize(tmp_path):
    """The issue's bar: the FASTSim file imports and runs optimize --evals 1e5."""
    r = cli("optimize", "--evals", "1e5", "--vehicle", f"fastsim:{FUSION}", "--out", str(tmp_path / "o"), "--quiet")
    assert r.returncode == 0, r.stderr
    assert rs.read_metadata(tmp_path / "o")["vehicle"]["name"] == "2012 Ford Fusion"


@pytest.mark.parametrize("header, grade", [("cycSecs,cycMps,cycGrade,cycRoadType", "0.02"),
                                           ("time_seconds,speed_meters_per_second,grade", "0.02")])
def test_fastsim_cycle_files_are_read_without_a_column_map(tmp_path, header, grade):
    udds = rs.Cycle.builtin("udds")
    extra = ",0" if header.count(",") == 3 else ""
    path = tmp_path / "mine.csv"
    path.write_text(header + "\n" + "".join(f"{t:g},{float(v)!r},{grade}{extra}\n" for t, v in zip(udds.time_s, udds.speed_mps)))
    c = rs.Cycle.from_csv(path)
    assert np.array_equal(c.speed_mps, udds.speed_mps) and np.allclose(c.grade_rad, np.arctan(0.02))
    assert cli("grid", "--n", "2000", "--cycle", str(path), "--out", str(tmp_path / "g"), "--quiet").returncode == 0
