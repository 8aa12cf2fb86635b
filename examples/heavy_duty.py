"""Heavy vehicles against a car: for each heavy preset on each of its duty cycles (and the
midsize sedan and the default car on UDDS for contrast), in the space sized to the vehicle
(``space="sized"``, the physical model's default),
the baseline against its published range, the braking energy the cycle offers, and the best
design's fuel saved, mass, spring and recovered_share from ``optimize`` with the grid's best
beside it; then a picture of each front, fuel saved against RBLA mass:

    python examples/heavy_duty.py [--evals N] [--grid N] [OUT.png]   # default 1e6, 1e6, docs/heavy_duty.png

(a grid of the sized space is cheap, most of its designs failing a check before any cycle
runs: 1e6 designs take about half a second here).

The table of docs/heavy-vehicles.md is this script's output at the defaults.
"""

from __future__ import annotations

import argparse
from pathlib import Path

import numpy as np
import polars as pl

import rbla_sweep as rs
from rbla_sweep import defaults
from rbla_sweep.problem.vehicles import DUTY_CYCLES, resolve_vehicle

from heavy_baselines import RANGES as HEAVY_RANGES

ROOT = Path(__file__).resolve().parent.parent

# published in-service fuel economy of the class, mpg (docs/heavy-vehicles.md)
RANGES = {**HEAVY_RANGES, "midsize-sedan": "-", "default-car": "-"}
# (label, vehicle, cycle): each heavy preset on its duty cycles, then two cars on UDDS
RUNS = ([(v, v, c) for v, cycles in DUTY_CYCLES.items() for c in cycles]
        + [("midsize-sedan", "midsize-sedan", "udds"), ("default-car", defaults.VEHICLE, "udds")])


def front_2d(front: pl.DataFrame) -> pl.DataFrame:
    """The designs no other beats in both fuel saved (more) and RBLA mass (less)."""
    f = front.sort(["rbla_mass_kg", "fuel_saved_pct"], descending=[False, True])
    best = -np.inf
    keep = []
    for x in f["fuel_saved_pct"]:
        keep.append(x > best)
        best = max(best, x)
    return f.filter(pl.Series(keep))


def _edges(report: dict | None) -> str:
    """The parameters a run's best design sits on the edge of the space of, or "none"; and
    the vehicle's own limits that stop it."""
    if not report:
        return "-"
    space = ", ".join(f"{e['parameter']} ({e['side']})" for e in report["at_bounds"]) or "none"
    own = sorted({e["limit"] for e in report["at_vehicle_limits"]})
    return space + (f" (vehicle: {', '.join(own)})" if own else "")


def main() -> None:
    p = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    p.add_argument("--evals", type=float, default=1e6)
    p.add_argument("--grid", type=float, default=1e6)
    p.add_argument("out", nargs="?", default=str(ROOT / "docs" / "heavy_duty.png"))
    args = p.parse_args()
    table = rs.cycle_table()
    print(f"{'vehicle':14s} {'cycle':21s} {'baseline mpg':>12s}  {'range':33s} {'braking kJ/km':>13s} "
          f"{'fuel saved':>10s} {'grid':>7s} {'RBLA kg':>8s} {'spring':22s} {'recovered':>9s}  on bounds (optimize; grid)")
    fronts = []
    for label, v, c in RUNS:
        veh = resolve_vehicle(v)
        base = rs.baseline(v, c)["mpg"]
        braking = table.filter(pl.col("name") == c)["braking_j_per_kg_km"][0] * veh["mass_kg"] / 1e3
        opt = rs.optimize(args.evals, vehicle=v, cycle=c, model="physical", space="sized", fatigue=False)
        grid = rs.grid(args.grid, vehicle=v, cycle=c, model="physical", space="sized", keep="pareto", fatigue=False)
        front = opt.pareto.filter(pl.col("fuel_saved_pct").is_not_nan())
        g = grid.summary["best"]["fuel_saved_pct (max)"]
        grid_best = f"{g['fuel_saved_pct']:6.2f}%" if g else "   none"
        if front.height == 0:
            print(f"{label:14s} {c:21s} {base:12.2f}  {RANGES[label]:33s} {braking:13.1f}  no design saves fuel")
            continue
        best = front.sort("fuel_saved_pct", descending=True).row(0, named=True)
        edges = "; ".join(_edges(r.summary["bounds"]["fuel_saved_pct (max)"]) for r in (opt, grid))
        spring = f"{best['spring_type']}, {best['material']}"
        print(f"{label:14s} {c:21s} {base:12.2f}  {RANGES[label]:33s} {braking:13.1f} {best['fuel_saved_pct']:9.2f}% "
              f"{grid_best:>7s} {best['rbla_mass_kg']:8.0f} {spring:22s} {best['recovered_share']:9.3f}  {edges}")
        fronts.append((f"{label} / {c}", front_2d(front)))
    try:
        import matplotlib
        matplotlib.use("Agg")
        import matplotlib.pyplot as plt
    except ImportError:
        print("matplotlib is needed for the picture: pip install matplotlib")
        return
    fig, ax = plt.subplots(figsize=(8, 5))
    for label, f in fronts:
        ax.plot(f["rbla_mass_kg"], f["fuel_saved_pct"], marker=".", label=label)
    ax.set_xscale("log")
    ax.axhline(0, color="grey", lw=0.5)
    ax.set_xlabel("RBLA mass, kg")
    ax.set_ylabel("fuel saved, %")
    ax.set_title("Best fuel saved for each RBLA mass (space sized to the vehicle, optimize)")
    ax.legend(fontsize=8)
    fig.tight_layout()
    Path(args.out).parent.mkdir(parents=True, exist_ok=True)
    fig.savefig(args.out, dpi=120)
    print(f"wrote {args.out}")


if __name__ == "__main__":
    main()
