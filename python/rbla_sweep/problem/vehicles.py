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
from .spec import read_toml

__all__ = ["baseline", "load_vehicle", "resolve_vehicle", "vehicle", "vehicles", "DUTY_CYCLES", "run_cycles"]

# The built-in cycles each heavy preset works on (cycles/heavy_duty/PROVENANCE.md): a run
# with no cycle given uses them. A vehicle TOML or dict may name its own (`duty_cycles`).
DUTY_CYCLES: dict[str, tuple[str, ...]] = {
    "city-bus": ("manhattan", "orange_county_bus"),
    "refuse-truck": ("ny_garbage_truck", "orange_county_refuse"),
    "box-truck": ("cshvr", "nyc_composite"),
}


# A vehicle's own limits on an RBLA, which a space sized to it keeps (rbla_sweep.problem.sizing):
# `package_length_m`, the longest spring it has room for (None: the thesis' 170 in, 4.318
# m), and `max_rbla_mass_kg`, the largest RBLA mass it may carry (None: a tenth of its own
# mass). The heavy presets' packages are assumed, about their wheelbases less the room the
# axles' own hardware takes: a 40-ft bus's 7.3 m, a refuse truck's 5.3 m, a Class 4 box
# truck's 4.3 m. `min_axle_gear_m`, the smallest axle gear its axle takes (None: the
# thesis' 2 in on the thesis sedan, scaled with the wheel torque: rbla_sweep.problem.sizing).
# `axle_room_m`, the length of countershaft the room along its axle holds (None: a car's
# 1.0 m, rbla_sweep.problem.sizing). The heavy presets' are assumed from their non-driven axles'
# tracks less the tyres, hubs and brakes: a bus's and a refuse truck's front axle (about
# 2.1 m) 1.5 m, a Class 4 box truck's (about 1.7 m) 1.2 m.
OWN_LIMITS = ("package_length_m", "max_rbla_mass_kg", "min_axle_gear_m", "axle_room_m")
# a vehicle that names no limits of its own (a measured car): the space's defaults
UNLIMITED: dict[str, Any] = {"duty_cycles": [], **dict.fromkeys(OWN_LIMITS)}
PACKAGE_LENGTH_M: dict[str, float] = {"city-bus": 6.0, "refuse-truck": 4.5, "box-truck": 3.5}
AXLE_ROOM_M: dict[str, float] = {"city-bus": 1.5, "refuse-truck": 1.5, "box-truck": 1.2}


def vehicles() -> list[str]:
    """Names of the vehicle presets."""
    return list(_core.vehicle_presets())


def _preset(name: str) -> dict[str, Any]:
    """A vehicle preset as a dict (the keys of ``rbla_sweep._core.VEHICLE_FIELDS``, its
    name, duty cycles and own limits; coast-down coefficients None unless given)."""
    return {**_core.vehicle_preset(name), "duty_cycles": list(DUTY_CYCLES.get(name, ())),
            "package_length_m": PACKAGE_LENGTH_M.get(name), "max_rbla_mass_kg": None, "min_axle_gear_m": None,
            "axle_room_m": AXLE_ROOM_M.get(name)}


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
    unknown = set(overrides) - set(v)
    if unknown:
        raise ArgumentError(f"vehicle: unknown key(s) {', '.join(sorted(unknown))}")
    for k, x in overrides.items():
        if k != "name" and k not in RECORDS:
            _check_field(k, x)
    v.update(overrides)
    return v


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


# no vehicle figure comes near this; larger ones only make NaN and infinite results
_LARGEST = 1e9


# The vehicle's components and the keys each holds (the core's Vehicle: its road load,
# engine and transmission): a vehicle file or dict may group its keys in tables named after
# them, or give them flat; a vehicle dict is flat.
COMPONENTS: dict[str, tuple[str, ...]] = {
    c: tuple(k for k, kc in _core.VEHICLE_COMPONENTS if kc == c)
    for c in dict.fromkeys(c for _, c in _core.VEHICLE_COMPONENTS if c)
}
COMPONENT_KEYS = frozenset(k for keys in COMPONENTS.values() for k in keys)  # the keys a component holds


def flat(v: Mapping[str, Any]) -> dict[str, Any]:
    """``v`` with the keys of its component tables (``road_load``, ``engine``,
    ``transmission``) brought to the top; an ArgumentError names a key in the wrong table
    and a key given twice."""
    out = {k: x for k, x in v.items() if k not in COMPONENTS}
    for component, keys in COMPONENTS.items():
        table = v.get(component)
        if table is None:
            continue
        if not isinstance(table, Mapping):
            raise ArgumentError(f"vehicle.{component}: must be a table of {', '.join(keys)} (got {table!r:.40})")
        for k, x in table.items():
            if k not in keys:
                home = next((c for c, ks in COMPONENTS.items() if k in ks), None)
                where = f"; it belongs in {home}" if home else ""
                raise ArgumentError(f"vehicle.{component}.{k}: not a key of the {component}{where}; "
                                    f"its keys: {', '.join(keys)}")
            if k in out:
                raise ArgumentError(f"vehicle.{k}: given twice (flat and in {component})")
            out[k] = x
    return out


def grouped(v: Mapping[str, Any]) -> dict[str, Any]:
    """The flat vehicle ``v`` with its components' keys in their tables (the form a vehicle
    file is written in: the vehicle's own keys first, then a table per component)."""
    out: dict[str, Any] = {k: x for k, x in v.items() if k not in COMPONENT_KEYS}
    for component, keys in COMPONENTS.items():
        table = {k: v[k] for k in keys if k in v}
        if table:
            out[component] = table
    return out


