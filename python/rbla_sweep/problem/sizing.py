"""The design space sized to the vehicle: the ranges a run searches and the limits a
design is held to follow from the vehicle and its cycles, so a bus is not offered a
sedan's store.

Two spaces (``space=`` of grid, sample, optimize, evaluate_design and inspect;
``--space`` on the command line):

- ``"thesis"`` (the default under the thesis model): the ranges of :data:`rbla_sweep.TYPE_SPACES` and the bounds
  of docs/model.md section 9, for every vehicle; the thesis study's rows bit for bit.
- ``"sized"`` (the default under the physical model): from the vehicle's largest stop on the run's cycles (½ m v² of the fastest
  approach to rest, factor ``e`` against the thesis sedan's on UDDS, at least 1) and its
  wheel torque at a given deceleration (m r_w, factor ``t`` against the thesis sedan's, at
  least 1; of the vehicle alone, so a design is the same design on every cycle):

  * springs in parallel up to 8 × e times the thesis' count (its 8 steel springs, 32 cords),
    log-spaced;
  * wire and bar from the thinnest to the thickest any material is made in (hot-coiled
    51CrV4 bar to 60 mm), strip to 10 mm thick and 0.3 m wide, rubber cords to 50 mm; a
    grid gives the cords' diameter and the strips' width one level (a store depends on
    them only through the section its count makes: see ``weight=0`` below);
  * cord lengths up to the vehicle's package length;
  * drums of 25.4 mm up to half the wheel's radius (on the countershaft beside the axle,
    as the gears, half the wheel's radius left beneath it: the vehicle's own end);
  * each drum's ropes 1 to 8 side by side, each reeved over 1 to 8 parts of line, of
    steel or of HMPE fibre (``rope_material``);
  * axle gears from the thesis' 2 in on the thesis sedan, grown as a shaft's diameter
    with the wheel torque, t^(1/3), or from the smallest the vehicle's own axle takes (its
    ``min_axle_gear_m``), up to the wheel's radius in diameter (half the wheel's radius left
    beneath the axle, the vehicle's own end); each gear's bore must pass the shaft its own
    train's torque needs (the ``axle_shaft`` check: rust/core/src/load_path.rs);
    countershaft gears up to the same and down to what
    their teeth allow (ratios from 2 in over the wheel's radius to the wheel's radius over
    ½ in); each train's face width the one its teeth need;
  * the vehicle's own limits: its package length (``package_length_m``, the longest spring
    and, in the thesis' proportion 130/170, the longest strap), the largest RBLA mass it
    may carry (``max_rbla_mass_kg``, default a tenth of its mass), its axle's smallest gear
    where it gives one, the room along its axle for the countershaft (``axle_room_m``, the
    drum or the stack of springs and both trains' gears; default a car's 1.0 m), and the
    strength of the load path (each train's gear teeth and axle shaft, the drum's rope,
    its bending fatigue and its fleet angle:
    ``rbla_sweep._core.LIMIT_NAMES``'s ``load_path``), all checked; a best design on a
    range's end that is the vehicle's own is reported as stopped by the vehicle
    (``Dimension.limits``, :mod:`rbla_sweep.space.bounds`), not as on a bound of the space;
  * the rate bounds of the thesis' drum springs (570–22,600 N/m, a sedan's) dropped.

  The comfort acceleration stays 0.25 g (a limit of the people aboard, not of the size).
"""

from __future__ import annotations

import math
from collections.abc import Mapping, Sequence
from dataclasses import dataclass
from functools import cache
from typing import Any

from .. import _core
from .._core import ArgumentError
from ..defaults import SPACE_OF_MODEL
from .cycles import Cycle, resolve
from ..space.dimensions import ROPES as ROPE_NAMES, TYPE_SPACES, Dimension, materials_for

__all__ = ["SPACES", "Demand", "demand", "sized_spaces", "limits", "space_limits", "type_spaces", "PACKAGE_LENGTH_M"]

