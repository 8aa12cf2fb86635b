"""Mechanisms over a drive cycle: the batched Rust kernel (docs/model.md section 4)."""

from __future__ import annotations

from collections.abc import Mapping
from typing import Any

import numpy as np
import numpy.typing as npt
import polars as pl

from .. import _core
from .._core import ArgumentError
from ..inputs import real
from ..problem.cycles import Cycle, resolve
from ..problem.problem import POLICIES

__all__ = ["simulate_mechanism", "trace_mechanism"]

_ROAD_KEYS = {"crr", "cda_m2", "air_density_kgm3"}


def _road_load(road_load: Mapping[str, float] | None) -> tuple[float, float, float] | None:
    if road_load is None:
        return None
    if not isinstance(road_load, Mapping):
        raise ArgumentError(f"road_load: expected None or a dict with keys crr, cda_m2, air_density_kgm3 (got {road_load!r})")
    unknown = set(road_load) - _ROAD_KEYS
    if unknown:
        raise ArgumentError(f"road_load: unknown key(s) {', '.join(sorted(unknown))}; known: crr, cda_m2, air_density_kgm3")
    values = {"crr": 0.0, "cda_m2": 0.0, "air_density_kgm3": 1.2, **road_load}
    try:
        return (float(values["crr"]), float(values["cda_m2"]), float(values["air_density_kgm3"]))
    except (TypeError, ValueError):
        raise ArgumentError(f"road_load: values must be numbers (got {dict(road_load)!r})") from None


def _drive(cycle: Cycle, wheel_radius_m: float, policy: str, road_load: Mapping[str, float] | None) -> dict[str, Any]:
    """How the kernel drives a mechanism: the cycle, the wheel radius, the clutch policy and
    the road load (``_core.simulate`` and ``_core.trace`` take it as one dict)."""
    if policy not in POLICIES:
        raise ArgumentError(f"policy: must be one of {', '.join(POLICIES)} (got {policy!r})")
    return {"cycle": cycle.arrays(), "wheel_radius_m": real("wheel_radius_m", wheel_radius_m), "policy": policy,
            "road_load": _road_load(road_load)}


def _broadcast(args: dict[str, npt.ArrayLike]) -> dict[str, npt.NDArray[np.float64]]:
    arrays: dict[str, npt.NDArray[np.float64]] = {}
    for name, value in args.items():
        try:
            if np.asarray(value).dtype == bool:
                raise TypeError
            a = np.asarray(value, dtype=np.float64)
        except (TypeError, ValueError, OverflowError):
            raise ArgumentError(f"{name}: must be a number or a 1-D array of numbers (got {value!r:.60})") from None
        if a.ndim > 1:
            raise ArgumentError(f"{name}: must be a scalar or a 1-D array (got shape {a.shape})")
        arrays[name] = a
    lengths = {n: a.shape[0] for n, a in arrays.items() if a.ndim == 1}
    sizes = set(lengths.values()) - {1}
    if len(sizes) > 1:
        desc = ", ".join(f"{n}={k}" for n, k in lengths.items())
        raise ArgumentError(f"mechanism arrays have mismatched lengths: {desc}")
    n = sizes.pop() if sizes else 1
    return {k: np.ascontiguousarray(np.broadcast_to(a, (n,))) for k, a in arrays.items()}


