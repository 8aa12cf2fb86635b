"""One design end to end: geometry → mechanism (docs/model.md sections 5, 6) → cycle (section 4)
→ the thesis fuel-economy metric (section 7)."""

from __future__ import annotations

from collections.abc import Mapping
from dataclasses import asdict, dataclass, replace
from types import MappingProxyType
from typing import TYPE_CHECKING, Any

import numpy as np

from .. import _core
from .._core import ArgumentError
from ..io.columns import frame
from ..problem.problem import Problem, ProblemKeywords, problem_of
from ..space.dimensions import core_design, default_rope, materials_for
from ..inputs import real

if TYPE_CHECKING:
    from typing_extensions import Unpack

__all__ = ["ExtensionDesign", "DEFAULT_DESIGN", "DEFAULT_DESIGNS", "THESIS_DESIGN", "design_parameters", "evaluate_design"]


@dataclass(frozen=True)
class ExtensionDesign:
    """A helical extension spring design (the thesis' type): springs on a drum, two trains.

    The defaults are a feasible design of the default problem and of the thesis' (see
    :data:`DEFAULT_DESIGNS`); a starting point, not an optimum (the sweep finds those).
    Other types are given as dicts."""

    wire_d_m: float = 0.00852
    coil_d_m: float = 0.085
    active_coils: float = 115.0
    material: str = "oil_tempered_a229"
    n_springs: int = 1
    drum_radius_m: float = 0.0391
    ratio_rb: float = 1.36
    ratio_la: float = 0.937
    axle_gear_rb_m: float = 0.119
    axle_gear_la_m: float = 0.0837

    def replace(self, **changes: Any) -> ExtensionDesign:
        return replace(self, **changes)

    def parameters(self) -> dict[str, Any]:
        """The design as the engine's parameters (spring index C = D / d for the coil)."""
        p = asdict(self)
        p["spring_index"] = p.pop("coil_d_m") / p["wire_d_m"]
        return {"spring_type": "extension", **p}


DEFAULT_DESIGN = ExtensionDesign()

# One feasible design of each type, both in the default problem (the measured Altima on
# UDDS, the physical model, the space sized to it, a drum's rope a straight fibre one there)
# and in the thesis' (the thesis sedan, the thesis model and space, its straight steel
# rope): of a 3e5-design Sobol sample of the thesis space (compression: 1e6
# of the sized), the design with the most fuel saved in the default problem under 90 kg of
# RBLA that gains by the thesis metric in both, rounded to three figures; starting points
# for `evaluate_design`, not optima. Only the cords save fuel on this car: every steel
# spring's mass costs more than it returns, and no compression spring of the sample gains
# even by the thesis metric (this one, among the best: -0.26 % here, -0.35 % in the
# thesis' problem). The torsion spring has 150 coils, few enough that its 0.85 m of coils
# and both trains' gears fit the room along the car's axle (1 m: the countershaft_length
# check).
DEFAULT_DESIGNS: Mapping[str, Mapping[str, Any]] = {
    "extension": DEFAULT_DESIGN.parameters(),
    "compression": {"spring_type": "compression", "material": "oil_tempered_a229", "n_springs": 1,
                    "wire_d_m": 0.00408, "spring_index": 9.33, "active_coils": 21.1, "drum_radius_m": 0.0257,
                    "axle_gear_rb_m": 0.124, "axle_gear_la_m": 0.0813, "ratio_rb": 3.62, "ratio_la": 2.61},
    "torsion": {"spring_type": "torsion", "material": "hard_drawn_a227", "n_springs": 1, "wire_d_m": 0.00567,
                "spring_index": 11.4, "active_coils": 150.0, "axle_gear_rb_m": 0.0922, "axle_gear_la_m": 0.0743,
                "ratio_rb": 2.56, "ratio_la": 1.44},
    "spiral": {"spring_type": "spiral", "material": "stainless_302", "n_springs": 8, "strip_thickness_m": 0.000591,
               "strip_width_m": 0.0797, "strip_length_m": 7.38, "axle_gear_rb_m": 0.116, "axle_gear_la_m": 0.103,
               "ratio_rb": 1.64, "ratio_la": 1.72},
    "elastomer": {"spring_type": "elastomer", "material": "natural_rubber", "n_springs": 94, "cord_d_m": 0.00811,
                  "cord_length_m": 1.85, "drum_radius_m": 0.0582, "axle_gear_rb_m": 0.0974, "axle_gear_la_m": 0.0643,
                  "ratio_rb": 0.625, "ratio_la": 0.414},
}
# read-only: a user's change would change every later use
DEFAULT_DESIGNS = MappingProxyType({t: MappingProxyType(d) for t, d in DEFAULT_DESIGNS.items()})


