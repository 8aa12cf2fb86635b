"""What a vehicle was measured doing, as :mod:`rbla_sweep.calibration.calibrate` fits it: a trace
(time, speed and fuel flow per sample, :func:`read_trace`; the Camry's shipped ones,
:func:`shipped_trace`) or a Test Car List row's measured figures
(:func:`figure_measurements`), each with its cycle, its source and the fit's residuals
(the module text of :mod:`rbla_sweep.calibration.calibrate` says how they are weighed)."""

from __future__ import annotations

import hashlib
import io
import math
import re
from collections.abc import Mapping, Sequence
from dataclasses import dataclass, replace
from importlib import resources
from pathlib import Path
from typing import Any

import numpy as np
import polars as pl

from .. import _core
from .._core import ArgumentError
from ..problem.car_list import measured_cycle
from ..problem.cycles import Cycle
from ..inputs import read_user_text

__all__ = ["Measurement", "read_trace", "parse_columns", "shipped_trace", "figure_cycle", "figure_measurements",
           "FIGURES", "ROLES", "TRACES", "TRACE_CAR", "CURVE_WEIGHT", "WINDOW_S", "GASOLINE_G_PER_CM3"]

# a trace's curve: its fuel in windows of this length, their root mean square weighed this
# much against the trace's total
CURVE_WEIGHT = 0.1
WINDOW_S = 10.0
# the density a flow in g/s is read at, g/cm³: US certification gasoline (E10) is about
# 0.74-0.75; assumed, as no trace states its fuel's (a diesel's trace: give cm³/s)
GASOLINE_G_PER_CM3 = 0.743
J_PER_KWH, L_PER_GAL = _core.UNITS["J_PER_KWH"], _core.UNITS["L_PER_GAL"]  # units.rs
# ANL's 2018 Camry XLE on the dynamometer (data/measured/PROVENANCE.md): trace → file
TRACES = {"hot_udds": "61811012_hot_udds.csv", "hwfet_x2": "61811013_hwfet_x2.csv"}
# the traces carry no road load: the MY2022 Camry XLE/XSE row at 3,625 lb, the nearest
# stated one (same platform and powertrain family; PROVENANCE.md)
TRACE_CAR = "testcar:520"
# the roles of a trace's columns, and ANL D3's own names for them
ROLES = ("time_s", "speed_mps", "speed_kmh", "speed_mph", "fuel_ccps", "fuel_gps")
# each speed role's unit in m/s (units.rs)
SPEED_MPS = {"speed_mps": 1.0, "speed_kmh": 1 / 3.6, "speed_mph": _core.UNITS["MPS_PER_MPH"]}
# the other units a fuel economy figure is given in, as mpg of a figure x in them: L/100 km
# (100 km over the gallon's litres per mile), km/L
MPG_OF = {"L/100 km": lambda x: 100 * _core.UNITS["L_PER_GAL"] / (x * _core.UNITS["MPS_PER_MPH"] * 3.6),
          "km/L": lambda x: x * _core.UNITS["L_PER_GAL"] / (_core.UNITS["MPS_PER_MPH"] * 3.6)}
_D3 = [(re.compile(r"^Time\[s\]$"), "time_s"), (re.compile(r"^Dyno_Spd\[mph\]$"), "speed_mph"),
       (re.compile(r"^Eng_FuelFlow\w*\[ccps\]$"), "fuel_ccps"), (re.compile(r"^Eng_FuelFlow\w*\[gps\]$"), "fuel_gps")]

# a Test Car List row's measured figures: name → its column
FIGURES: dict[str, str] = {"bag1": "ftp_bag1_mpg", "bag2": "ftp_bag2_mpg", "bag3": "ftp_bag3_mpg",
                           "hwfet": "hwfet_mpg", "us06": "us06_mpg"}