SPACES: tuple[str, ...] = ("thesis", "sized")

# the thesis' spring package (docs/model.md section 9: 170 in), a car's unless it says otherwise
PACKAGE_LENGTH_M = 4.318
# the room along a car's axle for the countershaft's parts, m: assumed, a midsize car's rear
# track (about 1.57 m) less its tyres (0.2 m each) and each side's hub, brake and knuckle
# (about 0.1 m); a vehicle's own `axle_room_m` where it gives one
AXLE_ROOM_M = 1.0
# strap travel over package length in the thesis (130 in of 170 in)
_TRAVEL_SHARE = 3.302 / 4.318
# the largest RBLA mass as a share of the vehicle's, where the vehicle does not say
MASS_SHARE = 0.1
# the thesis' smallest gear (docs/model.md section 9: 2 in)
THESIS_GEAR_MIN_M = 0.0508
# the smallest countershaft pinion a sized space offers, ½ in: the gear teeth check stops a
# store's pinion well above it (bending on an 18-tooth pinion carries T ≤ 2.2e6 d³ N·m,
# about an eighteenth of what the solid shaft beneath it carries in torsion at yield;
# rust/core/src/load_path.rs)
SMALLEST_PINION_M = 0.0127
# A store of rubber cords depends on their count and diameter only through n d² (force,
# mass and inertia all go as the cords' total section), a stack of spiral springs on theirs
# only through n b (the stack's width): a grid over both would spend its levels on designs
# that are the same design, and put its best on the edges of the pair (the most of the
# thinnest). A grid gives the size one level, the middle of its range (weight 0), and the
# count carries the section; a search keeps both free (measured: a continuous section
# searches better than a count alone, and a wider count range worse).


@dataclass(frozen=True)
class Demand:
    """What a vehicle's cycles ask of a store: the kinetic energy of its largest stop, J."""

    largest_stop_j: float


def demand(vehicle: Mapping[str, Any], cycles: Sequence[Cycle | str]) -> Demand:
    """The stops of every cycle: each run from rest to rest (or from the start) that ends at
    rest, ½ m v² at its peak speed."""
    mass = float(vehicle["mass_kg"])
    peak_v = 0.0
    for c in cycles:
        peak = 0.0
        for x in resolve(c).speed_mps:
            if x > 0:
                peak = max(peak, float(x))
            elif peak > 0:  # back at rest: a stop
                peak_v, peak = max(peak_v, peak), 0.0
    return Demand(0.5 * mass * peak_v * peak_v)


@cache
def _reference() -> Demand:
    """The thesis sedan on UDDS: the space the thesis sized."""
    return demand(_core.vehicle_preset("thesis-sedan"), ["udds"])


def check_space(space: str | None, model: str = "thesis") -> str:
    """The space's name: ``space``, or when None the one ``model`` searches
    (``defaults.SPACE_OF_MODEL``: the thesis' under the thesis model, sized under the
    physical)."""
    if space is None:
        return SPACE_OF_MODEL[model]
    if space not in SPACES:
        raise ArgumentError(f"space: must be one of {', '.join(SPACES)} (got {space!r:.40})")
    return space


def _energy_factor(d: Demand) -> float:
    return max(1.0, d.largest_stop_j / _reference().largest_stop_j)


def package_length_m(vehicle: Mapping[str, Any]) -> float:
    return float(vehicle.get("package_length_m") or PACKAGE_LENGTH_M)


def axle_room_m(vehicle: Mapping[str, Any]) -> float:
    return float(vehicle.get("axle_room_m") or AXLE_ROOM_M)


def max_rbla_mass_kg(vehicle: Mapping[str, Any]) -> float:
    x = vehicle.get("max_rbla_mass_kg")
    return float(x) if x is not None else MASS_SHARE * float(vehicle["mass_kg"])


