"""The fuel model against a car measured second by second, before and after calibrating it
to that car: ANL's 2018 Toyota Camry XLE on the dynamometer (hot UDDS, and two HWFETs back
to back; python/rbla_sweep/data/measured/PROVENANCE.md), driven in the model as the Test Car
List's Camry XLE/XSE at 3,625 lb. Prints predicted against measured totals under the
fleet's calibration, under the car's own fitted on both traces (``rs.calibrate``), and
each trace predicted by a fit on the other alone; draws the cumulative fuel curves:

    python examples/camry.py [OUT.png]        # default docs/camry.png
"""

from __future__ import annotations

import sys
from pathlib import Path

import numpy as np

import rbla_sweep as rs
from rbla_sweep.calibration.measurements import TRACE_CAR, TRACES, shipped_trace
from rbla_sweep.problem.vehicles import resolve_vehicle

ROOT = Path(__file__).resolve().parent.parent
MJ = 1e6


def main() -> None:
    out = Path(sys.argv[1]) if len(sys.argv) > 1 else ROOT / "docs" / "camry.png"
    car = resolve_vehicle(TRACE_CAR)
    traces = [shipped_trace(name) for name in TRACES]
    both = rs.calibrate(TRACE_CAR, traces=traces)
    labels = ("fleet's calibration", "own, both traces", "own, the other trace")
    print(f"{car['name']}: predicted against measured fuel (predicted / measured - 1)")
    print(f"  {'trace':9s} {'miles':>5s} {'measured':>15s}   " + "   ".join(f"{k:>20s}" for k in labels))
    curves = []
    for t in traces:
        # the trace predicted by a fit on the other alone
        other = rs.calibrate(TRACE_CAR, traces=[o for o in traces if o is not t]).vehicle
        measured = t.step_fuel_j(car)
        miles = t.cycle.distance_m / rs._core.UNITS["M_PER_MILE"]
        gal = car["fuel_kwh_per_gal"] * rs._core.UNITS["J_PER_KWH"]  # J per gallon
        predicted = {k: rs.baseline(v, t.cycle, per_step=True)["step_fuel_j"] for k, v in zip(labels, (car, both.vehicle, other))}
        cells = "   ".join(f"{p.sum() / MJ:7.2f} MJ {100 * (p.sum() / measured.sum() - 1):+6.1f}%" for p in predicted.values())
        print(f"  {t.name:9s} {miles:5.2f} {measured.sum() / MJ:6.2f} MJ ({miles * gal / measured.sum():4.1f} mpg)   {cells}")
        curves.append((t, np.cumsum(measured), {k: np.cumsum(p) for k, p in predicted.items()}))
    print("  fitted values (fleet -> own): " + ", ".join(
        f"{p['name']} {p['start']:.4g} -> {p['fitted']:.4g}" for p in both.parameters if abs(p["fitted"] - p["start"]) > 1e-3 * (p["hi"] - p["lo"])))
    try:
        import matplotlib
        matplotlib.use("Agg")
        import matplotlib.pyplot as plt
    except ImportError:
        print("the picture needs matplotlib: pip install 'rbla-sweep[plots]'")
        return
    fig, axes = plt.subplots(2, len(curves), figsize=(11, 5.5), sharex="col", height_ratios=(1, 2.2))
    for k, (t, meas, pred) in enumerate(curves):
        axes[0, k].plot(t.cycle.time_s, t.cycle.speed_mps * 3.6, color="0.4", lw=0.8)
        axes[0, k].set(title=t.name.replace("_", " "), ylabel="speed, km/h" if k == 0 else None)
        x = t.cycle.time_s[1:]
        axes[1, k].plot(x, meas / MJ, label="measured (ANL)", color="k")
        for (label, p), style in zip(pred.items(), ("--", ":", "-.")):
            axes[1, k].plot(x, p / MJ, label=f"predicted, {label}", ls=style)
        axes[1, k].set(xlabel="time, s", ylabel="cumulative fuel, MJ" if k == 0 else None)
        axes[1, k].legend(loc="upper left", frameon=False, fontsize=8)
    fig.suptitle("2018 Toyota Camry XLE: fuel model against the dynamometer, before and after calibrating", fontsize=11)
    fig.tight_layout()
    out.parent.mkdir(parents=True, exist_ok=True)
    fig.savefig(out, dpi=110)
    print(f"wrote {out}")


if __name__ == "__main__":
    main()
