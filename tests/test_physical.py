"""The physical model: road load, losses, the fuel model, vehicle presets and files, several
cycles in one sweep."""

from __future__ import annotations

import numpy as np
import polars as pl
import pytest

import rbla_sweep as rs
from rbla_sweep.problem.vehicles import resolve_vehicle

from reference_fuel import reference_fuel, reference_launch_margin

from command import cli, refused


@pytest.mark.parametrize(("cycle", "fastsim_mpg"), [("udds", 34.4), ("hwfet", 47.0)])
def test_midsize_sedan_within_ten_percent_of_fastsim(cycle, fastsim_mpg):
    b = rs.baseline("midsize-sedan", cycle)
    assert abs(b["mpg"] / fastsim_mpg - 1) < 0.10
    assert b["l_per_100km"] == pytest.approx(235.214583 / b["mpg"], rel=1e-6)  # US mpg ↔ L/100 km


@pytest.mark.parametrize("vehicle", rs.vehicles())
@pytest.mark.parametrize("cycle", ["udds", "hwfet", "us06", "nycc", "ftp75"])
def test_fuel_bookkeeping_closes(vehicle, cycle):
    """fuel = what the engine did: e · fuel = brake work + enrichment + friction, and the
    brake work = wheel work / η_dt + launch slip + engine inertia + accessories."""
    v, b = rs.vehicle(vehicle), rs.baseline(vehicle, cycle)
    want = (b["engine_work_j"] + b["enrichment_j"] + b["friction_j"]) / v["marginal_efficiency"]
    assert b["fuel_j"] == pytest.approx(want, rel=1e-9)
    drove = b["wheel_work_j"] / v["drivetrain_efficiency"] + b["launch_loss_j"] + b["inertia_j"] - b["inertia_returned_j"] + b["accessory_j"]
    assert b["engine_work_j"] == pytest.approx(drove, rel=1e-9)
    assert min(b["launch_loss_j"], b["inertia_j"], b["enrichment_j"], b["friction_j"]) >= 0
    c = rs.Cycle.builtin(cycle)
    assert b["idle_s"] + b["traction_s"] + b["cut_s"] == pytest.approx(c.duration_s, rel=1e-12)
    assert b["distance_m"] == pytest.approx(c.distance_m, rel=1e-12)


# an automatic, a CVT, a diesel, an automated manual, the Camry and a manual
@pytest.mark.parametrize("vehicle", ["midsize-sedan", "compact-car", "city-bus", "testcar:0", "testcar:520",
                                     "thesis-sedan"])
@pytest.mark.parametrize("cycle", ["udds", "us06", "nycc", "ftp75", "william_h_martin_refuse"])
def test_fuel_model_matches_the_numpy_reference_step_by_step(vehicle, cycle):
    v, c = resolve_vehicle(vehicle), rs.Cycle.builtin(cycle)
    b = rs.baseline(v, c, per_step=True)
    fuel, work, marginal = reference_fuel(v, c.time_s, c.speed_mps, c.grade_rad, cold_start=c.cold_start)
    np.testing.assert_allclose(b["step_fuel_j"], fuel, rtol=1e-9, atol=1e-9)
    np.testing.assert_allclose(b["step_wheel_work_j"], work, rtol=1e-12, atol=1e-9)
    np.testing.assert_allclose(b["step_marginal"], marginal, rtol=1e-9)
    assert b["fuel_j"] == pytest.approx(fuel.sum(), rel=1e-12)


def test_a_cold_start_burns_its_extra_friction_and_fades():
    ftp = rs.Cycle.builtin("ftp75")
    assert ftp.cold_start and not rs.Cycle.builtin("udds").cold_start
    warm = rs.Cycle.from_arrays("ftp75-warm", ftp.time_s, ftp.speed_mps)
    v = rs.vehicle("midsize-sedan")
    c, w = rs.baseline(v, ftp), rs.baseline(v, warm)
    # the same driving; the extra fuel is the extra friction, through the Willans slope
    assert c["wheel_work_j"] == w["wheel_work_j"] and c["engine_work_j"] == w["engine_work_j"]
    extra = c["friction_j"] - w["friction_j"]
    assert extra > 0 and c["fuel_j"] - w["fuel_j"] == pytest.approx(extra / v["marginal_efficiency"], rel=1e-9)
    # all of it early: after six time constants the two burn the same per step
    cs, ws = rs.baseline(v, ftp, per_step=True), rs.baseline(v, warm, per_step=True)
    late = np.cumsum(np.diff(ftp.time_s)) > 6 * v["warm_up_s"]
    np.testing.assert_allclose(cs["step_fuel_j"][late], ws["step_fuel_j"][late], rtol=1e-2)
    assert cs["step_fuel_j"][0] > ws["step_fuel_j"][0] * (1 + 0.5 * v["cold_friction_factor"] * 0.5)
    with pytest.raises(rs.CycleError, match="cold_start"):
        rs.Cycle.from_arrays("x", [0.0, 1.0], [0.0, 1.0], cold_start="yes")


