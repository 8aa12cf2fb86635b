"""The fuel model's global calibration, fitted on the shipped EPA Test Car List file only
(python/rbla_sweep/data/vehicles/, model year 2022; see its PROVENANCE.md): one set of
values for every gasoline car, nothing per vehicle. Each row is built as a vehicle from its
own test weight, coast-down road load, engine and transmission, run over hot UDDS, HWFET
and US06, and the residuals log(predicted / measured) of all rows and cycles are
fitted in three stages within physical bounds: the speed thresholds scanned on a grid,
then the sum of squared residuals minimised (scipy's least_squares), then a Nelder-Mead
polish on what the model is judged by, the worst of each cycle's median and 90th
percentile |error| against its target (TARGETS); then, the warm values held, the cold start's extra
friction on FTP-75's cold first bag:

    python examples/fit_fuel.py            # fit, print the values, the error table and the
                                           # change against the shipped calibration
    python examples/fit_fuel.py --evaluate # only the shipped calibration's error table
    python examples/fit_fuel.py --polish N # N Nelder-Mead evaluations per polish (default 1500)
    python examples/fit_fuel.py --folds K  # K-fold cross-validation: each fold's cars predicted
                                           # by a fit on the other folds (about ten minutes for 2)

The shipped values (rust/core/src/vehicle/engine.rs, GASOLINE) are this script's output, rounded.
The idle speed (750 rpm) is set, not fitted. About eight minutes on two cores.

The model is judged on cars it was not fitted on (the rest of the selection the file comes
from), so `--folds` estimates that error within the file: the cars are split into K folds
by test vehicle (a vehicle's configurations stay together, so no fold is predicted by a fit
that saw the same car), each fold is predicted by the calibration fitted on the others,
and the error table of those out-of-fold predictions is printed beside the in-sample one.
"""

from __future__ import annotations

import sys

import numpy as np
import polars as pl
from scipy.optimize import least_squares, minimize

from rbla_sweep import _core
from rbla_sweep.calibration.calibrate import COLD_MAX, RANGES
from rbla_sweep.problem.car_list import WARM, error_table, error_text, test_cars
from rbla_sweep.problem.car_list import test_car_errors as car_errors

# (name, lower bound, upper bound): physical ranges, not fitting conveniences; a vehicle's own
# calibration (rbla-sweep calibrate) holds its values to the same
BOUNDS = RANGES


# thresholds in speed change the fuel in steps, not smoothly: scanned on a grid first, one
# at a time, the rest held
SCANS = [
    ("fuel_cut_speed_mps", np.arange(2.0, 12.5, 1.0)),    # fuel resumes below this speed
    ("converter_lockup_mps", np.arange(0.0, 16.0, 2.0)),  # the converter runs open below it
]
LOSS = "linear"


# each warm cycle's median and 90th percentile |error|, %, that the fit must not exceed: the
# model's own errors when the engine's spin-up was charged as work and none of its fall
# credited (a 1 Hz light-duty cycle hid that loss; closing the rotation's bookkeeping must
# not cost the fleet accuracy)
TARGETS = {"udds": (4.3, 11.1), "hwfet": (3.6, 9.0), "us06": (3.5, 8.3)}
MAX_POLISH = 1500
WARM_UP_S = 150.0  # the cold start's time constant, set (see main)


def _simplex(x: np.ndarray, lo: np.ndarray, hi: np.ndarray) -> np.ndarray:
    """A start simplex of steps of 2% of each parameter's range, inside the bounds."""
    step = 0.02 * (hi - lo)
    points = [x] + [np.clip(x + np.where(np.arange(len(x)) == i, np.where(x + step[i] <= hi[i], step[i], -step[i]), 0),
                            lo, hi) for i in range(len(x))]
    return np.array(points)


def cost(r: np.ndarray) -> float:
    """least_squares' cost of residuals r (its linear loss: half the sum of squares)."""
    return float(0.5 * np.sum(r**2))


def residuals(errors) -> np.ndarray:
    e = errors["error_pct"].drop_nulls().to_numpy()
    return np.log1p(e / 100)


# where the fit starts (the values of a first fit of the same model, rounded), so that
# running the script again gives the same result whatever is shipped
START = {"marginal_efficiency": 0.45, "friction_mep_pa": 144e3, "friction_power_exponent": 0.5,
         "enrichment_per_mpa": 0.12, "engine_inertia_kgm2_per_l": 0.12, "shift_rpm": 1140.0,
         "manual_shift_rpm": 1450.0,
         "shift_rpm_per_power": 970.0, "shift_rpm_per_mps2": 1000.0, "launch_rpm": 1330.0,
         "converter_lockup_mps": 8.0, "open_converter_efficiency": 0.92, "fuel_cut_speed_mps": 4.0,
         "accessory_w": 800.0, "drivetrain_efficiency": 0.98}


def folds(cars: pl.DataFrame, k: int) -> list[pl.DataFrame]:
    """``cars`` in ``k`` folds of whole test vehicles (every configuration of a vehicle in
    the same fold), the vehicles dealt in a fixed shuffled order: the same folds every run."""
    ids = sorted(cars["test_vehicle_id"].unique())
    order = np.random.default_rng(2022).permutation(len(ids))
    fold_of = {ids[j]: i % k for i, j in enumerate(order)}
    assigned = cars.with_columns(pl.col("test_vehicle_id").replace_strict(fold_of).alias("_fold"))
    return [assigned.filter(pl.col("_fold") == i).drop("_fold") for i in range(k)]


