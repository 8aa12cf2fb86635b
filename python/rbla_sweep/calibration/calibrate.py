"""Calibration to one vehicle's own measurements: the fuel model's engine and driveline
parameters fitted to what that vehicle burned, so that it predicts the cycles it was not
measured on (``rbla-sweep calibrate``, :func:`calibrate`).

Two kinds of measurement:

- **traces**: a CSV per test with time, speed and fuel flow per sample (:func:`read_trace`;
  ANL D3's column names are recognised), each run as its own cycle at its own step;
- **test figures**: a Test Car List row's own measured mpg (:data:`FIGURES`: FTP-75's bags
  1-3, HWFET, US06), each on its own cycle (bag 1 from a cold start).

The fit. The parameters are those the fleet's calibration fits (:data:`RANGES`, the
physical ranges ``examples/fit_fuel.py`` holds them to; the engine's inertia per litre of the
vehicle's displacement; each range widened to take in the vehicle's own starting value, so a
preset's stated value is never outside), and FTP-75 bag 1's cold-start friction where a cold
bag is measured. The speed thresholds (fuel cut, converter lock-up) change the fuel in
steps, not smoothly, and are held. scipy's ``least_squares`` (bounded trust region, from the
vehicle's own values) minimises the sum of squares of:

- per trace: log(predicted / measured total fuel), weight 1, and its curve: in each 10 s
  window, (predicted − measured fuel) over the trace's mean window fuel, weighed so that
  their root mean square counts :data:`CURVE_WEIGHT` (0.1) as much (a curve 10 % off in each
  window weighs as a total 1 % off);
- per figure: log(predicted / measured mpg), weight 1;
- a prior holding each parameter to its starting value (the fleet's calibration for a
  test car): w × (x − x₀) / (its range). A trace has a curve of a hundred windows and pins
  the engine down; a handful of figures do not, so w (``prior``) is :data:`PRIOR` by kind,
  0.05 for traces and 2.0 for figures, but for the parameters a car's figures do tell
  apart (:data:`FREE`: the cold start's friction, which only bag 1 sees, and the accessory
  load, a car's own in watts on every cycle), held at 0.05 (chosen on the shipped data,
  docs/calibration.md: with every parameter at 0.05, a fit on a car's bags
  and HWFET predicted its US06 worse than the fleet's calibration by over 2 points in a
  sixth of the cars; the figures' 2.0 since the fleet's calibration was refitted, where
  1.5 left 6 % of the cars so).

The result is a vehicle TOML every command takes (``--vehicle car.toml``), with the data's
hashes, the fitted values and their ranges, and each measurement's error in its
``[calibration]`` table; the same inputs write the same file, byte for byte.
"""

from __future__ import annotations

import math
from collections.abc import Mapping, Sequence
from dataclasses import dataclass, field, replace
from pathlib import Path
from typing import Any

import numpy as np
import polars as pl

from .. import _core, defaults
from .._core import ArgumentError
from ..problem.car_list import resolve_test_car, test_car_row
from ..problem.cycles import Cycle
from ..inputs import paths
from .measurements import CURVE_WEIGHT, MPG_OF, SPEED_MPS, WINDOW_S, Measurement, figure_measurements, read_trace
from ..problem.vehicles import resolve_vehicle, shortfall, shortfall_text

__all__ = ["calibrate", "Calibration", "compare", "parameters", "RANGES", "PRIOR", "FREE", "COLD_MAX"]