@dataclass(frozen=True)
class Measurement:
    """One measured test: its cycle and what the vehicle burned on it, as fuel per step (a
    trace, cm³ from sample i to i + 1) or as mpg (a figure), and where it comes from (a
    file's SHA-256, or a test car's column)."""

    name: str
    kind: str  # "trace" | "figure"
    cycle: Cycle
    source: dict[str, Any]
    step_fuel_cm3: np.ndarray | None = None
    mpg: float | None = None
    where: str | None = None  # a trace's path as the user gave it, for what refuses it

    @property
    def label(self) -> str:
        """How a refusal names the measurement: a trace by its path, a figure by its name."""
        return self.where or self.source.get("file") or self.name

    def step_fuel_j(self, vehicle: Mapping[str, Any]) -> np.ndarray:
        """A trace's fuel per step in J of the vehicle's fuel (its ``fuel_kwh_per_gal``)."""
        return self.step_fuel_cm3 * vehicle["fuel_kwh_per_gal"] * J_PER_KWH / (L_PER_GAL * 1e3)

    def error_pct(self, vehicle: Mapping[str, Any]) -> float:
        """Predicted over measured − 1, %: total fuel for a trace, mpg for a figure."""
        if self.kind == "trace":
            predicted = _core.baseline(dict(vehicle), self.cycle.arrays(), None, False)["fuel_j"]
            return 100 * (predicted / float(self.step_fuel_j(vehicle).sum()) - 1)
        return 100 * (_core.baseline(dict(vehicle), self.cycle.arrays(), None, False)["mpg"] / self.mpg - 1)

    def residuals(self, vehicle: Mapping[str, Any]) -> np.ndarray:
        """The fit's residuals of this measurement (module text)."""
        if self.kind == "figure":
            return np.array([math.log(_core.baseline(dict(vehicle), self.cycle.arrays(), None, False)["mpg"] / self.mpg)])
        total, curve = self._trace_residuals(vehicle)
        return np.concatenate([[total], CURVE_WEIGHT * curve / math.sqrt(len(curve))])

    def curve_rms_pct(self, vehicle: Mapping[str, Any]) -> float:
        """A trace's curve error: the root mean square of each window's (predicted −
        measured) fuel over the mean window's, %."""
        return 100 * float(np.sqrt(np.mean(self._trace_residuals(vehicle)[1] ** 2)))

    def shape(self, vehicle: Mapping[str, Any]) -> float:
        """How well a trace's curve follows the model's, whatever their totals: the
        correlation of predicted and measured fuel over the windows (a speed read in the
        wrong unit bends the curve, as drag and inertia go with speed unlike rolling)."""
        p, m = self._windowed(vehicle)
        return float(np.corrcoef(p, m)[0, 1]) if p.size > 1 and p.std() > 0 and m.std() > 0 else 0.0

    def _trace_residuals(self, vehicle: Mapping[str, Any]) -> tuple[float, np.ndarray]:
        """log(predicted / measured total), and each window's error over the mean window."""
        p, m = self._windowed(vehicle)
        return math.log(p.sum() / m.sum()), (p - m) / m.mean()

    def _windowed(self, vehicle: Mapping[str, Any]) -> tuple[np.ndarray, np.ndarray]:
        """A trace's predicted and measured fuel in each :data:`WINDOW_S` window, J."""
        predicted = _core.baseline(dict(vehicle), self.cycle.arrays(), None, True)["step_fuel_j"]
        windows = _windows(self.cycle.time_s)
        return np.add.reduceat(predicted, windows), np.add.reduceat(self.step_fuel_j(vehicle), windows)


def _windows(time_s: np.ndarray) -> np.ndarray:
    """The first step of each :data:`WINDOW_S` window of a trace's steps."""
    k = np.floor((time_s[:-1] - time_s[0]) / WINDOW_S).astype(np.int64)
    return np.flatnonzero(np.r_[True, k[1:] != k[:-1]])


