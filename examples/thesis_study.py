"""Reproduce Nieman's (2014) study: the thesis sedan on UDDS, one steel extension spring on
a drum, the thesis model (no road load, lossless gears, the mpg metric of eqs. 5.5-5.6)
with the thesis' own checks (``--stress-model thesis``: the body shear with docs/model.md
section 10's corrections against 500 MPa, 4 <= C <= 12, Table 5.1's bounds; no hook, no
initial tension, no material size table), searched over the thesis bounds, and compared
with the thesis' +8.4% (27.4 -> 29.7 mpg).

    python examples/thesis_study.py [N]      # N designs per study, default 1e6

Prints first the thesis' optimum itself as printed (rs.THESIS_DESIGN, Table 5.1) under
both policies and both stress models, with its peak shear stress against 500 MPa and its
stored energy per kg against steel's bound; then one line per study: the best feasible
design by mpg gain and what it weighs; then the thesis' own method, a constrained optimiser
(here `rs.optimize` with N evaluations and its SLSQP polish, where the thesis used fmincon)
on the one-spring lockup problem, with the checks active at its optimum; then the same
sample under today's real spring model (hooks, initial tension, the material table).
"""

from __future__ import annotations

import sys

import rbla_sweep as rs

THESIS_GAIN_PCT = 100 * (29.7 / 27.4 - 1)  # +8.4 %
# the thesis' car and metric (eqs. 5.5-5.6), which the defaults are not
CAR = dict(vehicle="thesis-sedan", model="thesis")


STEEL_SHEAR_LIMIT_PA = 500e6  # the thesis' endurance limit


def printed() -> None:
    """The thesis' optimum as printed, under the thesis' checks and under today's."""
    d = rs.THESIS_DESIGN
    m = {x["name"]: x for x in rs._core.material_table()}[d["material"]]
    # a helical spring in shear stores at most τ² / (4 G) per unit volume (uniform torsion
    # of round wire, Shigley section 10-2); at 500 MPa, per kg of steel
    bound = STEEL_SHEAR_LIMIT_PA**2 / (4 * m["shear_modulus_pa"] * m["density_kgm3"])
    for stress_model in ("thesis", "material"):
        for policy in ("lockup", "ideal"):
            r = rs.evaluate_design(d, stress_model=stress_model, policy=policy, **CAR)
            label = f"printed design, {policy}, {stress_model} checks"
            print(f"{label:44s} {r['mpg_gain_pct']:+6.2f} %  {r['mpg']:5.2f} mpg  RBLA {r['rbla_mass_kg']:6.1f} kg "
                  f"(springs {r['spring_mass_kg']:6.1f} kg)  E_LA {r['e_la_j'] / 1e3:7.1f} kJ  "
                  f"violations: {r['violations'] or 'none'}")
    r = rs.evaluate_design(d, stress_model="thesis", **CAR)
    print(f"  k {r['spring_rate_n_per_m'] / 1e3:.1f} kN/m ({d['active_coils']:.2f} active coils), x_smax "
          f"{r['travel_m']:.3f} m: peak shear (Shigley, K_W 8 F D / pi d^3) {r['peak_stress_pa'] / 1e6:,.0f} MPa, "
          f"{r['peak_stress_pa'] / STEEL_SHEAR_LIMIT_PA:.1f} x the 500 MPa it was held to")
    print(f"  stores {r['capacity_j'] / 1e3:.1f} kJ in {r['spring_mass_kg']:.2f} kg: {r['energy_density_j_per_kg']:,.0f} J/kg, "
          f"{r['energy_density_j_per_kg'] / bound:.0f} x steel's {bound:.0f} J/kg at 500 MPa\n")


def best(n: int, label: str, params: dict, stress_model: str = "thesis", **kw: object) -> dict:
    extension = dict([rs.space.dimensions.parse_param("spring_type=extension", rs.DEFAULT_SPACE)])
    r = rs.sample(n, method="sobol", seed=0, keep="pareto", stress_model=stress_model, fatigue=False,
                  params={**extension, **params}, **{**CAR, **kw})
    top = r.pareto.sort("mpg_gain_pct", descending=True).row(0, named=True)
    print(
        f"{label:44s} {top['mpg_gain_pct']:+6.2f} %  {top['mpg']:5.2f} mpg  "
        f"RBLA {top['rbla_mass_kg']:6.1f} kg (springs {top['spring_mass_kg']:6.1f} kg)  "
        f"E_LA/E_r {top['gain']:.3f}  ({r.summary['feasible']:,} feasible of {r.summary['designs']:,})"
    )
    return top


def optimised(n: int, params: dict) -> None:
    extension = dict([rs.space.dimensions.parse_param("spring_type=extension", rs.DEFAULT_SPACE)])
    r = rs.optimize(n, seed=0, stress_model="thesis", fatigue=False, objectives=[("mpg_gain_pct", "max")],
                    params={**extension, **params}, **CAR)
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
    p = rs.space.dimensions.parse_param
    one_spring = dict([p("n_springs=1", rs.DEFAULT_SPACE)])
    # the thesis' own bound on the wire (Table 5.1, up to its optimum's 20.3 mm); the
    # default space stops at the material table's 12.7 mm, which the thesis did not have
    wire = dict([p("wire_d_m=0.0008:0.0203", rs.DEFAULT_SPACE)])
    print(f"thesis: {THESIS_GAIN_PCT:+.2f} % (27.4 -> 29.7 mpg), thesis-sedan on UDDS\n")
    printed()
    top = best(n, "one spring, lockup (the thesis' device)", params={**one_spring, **wire})
    best(n, "one spring, ideal torque modulation", params={**one_spring, **wire}, policy="ideal")
    best(n, "up to eight springs on the drum, lockup", params=wire)
    optimised(n, params={**one_spring, **wire})
    best(n, "one spring, lockup, today's spring model", params=one_spring, stress_model="material")
    print("\nbest one-spring design:")
    for k in ("material", "wire_d_m", "coil_d_m", "active_coils", "drum_radius_m", "ratio_rb", "ratio_la",
              "axle_gear_rb_m", "axle_gear_la_m", "kappa", "theta_max", "theta_limit", "preload_nm",
              "spring_length_m", "e_rb_j", "e_la_j"):
        v = top[k]
        print(f"  {k:16s} {v:.5g}" if isinstance(v, float) else f"  {k:16s} {v}")


if __name__ == "__main__":
    main()
