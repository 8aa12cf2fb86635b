"""Reproduce Nieman's (2014) study: the thesis sedan on UDDS, one steel extension spring on
a drum, the thesis model (no road load, lossless gears, tau <= 500 MPa, the mpg metric of
eqs. 5.5-5.6), searched over the thesis bounds, and compared with the thesis' +8.4%
(27.4 -> 29.7 mpg). The spring is MODEL.md's extension spring: with its hooks (bending
limit 500 / 0.577 MPa) and initial tension, which the thesis did not model.

    python examples/thesis_study.py [N]      # N designs per study, default 1e6

Prints one line per study: the best feasible design by mpg gain and what it weighs; then
the thesis' own method, a constrained optimiser (here `rs.optimize` with N evaluations and
its SLSQP polish, where the thesis used fmincon) on the one-spring lockup problem, with the
checks active at its optimum.
"""

from __future__ import annotations

import sys

import rbla_sweep as rs

THESIS_GAIN_PCT = 100 * (29.7 / 27.4 - 1)  # +8.4 %


def best(n: int, label: str, params: dict, **kw: object) -> dict:
    extension = dict([rs.space.parse_param("spring_type=extension", rs.DEFAULT_SPACE)])
    r = rs.sample(n, method="sobol", seed=0, keep="pareto", stress_model="thesis", fatigue=False,
                  params={**extension, **params}, **kw)
    top = r.pareto.sort("mpg_gain_pct", descending=True).row(0, named=True)
    print(
        f"{label:44s} {top['mpg_gain_pct']:+6.2f} %  {top['mpg']:5.2f} mpg  "
        f"RBLA {top['rbla_mass_kg']:6.1f} kg (springs {top['spring_mass_kg']:6.1f} kg)  "
        f"E_LA/E_r {top['gain']:.3f}  ({r.summary['feasible']:,} feasible of {r.summary['designs']:,})"
    )
    return top


def optimised(n: int, params: dict) -> None:
    extension = dict([rs.space.parse_param("spring_type=extension", rs.DEFAULT_SPACE)])
    r = rs.optimize(n, seed=0, stress_model="thesis", fatigue=False, objectives=[("mpg_gain_pct", "max")],
                    params={**extension, **params})
    top = r.pareto.sort("mpg_gain_pct", descending=True).row(0, named=True)
    print(
        f"{'one spring, lockup, optimised':44s} {top['mpg_gain_pct']:+6.2f} %  "
        f"{top['mpg']:5.2f} mpg  RBLA {top['rbla_mass_kg']:6.1f} kg (springs {top['spring_mass_kg']:6.1f} kg)  "
        f"E_LA/E_r {top['gain']:.3f}  ({n:,} evaluations, found by {top['origin']}, {r.summary['wall_s']:.1f} s)"
    )
    for p in r.summary["polish"]:
        end = f"{p['end']:+.3f} %" if p["end"] is not None else "-"
        print(f"  polish {p['subspace']:32s} {p['start']:+.3f} % -> {end}; active: "
              f"{', '.join(p['active_checks']) or 'none'}; bounds: {', '.join(p['binding_bounds']) or 'none'}")


def main() -> None:
    n = int(float(sys.argv[1])) if len(sys.argv) > 1 else 1_000_000
    p = rs.space.parse_param
    one_spring = dict([p("n_springs=1", rs.DEFAULT_SPACE)])
    print(f"thesis: {THESIS_GAIN_PCT:+.2f} % (27.4 -> 29.7 mpg), thesis-sedan on UDDS\n")
    top = best(n, "one spring, lockup (the thesis' device)", params=one_spring)
    best(n, "one spring, ideal torque modulation", params=one_spring, policy="ideal")
    best(n, "up to eight springs on the drum, lockup", params={})
    optimised(n, params=one_spring)
    print("\nbest one-spring design:")
    for k in ("material", "wire_d_m", "coil_d_m", "active_coils", "drum_radius_m", "ratio_rb", "ratio_la",
              "axle_gear_rb_m", "axle_gear_la_m", "kappa", "theta_max", "theta_limit", "preload_nm",
              "spring_length_m", "e_rb_j", "e_la_j"):
        v = top[k]
        print(f"  {k:16s} {v:.5g}" if isinstance(v, float) else f"  {k:16s} {v}")


if __name__ == "__main__":
    main()