# The thesis' optimum for its sedan, as printed (Nieman 2014, Table 5.1, row "Sedan"): one
# extension spring of d_s 2.03 cm, D_s 8.13 cm and k 192.2 kgf/cm on a drum of r_d 2.54 cm,
# wound x_smax 127.4 cm; axle gears d_RB 5.08 cm and d_LA 9.29 cm at R_RB 0.28 and R_LA
# 0.16 (its ẍ_cmax 2.4 m/s² and l_s 223.8 cm follow from the rest). Its rate is the printed
# k, so the active coils follow from k = G d⁴ / (8 D³ N_a) (docs/model.md section 10); its travel
# is the printed x_smax (``travel_m``: θmax = x_smax / r_d), not a travel cut to the stress
# limit, so its checks say how far the printed design is from feasible. The thesis names no
# wire grade: hard-drawn A227 (every spring steel here has G = 79.3 GPa and 7850 kg/m³).
_K_PRINTED_N_PER_M = 192.2 * 9.80665 / 0.01  # kgf/cm → N/m
_G_STEEL_PA = 79.3e9
THESIS_DESIGN: Mapping[str, Any] = MappingProxyType({
    "spring_type": "extension", "material": "hard_drawn_a227", "n_springs": 1,
    "wire_d_m": 0.0203, "spring_index": 0.0813 / 0.0203,
    "active_coils": _G_STEEL_PA * 0.0203**4 / (8 * 0.0813**3 * _K_PRINTED_N_PER_M),
    "drum_radius_m": 0.0254, "axle_gear_rb_m": 0.0508, "axle_gear_la_m": 0.0929, "ratio_rb": 0.28, "ratio_la": 0.16,
    "travel_m": 1.274,
})


def row_design(row: Mapping[str, Any]) -> dict[str, Any]:
    """The design of a run's row (a mapping of its columns): its spring type and the type's
    parameters, as :func:`evaluate_design` takes it."""
    t = row["spring_type"]
    return {"spring_type": t, **{k: row[k] for k in _core.spring_parameters(t)}}


def design_parameters(design: ExtensionDesign | Mapping[str, Any]) -> dict[str, Any]:
    """A design's spring type and full parameters: an ExtensionDesign, or a dict with
    ``spring_type`` (default extension) and any parameters, the rest from that type's
    default design."""
    if isinstance(design, ExtensionDesign):
        return design.parameters()
    if not isinstance(design, Mapping):
        raise ArgumentError(f"design: expected an ExtensionDesign or a dict of parameters (got {design!r:.60})")
    t = design.get("spring_type", "extension")
    if not isinstance(t, str) or t not in DEFAULT_DESIGNS:
        raise ArgumentError(f"spring_type: unknown {t!r}; known: {', '.join(DEFAULT_DESIGNS)}")
    if "design_id" in design and "feasible" in design:  # a run's row, read back from its files:
        own = set(_core.spring_parameters(t)) | {"spring_type"}  # its parameters, not its figures
        design = {k: v for k, v in design.items() if k in own}
    flags = [k for k, v in design.items() if isinstance(v, bool)]
    if flags:  # True is 1 to Python, never a size
        raise ArgumentError(f"{flags[0]}: must be a number, not {design[flags[0]]!r}")
    return {**DEFAULT_DESIGNS[t], **design}


