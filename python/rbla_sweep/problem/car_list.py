"""Measured cars: the EPA Test Car List rows shipped in ``data/vehicles/`` (model year 2022,
unadjusted dynamometer fuel economy with each car's coast-down road load; see its
PROVENANCE.md), a vehicle built from one row, and the physical model's baseline against
what each car burned.

A row's vehicle: its test weight, its coast-down target A + B v + C v², its engine
(displacement, rated power) and transmission (type, gear count, engine speed per vehicle
speed in top gear) under the fuel model's one global calibration
(``rbla_sweep._core.GASOLINE_CALIBRATION``, fitted on this file by
``examples/fit_fuel.py``), wheels and thesis-metric fields from ``midsize-sedan``. Nothing
is fitted per car."""

from __future__ import annotations

import difflib
import math
from collections.abc import Mapping, Sequence
from importlib import resources
from typing import Any

import numpy as np
import polars as pl

from .. import _core
from .._core import ArgumentError
from .cycles import Cycle
from ..inputs import user_file

__all__ = ["test_cars", "test_car_vehicle", "test_car_errors", "error_table", "error_text", "resolve_test_car", "test_car_row",
           "TRANSMISSIONS", "MEASURED"]

FILE = "data/vehicles/epa_test_cars_2022.csv"
# EPA transmission codes (PROVENANCE.md): automatic, semi-automatic, automated manual,
# manual, continuously variable
TRANSMISSIONS = ("A", "SA", "AM", "AMS", "M", "CVT", "SCV", "AV", "AV-S")
# measured column of each cycle the model is held to (hot UDDS: no cold start in the model)
MEASURED = {"udds": "hot_udds_mpg", "hwfet": "hwfet_mpg", "us06": "us06_mpg", "ftp75_bag1": "ftp_bag1_mpg"}
# the warm cycles the fuel model's targets are on
WARM = ("udds", "hwfet", "us06")
# FTP-75's bags in its shipped trace (cycles/PROVENANCE.md), s: bag 1 from a cold start, bag 2
# the stabilised phase, bag 3 bag 1's trace again on a hot engine
FTP_BAGS_S = {"ftp75_bag1": (0.0, 505.0, True), "ftp75_bag2": (505.0, 1369.0, False),
              "ftp75_bag3": (1369.0, 1874.0, False)}

N_PER_LBF, MPS_PER_MPH, KG_PER_LB, W_PER_HP = (
    _core.UNITS[k] for k in ("N_PER_LBF", "MPS_PER_MPH", "KG_PER_LB", "W_PER_HP"))  # units.rs
_NUMBERS = ("test_weight_lb", "target_a_lbf", "target_b_lbf_per_mph", "target_c_lbf_per_mph2", "displacement_l",
            "rated_hp", "gears", "n_v_ratio")
# the most distinct names a misspelt car is matched against by similarity (a second here)
_CLOSE_MATCH_NAMES = 20_000
# the row's column each vehicle field comes from, for a refusal that names what the user gave
_FROM_ROW = {"mass_kg": "test_weight_lb", "coastdown_a_n": "target_a_lbf", "coastdown_b_n_per_mps": "target_b_lbf_per_mph",
             "coastdown_c_n_per_mps2": "target_c_lbf_per_mph2", "rated_power_w": "rated_hp",
             "top_gear_rpm_per_mps": "n_v_ratio", "base_mpg": MEASURED["udds"]}
CONTINUOUS = ("CVT", "SCV", "AV", "AV-S")  # continuously variable: no fixed ratios
NO_CONVERTER = ("M", "AM", "AMS")  # a clutch, not a torque converter
MANUAL = ("M",)  # shifted by the driver
# The list gives no rated speed: one for every car, the rated speed of a typical gasoline
# engine (used only by the shift rule's power reserve)
RATED_RPM = 6000.0
# top-gear engine speed per vehicle speed a car can have, rpm/mph (the list's 4.2 or 0 are
# not real: 60 mph at 250 rpm)
N_V_RANGE = (10.0, 80.0)


