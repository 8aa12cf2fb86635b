"""The test-figure route of `rbla-sweep calibrate` over the shipped Test Car List: each car
that has a US06 figure is fitted on its own FTP-75 bags 1-3 and HWFET figures
(``rs.calibrate(car, figures=[...])``), and its US06 is predicted, against the fleet's one
calibration predicting the same figure:

    python examples/calibrate_test_cars.py        # about 20 s

Prints the median and 90th percentile |error| of both, and the share of cars its own fit
predicts worse than the fleet's by over 2 points (docs/calibration.md's
figures are this script's output).
"""

from __future__ import annotations

import numpy as np
import polars as pl

import rbla_sweep as rs
from rbla_sweep.calibration.measurements import FIGURES, figure_measurements
from rbla_sweep.problem.car_list import test_car_vehicle

FIT = ["bag1", "bag2", "bag3", "hwfet"]
PREDICT = "us06"


def errors(cars: pl.DataFrame) -> pl.DataFrame:
    """Per car with a US06 figure: the fleet's and its own calibration's US06 error, %
    (``cars``: rows of the shipped file with their index in ``_row``)."""
    rows = []
    for i, row in enumerate(cars.iter_rows(named=True)):
        if row.get("us06_mpg") is None or any(row.get(c) is None for c in ("ftp_bag1_mpg", "hwfet_mpg")):
            continue
        try:
            car = test_car_vehicle(row)
        except rs.ArgumentError:
            continue  # a row the model cannot build (the fleet's table lists them)
        target = figure_measurements(row, [PREDICT])[0]
        cal = rs.calibrate(f"testcar:{row['_row']}", figures=[f for f in FIT if row.get(FIGURES[f]) is not None],
                           left_out=False)
        rows.append({"make": row["make"], "model": row["model"], "fleet_pct": target.error_pct(car),
                     "own_pct": target.error_pct(cal.vehicle)})
    return pl.DataFrame(rows)


def main() -> None:
    cars = rs.test_cars().with_row_index("_row")
    e = errors(cars)
    fleet, own = e["fleet_pct"].abs().to_numpy(), e["own_pct"].abs().to_numpy()
    print(f"{e.height} cars with a US06 figure, fitted on {', '.join(FIT)}; US06 predicted (predicted / measured mpg - 1):")
    for name, x in (("the fleet's calibration", fleet), ("its own calibration", own)):
        print(f"  {name:24s} median |error| {np.median(x):4.2f} %   90th percentile {np.quantile(x, 0.9):4.2f} %")
    worse = float(np.mean(own > fleet + 2.0)) * 100
    print(f"  its own worse than the fleet's by over 2 points: {worse:.1f} % of the cars")


if __name__ == "__main__":
    main()