def simulate_mechanism(
    cycle: Cycle | str,
    *,
    mass_kg: npt.ArrayLike,
    base_mass_kg: float,
    wheel_radius_m: float,
    kappa: npt.ArrayLike,
    theta_max: npt.ArrayLike,
    ratio_rb: npt.ArrayLike,
    ratio_la: npt.ArrayLike,
    inertia_rb: npt.ArrayLike,
    inertia_la: npt.ArrayLike,
    preload_nm: npt.ArrayLike = 0.0,
    release_efficiency: npt.ArrayLike = 1.0,
    rb_efficiency: npt.ArrayLike = 1.0,
    policy: str = "lockup",
    road_load: Mapping[str, float] | None = None,
) -> pl.DataFrame:
    """Simulates mechanisms over a drive cycle, one row per mechanism.

    Every mechanism argument may be a scalar or a 1-D array; they broadcast together.
    ``preload_nm`` is the countershaft torque the spring carries as it starts to wind (an
    extension spring's initial tension: torque τ0 + κ θ), ``release_efficiency`` the share
    of released energy that reaches the wheel (hysteresis, LA meshes), ``rb_efficiency`` the
    share of the wheel's work in RB that the spring stores (the RB mesh).
    ``mass_kg`` is the total mass (vehicle + RBLA), ``base_mass_kg`` the vehicle alone
    (for E_r, thesis eq. 5.3). ``road_load`` is None (the thesis model) or a dict with
    keys ``crr``, ``cda_m2``, ``air_density_kgm3``. The work runs in Rust with the GIL
    released.

    Returns
    -------
    polars.DataFrame
        e_rb_j, e_la_j, theta_end_rad, n_rb_engagements, n_la_engagements, gain
        (= e_la_j / E_r of the base mass).

    Examples
    --------
    >>> import rbla_sweep as rs
    >>> df = rs.simulate_mechanism("udds", mass_kg=950.0, base_mass_kg=907.2,
    ...     wheel_radius_m=0.3048, kappa=[50.0, 100.0], theta_max=60.0, ratio_rb=3.0,
    ...     ratio_la=3.0, inertia_rb=2.0, inertia_la=2.0)
    >>> df.height, bool((df["e_la_j"] <= df["e_rb_j"]).all())
    (2, True)
    """
    cyc = resolve(cycle)
    if not (np.isfinite(real("base_mass_kg", base_mass_kg)) and base_mass_kg > 0):
        raise ArgumentError(f"base_mass_kg: must be a finite number > 0 (got {base_mass_kg!r})")
    arrays = _broadcast(
        dict(
            mass_kg=mass_kg,
            kappa=kappa,
            theta_max=theta_max,
            ratio_rb=ratio_rb,
            ratio_la=ratio_la,
            inertia_rb=inertia_rb,
            inertia_la=inertia_la,
            preload_nm=preload_nm,
            release_efficiency=release_efficiency,
            rb_efficiency=rb_efficiency,
        )
    )
    out = _core.simulate(_drive(cyc, wheel_radius_m, policy, road_load), arrays)
    e_r = float(base_mass_kg) * cyc.positive_ke_per_kg
    return pl.DataFrame(out).with_columns((pl.col("e_la_j") / e_r).alias("gain"))


_MODES = np.array(["idle", "rb", "la"])


def trace_mechanism(
    cycle: Cycle | str,
    *,
    mass_kg: float,
    wheel_radius_m: float,
    kappa: float,
    theta_max: float,
    ratio_rb: float,
    ratio_la: float,
    inertia_rb: float,
    inertia_la: float,
    preload_nm: float = 0.0,
    release_efficiency: float = 1.0,
    rb_efficiency: float = 1.0,
    policy: str = "lockup",
    road_load: Mapping[str, float] | None = None,
) -> pl.DataFrame:
    """One mechanism's history, one row per cycle step (for plotting one design).

    Columns: time_s (end of the step), speed_mps, theta_rad, mode ("idle", "rb", "la":
    what the mechanism did in the step), spring_energy_j (τ0 θ + ½ κ θ² after the step).

    Examples
    --------
    >>> import rbla_sweep as rs
    >>> tr = rs.trace_mechanism("udds", mass_kg=950.0, wheel_radius_m=0.3048, kappa=50.0,
    ...     theta_max=60.0, ratio_rb=3.0, ratio_la=3.0, inertia_rb=2.0, inertia_la=2.0)
    >>> tr.height
    1369
    """
    cyc = resolve(cycle)
    scalars = {k: real(k, v) for k, v in dict(
        mass_kg=mass_kg, kappa=kappa, theta_max=theta_max, ratio_rb=ratio_rb,
        ratio_la=ratio_la, inertia_rb=inertia_rb, inertia_la=inertia_la, preload_nm=preload_nm,
        release_efficiency=release_efficiency, rb_efficiency=rb_efficiency).items()}
    out = _core.trace(_drive(cyc, wheel_radius_m, policy, road_load), scalars)
    return pl.DataFrame(
        {
            "time_s": cyc.time_s[1:],
            "speed_mps": cyc.speed_mps[1:],
            "theta_rad": out["theta_rad"],
            "mode": _MODES[out["mode"]],
            "spring_energy_j": out["spring_energy_j"],
        }
    )
