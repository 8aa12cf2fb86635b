"""Stored energy per kg of spring for every spring type, at each stress model's allowable:
the best feasible design of a Sobol sample of each type's default space (thesis sedan,
UDDS), next to the bound of its loading for a uniformly shaped, fully used spring:
τ²/(4 G ρ) for round wire in torsion (helical bodies), σ²/(8 E ρ) for round wire in
bending (torsion springs), σ²/(6 E ρ) for a strip in bending (spiral), ½ E ε²/ρ for a cord
in tension (elastomer), at the best design's allowable.

    python examples/energy_density.py [N]     # N designs per type, default 20000

Prints the table of docs/springs.md (markdown).
"""

from __future__ import annotations

import sys


import rbla_sweep as rs

MODELS = ("material", "static", "thesis")


def bound(t: str, allowable_pa: float, material: str) -> float:
    """The energy density of the fully used section at the allowable (see the module)."""
    m = {x["name"]: x for x in rs._core.material_table()}[material]
    e, g, rho = m["youngs_modulus_pa"], m["shear_modulus_pa"], m["density_kgm3"]
    if t in ("extension", "compression"):
        return allowable_pa**2 / (4 * g * rho)
    if t == "torsion":
        return allowable_pa**2 / (8 * e * rho)
    if t == "spiral":
        return allowable_pa**2 / (6 * e * rho)
    return 0.5 * allowable_pa**2 / e / rho


def table(n: int) -> list[str]:
    rows = ["| spring type | " + " | ".join(f"{m} model: best J/kg (bound)" for m in MODELS) + " |",
            "|---|" + "---|" * len(MODELS)]
    for t in rs.SPRING_TYPES:
        only = dict([rs.space.dimensions.parse_param(f"spring_type={t}", rs.DEFAULT_SPACE)])
        cells = []
        for model in MODELS:
            r = rs.sample(n, method="sobol", seed=0, params=only, stress_model=model, keep="feasible", fatigue=False,
                          model="thesis", vehicle="thesis-sedan")
            assert r.designs is not None
            best = r.designs.sort("energy_density_j_per_kg", descending=True).row(0, named=True)
            b = bound(t, best["allowable_stress_pa"], best["material"])
            cells.append(f"{best['energy_density_j_per_kg']:,.0f} ({b:,.0f})")
        rows.append(f"| {t} | " + " | ".join(cells) + " |")
    return rows


if __name__ == "__main__":
    print("\n".join(table(int(float(sys.argv[1])) if len(sys.argv) > 1 else 20_000)))
