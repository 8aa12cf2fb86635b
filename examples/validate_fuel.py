"""The physical model's baseline against measured cars: every row of the shipped EPA Test
Car List (model year 2022, unadjusted dynamometer fuel economy; see
python/rbla_sweep/data/vehicles/PROVENANCE.md) built as a vehicle from its own test
weight, coast-down road load and displacement (nothing fitted per car), run over hot UDDS,
HWFET and US06, and compared with what the car burned.

    python examples/validate_fuel.py [--cars]     # --cars: one line per car and cycle
"""

from __future__ import annotations

import sys

from rbla_sweep.measured import error_table
from rbla_sweep.measured import test_car_errors as car_errors


def main() -> None:
    errors = car_errors()
    if "--cars" in sys.argv:
        for r in errors.iter_rows(named=True):
            print(f"{r['make'] + ' ' + r['model']:40s} {r['cycle']:6s} {r['measured_mpg']:5.1f} -> {r['predicted_mpg']:5.1f} "
                  f"({r['error_pct']:+5.1f}%)")
    print("cycle   cars  median error  median |error|  90th pct |error|   (predicted / measured - 1)")
    for r in error_table(errors).iter_rows(named=True):
        print(f"{r['cycle']:6s} {r['cars']:5d}  {r['median_error_pct']:+11.1f}%  {r['median_abs_error_pct']:13.1f}%  "
              f"{r['p90_abs_error_pct']:15.1f}%")


if __name__ == "__main__":
    main()