def evaluate_design(
    design: ExtensionDesign | Mapping[str, Any] = DEFAULT_DESIGN,
    *,
    problem: Problem | None = None,
    **keywords: Unpack[ProblemKeywords],
) -> dict[str, Any]:
    """Evaluates one design: geometry, masses, inertias, stress, feasibility (``feasible``,
    ``violations``), energies and the metrics of ``model`` ("thesis": the thesis metric;
    "physical": road load, losses and fuel) on each cycle, exactly as a sweep's row.
    ``design`` is an :class:`ExtensionDesign` or a dict such as ``{"spring_type":
    "torsion", "wire_d_m": 0.01}`` (parameters not given come from :data:`DEFAULT_DESIGNS`);
    a drum spring's dict may give ``travel_m``, the travel it is built with (as
    :data:`THESIS_DESIGN` does), instead of the largest its limits allow. The problem's
    keywords default as :func:`rbla_sweep.problem`'s, as every run's do (no cycle: the
    vehicle's duty cycles, else UDDS), or give a ``problem``.

    Parameters
    ----------
    design
        The design: an :class:`ExtensionDesign`, a dict with ``spring_type`` and any of
        its parameters, or a run's row.
    problem
        The problem (:func:`rbla_sweep.problem`), instead of its keywords.
    **keywords
        :class:`rbla_sweep.problem.problem.ProblemKeywords`: the problem's keywords.

    Returns
    -------
    dict
        The design's row, as a sweep writes it, with the vehicle's and the first cycle's
        names.

    Examples
    --------
    >>> import rbla_sweep as rs
    >>> r = rs.evaluate_design()
    >>> r["feasible"], r["e_la_j"] <= r["e_rb_j"]
    (True, True)
    >>> p = rs.evaluate_design({"spring_type": "torsion"}, model="physical")
    >>> p["fuel_j"] > 0, p["fuel_saved_pct"] < 0  # this steel spring's mass costs more than it returns
    (True, True)
    """
    params = design_parameters(design)
    p = problem_of(problem, keywords)
    veh, cycles, model = p.vehicle, p.cycles, p.model
    t = params.pop("spring_type")
    if "rope_material" in _core.spring_parameters(t):  # a drum's rope, if not given: the space's
        params = {**default_rope(p.space), **params}
    travel = params.pop("travel_m", None)
    if travel is not None:
        if t not in ("extension", "compression", "elastomer"):
            raise ArgumentError(f"travel_m: only a spring on the drum has a strap travel, not a {t} spring")
        travel = real("travel_m", travel)
    if params.get("material") not in materials_for(t, sized=True):  # as a sweep refuses it
        raise ArgumentError(f"material: {params.get('material')} does not suit {t} springs; "
                            f"they take {', '.join(materials_for(t, sized=True))}")
    context = p.context if travel is None else _core.SweepContext(**p.context_args(travel))
    # the row a sweep writes, from the core's one-design entry point, and the design's checks
    own = _core.Design(t, params, context).figures()  # checks the parameters, naming a bad one
    row = frame(_core.DesignSpace.designs([(t, np.array([core_design(t, params)]))]).chunk(context)).row(0, named=True)
    return {
        **row,
        **params,
        "checks": own["checks"],
        "clearance_rb_m": own["clearance_rb_m"],
        "clearance_la_m": own["clearance_la_m"],
        "mass_kg": own["mass_kg"],
        "spring_type": t,
        "cycle": cycles[0].name,
        "vehicle": veh["name"],
        "e_r_j": veh["mass_kg"] * cycles[0].positive_ke_per_kg,
    }


