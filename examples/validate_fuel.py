"""The physical model's baseline against measured cars: every row of the shipped EPA Test
Car List (model year 2022, unadjusted dynamometer fuel economy; see
python/rbla_sweep/data/vehicles/PROVENANCE.md) built as a vehicle from its own test
weight, coast-down road load, engine and transmission (nothing fitted per car), run over
hot UDDS, HWFET, US06 and FTP-75's first bag from a cold start, and compared with what the
car burned.

    python examples/validate_fuel.py [--cars]     # --cars: one line per car and cycle
"""

from __future__ import annotations

import sys

from rbla_sweep.problem.car_list import error_text
from rbla_sweep.problem.car_list import test_car_errors as car_errors


def main() -> None:
    errors = car_errors()
    if "--cars" in sys.argv:
        for r in errors.iter_rows(named=True):
            car = f"{r['make'] + ' ' + r['model']:40s} {r['cycle']:6s} {r['measured_mpg']:5.1f}"
            print(f"{car} skipped: {r['skipped']}" if r["skipped"] is not None else
                  f"{car} -> {r['predicted_mpg']:5.1f} ({r['error_pct']:+5.1f}%)")
    print(error_text(errors))


if __name__ == "__main__":
    main()
