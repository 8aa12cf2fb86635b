"""A pure launch from rest (docs/model.md section 8): closed form and RK4 integration."""

from __future__ import annotations

from typing import Any

from .. import _core
from ..inputs import real, whole

__all__ = ["pure_launch", "integrate_launch"]


def pure_launch(
    *,
    mass_kg: float,
    wheel_radius_m: float,
    inertia_kgm2: float,
    stiffness_n_per_m: float,
    drum_radius_m: float,
    ratio: float,
    deflection_m: float,
) -> dict[str, float]:
    """A wound linear spring on a drum launching a vehicle at rest, level road, no drag
    (thesis eqs. 3.10–3.27): a quarter period of a harmonic oscillation.

    Returns a dict with top_speed_mps, peak_accel_mps2, peak_force_n (spring force at
    release, k x_s0), distance_m and duration_s (to full release).

    Examples
    --------
    >>> import rbla_sweep as rs
    >>> r = rs.pure_launch(mass_kg=907.2, wheel_radius_m=0.3048, inertia_kgm2=2.0,
    ...     stiffness_n_per_m=5000.0, drum_radius_m=0.05, ratio=2.0, deflection_m=1.0)
    >>> round(r["top_speed_mps"], 3), r["peak_force_n"]
    (2.32, 5000.0)
    """
    return dict(_core.launch(_setup(mass_kg=mass_kg, wheel_radius_m=wheel_radius_m, inertia_kgm2=inertia_kgm2,
                                      stiffness_n_per_m=stiffness_n_per_m, drum_radius_m=drum_radius_m, ratio=ratio,
                                      deflection_m=deflection_m)))


def _setup(**values: Any) -> dict[str, float]:
    return {k: real(k, v) for k, v in values.items()}


def integrate_launch(
    *,
    mass_kg: float,
    wheel_radius_m: float,
    inertia_kgm2: float,
    stiffness_n_per_m: float,
    drum_radius_m: float,
    ratio: float,
    deflection_m: float,
    crr: float = 0.0,
    cda_m2: float = 0.0,
    air_density_kgm3: float = 1.2,
    grade_rad: float = 0.0,
    steps: int = 2000,
) -> dict[str, float]:
    """The same launch integrated in time (fixed-step RK4 on (x, v)) with optional
    rolling resistance, drag and grade; same keys as :func:`pure_launch`. With no
    resistance it agrees with the closed form far inside 0.5%.

    Examples
    --------
    >>> import rbla_sweep as rs
    >>> args = dict(mass_kg=907.2, wheel_radius_m=0.3048, inertia_kgm2=2.0,
    ...     stiffness_n_per_m=5000.0, drum_radius_m=0.05, ratio=2.0, deflection_m=1.0)
    >>> cf, rk = rs.pure_launch(**args), rs.integrate_launch(**args)
    >>> abs(rk["duration_s"] / cf["duration_s"] - 1) < 1e-6
    True
    """
    setup = _setup(mass_kg=mass_kg, wheel_radius_m=wheel_radius_m, inertia_kgm2=inertia_kgm2,
                   stiffness_n_per_m=stiffness_n_per_m, drum_radius_m=drum_radius_m, ratio=ratio,
                   deflection_m=deflection_m, crr=crr, cda_m2=cda_m2, air_density_kgm3=air_density_kgm3,
                   grade_rad=grade_rad)
    return dict(_core.launch(setup, integrate=True, steps=whole("steps", steps, 1, 10_000_000)))
