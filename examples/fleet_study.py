"""Which vehicles gain from a spring RBLA, and why: a fleet run over the shipped Test Car
List's cars and over the presets (``rs.fleet``), then the distribution of the best fuel
saved, the vehicles that gain most and least, and how much of the car-to-car spread the
braking energy per km, the baseline's fuel per km and the test weight explain (the R² of a
least-squares line on each, and on the three together), and the picture:

    python examples/fleet_study.py [--evals N] [--cars DIR] [--presets DIR] [OUT.png]

(default 1e5 evaluations per vehicle; ``--cars DIR`` / ``--presets DIR`` read a finished
fleet folder instead of running it; the picture defaults to docs/fleet.png). The section
"Which vehicles gain" of docs/fleet.md is this script's output.
"""

from __future__ import annotations

import argparse
import time
from pathlib import Path

import numpy as np
import polars as pl

import rbla_sweep as rs

ROOT = Path(__file__).resolve().parent.parent
EXPLAINERS = ("braking_j_per_km", "baseline_fuel_j_per_km", "test_weight_kg")


def run(vehicles: str, evals: float, folder: str | None) -> pl.DataFrame:
    """A fleet's table: read from a finished ``folder``, else run (and timed)."""
    if folder is not None:
        return pl.read_parquet(Path(folder) / "fleet.parquet")
    t = time.perf_counter()
    f = rs.fleet(vehicles, evals=evals)
    wall = time.perf_counter() - t
    print(f"{vehicles}: {f.table.height} vehicles ({len(f.skipped)} rows skipped) in {wall:.0f} s, "
          f"{f.table.height * evals / wall:,.0f} evaluations/s")
    return f.table


def r_squared(x: np.ndarray, y: np.ndarray) -> float:
    """The share of y's variance a least-squares fit on the columns of x (and a constant)
    explains."""
    a = np.column_stack([np.ones(len(y)), x])
    coef, *_ = np.linalg.lstsq(a, y, rcond=None)
    residual = y - a @ coef
    return 1.0 - float(residual @ residual) / float(((y - y.mean()) ** 2).sum())


def main() -> None:
    p = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    p.add_argument("--evals", type=float, default=1e5)
    p.add_argument("--cars", default=None, metavar="DIR", help="a finished fleet folder of the test cars")
    p.add_argument("--presets", default=None, metavar="DIR", help="a finished fleet folder of the presets")
    p.add_argument("out", nargs="?", default=str(ROOT / "docs" / "fleet.png"))
    args = p.parse_args()
    cars = run("testcars", args.evals, args.cars)
    presets = run("presets", args.evals, args.presets)
    y_col = cars["objective"][0]
    saved = cars[y_col].fill_null(0.0).to_numpy()  # a car with no design that saves gains nothing
    q = np.percentile(saved, [10, 25, 50, 75, 90])
    print(f"\n{cars.height} test cars, best {y_col}: median {q[2]:.2f} %, quartiles {q[1]:.2f}-{q[3]:.2f} %, "
          f"10th-90th percentile {q[0]:.2f}-{q[4]:.2f} %; {np.mean(saved > 0):.0%} gain at all")
    shown = ["vehicle", "test_weight_kg", "braking_j_per_km", "baseline_mpg", y_col, "rbla_mass_kg", "spring_type"]
    ranked = cars.with_columns(pl.col(y_col).fill_null(0.0)).sort(y_col, descending=True)
    with pl.Config(tbl_rows=20, tbl_cols=10, tbl_width_chars=160, fmt_str_lengths=40):
        print("\nthe cars that gain most:")
        print(ranked.head(5).select(shown))
        print("the cars that gain least:")
        print(ranked.tail(5).select(shown))
        print("\nthe presets:")
        print(presets.select(shown))
    print(f"\nhow much of the spread across the test cars each explains (R² of a straight line, {y_col}):")
    x = cars.select(EXPLAINERS).to_numpy()
    for i, name in enumerate(EXPLAINERS):
        print(f"  {name:24s} {r_squared(x[:, [i]], saved):.2f}")
    print(f"  {'all three':24s} {r_squared(x, saved):.2f}")
    # not a property of the car: how large a store its search reached
    reached = cars["rbla_mass_kg"].fill_null(0.0).to_numpy()[:, None]
    print(f"  {'rbla_mass_kg (found)':24s} {r_squared(reached, saved):.2f}")
    both = pl.concat([cars, presets], how="diagonal_relaxed")
    fig = rs.fleet_figure(rs.FleetResult(both, pl.DataFrame(), [], {}))
    Path(args.out).parent.mkdir(parents=True, exist_ok=True)
    fig.savefig(args.out, dpi=110)
    print(f"wrote {args.out}")


if __name__ == "__main__":
    main()