def test_a_users_trace_may_start_cold(tmp_path):
    path = tmp_path / "trace.csv"
    path.write_text("time_s,speed_mps\n0,0\n10,5\n20,8\n30,0\n40,0\n")
    warm, cold = rs.Cycle.from_csv(path), rs.Cycle.from_csv(path, cold_start=True)
    assert not warm.cold_start and cold.cold_start and np.array_equal(warm.speed_mps, cold.speed_mps)
    assert rs.baseline("midsize-sedan", cold)["fuel_j"] > rs.baseline("midsize-sedan", warm)["fuel_j"]


def test_heavier_vehicles_burn_more():
    light, heavy = rs.baseline("midsize-sedan", "udds"), rs.baseline("midsize-sedan", "udds", mass_kg=1844.0)
    assert heavy["fuel_j"] > light["fuel_j"] and heavy["wheel_work_j"] > light["wheel_work_j"]


@pytest.fixture(scope="module")
def physical():
    return rs.sample(3000, method="sobol", seed=4, vehicle="midsize-sedan", cycle="udds,hwfet", model="physical",
                     keep="all", fatigue=False)


def test_fuel_per_design_follows_the_model(physical):
    """fuel = base fuel at m₀ + m_RBLA − E_LA,net · M(E_LA,net / engagements), with E_LA,net
    what the spring delivers less the LA lock-up losses and M the base vehicle's marginal
    fuel over the first joules of each run of traction (the numpy reference); the table
    interpolations are good to 0.1%."""
    v = rs.vehicle("midsize-sedan")
    d = physical.designs.filter(pl.col("feasible")).head(40)
    steps = {c: rs.baseline(v, c, per_step=True) for c in ("udds", "hwfet")}
    for row in d.iter_rows(named=True):
        for c in ("udds", "hwfet"):
            heavy = rs.baseline(v, c, mass_kg=v["mass_kg"] + row["rbla_mass_kg"])["fuel_j"]
            net = row[f"e_la_net_j_{c}"]
            margin = reference_launch_margin(steps[c]["step_wheel_work_j"], steps[c]["step_marginal"],
                                             net / max(row[f"n_la_engagements_{c}"], 1))
            assert row[f"fuel_j_{c}"] == pytest.approx(heavy - net * margin, rel=1e-3)
            assert 0 <= net <= row[f"e_la_j_{c}"]
        assert row["fuel_j"] == row["fuel_j_udds"]  # the first cycle under the plain names


def test_combined_and_worst(physical):
    b = {c: rs.baseline("midsize-sedan", c) for c in ("udds", "hwfet")}
    per_m = {c: b[c]["fuel_j"] / b[c]["distance_m"] for c in b}
    d = physical.designs.head(200)
    w = {"udds": 0.55, "hwfet": 0.45}
    fuel = sum(w[c] * (1 - d[f"fuel_saved_pct_{c}"].to_numpy() / 100) * per_m[c] for c in w)
    want = 100 * (1 - fuel / sum(w[c] * per_m[c] for c in w))
    np.testing.assert_allclose(d["fuel_saved_pct_combined"].to_numpy(), want, rtol=1e-9)
    mpg = 1 / (0.55 / d["phys_mpg_udds"].to_numpy() + 0.45 / d["phys_mpg_hwfet"].to_numpy())
    np.testing.assert_allclose(d["phys_mpg_combined"].to_numpy(), mpg, rtol=1e-12)
    worst = np.minimum(d["fuel_saved_pct_udds"].to_numpy(), d["fuel_saved_pct_hwfet"].to_numpy())
    np.testing.assert_array_equal(d["fuel_saved_pct_worst"].to_numpy(), worst)
    # the default front maximises the combined saving
    assert tuple(physical.metadata["objectives"][0]) == ("fuel_saved_pct_combined", "max")