# (name, lower bound, upper bound): physical ranges, not fitting conveniences (the fleet's
# calibration, examples/fit_fuel.py, holds its one set of values to the same)
RANGES: list[tuple[str, float, float]] = [
    ("marginal_efficiency", 0.35, 0.45),        # Willans slope of spark-ignition engines
    ("friction_mep_pa", 50e3, 300e3),           # friction + pumping at zero speed
    ("friction_power_exponent", 0.0, 1.0),
    ("enrichment_per_mpa", 0.0, 0.5),
    ("engine_inertia_kgm2_per_l", 0.0, 0.12),   # engine, flywheel and converter
    ("shift_rpm", 700.0, 1600.0),
    ("manual_shift_rpm", 700.0, 2500.0),        # a driver upshifts later than a controller
    ("shift_rpm_per_power", 0.0, 3000.0),
    ("shift_rpm_per_mps2", 0.0, 2000.0),
    ("launch_rpm", 900.0, 2000.0),
    ("open_converter_efficiency", 0.8, 1.0),
    ("accessory_w", 200.0, 800.0),              # electrical load with the air conditioning off
    ("drivetrain_efficiency", 0.85, 0.98),      # gear meshes under load
]
COLD_MAX = 5.0  # a cold engine's friction at most six times the warm one's
# the prior's weight by kind of measurement (module text)
PRIOR = {"trace": 0.05, "figure": 2.0}
# the heaviest prior a user may give: at 1000 the values barely move (a parameter one range
# off weighs as a measurement 1000 times off in log), and heavier ones overflow the fit
MAX_PRIOR = 1e3
FREE: dict[str, float] = {"accessory_w": 0.05, "cold_friction_factor": 0.05}
# the fit's evaluations at most, per parameter
MAX_EVALUATIONS_PER_PARAMETER = 100
# a measured total more than this factor from the model's start is taken for wrong units;
# one more than UNITS_OFF from it, when another unit fits far better (_check_units)
UNITS_FACTOR = 2.0
UNITS_OFF = 1.25
# a measured trace the vehicle cannot follow (vehicles.shortfall) for more than this share
# of its time is not the vehicle's, or not in the units given; a brief excess (a logger's
# noise, a hard launch) is fitted, as every command runs it
FOLLOW_SHARE = 0.05


def parameters(vehicle: Mapping[str, Any], cold: bool) -> list[tuple[str, float, float]]:
    """The vehicle fields the fit moves, each with its range (module text)."""
    out = []
    for name, lo, hi in RANGES:
        if name == "manual_shift_rpm":  # the vehicle has one shift speed: its range is shift_rpm's, widened
            continue
        if name == "engine_inertia_kgm2_per_l":
            name, lo, hi = "engine_inertia_kgm2", lo * vehicle["displacement_l"], hi * vehicle["displacement_l"]
        if name == "open_converter_efficiency" and not vehicle["converter"]:
            continue
        x = float(vehicle[name])
        out.append((name, min(lo, x), max(hi, x)))
    if cold:
        out.append(("cold_friction_factor", 0.0, max(COLD_MAX, float(vehicle["cold_friction_factor"]))))
    return out


@dataclass
class Calibration:
    """What :func:`calibrate` found: the fitted ``vehicle``, each fitted parameter
    (``parameters``: name, start, fitted, lo, hi, at_bound), each measurement's error
    before and after the fit and, with two or more, predicted by a fit on the others
    (``measurements``), and how it was weighed (``prior``)."""

    vehicle: dict[str, Any]
    start: dict[str, Any]
    parameters: list[dict[str, Any]]
    measurements: list[dict[str, Any]]
    prior: float
    evaluations: int
    record: dict[str, Any] = field(default_factory=dict)

    def write(self, path: str | Path) -> Path:
        """Writes the fitted vehicle as a TOML file every command takes, its
        ``[calibration]`` table the record of the fit (whole or not at all, read back whole:
        :func:`rbla_sweep.problem.vehicles.save_vehicle`)."""
        from ..problem.vehicles import save_vehicle

        return save_vehicle({**self.vehicle, "calibration": self.record}, path,
                            "a vehicle's fuel model fitted to its own measurements by rbla-sweep calibrate\n"
                            "(rbla_sweep.calibration.calibrate); use it wherever a vehicle goes: --vehicle FILE.toml")

    def summary(self) -> dict[str, Any]:
        return {"vehicle": self.vehicle["name"], "prior": self.prior, "evaluations": self.evaluations,
                "parameters": self.parameters, "measurements": self.measurements}