def min_axle_gear_m(vehicle: Mapping[str, Any]) -> float:
    """The smallest axle gear the sized space offers: the vehicle's own (its axle's), or the
    thesis' 2 in on the thesis sedan (docs/model.md section 9) grown as a shaft does with
    the wheel torque at a given deceleration, d ∝ (m r_w)^(1/3) (a solid shaft in torsion:
    Shigley, 10th ed., eq. 3-37). That is where the search's range starts; the shaft beneath
    each design's gear is checked for the design's own torque (``axle_shaft``). Measured
    (docs/load-path.md), a range from 2 in on every vehicle finds no better design and
    leaves the heavy vehicles' searches far less converged."""
    x = vehicle.get("min_axle_gear_m")
    if x is not None:
        return float(x)
    ref = _core.vehicle_preset("thesis-sedan")
    torque = float(vehicle["mass_kg"]) * float(vehicle["wheel_radius_m"]) / (ref["mass_kg"] * ref["wheel_radius_m"])
    return THESIS_GEAR_MIN_M * max(1.0, torque) ** (1 / 3)


def _largest_size_m(spring_type: str) -> float:
    sizes = {m["name"]: m["size_max_m"] for m in _core.material_table()}
    return max(sizes[m] for m in materials_for(spring_type, sized=True))


# a drum's rope over 1 to 8 parts of line (a block and tackle of up to 7 sheaves: the
# tension and the drum the rope needs fall as 1/n and 1/√n, the sheaves' losses grow), and
# 1 to 8 ropes side by side, each over its own tackle (each rope's drum 1/√k the size, the
# drum k times one rope's grooves wide: the countershaft_length check holds it to the room
# along the axle; docs/load-path.md)
ROPE_PARTS = Dimension(1, 8, integer=True)
ROPES = Dimension(1, 8, integer=True)
# and of either material: steel, whose bending fatigue over a vehicle's life asks for a drum
# some twice as large as its strength does, or HMPE fibre at its maker's smaller sheave
ROPE_MATERIALS = Dimension(values=ROPE_NAMES)


def sized_spaces(vehicle: Mapping[str, Any], d: Demand) -> dict[str, dict[str, Dimension]]:
    """Each spring type's ranges for this vehicle on cycles of demand ``d`` (the rules in
    the module's text)."""
    e = _energy_factor(d)
    lim = dict(limits(vehicle))
    package = lim["max_spring_length_m"][0]
    # a grid's levels shared evenly (weight 1): where the load path is checked, the gears'
    # sizes and the springs' count matter as much as the ratios (the thesis space gives
    # ratios 1.3, gears 0.4, counts 0.6); measured (examples/heavy_duty.py), a grid of 1e6
    # designs then keeps every heavy vehicle's and the Altima's best off the space's edges
    # the axle gear's ends: its axle below where the vehicle gives one (min_axle_gear_m),
    # the road beneath above (a gear of the wheel's radius leaves half of it under the axle)
    top = "wheel_radius_m" if lim["axle_gear_m"][1] == float(vehicle["wheel_radius_m"]) else None
    floor = "min_axle_gear_m" if vehicle.get("min_axle_gear_m") is not None else None
    gear = Dimension(*lim["axle_gear_m"], log=True, limits=(floor, top))
    ratio = Dimension(*lim["ratio"], log=True)
    trains = {"axle_gear_rb_m": gear, "axle_gear_la_m": gear, "ratio_rb": ratio, "ratio_la": ratio}
    drum = Dimension(*lim["drum_radius_m"], log=True, limits=(None, top))
    # the counts log-spaced: a store's size, like every size here, in ratios
    steel_n = Dimension(1, math.ceil(64 * e), integer=True, log=True)
    out: dict[str, dict[str, Dimension]] = {}
    for st, base in TYPE_SPACES.items():
        dims = {**base, **{k: v for k, v in trains.items() if k in base}}
        dims["material"] = Dimension(values=materials_for(st, sized=True))
        if "drum_radius_m" in dims:
            dims["drum_radius_m"] = drum
            dims["rope_parts"] = ROPE_PARTS
            dims["ropes"] = ROPES
            dims["rope_material"] = ROPE_MATERIALS
        if "wire_d_m" in dims:
            dims["wire_d_m"] = Dimension(base["wire_d_m"].lo, _largest_size_m(st), log=True)
        if st == "elastomer":
            dims["n_springs"] = Dimension(1, math.ceil(256 * e), integer=True, log=True)
            dims["cord_d_m"] = Dimension(base["cord_d_m"].lo, _largest_size_m(st), log=True, weight=0)
            # cords as long as the package holds: shorter than the thesis' shortest where it is
            dims["cord_length_m"] = Dimension(min(base["cord_length_m"].lo, package), package, log=True)
        else:
            dims["n_springs"] = steel_n
        if st == "spiral":
            dims["strip_thickness_m"] = Dimension(base["strip_thickness_m"].lo, 0.01, log=True)
            dims["strip_width_m"] = Dimension(base["strip_width_m"].lo, 0.3, log=True, weight=0)
            dims["strip_length_m"] = Dimension(base["strip_length_m"].lo, 30.0 * max(1.0, e), log=True)
        out[st] = {k: dims[k] for k in base}  # the type's parameter order
    return out


