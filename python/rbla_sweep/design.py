"""One design end to end: geometry → mechanism (MODEL.md sections 5, 6) → cycle (section 4)
→ the thesis fuel-economy metric (section 7)."""

from __future__ import annotations

from dataclasses import asdict, dataclass, replace
from typing import Any

from . import _core
from ._core import ArgumentError
from .cycles import Cycle, resolve
from .simulate import simulate_mechanism

__all__ = ["ExtensionDesign", "DEFAULT_DESIGN", "evaluate_design", "vehicle", "vehicles"]


def vehicles() -> list[str]:
    """Names of the vehicle presets."""
    return list(_core.vehicle_presets())


def vehicle(name: str = "thesis-sedan", **overrides: float) -> dict[str, Any]:
    """A vehicle preset as a dict (mass_kg, wheel_radius_m, wheel_inertia_kgm2, base_mpg,
    mpg_penalty_per_lb), with any key overridden.

    Examples
    --------
    >>> import rbla_sweep as rs
    >>> rs.vehicle()["mass_kg"]
    907.2
    """
    v = dict(_core.vehicle_preset(name))
    unknown = set(overrides) - set(v)
    if unknown:
        raise ArgumentError(f"vehicle: unknown key(s) {', '.join(sorted(unknown))}")
    v.update(overrides)
    return v


@dataclass(frozen=True)
class ExtensionDesign:
    """A helical extension spring design (the thesis' type): springs on a drum, two trains.

    The defaults are a feasible design found by a random search over the thesis bounds
    for the thesis sedan on UDDS with a modest mass (under 90 kg of RBLA); they are a
    starting point, not an optimum (the sweep finds those)."""

    wire_d_m: float = 0.0087
    coil_d_m: float = 0.075
    active_coils: float = 130.0
    material: str = "music_wire_a228"
    n_springs: int = 4
    drum_radius_m: float = 0.044
    ratio_rb: float = 0.76
    ratio_la: float = 0.52
    axle_gear_rb_m: float = 0.102
    axle_gear_la_m: float = 0.064

    def replace(self, **changes: Any) -> ExtensionDesign:
        return replace(self, **changes)


DEFAULT_DESIGN = ExtensionDesign()


def evaluate_design(
    design: ExtensionDesign = DEFAULT_DESIGN,
    *,
    vehicle: str | dict[str, Any] = "thesis-sedan",
    cycle: Cycle | str = "udds",
    policy: str = "lockup",
    stress_model: str = "thesis",
) -> dict[str, Any]:
    """Evaluates one design on one cycle: geometry, masses, inertias, stress, feasibility
    (``feasible``, ``violations``), energies and the thesis fuel-economy metric.

    Examples
    --------
    >>> import rbla_sweep as rs
    >>> r = rs.evaluate_design()
    >>> r["feasible"], r["e_la_j"] <= r["e_rb_j"]
    (True, True)
    """
    veh = resolve_vehicle(vehicle)
    cyc = resolve(cycle)
    mech = dict(_core.evaluate_extension(vehicle=veh, stress_model=stress_model, **asdict(design)))
    sim = simulate_mechanism(
        cyc,
        base_mass_kg=veh["mass_kg"],
        wheel_radius_m=veh["wheel_radius_m"],
        policy=policy,
        **{k: mech[k] for k in ("mass_kg", "kappa", "theta_max", "ratio_rb", "ratio_la", "inertia_rb", "inertia_la")},
    ).row(0, named=True)
    e_r = veh["mass_kg"] * cyc.positive_ke_per_kg
    mpg = _core.thesis_mpg(veh, sim["e_la_j"], e_r, mech["rbla_mass_kg"])
    return {
        **asdict(design),
        **mech,
        **sim,
        "cycle": cyc.name,
        "vehicle": veh["name"],
        "e_r_j": e_r,
        "mpg": mpg,
        "mpg_gain_pct": 100.0 * (mpg / veh["base_mpg"] - 1.0),
    }


def resolve_vehicle(v: str | dict[str, Any]) -> dict[str, Any]:
    """A vehicle dict from a preset name or a dict of overrides of the default preset."""
    if isinstance(v, str):
        return vehicle(v)
    if isinstance(v, dict):
        return {**vehicle(), "name": "custom", **v}
    raise ArgumentError(f"vehicle: expected a preset name or a dict (got {v!r})")
