"""Rust kernel vs the plain-numpy reference on the same mechanisms, in one process.

    python benches/reference_ratio.py [N]

Prints both times and their ratio (ratios survive a noisy machine; absolute times don't).
"""

from __future__ import annotations

import sys
import time
from pathlib import Path

import numpy as np

sys.path.insert(0, str(Path(__file__).resolve().parent.parent / "tests"))

import rbla_sweep as rs  # noqa: E402
from reference import random_mechanisms, reference_kernel  # noqa: E402


def main() -> None:
    n = int(float(sys.argv[1])) if len(sys.argv) > 1 else 20_000
    cyc = rs.Cycle.builtin("udds")
    mech = random_mechanisms(np.random.default_rng(0), n)
    t0 = time.perf_counter()
    reference_kernel(cyc.time_s, cyc.speed_mps, cyc.grade_rad, wheel_radius_m=0.3048, **mech)
    t_ref = time.perf_counter() - t0
    t0 = time.perf_counter()
    rs.simulate_mechanism(cyc, base_mass_kg=907.2, wheel_radius_m=0.3048, **mech)
    t_rust = time.perf_counter() - t0
    print(f"{n} mechanisms over UDDS (thesis model, lockup)")
    print(f"numpy reference {t_ref:8.3f} s  {n / t_ref:12,.0f} designs/s")
    print(f"rust kernel     {t_rust:8.3f} s  {n / t_rust:12,.0f} designs/s")
    print(f"ratio           {t_ref / t_rust:8.1f}x")


if __name__ == "__main__":
    main()
