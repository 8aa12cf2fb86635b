"""Vehicles from FASTSim (NREL's Future Automotive Systems Technology Simulator): a
FASTSim 3 vehicle file (YAML, SI units named by suffix) mapped onto this model's vehicle,
what maps taken and what does not assumed, each assumption said.

What maps: the test mass, the road load (rolling resistance, drag coefficient, frontal
area), the wheels (radius, inertia each, count), the engine's rated power, the auxiliary
load and the transmission's efficiency. What a FASTSim vehicle does not give (its engine is
an efficiency curve by power, with no size, speeds or gears) comes from the preset of its
class, ``midsize-sedan`` (itself FASTSim's 2012 Ford Fusion) below 4,536 kg (10,000 lb,
the light-duty limit of 40 CFR 86.1803-01) and ``box-truck`` (a diesel) above: the
displacement scaled with the rated power at the preset's specific power (and the engine
inertia with it), the rated speed, gears and top-gear ratio, the torque converter, and the
fuel model's calibration (the fleet's, not the file's curve: its peak efficiency is
recorded beside the model's for comparison). Only conventional vehicles (``pt_type: Conv``)
map; hybrids and electric vehicles are refused.

    rbla-sweep import-vehicle 2012_Ford_Fusion.yaml -o fusion.toml
    rbla-sweep optimize --vehicle fastsim:2012_Ford_Fusion.yaml

The vehicle is a preset's overrides (``preset``, the mapped keys, and a ``source`` record
of the file and what was assumed): :func:`rbla_sweep.problem.vehicles.resolve_vehicle` builds it,
:func:`rbla_sweep.problem.vehicles.save_vehicle` writes it as TOML.
"""

from __future__ import annotations

import hashlib
import math
from pathlib import Path
from typing import Any

from .. import _core
from .._core import ArgumentError
from .cycles import Cycle
from ..inputs import read_user_text

__all__ = ["read_fastsim", "LIGHT_DUTY_MAX_KG"]

# 10,000 lb: the light-duty vehicles' upper gross weight (40 CFR 86.1803-01)
LIGHT_DUTY_MAX_KG = 4536.0
# the preset each class starts from, for what a FASTSim file does not give
BASES = {"light": "midsize-sedan", "heavy": "box-truck"}


def _number(doc: Any, path: str, where: str, required: bool = True) -> float | None:
    """The number at the dotted ``path`` of the YAML document ``doc`` (None when absent and
    not ``required``); a refusal names the key and the file."""
    x = doc
    for key in path.split("."):
        x = x.get(key) if isinstance(x, dict) else None
    if x is None:
        if required:
            raise ArgumentError(f"vehicle {where}: no {path} (a FASTSim 3 vehicle file has it)")
        return None
    if isinstance(x, bool) or not isinstance(x, (int, float)) or not math.isfinite(x) or x <= 0:
        raise ArgumentError(f"vehicle {where}: {path} must be a positive number (got {x!r:.40})")
    return float(x)


def read_fastsim(path: str | Path) -> tuple[dict[str, Any], list[str]]:
    """The vehicle a FASTSim 3 vehicle file describes (module text), and what was assumed,
    one line each."""
    import yaml

    where = repr(str(path))
    text = read_user_text(path, "vehicle")
    try:
        doc = yaml.safe_load(text)
    except yaml.YAMLError as e:
        raise ArgumentError(f"vehicle {where}: not valid YAML ({str(e).splitlines()[0][:120]})") from None
    if not isinstance(doc, dict) or "chassis" not in doc or "pt_type" not in doc:
        raise ArgumentError(f"vehicle {where}: not a FASTSim 3 vehicle file (no chassis and pt_type)")
    pt = doc["pt_type"]
    kind = next(iter(pt)) if isinstance(pt, dict) and pt else pt
    if kind != "Conv" or not isinstance(pt, dict):
        raise ArgumentError(f"vehicle {where}: pt_type {kind!r:.40}: only conventional vehicles (Conv) map to this model")
    conv = pt["Conv"]
    mass = _number(doc, "mass_kilograms", where)
    power = _number(conv, "fc.pwr_out_max_watts", where)
    base_name = BASES["light" if mass <= LIGHT_DUTY_MAX_KG else "heavy"]
    base = _core.vehicle_preset(base_name)
    scale = power / base["rated_power_w"]
    eff = conv.get("transmission", {}).get("eff_interp") if isinstance(conv.get("transmission"), dict) else None
    if isinstance(eff, bool) or not isinstance(eff, (int, float)):
        eff = None  # an efficiency map, not one figure: the preset's
    mapped = {
        "mass_kg": mass,
        "rolling_resistance": _number(doc, "chassis.wheel_rr_coef", where),
        "drag_coefficient": _number(doc, "chassis.drag_coef", where),
        "frontal_area_m2": _number(doc, "chassis.frontal_area_square_meters", where),
        "wheel_radius_m": _number(doc, "chassis.wheel_radius_meters", where),
        "wheel_inertia_kgm2": _number(doc, "chassis.wheel_inertia_kilogram_square_meters", where),
        "n_wheels": _number(doc, "chassis.num_wheels", where),
        "rated_power_w": power,
        "accessory_w": _number(doc, "pwr_aux_base_watts", where, required=False) or base["accessory_w"],
        "drivetrain_efficiency": float(eff) if eff is not None else base["drivetrain_efficiency"],
        # what the file does not give: the class's preset, the engine scaled with its power
        "displacement_l": base["displacement_l"] * scale,
        "engine_inertia_kgm2": base["engine_inertia_kgm2"] * scale,
    }
    assumed = [f"the engine's size, speeds, gears and top-gear ratio, its converter and the fuel model's calibration "
               f"are {base_name}'s, the displacement scaled with rated power ({mapped['displacement_l']:.3g} L)"]
    if eff is None:
        assumed.append(f"the transmission's efficiency is {base_name}'s ({base['drivetrain_efficiency']:g}): "
                       "the file gives a map, not one figure")
    if doc.get("pwr_aux_base_watts") is None:
        assumed.append(f"the auxiliary load is {base_name}'s ({base['accessory_w']:g} W)")
    curve = ((conv.get("fc") or {}).get("eff_interp_from_pwr_out") or {}).get("data", {}).get("values", {}).get("data")
    peak = max(curve) if isinstance(curve, list) and curve and all(isinstance(x, (int, float)) for x in curve) else None
    source = {"format": "FASTSim 3", "file": Path(path).name, "sha256": hashlib.sha256(text.encode()).hexdigest(),
              "base": base_name, "fastsim_peak_efficiency": peak, "assumed": assumed}
    name = doc.get("name") if isinstance(doc.get("name"), str) and doc.get("name") else Path(path).stem
    v = {**base, **mapped, "name": name}
    try:  # the core checks every field; the thesis metric's base is the model's own UDDS (as a preset's)
        v["base_mpg"] = _core.baseline(v, Cycle.builtin("udds").arrays())["mpg"]
        _core.thesis_mpg(v, 0.0, 1.0, 0.0)
    except ArgumentError as e:
        raise ArgumentError(f"vehicle {where}: {e}") from None
    return {"preset": base_name, "name": name, **mapped, "base_mpg": v["base_mpg"], "source": source}, assumed

