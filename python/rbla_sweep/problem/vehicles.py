"""Vehicles: the presets (defined in the core, with their sources), user vehicles from TOML
or dicts, and the base vehicle's own fuel under the physical model (``baseline``)."""

from __future__ import annotations

from collections.abc import Mapping
from pathlib import Path
from typing import Any

import numpy as np

from .. import _core, defaults
from .._core import ArgumentError
from .cycles import Cycle, resolve
from .car_list import resolve_test_car
from ..inputs import read_user_text

__all__ = ["baseline", "load_vehicle", "resolve_vehicle", "vehicle", "vehicles", "DUTY_CYCLES", "run_cycles"]

# The built-in cycles each heavy preset works on (cycles/heavy_duty/PROVENANCE.md; the
# presets' own, rust/core/src/vehicle/presets.rs): a run with no cycle given uses them. A
# vehicle file or dict may name its own (`duty_cycles`).
DUTY_CYCLES: dict[str, tuple[str, ...]] = {
    name: tuple(cycles) for name in _core.vehicle_presets() if (cycles := _core.vehicle_preset(name)["duty_cycles"])
}


def vehicles() -> list[str]:
    """Names of the vehicle presets."""
    return list(_core.vehicle_presets())


def vehicle(name: str | Path = defaults.VEHICLE, **overrides: Any) -> dict[str, Any]:
    """A vehicle as a dict, by any name a run takes (a preset, ``testcar:...``,
    ``fastsim:...``, a vehicle TOML; :func:`resolve_vehicle`), with any key overridden;
    without a name, the vehicle every run uses when it is given none (``defaults.VEHICLE``,
    the measured Altima).

    Examples
    --------
    >>> import rbla_sweep as rs
    >>> rs.vehicle("thesis-sedan")["mass_kg"]
    907.2
    >>> rs.vehicle()["name"]
    'NISSAN ALTIMA SR/PLATINUM (FRB174)'
    """
    v = resolve_vehicle(name)
    return resolve_vehicle({**v, **overrides}) if overrides else v


def baseline(vehicle: str | dict[str, Any] = defaults.VEHICLE, cycle: Cycle | str = defaults.CYCLE,
             mass_kg: float | None = None, per_step: bool = False) -> dict[str, Any]:
    """The base vehicle's own figures under the physical model (no RBLA): mpg,
    l_per_100km, fuel_j, distance_m and the fuel bookkeeping (wheel_work_j, engine_work_j,
    launch_loss_j, inertia_j, inertia_returned_j, accessory_j, friction_j, enrichment_j,
    idle_s, traction_s, cut_s); at ``mass_kg`` if given. ``per_step`` adds arrays over the cycle's steps (step
    i from sample i to i + 1): step_fuel_j, step_wheel_work_j and step_marginal (fuel per
    joule of wheel work at the margin).

    Examples
    --------
    >>> import rbla_sweep as rs
    >>> round(rs.baseline("midsize-sedan", "hwfet")["mpg"], 1)
    45.3
    """
    veh = resolve_vehicle(vehicle)
    cyc = resolve(cycle)
    return {**_core.baseline(veh, cyc.arrays(), mass_kg, per_step), "vehicle": veh["name"], "cycle": cyc.name}


# a trace that asks more than this share of the engine's rated power at the wheels (through
# the driveline) asks what the vehicle cannot give there
POWER_MARGIN = 1.05


def shortfall(vehicle: Mapping[str, Any], cycle: Cycle) -> dict[str, float] | None:
    """Where ``vehicle`` cannot follow ``cycle`` (None where it can): the share of the
    cycle's time whose wheel power is beyond :data:`POWER_MARGIN` times what its engine
    gives through the driveline, and the worst step (its time, the power asked and the
    power the engine gives). The model burns there what its Willans line gives beyond rated
    power, for the base vehicle and every design alike; every command reports it the same."""
    b = _core.baseline(dict(vehicle), cycle.arrays(), None, True)
    dt = np.diff(cycle.time_s)
    power = b["step_wheel_work_j"] / dt
    limit = POWER_MARGIN * float(vehicle["rated_power_w"]) * float(vehicle["drivetrain_efficiency"])
    over = power > limit
    if not over.any():
        return None
    i = int(np.argmax(power))
    return {"share": float(dt[over].sum() / dt.sum()), "t_s": float(cycle.time_s[i]), "asked_w": float(power[i]),
            "gives_w": limit}


def shortfall_text(vehicle_name: str, cycle_name: str, s: Mapping[str, float]) -> str:
    """What :func:`shortfall` found, in one line."""
    share = 100 * s["share"]
    return (f"{vehicle_name} cannot follow {cycle_name} for {share:.2g} % of its time: at t = {s['t_s']:g} s it asks "
            f"{s['asked_w'] / 1e3:.0f} kW at the wheels, its engine gives {s['gives_w'] / 1e3:.0f} (the fuel there "
            "is the engine's line beyond rated power)")


