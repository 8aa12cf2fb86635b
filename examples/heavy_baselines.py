"""Each heavy preset's baseline (no RBLA) on every one of the eleven heavy-duty cycles,
beside the published range of its class; the three traces sampled at 10 Hz also decimated
to 1 Hz (every tenth sample), with the fuel cost of 105 kg more at each rate:

    python examples/heavy_baselines.py

The tables of docs/heavy-vehicles.md ("Baselines") and docs/cycles.md ("Traces sampled at
10 Hz") are this script's output.
"""

from __future__ import annotations

import rbla_sweep as rs
from rbla_sweep.problem.cycles import kind
from rbla_sweep.problem.vehicles import DUTY_CYCLES

# published in-service fuel economy of the class, mpg (docs/heavy-vehicles.md)
RANGES = {
    "city-bus": "2-4 (40-ft diesel transit buses)",
    "refuse-truck": "2-3 (refuse trucks in collection)",
    "box-truck": "9-10 (Class 4 step vans)",
}
# the shipped traces sampled at 10 Hz, each with the preset that drives it
TEN_HZ = {"orange_county_refuse": "refuse-truck", "william_h_martin_refuse": "refuse-truck",
          "hhddt_cruise": "box-truck"}
EXTRA_KG = 105.0


def decimated(cycle: rs.Cycle) -> rs.Cycle:
    """``cycle`` at every tenth sample."""
    return rs.Cycle.from_arrays(f"{cycle.name}-1hz", cycle.time_s[::10], cycle.speed_mps[::10], cycle.grade_rad[::10])


def mass_cost_pct(vehicle: str, cycle: rs.Cycle) -> float:
    """The fuel that EXTRA_KG more mass costs, % of the baseline's."""
    base = rs.baseline(vehicle, cycle)
    heavy = rs.baseline(vehicle, cycle, mass_kg=rs.vehicle(vehicle)["mass_kg"] + EXTRA_KG)
    return 100 * (heavy["fuel_j"] / base["fuel_j"] - 1)


def main() -> None:
    heavy = [n for n in rs.cycles() if kind(n) == "heavy-duty"]
    print(f"{'cycle':24s} " + " ".join(f"{v:>14s}" for v in RANGES) + "   (mpg; * a duty cycle of the preset)")
    for c in heavy:
        cells = [f"{rs.baseline(v, c)['mpg']:.2f}{'*' if c in DUTY_CYCLES[v] else ' '}" for v in RANGES]
        print(f"{c:24s} " + " ".join(f"{x:>14s}" for x in cells))
    print("published: " + "; ".join(f"{v} {r}" for v, r in RANGES.items()))
    print(f"\n{'cycle':24s} {'vehicle':13s} {'mpg 10 Hz':>9s} {'1 Hz':>6s} {'diff':>6s}  "
          f"{'+105 kg, 10 Hz':>14s} {'1 Hz':>6s} {'ratio':>6s}")
    for c, v in TEN_HZ.items():
        fine = rs.Cycle.builtin(c)
        coarse = decimated(fine)
        m10, m1 = rs.baseline(v, fine)["mpg"], rs.baseline(v, coarse)["mpg"]
        k10, k1 = mass_cost_pct(v, fine), mass_cost_pct(v, coarse)
        print(f"{c:24s} {v:13s} {m10:9.2f} {m1:6.2f} {100 * (m10 / m1 - 1):+5.1f}%  "
              f"{k10:13.2f}% {k1:5.2f}% {k10 / k1:6.2f}")


if __name__ == "__main__":
    main()
