"""The fuel model against a car measured second by second: ANL's 2018 Toyota Camry XLE on
the dynamometer (hot UDDS, and two HWFETs back to back; python/rbla_sweep/data/measured/
PROVENANCE.md), driven in the model as the Test Car List's Camry XLE/XSE at 3,625 lb. Prints
predicted and measured totals and draws both cumulative fuel curves over time:

    python examples/camry.py [OUT.png]        # default docs/camry.png
"""

from __future__ import annotations

import sys
from pathlib import Path

import numpy as np

import rbla_sweep as rs
from rbla_sweep.measured import TRACE_CAR, TRACES, measured_trace
from rbla_sweep.vehicles import resolve_vehicle

ROOT = Path(__file__).resolve().parent.parent
MJ = 1e6


def main() -> None:
    out = Path(sys.argv[1]) if len(sys.argv) > 1 else ROOT / "docs" / "camry.png"
    car = resolve_vehicle(TRACE_CAR)
    curves = []
    print(f"{car['name']}: predicted against measured fuel")
    for name in TRACES:
        cycle, measured = measured_trace(name)
        predicted = rs.baseline(car, cycle, per_step=True)["step_fuel_j"]
        err = 100 * (predicted.sum() / measured.sum() - 1)
        miles = cycle.distance_m / rs._core.UNITS["M_PER_MILE"]
        gal = car["fuel_kwh_per_gal"] * rs._core.UNITS["J_PER_KWH"]  # J per gallon
        print(f"  {name:9s} {miles:5.2f} mi  measured {measured.sum() / MJ:6.2f} MJ ({miles * gal / measured.sum():4.1f} mpg)"
              f"  predicted {predicted.sum() / MJ:6.2f} MJ ({miles * gal / predicted.sum():4.1f} mpg)  {err:+5.1f}%")
        curves.append((name, cycle, np.cumsum(measured), np.cumsum(predicted)))
    try:
        import matplotlib
        matplotlib.use("Agg")
        import matplotlib.pyplot as plt
    except ImportError:
        print("the picture needs matplotlib: pip install 'rbla-sweep[plots]'")
        return
    fig, axes = plt.subplots(2, len(curves), figsize=(11, 5.5), sharex="col", height_ratios=(1, 2.2))
    for k, (name, cycle, meas, pred) in enumerate(curves):
        t = cycle.time_s[1:]
        axes[0, k].plot(cycle.time_s, cycle.speed_mps * 3.6, color="0.4", lw=0.8)
        axes[0, k].set(title=name.replace("_", " "), ylabel="speed, km/h" if k == 0 else None)
        axes[1, k].plot(t, meas / MJ, label="measured (ANL)", color="k")
        axes[1, k].plot(t, pred / MJ, label="predicted", color="tab:orange", ls="--")
        axes[1, k].set(xlabel="time, s", ylabel="cumulative fuel, MJ" if k == 0 else None)
        axes[1, k].legend(loc="upper left", frameon=False)
    fig.suptitle("2018 Toyota Camry XLE: fuel model against the dynamometer", fontsize=11)
    fig.tight_layout()
    out.parent.mkdir(parents=True, exist_ok=True)
    fig.savefig(out, dpi=110)
    print(f"wrote {out}")


if __name__ == "__main__":
    main()