def _check_measurements(vehicle: Mapping[str, Any], data: Sequence[Measurement]) -> None:
    """Refuses what the vehicle cannot drive or what is in the wrong units."""
    seen: dict[str, str] = {}
    for m in data:
        key = m.source.get("sha256") or f"{m.source.get('test_car')}:{m.source.get('column')}"
        if key in seen:
            raise ArgumentError(f"trace {m.label!r}: given twice (the same data as {seen[key]!r})")
        seen[key] = m.label
        if m.kind == "trace":
            short = shortfall(vehicle, m.cycle)
            if short is not None and short["share"] > FOLLOW_SHARE:
                raise ArgumentError(f"trace {m.label!r}: {shortfall_text(vehicle['name'], 'it', short)}: more than "
                                    f"{100 * FOLLOW_SHARE:g} % of it (the speed's units, or another vehicle?)")
            _check_units(vehicle, [m])
    figures = [m for m in data if m.kind == "figure"]
    if figures:
        _check_units(vehicle, figures)


def _offs(vehicle: Mapping[str, Any], group: Sequence[Measurement]) -> list[float]:
    """|log(predicted / measured)| of each measurement of ``group`` at the vehicle's start."""
    logs = []
    for m in group:
        e = m.error_pct(vehicle)
        logs.append(abs(math.log1p(e / 100)) if -100 < e < math.inf else math.inf)
    return logs


def _rms(xs: Sequence[float]) -> float:
    return math.sqrt(sum(x * x for x in xs) / len(xs))


def _factor(z: float) -> str:
    """A log distance as the factor it is."""
    return f"{math.exp(min(z, 700.0)):.3g}"


def _check_units(vehicle: Mapping[str, Any], group: Sequence[Measurement]) -> None:
    """Refuses measurements the model would take for wrong units: a trace, or a test car's
    figures together (they are in one unit), more than :data:`UNITS_FACTOR` from the
    model's start, or :data:`UNITS_OFF` off when another unit they could be in (a trace's
    speed in km/h, mph or m/s; figures in L/100 km or km/L) brings them within half that
    (in log), a trace's curve then following the model's more closely. Read in the wrong
    units, the fit would move the engine to make up for them."""
    first = group[0]
    if first.kind == "trace":
        given = next(r for r in first.source["columns"].values() if r in SPEED_MPS)
        c = first.cycle
        others = {r: [replace(first, cycle=Cycle(c.name, c.time_s, c.speed_mps * SPEED_MPS[r] / SPEED_MPS[given],
                                                   c.grade_rad))] for r in SPEED_MPS if r != given}
        who, what, hint = f"trace {first.label!r}", f"its speed read as {given}", "check the speed's units (--columns NAME={})"
    else:
        others = {u: [replace(m, mpg=f(m.mpg)) for m in group] for u, f in MPG_OF.items()}
        who = f"test figures {', '.join(m.name for m in group)}"
        what, hint = "read as mpg", "the test figures are unadjusted mpg (these read as {})"
    offs = _offs(vehicle, group)
    worst, x, far = group[offs.index(max(offs))], _rms(offs), max(offs)
    if x <= math.log(UNITS_OFF) and far <= math.log(UNITS_FACTOR):
        return
    alt, y = min(((u, _rms(_offs(vehicle, a))) for u, a in others.items()), key=lambda uy: uy[1])
    # another unit fits when it brings the whole far closer and, for a trace, its curve's
    # shape too (a car far from the model in the right units keeps its shape best in them)
    fits = y < x / 2 and (first.kind != "trace" or others[alt][0].shape(vehicle) > first.shape(vehicle))
    them = "them" if len(group) > 1 else "it"
    if fits:
        raise ArgumentError(f"{who}: the model of {vehicle['name']} differs from {them} by a factor {_factor(x)} ({what}); "
                            f"read as {alt}, {_factor(y)}: {hint.format(alt)}")
    if far > math.log(UNITS_FACTOR):
        check = "the units of its fuel flow and speed (--columns)" if worst.kind == "trace" else "that it is the car's mpg"
        raise ArgumentError(f"{worst.kind} {worst.label!r}: the model of {vehicle['name']} differs from it by a factor "
                            f"{_factor(far)} ({what}): check {check}")