# The vehicle's components and the keys each holds (the core's Vehicle, in the order of its
# file): a vehicle file or dict gives its keys in tables named after them, or flat.
COMPONENTS: dict[str, tuple[str, ...]] = {c: tuple(keys) for c, keys in _core.VEHICLE_COMPONENTS}
# the tables a vehicle file keeps and the model does not use: the record of a fit
# (rbla-sweep calibrate) and of an import (rbla-sweep import-vehicle)
RECORDS: tuple[str, ...] = tuple(_core.VEHICLE_RECORDS)


def _fields(v: Mapping[str, Any]) -> dict[str, Any]:
    """What a vehicle sets (its name and records aside; no duty cycles: none)."""
    return {k: x for k, x in v.items() if k != "name" and k not in RECORDS and x not in (None, [], ())}


def save_vehicle(v: Mapping[str, Any], out: str | Path, header: str) -> Path:
    """The vehicle ``v`` (a preset's overrides or whole, with any :data:`RECORDS`) as a
    vehicle file every command takes (``--vehicle FILE.toml``), written by the core (every
    component's fields in its table): ``header`` as its comment lines, whole or not at all,
    and checked to read back as the same vehicle."""
    from ..io.files import atomic

    resolved = resolve_vehicle(v)
    text = "".join(f"# {line}\n" for line in header.splitlines()) + _core.vehicle_to_toml(resolved)
    target = Path(out)
    with atomic(target) as tmp:
        tmp.write_text(text, encoding="utf-8")
        if _fields(load_vehicle(tmp)) != _fields(resolved):
            raise ArgumentError(f"{target}: would not read back as the vehicle")  # pragma: no cover
    return target


def resolve_vehicle(v: str | Path | Mapping[str, Any]) -> dict[str, Any]:
    """A vehicle dict from a preset name, a vehicle file (``preset = NAME`` to start from,
    then any of its keys), a measured car (``testcar:ROW``, ``testcar:MAKE MODEL`` or
    ``testcar:FILE.csv:ROW``, see :mod:`rbla_sweep.problem.car_list`), a FASTSim file
    (``fastsim:FILE``), or a dict of a file's keys (the thesis sedan's unless it names its
    ``preset``). The dict is flat: every field (None: not given), the name, the duty cycles
    and any records."""
    if isinstance(v, str) and v.startswith("testcar:"):
        return resolve_test_car(v)
    if isinstance(v, str) and v.startswith("fastsim:"):
        from .fastsim import read_fastsim

        return resolve_vehicle(read_fastsim(v.removeprefix("fastsim:"))[0])
    if isinstance(v, Path) or (isinstance(v, str) and v.endswith(".toml")):
        return load_vehicle(v)
    if isinstance(v, str):
        return _core.vehicle_preset(v)
    if isinstance(v, Mapping):
        return _core.vehicle_from_table(dict(v), "custom")
    raise ArgumentError(f"vehicle: expected a preset name, a .toml path or a dict (got {v!r})")


def run_cycles(vehicle: Mapping[str, Any], cycle: Any) -> tuple[Any, str]:
    """The cycles a run uses and where they come from: ``cycle`` when given ("given"),
    else the vehicle's duty cycles ("the vehicle's duty cycles"), else the default cycle
    ("default")."""
    if cycle is not None:
        return cycle, "given"
    duty = list(vehicle.get("duty_cycles") or ())
    if duty:
        return duty, "the vehicle's duty cycles"
    return defaults.CYCLE, "default"


def load_vehicle(path: str | Path) -> dict[str, Any]:
    """A user vehicle from its file (read by the core: rbla_core::vehicle::file):
    ``name`` (default the file's stem), optionally ``preset`` (the preset it modifies,
    default thesis-sedan), ``duty_cycles`` (the cycles a run uses when none is given), any
    vehicle keys (see ``rbla-sweep vehicles --keys``) in the tables of the components that
    hold them (``[chassis]``, ``[thesis]``, ``[road_load]``, ``[engine]``,
    ``[transmission]``, ``[package]``) or flat, and the records ``[calibration]`` (of
    ``rbla-sweep calibrate``) and ``[source]`` (of ``rbla-sweep import-vehicle``), kept
    and not used by the model. An error names the file and the key."""
    p = Path(path)
    text = read_user_text(p, "vehicle")
    try:
        return _core.vehicle_from_toml(text, p.stem)
    except ArgumentError as e:
        raise ArgumentError(f"vehicle file {str(p)!r}: {e}") from None
