"""Measured cars, the fuel model's yardstick: a vehicle from a Test Car List row, usable
wherever a vehicle is; bad rows named; the error table the fuel model is judged by."""

from __future__ import annotations

import subprocess
import sys

import polars as pl
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

import rbla_sweep as rs
from rbla_sweep.problem.car_list import error_table
from rbla_sweep.problem.vehicles import resolve_vehicle
from rbla_sweep.problem.car_list import test_car_errors as car_errors


def test_a_row_is_a_vehicle_everywhere():
    row = rs.test_cars().row(0, named=True)
    v = rs.test_car_vehicle(row)
    assert abs(v["mass_kg"] - row["test_weight_lb"] * 0.45359237) < 1e-9
    assert abs(v["coastdown_a_n"] - row["target_a_lbf"] * 4.4482216152605) < 1e-9
    base = rs.baseline(v, "hwfet")
    assert base["vehicle"] == v["name"] and base["mpg"] > 0
    assert rs.evaluate_design(vehicle=v, model="physical")["fuel_j"] > 0


@pytest.mark.parametrize("change, field", [({"test_weight_lb": None}, "test_weight_lb"),
                                           ({"target_a_lbf": "x"}, "target_a_lbf"),
                                           ({"displacement_l": 50.0}, "displacement_l"),
                                           ({"transmission": "Q"}, "transmission"),
                                           ({"n_v_ratio": 0.0}, "n_v_ratio"),
                                           ({"gears": 1, "transmission": "A"}, "gears"),
                                           ({"rated_hp": None}, "rated_hp"),
                                           ({"target_b_lbf_per_mph": -5.0}, "coastdown_b")])
def test_a_bad_row_names_the_field_and_the_car(change, field):
    row = {**rs.test_cars().row(0, named=True), **change}
    with pytest.raises(rs.ArgumentError, match=rf"ACURA ILX.*{field}"):
        rs.test_car_vehicle(row)


def test_rows_the_model_cannot_build_are_skipped_with_their_reason():
    cars = rs.test_cars()
    errors = car_errors(cars.filter(pl.col("n_v_ratio") < 10))
    assert errors.height > 0 and errors["predicted_mpg"].is_null().all()
    assert errors["skipped"].str.contains("n_v_ratio").all()


def test_the_error_table_is_computed_over_the_file():
    errors = car_errors(rs.test_cars().head(20))
    table = {r["cycle"]: r for r in error_table(errors).iter_rows(named=True)}
    assert table["udds"]["cars"] == 20 and table["hwfet"]["cars"] == 20
    assert 0 <= table["udds"]["median_abs_error_pct"] <= table["udds"]["p90_abs_error_pct"]


@pytest.mark.slow
def test_the_command_line_takes_a_test_car(tmp_path):
    r = subprocess.run([sys.executable, "-m", "rbla_sweep.cli.parser", "grid", "--n", "300", "--model", "physical",
                        "--vehicle", "testcar:ACURA ILX", "--out", str(tmp_path / "o"), "--json"],
                       capture_output=True, text=True)
    assert r.returncode == 0, r.stderr
    assert rs.read_metadata(tmp_path / "o" / "pareto.parquet")["vehicle"]["name"].startswith("ACURA ILX")
    bad = subprocess.run([sys.executable, "-m", "rbla_sweep.cli.parser", "grid", "--n", "300", "--vehicle", "testcar:99999",
                          "--out", str(tmp_path / "b")], capture_output=True, text=True)
    assert bad.returncode == 2 and "beyond" in bad.stderr


def test_the_thesis_metric_base_is_the_cars_measured_city_figure_or_the_models():
    row = rs.test_cars().row(0, named=True)
    assert rs.test_car_vehicle(row)["base_mpg"] == row["hot_udds_mpg"]
    v = rs.test_car_vehicle({**row, "hot_udds_mpg": None})
    assert v["base_mpg"] == rs.baseline(v, "udds")["mpg"]


def test_the_error_table_takes_the_measured_cycles_only():
    errors = car_errors(rs.test_cars().head(5), cycles=["ftp75_bag1"])
    assert set(errors["cycle"]) == {"ftp75_bag1"} and errors.height == 5
    with pytest.raises(rs.ArgumentError, match="'nedc' is not a measured cycle"):
        car_errors(rs.test_cars().head(5), cycles=["nedc"])