def _fit(vehicle: Mapping[str, Any], data: Sequence[Measurement],
         prior: float) -> tuple[dict[str, Any], int, list[tuple[str, float, float, float]]]:
    """The vehicle with its parameters fitted to ``data``; the evaluations; each fitted
    parameter as (name, lower bound, upper bound, value), in :func:`parameters`' order."""
    from scipy.optimize import least_squares

    params = parameters(vehicle, any(m.cycle.cold_start for m in data))
    names = [n for n, _, _ in params]
    lo, hi = np.array([p[1] for p in params]), np.array([p[2] for p in params])
    x0 = np.array([float(vehicle[n]) for n in names])
    w = np.array([min(prior, FREE.get(n, prior)) for n in names])

    def residuals(x: np.ndarray) -> np.ndarray:
        v = {**vehicle, **dict(zip(names, x.tolist()))}
        return np.concatenate([m.residuals(v) for m in data] + [w * (x - x0) / (hi - lo)])

    fit = least_squares(residuals, x0, bounds=(lo, hi), x_scale=hi - lo, diff_step=1e-3,
                        max_nfev=max(1, int(MAX_EVALUATIONS_PER_PARAMETER * len(names))))
    if fit.status <= 0 or not np.all(np.isfinite(fit.fun)):
        raise ArgumentError(f"calibrate: the fit did not converge in {fit.nfev} evaluations ({fit.message}); "
                            f"the measurements may disagree with each other or with the vehicle")
    values = fit.x.tolist()
    return {**vehicle, **dict(zip(names, values))}, int(fit.nfev), [(*p, x) for p, x in zip(params, values)]