def limits(vehicle: Mapping[str, Any]) -> list[tuple[str, list[float]]]:
    """The sized space's limits for the core (``SweepContext(limits=...)``): of the
    vehicle alone."""
    package = package_length_m(vehicle)
    gear_hi = max(0.1524, float(vehicle["wheel_radius_m"]))
    gear_lo = min_axle_gear_m(vehicle)
    if gear_lo > gear_hi:  # the vehicle's own axle needs a gear the road leaves no room for
        raise ArgumentError(f"vehicle.min_axle_gear_m: {gear_lo:g} m is larger than any axle gear the vehicle has room "
                            f"for ({gear_hi:g} m: a gear of the wheel's radius leaves half of it under the axle)")
    wire = max(_largest_size_m(st) for st in ("extension", "compression", "torsion"))
    return [
        ("axle_gear_m", [gear_lo, gear_hi]),
        ("countershaft_gear_m", [0.0, gear_hi]),
        # R = d_a / d_c: down to the largest countershaft gear on the thesis' smallest axle
        # gear, up to the largest axle gear on a ½ in pinion (the gear teeth check sets how
        # small a pinion the store's torque allows)
        ("ratio", [THESIS_GEAR_MIN_M / gear_hi, gear_hi / SMALLEST_PINION_M]),
        # the drum beside the axle, as the gears: half the wheel's radius left beneath it
        ("drum_radius_m", [0.0254, max(0.1524, float(vehicle["wheel_radius_m"])) / 2]),
        ("wire_d_m", [0.0008, wire]),
        ("coil_d_m", [0.0, 12.0 * wire]),  # the largest wire at the largest index
        ("rate_n_per_m", [0.0, 1e12]),
        ("max_spring_length_m", [package]),
        ("max_travel_m", [_TRAVEL_SHARE * package]),
        ("max_rbla_mass_kg", [max_rbla_mass_kg(vehicle)]),
        ("max_countershaft_length_m", [axle_room_m(vehicle)]),
        ("load_path", [1.0]),
    ]


def space_limits(space: str | None, vehicle: Mapping[str, Any]) -> list[tuple[str, list[float]]]:
    """The limits of the space named ``space`` for the core: none for the thesis' (its
    bounds are the core's own)."""
    return [] if check_space(space) == "thesis" else limits(vehicle)


def type_spaces(space: str | None, vehicle: Mapping[str, Any],
                cycles: Sequence[Cycle | str]) -> dict[str, dict[str, Dimension]]:
    """Each spring type's ranges in the space named ``space`` (its limits for the core:
    :func:`space_limits`)."""
    if check_space(space) == "thesis":
        return TYPE_SPACES
    return sized_spaces(vehicle, demand(vehicle, cycles))