def test_a_misspelt_test_car_is_answered_with_the_nearest_names():
    with pytest.raises(rs.ArgumentError, match="did you mean 'NISSAN ALTIMA SR/PLATINUM'"):
        resolve_vehicle("testcar:altima")
    with pytest.raises(rs.ArgumentError, match="did you mean 'TOYOTA CAMRY'"):
        resolve_vehicle("testcar:TOYOTA CAMRI")
    # the default vehicle is a row of the file, named as the listing names it
    assert resolve_vehicle(rs.defaults.VEHICLE)["name"] == "NISSAN ALTIMA SR/PLATINUM (FRB174)"


def test_a_name_that_is_several_rows_is_refused_with_the_rows():
    """Two configurations of one car are not taken by the first."""
    with pytest.raises(rs.ArgumentError, match=r"2 rows of the list are 'TOYOTA CAMRY XLE/XSE' \(row 519: 3,750 lb.*row 520"):
        resolve_vehicle("testcar:TOYOTA CAMRY XLE/XSE")
    assert resolve_vehicle("testcar:520")["mass_kg"] != resolve_vehicle("testcar:519")["mass_kg"]


@pytest.mark.slow
def test_the_listing_shows_every_car_and_the_skipped_ones():
    r = subprocess.run([sys.executable, "-m", "rbla_sweep.cli.parser", "vehicles", "--test-cars"], capture_output=True,
                       text=True, timeout=300)
    assert r.returncode == 0, r.stderr
    assert "Traceback" not in r.stderr
    skipped = [x for x in r.stdout.splitlines() if "skipped: n_v_ratio" in x]
    assert len(skipped) == 9 and all("Urus" in x or "Atlas" in x for x in skipped)  # three rows, three cycles each
    assert "udds    568 cars" in r.stdout


# any car the list could hold: a real row with its engine, gearbox and road load varied
CARS = st.fixed_dictionaries({
    "row": st.integers(0, 560),
    "test_weight_lb": st.floats(2000, 7000),
    "displacement_l": st.floats(1.0, 6.5),
    "rated_hp": st.floats(70, 700),
    "transmission": st.sampled_from(["A", "SA", "AM", "AMS", "M", "CVT"]),
    "gears": st.integers(4, 10),
    "n_v_ratio": st.floats(15, 45),
})


@settings(max_examples=40, deadline=None, derandomize=True, database=None)
@given(CARS)
def test_every_buildable_car_keeps_its_books_and_burns_more_cold(car):
    row = {**rs.test_cars().row(car.pop("row"), named=True), **car}
    try:
        v = rs.test_car_vehicle(row)
    except rs.ArgumentError:
        return  # a car the list could not hold (a road load that turns negative with this mass, ...)
    ftp = rs.Cycle.builtin("ftp75")
    warm = rs.Cycle.from_arrays("warm", ftp.time_s, ftp.speed_mps)
    c, w = rs.baseline(v, ftp), rs.baseline(v, warm)
    for b in (c, w):
        assert b["fuel_j"] * v["marginal_efficiency"] == pytest.approx(
            b["engine_work_j"] + b["enrichment_j"] + b["friction_j"], rel=1e-9)
        assert b["engine_work_j"] == pytest.approx(b["wheel_work_j"] / v["drivetrain_efficiency"] + b["launch_loss_j"]
                                                   + b["inertia_j"] - b["inertia_returned_j"] + b["accessory_j"], rel=1e-9)
        # the engine gives more than the wheels took: no energy is created
        assert b["engine_work_j"] > b["wheel_work_j"] and min(b["launch_loss_j"], b["inertia_j"]) >= 0
    assert c["fuel_j"] > w["fuel_j"] and c["wheel_work_j"] == w["wheel_work_j"]
    # a manual is the automated manual shifted later: at every step its engine turns at least as
    # fast, so it rubs at least as much
    by_hand, automated = (rs.test_car_vehicle({**row, "transmission": t}) for t in ("M", "AM"))
    assert rs.baseline(by_hand, warm)["friction_j"] >= rs.baseline(automated, warm)["friction_j"]