def calibrate(vehicle: Any = None, traces: Sequence[str | Path | Measurement] = (),
              columns: str | Mapping[str, str] | None = None, figures: Sequence[str] | bool | None = None,
              prior: float | None = None, left_out: bool = True) -> Calibration:
    """Fits ``vehicle``'s fuel model to its own measurements: ``traces`` (CSV files,
    :func:`read_trace`; ``columns`` maps their column names) or, for a test car
    (``testcar:...``), ``figures`` (True for every figure its row has, or a list of
    :data:`FIGURES`). ``prior`` weighs the pull towards the starting values (default
    :data:`PRIOR` by kind). With two or more measurements, each is also predicted by a fit on
    the others (``left_out=False``: not). Returns a :class:`Calibration`; ``.write(path)``
    writes the TOML.

    Examples
    --------
    >>> import rbla_sweep as rs
    >>> c = rs.calibrate("testcar:520", figures=["bag2", "hwfet"])  # a Camry: mpg predicted / measured - 1, %
    >>> [(round(m["start_error_pct"], 1), round(m["error_pct"], 1)) for m in c.measurements]
    [(-12.2, -4.1), (-11.1, -6.2)]
    """
    spec = defaults.VEHICLE if vehicle is None else vehicle
    traces = paths("traces", traces)
    if figures is not None and not isinstance(figures, bool):
        figures = paths("figures", figures)
    if figures and traces:
        raise ArgumentError("calibrate: give traces or test figures, not both")
    if figures:
        if not (isinstance(spec, str) and spec.startswith("testcar:")):
            raise ArgumentError(f"figures: the test figures are a test car's (--vehicle testcar:ROW|MAKE MODEL|FILE.csv:ROW; "
                                f"got {str(spec)!r:.60})")
        row = test_car_row(spec)
        data = figure_measurements(row, None if figures is True else list(figures))
        start = resolve_test_car(spec)
    else:
        if not traces:
            raise ArgumentError("calibrate: nothing to fit: give one or more traces (--trace FILE) or, for a test car, "
                                "its figures (--from-test-car)")
        start = resolve_vehicle(spec)
        data = [t if isinstance(t, Measurement) else read_trace(t, columns) for t in traces]
    kind = data[0].kind
    if prior is None:
        prior = PRIOR[kind]
    if isinstance(prior, bool) or not isinstance(prior, (int, float)) or not (0 <= prior <= MAX_PRIOR):
        raise ArgumentError(f"prior: must be a number from 0 to {MAX_PRIOR:g} (got {prior!r:.40})")
    start = {k: x for k, x in start.items() if k != "calibration"}
    _check_measurements(start, data)
    fitted, evaluations, found = _fit(start, data, float(prior))
    table = []
    for name, lo, hi, value in found:
        at = "lower" if math.isclose(value, lo, rel_tol=1e-6, abs_tol=1e-9 * (hi - lo)) else \
            "upper" if math.isclose(value, hi, rel_tol=1e-6, abs_tol=1e-9 * (hi - lo)) else None
        table.append({"name": name, "start": float(start[name]), "fitted": value, "lo": lo, "hi": hi, "at_bound": at})
    measured = []
    for i, m in enumerate(data):
        row = {"name": m.name, "kind": m.kind, "quantity": "fuel" if m.kind == "trace" else "mpg",
               "start_error_pct": m.error_pct(start), "error_pct": m.error_pct(fitted)}
        if m.kind == "trace":  # the second-by-second curve's error, before and after
            row.update(start_curve_rms_pct=m.curve_rms_pct(start), curve_rms_pct=m.curve_rms_pct(fitted))
        if left_out and len(data) > 1:  # predicted by a fit on the others
            others, _, _ = _fit(start, [d for j, d in enumerate(data) if j != i], float(prior))
            row["left_out_error_pct"] = m.error_pct(others)
        measured.append(row)
    fitted["name"] = f"{start['name']} (calibrated)"
    record = {"rbla_sweep": _core.__version__, "started_from": str(spec) if not isinstance(spec, Mapping) else start["name"],
              "prior": float(prior), "curve_weight": CURVE_WEIGHT, "window_s": WINDOW_S,
              "data": [{**{k: v for k, v in m.source.items()}, "name": m.name, "kind": m.kind,
                        **{k: v for k, v in r.items() if k.endswith("_pct")}} for m, r in zip(data, measured)],
              "parameters": {p["name"]: {k: v for k, v in p.items() if k != "name" and v is not None} for p in table}}
    return Calibration(fitted, start, table, measured, float(prior), evaluations, record)


def compare(cal: Calibration, n: float = 1e6, cycle: Any = None) -> dict[str, Any]:
    """What the calibration changes in the answer: the best ``fuel_saved_pct`` design of
    the default grid of about ``n`` designs under the fleet's calibration (the vehicle as it
    started) and under its own, each design's ``fuel_saved_pct`` under both (on the
    vehicle's duty cycles, else the default cycle, or ``cycle``)."""
    from ..design.designs import evaluate_design, row_design
    from ..sweep.run import grid
    from ..problem.vehicles import run_cycles

    vehicles = {"fleet": cal.start, "own": cal.vehicle}
    given = {"cycle": run_cycles(cal.start, cycle)[0]}  # the grid's cycles and the designs' the same
    out: dict[str, Any] = {}
    for label, veh in vehicles.items():
        r = grid(n, vehicle=veh, keep="pareto", fatigue=False, **given)
        front = r.pareto.filter(pl.col("fuel_saved_pct").is_not_nan())
        if front.height == 0:
            out[label] = None
            continue
        design = row_design(front.sort("fuel_saved_pct", descending=True).row(0, named=True))
        out[label] = {"design": design, **{f"fuel_saved_pct_{k}": float(evaluate_design(design, vehicle=v, **given)["fuel_saved_pct"])
                                           for k, v in vehicles.items()}}
    return out