def test_losses_are_applied(physical):
    d = physical.designs
    # a mesh each way, and a reeved rope's sheaves: 0.98 each, the drum hauling the tackle
    # while braking, (1 - 0.98^n) / (n 0.02), the spring hauling it while launching,
    # n 0.02 0.98^(n-1) / (1 - 0.98^n)
    n = d["rope_parts"].fill_null(1).to_numpy()
    assert (n > 1).any()
    hoist = np.where(n > 1, (1 - 0.98**n) / (n * 0.02), 1.0)
    lower = np.where(n > 1, n * 0.02 * 0.98 ** (n - 1) / (1 - 0.98**n), 1.0)
    np.testing.assert_allclose(d["rb_efficiency"], 0.98 * hoist, rtol=1e-12)
    rubber = (d["spring_type"] == "elastomer").to_numpy()
    np.testing.assert_allclose(d["release_efficiency"], np.where(rubber, 0.85, 1.0) * 0.98**2 * lower, rtol=1e-12)
    engaged = d.filter(pl.col("n_la_engagements_udds") > 0)
    assert (engaged["clutch_loss_j_udds"] > 0).all()
    # energies at both ends of each train; what the spring took in and did not give out is
    # still in it (≥ 0)
    np.testing.assert_allclose(d["e_rb_wheel_j"], d["e_rb_j"] / d["rb_efficiency"], rtol=1e-12)
    np.testing.assert_allclose(d["e_la_spring_j"], d["e_la_j"] / d["release_efficiency"], rtol=1e-12)
    assert (d["e_rb_j"] - d["e_la_spring_j"] >= -1e-6 * d["e_rb_j"]).all()


def test_thesis_model_leaves_fuel_columns_null():
    r = rs.grid(2000, model="thesis")
    assert r.designs is not None and r.designs["fuel_saved_pct"].null_count() == r.designs.height
    assert r.designs["mpg_gain_pct"].null_count() == 0


def test_physical_model_saves_less_than_the_thesis_metric_claims():
    t = rs.evaluate_design({"spring_type": "elastomer"}, model="thesis")
    p = rs.evaluate_design({"spring_type": "elastomer"}, model="physical")
    assert p["fuel_saved_pct"] < t["mpg_gain_pct"]




def test_a_vehicle_file_groups_its_keys_by_component_or_gives_them_flat(tmp_path):
    from rbla_sweep.problem.vehicles import COMPONENTS, resolve_vehicle, save_vehicle

    assert list(COMPONENTS) == ["chassis", "thesis", "road_load", "engine", "transmission", "package"]
    assert "idle_rpm" in COMPONENTS["engine"] and "gears" in COMPONENTS["transmission"]
    assert "mass_kg" in COMPONENTS["chassis"] and "package_length_m" in COMPONENTS["package"]
    # a vehicle written is every component's fields in its table, and reads back the same
    v = rs.vehicle("city-bus")
    written = save_vehicle(v, tmp_path / "bus.toml", "the bus")
    text = written.read_text()
    assert text.startswith("# the bus\n") and "[chassis]\nmass_kg = 13993.0" in text and "\nidle_rpm" not in text.split("[engine]")[0]
    assert rs.load_vehicle(written) == {**v, "name": "city-bus"}
    tables = tmp_path / "tables.toml"  # the form of the first component files: the chassis at the top
    tables.write_text('preset = "suv"\nmass_kg = 2200.0\n[road_load]\ndrag_coefficient = 0.35\n'
                      "[engine]\nidle_rpm = 700.0\n[transmission]\ngears = 6\nconverter = 0\n")
    flat_file = tmp_path / "flat.toml"  # the form written before the components: still read
    flat_file.write_text('preset = "suv"\nmass_kg = 2200.0\ndrag_coefficient = 0.35\nidle_rpm = 700.0\n'
                         "gears = 6\nconverter = 0\n")
    a, b = rs.load_vehicle(tables), rs.load_vehicle(flat_file)
    assert {k: x for k, x in a.items() if k != "name"} == {k: x for k, x in b.items() if k != "name"}
    assert (a["mass_kg"], a["drag_coefficient"], a["idle_rpm"], a["gears"], a["converter"]) == (2200.0, 0.35, 700.0, 6, 0)
    assert rs.baseline(a, "udds")["fuel_j"] == rs.baseline(b, "udds")["fuel_j"] != rs.baseline("suv", "udds")["fuel_j"]
    chassis = tmp_path / "chassis.toml"  # the form written now
    chassis.write_text('preset = "suv"\n[chassis]\nmass_kg = 2200.0\n[road_load]\ndrag_coefficient = 0.35\n'
                       "[engine]\nidle_rpm = 700.0\n[transmission]\ngears = 6\nconverter = 0\n")
    assert rs.load_vehicle(chassis) == {**a, "name": "chassis"}
    # a dict may group them too
    assert resolve_vehicle({"preset": "suv", "engine": {"idle_rpm": 700.0}})["idle_rpm"] == 700.0
    # None leaves a field that may be left not given so (the bus's own package length: the
    # space's default), and is refused for another
    assert rs.vehicle("city-bus")["package_length_m"] == 6.0 and rs.vehicle("city-bus", package_length_m=None)["package_length_m"] is None
    with pytest.raises(rs.ArgumentError, match="vehicle.mass_kg: must be a number"):
        rs.vehicle("city-bus", mass_kg=None)
    for text, words in (("[engine]\ngears = 6\n", ["vehicle.engine.gears", "belongs in transmission"]),
                        ("idle_rpm = 700.0\n[engine]\nidle_rpm = 600.0\n", ["vehicle.idle_rpm", "given twice"]),
                        ("engine = 3\n", ["vehicle.engine", "must be a table"]),
                        ("[transmission]\nconverter = 0.5\n", ["vehicle.converter", "1 (yes) or 0 (no)"]),
                        ("[chassis]\nidle_rpm = 600.0\n", ["vehicle.chassis.idle_rpm", "belongs in engine"]),
                        ("mass_kg = \n", ["bad.toml", "not valid TOML", "line 2"])):
        bad = tmp_path / "bad.toml"
        bad.write_text('preset = "suv"\n' + text)
        with pytest.raises(rs.ArgumentError) as e:
            rs.load_vehicle(bad)
        assert all(w in str(e.value) for w in words), (text, str(e.value))