def test_cars() -> pl.DataFrame:
    """The shipped Test Car List rows, one per test vehicle and configuration."""
    with resources.files("rbla_sweep").joinpath(FILE).open("rb") as f:
        return pl.read_csv(f, infer_schema_length=None)


def test_car_vehicle(row: Mapping[str, Any], calibration: Mapping[str, float] | None = None) -> dict[str, Any]:
    """A vehicle (as :func:`rbla_sweep.vehicle` gives) from one row of the Test Car List:
    a mapping with its columns. ``calibration`` replaces fields of the fitted one (the fit
    script's entry point). Errors name the field and the car.

    Examples
    --------
    >>> import rbla_sweep as rs
    >>> v = rs.test_car_vehicle(rs.test_cars().row(0, named=True))
    >>> v["name"], round(v["mass_kg"], 1), v["gears"]
    ('ACURA ILX (EK4H1D)', 1530.9, 8.0)
    """
    if not isinstance(row, Mapping):
        raise ArgumentError(f"test car: expected a mapping of the Test Car List's columns (got {row!r:.60})")
    car = f"{row.get('make', '?')} {row.get('model', '?')} ({row.get('test_vehicle_id', '?')})"
    x = {}
    if calibration is not None and not isinstance(calibration, Mapping):
        raise ArgumentError(f"calibration: a mapping of vehicle fields to values (got {calibration!r:.60})")
    for k in _NUMBERS:
        v = row.get(k)
        try:
            ok = not isinstance(v, bool) and isinstance(v, (int, float)) and math.isfinite(float(v))
        except OverflowError:  # an int too large for a float
            ok = False
        if not ok:
            raise ArgumentError(f"test car {car}: {k} must be a finite number (got {str(v)[:40]!r})")
        x[k] = float(v)
    for k in ("test_weight_lb", "rated_hp"):
        if x[k] <= 0:
            raise ArgumentError(f"test car {car}: {k} must be > 0 (got {x[k]:g})")
    if not 0.5 <= x["displacement_l"] <= 20:
        raise ArgumentError(f"test car {car}: displacement_l {x['displacement_l']:g} is outside 0.5..20 litres")
    transmission = row.get("transmission")
    if transmission not in TRANSMISSIONS:
        raise ArgumentError(f"test car {car}: transmission {transmission!r} is not an EPA code "
                            f"({', '.join(TRANSMISSIONS)})")
    continuous = transmission in CONTINUOUS
    if not continuous and not (2 <= x["gears"] <= 20 and x["gears"].is_integer()):
        raise ArgumentError(f"test car {car}: gears {x['gears']:g} is not a gear count for transmission {transmission}")
    if not N_V_RANGE[0] <= x["n_v_ratio"] <= N_V_RANGE[1]:
        raise ArgumentError(f"test car {car}: n_v_ratio {x['n_v_ratio']:g} rpm/mph is outside "
                            f"{N_V_RANGE[0]:g}..{N_V_RANGE[1]:g} (top-gear engine speed per vehicle speed)")
    base = {**_core.vehicle_preset("midsize-sedan"),
            "mass_kg": x["test_weight_lb"] * KG_PER_LB,
            "coastdown_a_n": x["target_a_lbf"] * N_PER_LBF,
            "coastdown_b_n_per_mps": x["target_b_lbf_per_mph"] * N_PER_LBF / MPS_PER_MPH,
            "coastdown_c_n_per_mps2": x["target_c_lbf_per_mph2"] * N_PER_LBF / MPS_PER_MPH**2}
    engine = {"displacement_l": x["displacement_l"], "rated_power_w": x["rated_hp"] * W_PER_HP, "rated_rpm": RATED_RPM,
              "gears": 0.0 if continuous else x["gears"], "top_gear_rpm_per_mps": x["n_v_ratio"] / MPS_PER_MPH,
              "converter": 0.0 if transmission in NO_CONVERTER else 1.0, "manual": 1.0 if transmission in MANUAL else 0.0}
    try:
        # the core checks every field (its physical range, a road load that turns negative,
        # a base fuel that comes out finite, ...)
        v = _core.test_car(base, engine, None if calibration is None else dict(calibration))
        # the thesis metric's base mpg (eqs. 5.5-5.6): the car's own measured hot UDDS, or
        # where the row has none, the model's, as the presets take theirs
        measured_udds = row.get(MEASURED["udds"])
        given = isinstance(measured_udds, (int, float)) and not isinstance(measured_udds, bool) \
            and math.isfinite(measured_udds) and measured_udds > 0
        v["base_mpg"] = float(measured_udds) if given else _core.baseline(v, Cycle.builtin("udds").arrays())["mpg"]
        _core.thesis_mpg(v, 0.0, 1.0, 0.0)  # the vehicle as a whole, base mpg included
    except ArgumentError as e:
        source = next((col for field, col in _FROM_ROW.items() if f"vehicle.{field}:" in str(e)), None)
        raise ArgumentError(f"test car {car}: {e}" + (f" (from the row's {source})" if source else "")) from None
    v["name"] = car
    return v