def parse_columns(text: str | Mapping[str, str] | None) -> dict[str, str] | None:
    """``'Time[s]=time_s,Dyno_Spd[mph]=speed_mph,...'`` (or a mapping) as a mapping of a
    file's column names to :data:`ROLES`."""
    if text is None:
        return None
    if isinstance(text, Mapping):
        pairs = list(text.items())
    elif isinstance(text, str):
        items = [item for item in text.split(",") if item.strip()]
        bare = next((item for item in items if "=" not in item), None)
        if bare is not None:
            raise ArgumentError(f"columns: each item is FILE_COLUMN=ROLE (got {bare.strip()!r:.60})")
        pairs = [item.rpartition("=")[::2] for item in items]
    else:
        raise ArgumentError(f"columns: a mapping or FILE_COLUMN=ROLE,... (got {text!r:.60})")
    out = {}
    for name, role in pairs:
        if not isinstance(name, str) or not isinstance(role, str) or not name.strip():
            raise ArgumentError(f"columns: each item is FILE_COLUMN=ROLE (got {name!r:.40}={role!r:.40})")
        if role.strip() not in ROLES:
            raise ArgumentError(f"columns: role {role.strip()!r:.40} of {name.strip()!r:.40} is not one of {', '.join(ROLES)}")
        if name.strip() in out and out[name.strip()] != role.strip():
            raise ArgumentError(f"columns: {name.strip()!r:.40} is given two roles ({out[name.strip()]} and {role.strip()})")
        out[name.strip()] = role.strip()
    return out


def read_trace(path: str | Path, columns: str | Mapping[str, str] | None = None) -> Measurement:
    """A measured trace from a CSV: time, speed and fuel flow per sample. ``columns`` maps
    the file's column names to :data:`ROLES` (``time_s``, one of ``speed_mps|speed_kmh|
    speed_mph``, one of ``fuel_ccps`` (cm³/s) or ``fuel_gps`` (g/s)); ANL D3's names are
    recognised without it, and so is a column named as its role. Several fuel columns (a
    dual-injection engine's direct and port flows) are summed. The fuel per step is the
    flow's trapezoid."""
    text = read_user_text(path, "trace", ArgumentError)
    p = Path(path)
    try:
        names = pl.read_csv(io.StringIO(text), n_rows=0, infer_schema_length=0).columns
    except pl.exceptions.PolarsError as e:
        raise ArgumentError(f"trace {str(p)!r}: not a CSV with a header ({str(e)[:120]})") from None
    given = parse_columns(columns) or {}
    roles = dict(given)
    for name in names:  # D3's names, or a role's own, where the user gave none for that role
        for pattern, role in [*_D3, *((re.compile(f"^{r}$"), r) for r in ROLES)]:
            fuel = role.startswith("fuel_")  # every fuel flow counts
            if pattern.match(name) and name not in roles and (fuel or role not in roles.values()):
                roles[name] = role
    for name in roles:
        if name not in names:
            raise ArgumentError(f"trace {str(p)!r}: no column {name!r} (its columns: {', '.join(names)[:200]})")
    for need, options in (("time", ("time_s",)), ("speed", ("speed_mps", "speed_kmh", "speed_mph")),
                          ("fuel flow", ("fuel_ccps", "fuel_gps"))):
        found = [n for n, r in roles.items() if r in options]
        if len(found) != 1 and not (need == "fuel flow" and found):
            what = "no" if not found else "more than one"
            raise ArgumentError(f"trace {str(p)!r}: {what} {need} column ({' or '.join(options)}); map the file's "
                                f"with --columns NAME={options[0]},... (its columns: {', '.join(names)[:200]})")
    cycle = Cycle.from_csv(p, columns={n: r for n, r in roles.items() if not r.startswith("fuel_")})
    if not cycle.distance_m > 0:
        raise ArgumentError(f"trace {str(p)!r}: the vehicle never moves (its speed is 0 on every row): nothing to fit")
    fuel = {n: r for n, r in roles.items() if r.startswith("fuel_")}
    cm3 = sum(_flow_cm3(p, text, n, r, cycle.time_s.size) for n, r in fuel.items())
    step = 0.5 * (cm3[1:] + cm3[:-1]) * np.diff(cycle.time_s)
    if step.sum() <= 0:
        raise ArgumentError(f"trace {str(p)!r}: fuel column{'s' if len(fuel) > 1 else ''} {', '.join(map(repr, fuel))} "
                            f"{'sum' if len(fuel) > 1 else 'sums'} to no fuel")
    source = {"file": p.name, "sha256": hashlib.sha256(text.encode()).hexdigest(), "columns": dict(sorted(roles.items()))}
    return Measurement(cycle.name, "trace", cycle, source, step_fuel_cm3=step, where=str(p))