def _option(name: str, default: int, least: int) -> int:
    """The whole number after ``name`` on the command line (``default`` without it)."""
    if name not in sys.argv:
        return default
    i = sys.argv.index(name) + 1
    text = sys.argv[i] if i < len(sys.argv) else ""
    if not text.isdigit() or int(text) < least:
        print(f"fit_fuel.py: {name}: a whole number, at least {least} (got {text!r})", file=sys.stderr)
        sys.exit(2)
    return int(text)


def main() -> None:
    max_polish = _option("--polish", MAX_POLISH, 0)
    k = _option("--folds", 0, 2)
    cars = test_cars()
    shipped = dict(_core.GASOLINE_CALIBRATION)
    errors = car_errors(cars)
    print("shipped calibration:")
    print(error_text(errors))
    for reason in sorted(errors["skipped"].drop_nulls().unique()):
        print(f"  skipped: {reason}")
    if "--evaluate" in sys.argv:
        return
    if k:
        parts = folds(cars, k)
        predicted = []
        for i, part in enumerate(parts):
            print(f"\n=== fold {i + 1} of {k}: fitted on the other {cars.height - part.height} rows, "
                  f"predicting its {part.height}")
            predicted.append(car_errors(part, fit(pl.concat([p for j, p in enumerate(parts) if j != i]), shipped, max_polish)))
        print(f"\nout of fold ({k} folds; each row predicted by the fit on the folds without it):")
        print(error_text(pl.concat(predicted)))
        print("in sample (the shipped calibration, fitted on every row):")
        print(error_text(errors))
        return
    fit(cars, shipped, max_polish)


def fit(cars: pl.DataFrame, shipped: dict[str, float], max_polish: int) -> dict[str, float]:
    """The calibration fitted on ``cars`` (printing each stage against ``shipped``)."""
    held = {n: START[n] for n, _ in SCANS}
    rest = {k: x for k, x in START.items() if k not in held}
    for n, grid in SCANS:
        costs = [cost(residuals(car_errors(cars, {**rest, **held, n: x}, WARM))) for x in grid]
        held[n] = float(grid[int(np.argmin(costs))])
        print(f"\nscan of {n}: " + "  ".join(f"{x:g}: {c:.3f}" for x, c in zip(grid, costs)) + f"  -> {held[n]:g}")
    names = [n for n, _, _ in BOUNDS]
    lo, hi = np.array([b[1] for b in BOUNDS]), np.array([b[2] for b in BOUNDS])
    x0 = np.clip([START[n] for n in names], lo, hi)

    def f(x):
        return residuals(car_errors(cars, {**held, **dict(zip(names, x))}, WARM))

    lsq = least_squares(f, x0, bounds=(lo, hi), loss=LOSS, diff_step=1e-3, x_scale=(hi - lo))
    print(f"\nleast squares ({lsq.nfev} evaluations, status {lsq.status}):")
    print(error_text(car_errors(cars, {**held, **dict(zip(names, lsq.x))}, WARM)))

    # then on what the model is judged by: the worst of each cycle's median and 90th
    # percentile |error| against its target (a smooth maximum, the 8-norm, so Nelder-Mead
    # sees every ratio move), from the scanned start and from the least-squares values; the
    # best of the four points by that measure is the result
    def judged(x):
        t = error_table(car_errors(cars, {**held, **dict(zip(names, np.clip(x, lo, hi)))}, WARM))
        ratios = [r[k] / TARGETS[r["cycle"]][i] for r in t.iter_rows(named=True)
                  for i, k in enumerate(("median_abs_error_pct", "p90_abs_error_pct"))]
        return float(np.sum(np.array(ratios) ** 8) ** (1 / 8))

    points = [x0, lsq.x]
    for start in (x0, lsq.x):
        polish = minimize(judged, start, method="Nelder-Mead",
                          options={"maxfev": max_polish, "xatol": 1e-4, "fatol": 1e-4, "initial_simplex": _simplex(start, lo, hi)})
        points.append(np.clip(polish.x, lo, hi))
    scores = [judged(x) for x in points]
    best = points[int(np.argmin(scores))]
    found = {**held, **dict(zip(names, best))}
    which = ["the scanned start", "least squares", "polished from the start", "polished from least squares"]
    print(f"\nfitted: {which[int(np.argmin(scores))]} (the 8-norm of the ratios to their targets {min(scores):.3f}; "
          f"the four: {', '.join(f'{x:.3f}' for x in scores)})")
    for n, value in found.items():
        bound = next(((lo_, hi_) for m, lo_, hi_ in BOUNDS if m == n), None)
        at = " (at its bound)" if bound and (np.isclose(value, bound[0]) or np.isclose(value, bound[1])) else ""
        print(f"  {n:28s} {value:12.4g}   shipped {shipped[n]:10.4g}{at}")
    # last, the cold start on FTP-75's cold first bag, the warm values held: its extra
    # friction c at a warm-up time constant set, not fitted (a bag's total fixes only the
    # integral of c e^(-t/tau)): 150 s, so the engine is within 5% of warm when bag 1 ends at
    # 505 s, as the FTP's "stabilised" second bag takes it to be
    cold = {"warm_up_s": WARM_UP_S}
    cold_fit = least_squares(lambda x: residuals(car_errors(cars, {**found, **cold, "cold_friction_factor": x[0]}, ["ftp75_bag1"])),
                        [1.0], bounds=([0.0], [COLD_MAX]), diff_step=1e-3)
    found.update(cold, cold_friction_factor=float(cold_fit.x[0]))
    print(f"\ncold start (FTP-75 bag 1, tau {WARM_UP_S:g} s): cold_friction_factor {cold_fit.x[0]:.4g}   "
          f"shipped {shipped['cold_friction_factor']:.4g}")
    print(error_text(car_errors(cars, found)))
    return found


if __name__ == "__main__":
    main()