def measured_cycle(name: str) -> Cycle:
    """The cycle a Test Car List figure was measured on: a shipped one, or one of
    :data:`FTP_BAGS_S` (its time from 0)."""
    if name in FTP_BAGS_S:
        ftp = Cycle.builtin("ftp75")
        a, b, cold = FTP_BAGS_S[name]
        i, j = int(np.searchsorted(ftp.time_s, a)), int(np.searchsorted(ftp.time_s, b)) + 1
        return Cycle.from_arrays(name, ftp.time_s[i:j] - ftp.time_s[i], ftp.speed_mps[i:j], ftp.grade_rad[i:j],
                                 cold_start=cold)
    return Cycle.builtin(name)


def test_car_errors(cars: pl.DataFrame | None = None, calibration: Mapping[str, float] | None = None,
                    cycles: Sequence[str] | None = None) -> pl.DataFrame:
    """Predicted (physical model, ``rs.baseline``) against measured mpg for every car and
    cycle it was tested on (``cycles``, of :data:`MEASURED`; all by default): columns make,
    model, test_vehicle_id, cycle, measured_mpg, predicted_mpg, error_pct (predicted /
    measured − 1) and skipped: why a row's vehicle cannot be built (its predictions null),
    else null."""
    cars = test_cars() if cars is None else cars
    unknown = [c for c in cycles or () if c not in MEASURED]
    if unknown:
        raise ArgumentError(f"cycles: {unknown[0]!r} is not a measured cycle; known: {', '.join(MEASURED)}")
    arrays = {name: measured_cycle(name).arrays() for name in (cycles or MEASURED)}
    rows = []
    for row in cars.iter_rows(named=True):
        try:
            v, skipped = test_car_vehicle(row, calibration), None
        except ArgumentError as e:
            v, skipped = None, str(e)
        for name, cycle in arrays.items():
            measured = row.get(MEASURED[name])
            if measured is None:
                continue
            predicted = None if v is None else _core.baseline(v, cycle)["mpg"]
            rows.append({"make": row["make"], "model": row["model"], "test_vehicle_id": row["test_vehicle_id"],
                         "cycle": name, "measured_mpg": float(measured), "predicted_mpg": predicted,
                         "error_pct": None if predicted is None else 100 * (predicted / float(measured) - 1),
                         "skipped": skipped})
    return pl.DataFrame(rows, schema_overrides={"predicted_mpg": pl.Float64, "error_pct": pl.Float64, "skipped": pl.String})


def error_table(errors: pl.DataFrame) -> pl.DataFrame:
    """Per cycle: cars, median error, median |error|, 90th percentile |error| (%), over
    the rows that could be built."""
    return errors.filter(pl.col("error_pct").is_not_null()).group_by("cycle", maintain_order=True).agg(
        pl.len().alias("cars"),
        pl.col("error_pct").median().alias("median_error_pct"),
        pl.col("error_pct").abs().median().alias("median_abs_error_pct"),
        pl.col("error_pct").abs().quantile(0.9, "linear").alias("p90_abs_error_pct"),
    ).sort(pl.col("cycle").replace_strict({c: i for i, c in enumerate(MEASURED)}, default=len(MEASURED)))