def _flow_cm3(p: Path, text: str, col: str, role: str, rows: int) -> np.ndarray:
    """Fuel column ``col`` of trace ``p`` (read from its ``text``) in cm³/s."""
    try:
        flow = pl.read_csv(io.StringIO(text), columns=[col], schema_overrides={col: pl.Float64})[col]
    except pl.exceptions.PolarsError as e:
        raise ArgumentError(f"trace {str(p)!r}: fuel column {col!r} is not numbers ({str(e)[:120]})") from None
    if flow.len() != rows or flow.null_count() or not np.all(np.isfinite(flow.to_numpy())):
        raise ArgumentError(f"trace {str(p)!r}: fuel column {col!r} must hold a finite number on every row")
    q = flow.to_numpy()
    if np.any(q < 0):
        i = int(np.argmax(q < 0))
        raise ArgumentError(f"trace {str(p)!r}: fuel column {col!r} is negative ({q[i]:g}) at row {i + 2}")
    return q if role == "fuel_ccps" else q / GASOLINE_G_PER_CM3


def shipped_trace(name: str) -> Measurement:
    """One of the Camry's :data:`TRACES`, as :func:`read_trace` reads it, named by its key."""
    if name not in TRACES:
        raise ArgumentError(f"trace {name!r}: unknown; known: {', '.join(TRACES)}")
    with resources.as_file(resources.files("rbla_sweep").joinpath(f"data/measured/{TRACES[name]}")) as path:
        trace = read_trace(path)
    return replace(trace, name=name, cycle=Cycle(name, trace.cycle.time_s, trace.cycle.speed_mps, trace.cycle.grade_rad),
                   where=None)


def figure_cycle(name: str) -> Cycle:
    """The cycle a test figure was measured on (FTP-75's bags: ``car_list.FTP_BAGS_S``)."""
    return measured_cycle(f"ftp75_{name}" if name.startswith("bag") else name)


def figure_measurements(row: Mapping[str, Any], figures: Sequence[str] | None = None) -> list[Measurement]:
    """A Test Car List row's measured figures (``figures``, of :data:`FIGURES`; default every
    one the row has)."""
    car = f"{row.get('make', '?')} {row.get('model', '?')} ({row.get('test_vehicle_id', '?')})"
    unknown = [f for f in figures or () if f not in FIGURES]
    if unknown:
        raise ArgumentError(f"figures: {unknown[0]!r:.40} is not a test figure; known: {', '.join(FIGURES)}")
    out = []
    for name in figures or FIGURES:
        x = row.get(FIGURES[name])
        if not (isinstance(x, (int, float)) and not isinstance(x, bool) and math.isfinite(x) and x > 0):
            if figures:
                raise ArgumentError(f"figures: test car {car} has no {name} figure ({FIGURES[name]} is {x!r:.20})")
            continue
        out.append(Measurement(name, "figure", figure_cycle(name), {"test_car": car, "column": FIGURES[name]},
                               mpg=float(x)))
    if not out:
        raise ArgumentError(f"figures: test car {car} has no measured figure to fit ({', '.join(FIGURES.values())})")
    return out