@pytest.mark.slow
def test_vehicle_files_and_coastdown(tmp_path):
    good = tmp_path / "van.toml"
    good.write_text('name = "my-van"\npreset = "delivery-van"\nmass_kg = 3900.0\n'
                    "coastdown_a_n = 300.0\ncoastdown_b_n_per_mps = 2.0\ncoastdown_c_n_per_mps2 = 1.1\n")
    v = rs.load_vehicle(good)
    assert v["name"] == "my-van" and v["mass_kg"] == 3900.0 and v["drag_coefficient"] == rs.vehicle("delivery-van")["drag_coefficient"]
    # coast-down replaces C_rr and C_d A: F = A m/m₀ + B v + C v²
    b = rs.baseline(v, "hwfet")
    assert b["fuel_j"] != rs.baseline({**v, "coastdown_a_n": None, "coastdown_b_n_per_mps": None,
                                       "coastdown_c_n_per_mps2": None}, "hwfet")["fuel_j"]
    r = cli("grid", "--n", "2000", "--model", "physical", "--vehicle", str(good), "--out", str(tmp_path / "o"), "--quiet")
    assert r.returncode == 0, r.stderr
    bad = tmp_path / "bad.toml"
    bad.write_text("coastdown_a_n = 100.0\ncoastdown_b_n_per_mps = -20.0\ncoastdown_c_n_per_mps2 = 0.4\n")
    r = cli("grid", "--n", "100", "--model", "physical", "--vehicle", str(bad), "--out", str(tmp_path / "p"))
    assert r.returncode == 2 and "coastdown_b_n_per_mps" in r.stderr and "negative" in r.stderr
    typo = tmp_path / "typo.toml"
    typo.write_text("mass_kgs = 1.0\n")
    r = cli("grid", "--n", "100", "--vehicle", str(typo), "--out", str(tmp_path / "q"))
    refused(r, "vehicle.mass_kgs: unknown key (did you mean mass_kg?)")


@pytest.mark.slow
def test_cli_physical_run_writes_both_models_columns(tmp_path):
    r = cli("grid", "--n", "3000", "--model", "physical", "--vehicle", "midsize-sedan", "--cycle", "udds,hwfet",
            "--out", str(tmp_path), "--quiet")
    assert r.returncode == 0, r.stderr
    d = pl.read_parquet(tmp_path / "designs")
    for col in ("mpg", "mpg_gain_pct", "phys_mpg", "fuel_l_per_100km", "fuel_saved_pct", "phys_mpg_udds",
                "fuel_saved_pct_hwfet", "fuel_saved_pct_combined", "fuel_saved_pct_worst", "e_la_j_hwfet"):
        assert col in d.columns, col
    meta = rs.read_metadata(tmp_path / "pareto.parquet")
    assert meta["cycles"] == ["udds", "hwfet"] and meta["model"]["model"] == "physical"
    assert meta["baseline"]["udds"]["mpg"] == pytest.approx(rs.baseline("midsize-sedan", "udds")["mpg"])
    for args, fragment in [(("--cycle", "udds,udds"), "given twice"), (("--model", "magic"), "invalid choice"),
                           (("--objectives", "fuel_saved_pct_combined:max,rbla_mass_kg:min", "--cycle", "udds"),
                            "fuel_saved_pct_combined")]:
        bad = cli("grid", "--n", "100", "--out", str(tmp_path / "x"), *args)
        assert bad.returncode == 2 and fragment in bad.stderr, bad.stderr