def error_text(errors: pl.DataFrame) -> str:
    """:func:`error_table` as text, a line per cycle under a header."""
    lines = ["cycle       cars  median error  median |error|  90th pct |error|   (predicted / measured - 1)"]
    for r in error_table(errors).iter_rows(named=True):
        lines.append(f"{r['cycle']:10s} {r['cars']:5d}  {r['median_error_pct']:+11.1f}%  {r['median_abs_error_pct']:13.1f}%  "
                     f"{r['p90_abs_error_pct']:15.1f}%")
    return "\n".join(lines)


def resolve_test_car(spec: str) -> dict[str, Any]:
    """``testcar:ROW`` (a row of the shipped file, from 0) or ``testcar:FILE.csv:ROW``, or
    ``testcar:MAKE MODEL`` (the first row whose make and model match, case-insensitive)."""
    return test_car_vehicle(test_car_row(spec))


def test_car_row(spec: str) -> dict[str, Any]:
    """The Test Car List row ``spec`` names (as :func:`resolve_test_car` takes it)."""
    rest = spec.removeprefix("testcar:")
    path, _, key = rest.rpartition(":") if rest.count(":") else ("", "", rest)
    if path:
        try:
            cars = pl.read_csv(user_file(path, f"vehicle {spec!r}: test-car list"), infer_schema_length=None)
        except (OSError, pl.exceptions.PolarsError) as e:
            raise ArgumentError(f"vehicle {spec!r}: cannot read {path!r} ({e})") from None
        missing = [c for c in ("make", "model") if c not in cars.columns]
        if missing:
            raise ArgumentError(f"vehicle {spec!r}: {path!r} has no column {missing[0]!r} (not a Test Car List)")
        cars = cars.with_columns(pl.col("make").cast(pl.String), pl.col("model").cast(pl.String))
    else:
        cars = test_cars()
    if key.isascii() and key.isdigit():  # a row number in ASCII digits ('²' and '٣' are names)
        if int(key) >= cars.height:
            raise ArgumentError(f"vehicle {spec!r}: row {key} is beyond the file's {cars.height} rows")
        return cars.row(int(key), named=True)
    match = cars.filter((pl.col("make") + " " + pl.col("model")).str.to_lowercase() == key.lower())
    if match.height == 0:
        names = (cars["make"] + " " + cars["model"]).drop_nulls().unique(maintain_order=True)
        near = [n for n in names if key.lower() in n.lower()][:5]
        if not near and len(names) <= _CLOSE_MATCH_NAMES:  # a close-match search over a huge list takes minutes
            near = difflib.get_close_matches(key.upper(), names, n=5)
        hint = f"; did you mean {', '.join(repr(n) for n in near)}?" if near else ""
        raise ArgumentError(f"vehicle {spec!r}: no car {key!r} in the list{hint} (rbla-sweep vehicles --test-cars lists them)")
    if match.height > 1:  # configurations of one car (transmission, weight, axle): the user picks
        rows = cars.with_row_index("_row").filter((pl.col("make") + " " + pl.col("model")).str.to_lowercase() == key.lower())
        listed = "; ".join(_configuration(r) for r in rows.head(6).iter_rows(named=True))
        raise ArgumentError(f"vehicle {spec!r}: {match.height} rows of the list are {key!r} ({listed}); "
                            f"give one by its row: testcar:{rows['_row'][0]}")
    return match.row(0, named=True)


def _configuration(row: Mapping[str, Any]) -> str:
    """How a row differs from its car's other configurations, for a refusal's list."""
    said = [f"{row.get('test_weight_lb'):,.0f} lb" if isinstance(row.get("test_weight_lb"), (int, float)) else None,
            f"{row.get('transmission')} {row.get('gears'):g}" if row.get("transmission") and row.get("gears") is not None else None,
            f"axle {row.get('axle_ratio')}" if row.get("axle_ratio") is not None else None]
    return f"row {row['_row']}: " + ", ".join(x for x in said if x)


# named for what they return, not tests: pytest must not collect them where they are imported
for _f in (test_cars, test_car_vehicle, test_car_errors, test_car_row):
    _f.__test__ = False  # type: ignore[attr-defined]