# the tables a vehicle file keeps and the model does not use: the record of a fit
# (rbla-sweep calibrate) and of an import (rbla-sweep import-vehicle)
RECORDS = ("calibration", "source")


def _fields(v: Mapping[str, Any]) -> dict[str, Any]:
    """What a vehicle sets (its name and records aside; no duty cycles: none)."""
    return {k: x for k, x in v.items() if k != "name" and k not in RECORDS and x not in (None, [], ())}


def save_vehicle(v: Mapping[str, Any], out: str | Path, header: str) -> Path:
    """The vehicle ``v`` (flat, a preset's overrides or whole, with any :data:`RECORDS`) as a
    TOML file every command takes (``--vehicle FILE.toml``): ``header`` as its comment
    lines, written by a TOML writer (whatever a name holds, it is a string of the file, not
    lines of it), whole or not at all, and checked to read back whole: the same document,
    and the same vehicle."""
    import tomli_w

    from ..io.files import atomic

    flat = {k: x for k, x in v.items() if k not in RECORDS and x not in (None, [], ())}
    document = {**grouped(flat), **{k: v[k] for k in RECORDS if k in v}}
    text = "".join(f"# {line}\n" for line in header.splitlines()) + tomli_w.dumps(document)
    target = Path(out)
    with atomic(target) as tmp:
        tmp.write_text(text, encoding="utf-8")
        if read_toml(tmp) != document or _fields(load_vehicle(tmp)) != _fields(resolve_vehicle(v)):
            raise ArgumentError(f"{target}: would not read back as the vehicle")  # pragma: no cover
    return target


def _check_field(key: str, x: Any) -> None:
    """A vehicle value as given: a real number (not a bool, not NaN), within bounds; a
    coast-down coefficient or the gear spread may be None (not given); n_wheels a whole
    number."""
    if x is None and (key.startswith("coastdown_") or key == "gear_spread" or key in OWN_LIMITS):
        return
    if key == "duty_cycles":
        if not (isinstance(x, (list, tuple)) and all(isinstance(c, str) and c for c in x)):
            raise ArgumentError(f"vehicle.duty_cycles: must be a list of cycle names or paths (got {x!r:.60})")
        return
    if isinstance(x, bool) or not isinstance(x, (int, float)):
        raise ArgumentError(f"vehicle.{key}: must be a number (got {x!r:.40})")
    if not (abs(x) <= _LARGEST):  # NaN fails too
        raise ArgumentError(f"vehicle.{key}: must be a finite number of at most {_LARGEST:g} in size (got {x!r})")
    if key in OWN_LIMITS and not x > 0:
        raise ArgumentError(f"vehicle.{key}: must be a number > 0 (got {x!r})")
    if key == "n_wheels" and (x != int(x) or x < 1):
        raise ArgumentError(f"vehicle.n_wheels: must be a whole number >= 1 (got {x!r})")


def resolve_vehicle(v: str | Path | Mapping[str, Any]) -> dict[str, Any]:
    """A vehicle dict from a preset name, a TOML file (``preset = NAME`` to start from, then
    any of its keys), a measured car (``testcar:ROW``, ``testcar:MAKE MODEL`` or
    ``testcar:FILE.csv:ROW``, see :mod:`rbla_sweep.problem.car_list`), or a dict of overrides of the
    default preset."""
    if isinstance(v, str) and v.startswith("testcar:"):
        return {**UNLIMITED, **resolve_test_car(v)}
    if isinstance(v, str) and v.startswith("fastsim:"):
        from .fastsim import read_fastsim

        return resolve_vehicle(read_fastsim(v.removeprefix("fastsim:"))[0])
    if isinstance(v, Path) or (isinstance(v, str) and v.endswith(".toml")):
        return load_vehicle(v)
    if isinstance(v, str):
        return _preset(v)
    if isinstance(v, Mapping):
        v = flat(v)
        preset = v.get("preset", "thesis-sedan")
        if not isinstance(preset, str):
            raise ArgumentError(f"vehicle.preset: must be a preset name (got {preset!r:.40})")
        base = _preset(preset)
        unknown = set(v) - set(base) - {"preset", "name", *RECORDS}
        if unknown:
            raise ArgumentError(f"vehicle: unknown key(s) {', '.join(sorted(unknown))}; known: {', '.join(base)}")
        if "name" in v and not isinstance(v["name"], str):
            raise ArgumentError(f"vehicle.name: must be a string (got {v['name']!r:.40})")
        for record, who in (("calibration", "rbla-sweep calibrate"), ("source", "rbla-sweep import-vehicle")):
            if record in v and not isinstance(v[record], Mapping):
                raise ArgumentError(f"vehicle.{record}: must be a table, the record {who} writes (got {v[record]!r:.40})")
        for k, x in v.items():
            if k not in ("preset", "name", *RECORDS):
                _check_field(k, x)
        return {**base, "name": "custom", **{k: x for k, x in v.items() if k != "preset"}}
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
    """A user vehicle from TOML: ``name``, optionally ``preset`` (the preset it modifies,
    default thesis-sedan), ``duty_cycles`` (the cycles a run uses when none is given), any
    vehicle keys (see ``rbla-sweep vehicles --keys``), flat or in the tables of the
    components that hold them (``[road_load]``, ``[engine]``, ``[transmission]``), and a
    ``[calibration]`` table (the record of ``rbla-sweep calibrate``: kept, not used by the
    model)."""
    raw = read_toml(Path(path))
    d = resolve_vehicle({**raw, "name": raw.get("name", Path(path).stem)})
    _core.thesis_mpg(d, 0.0, 1.0, 0.0)  # validates every key in the core (names the field)
    return d
