"""A plain-numpy reference of the fuel model (docs/model.md section 7; the engine by speed and
load as rust/core/src/vehicle/engine.rs documents it), vectorised over steps where the physics
allows it: gear choice over a matrix of gears, the engine's inertia from the shifted speed
array. The Rust fuel model is held to it step by step."""

from __future__ import annotations

import numpy as np

G = 9.80665
SPREAD = {0: 6.5, 1: 6.5, 2: 4.0, 3: 4.0, 4: 4.0, 5: 4.6, 6: 6.0, 7: 6.8, 8: 7.4, 9: 9.0}


def reference_motion(time_s, speed_mps):
    """The speeds the model runs on (docs/model.md section 3): a trace whose median step is
    under 1 s averaged, sample by sample, over +-h = (1 s - median step) / 2 of the trace
    (linear between samples), the window clipped to the trace; a coarser trace as it is."""
    t, s = np.asarray(time_s, float), np.asarray(speed_mps, float)
    h = 0.5 * (1.0 - np.median(np.diff(t)))
    if h <= 0:
        return s
    area = np.concatenate([[0.0], np.cumsum(0.5 * (s[1:] + s[:-1]) * np.diff(t))])

    def integral(x):
        k = np.clip(np.searchsorted(t, x, side="right"), 1, len(t) - 1) - 1
        d = x - t[k]
        return area[k] + d * (s[k] + 0.5 * (s[k + 1] - s[k]) / (t[k + 1] - t[k]) * d)

    a, b = np.maximum(t - h, t[0]), np.minimum(t + h, t[-1])
    return np.maximum((integral(b) - integral(a)) / (b - a), 0.0)


def reference_fuel(v: dict, time_s, speed_mps, grade_rad=None, mass_kg=None, cold_start=False):
    """Per-step fuel, J, and marginal fuel per wheel joule of vehicle dict ``v``."""
    t, s = np.asarray(time_s, float), reference_motion(time_s, speed_mps)
    psi = np.zeros_like(s) if grade_rad is None else np.asarray(grade_rad, float)
    m = v["mass_kg"] if mass_kg is None else mass_kg
    dt = np.diff(t)
    vb = (s[1:] + s[:-1]) / 2
    a = np.diff(s) / dt
    dx = vb * dt
    psi = psi[1:]
    if v["coastdown_a_n"] is not None:
        road = v["coastdown_a_n"] * m / v["mass_kg"] + m * G * np.sin(psi) + v["coastdown_b_n_per_mps"] * vb \
            + v["coastdown_c_n_per_mps2"] * vb**2
    else:
        road = m * G * (v["rolling_resistance"] * np.cos(psi) + np.sin(psi)) \
            + 0.5 * v["air_density_kgm3"] * v["drag_coefficient"] * v["frontal_area_m2"] * vb**2
    m_eff = m + v["n_wheels"] * v["wheel_inertia_kgm2"] / v["wheel_radius_m"] ** 2
    work = (m_eff * a + road) * dx
    p_wheel = np.maximum(work / dt, 0.0)

    # the shift rule: the lowest engine speed the rule allows among the ratios
    need = v["shift_rpm"] + v["shift_rpm_per_power"] * np.minimum(p_wheel / v["rated_power_w"], 1.0) \
        + v["shift_rpm_per_mps2"] * np.maximum(a, 0.0)
    need = np.maximum(need, v["rated_rpm"] * p_wheel / (0.9 * v["rated_power_w"]))
    top = vb * v["top_gear_rpm_per_mps"]
    gears = int(v["gears"])
    spread = v["gear_spread"] if v["gear_spread"] is not None else SPREAD.get(gears, 7.4)
    if gears == 0:
        gear_rpm = np.clip(need, top, top * spread)
    else:
        ratios = spread ** (np.arange(gears)[::-1] / max(gears - 1, 1))  # first gear first
        rpm = top[:, None] * ratios[None, :]
        ok = rpm >= need[:, None]
        highest = np.where(ok.any(axis=1), gears - 1 - np.argmax(ok[:, ::-1], axis=1), 0)
        gear_rpm = rpm[np.arange(len(vb)), highest]
    gear = np.zeros(len(vb), int) if gears == 0 else highest + 1  # 0: a CVT, no shifts
    rpm = np.maximum(gear_rpm, v["launch_rpm"])
    sr = np.maximum(gear_rpm / rpm, 1e-6)
    if v["converter"]:
        eta_launch = np.minimum(sr * (2 - sr), np.where(vb < v["converter_lockup_mps"], v["open_converter_efficiency"], 1.0))
    else:  # a friction clutch passes its torque unchanged
        eta_launch = sr

    vd = v["displacement_l"] * 1e-3

    def friction(n):
        k = (v["rated_power_w"] / vd / 60e6) ** v["friction_power_exponent"]
        return (v["friction_mep_pa"] + 5e3 * (n / 1000) ** 2) * k * vd * n / 120

    # a cold start: friction and pumping 1 + c exp(-t / tau) times the warm engine's, t at
    # each step's start
    started = np.concatenate([[0.0], np.cumsum(dt)[:-1]])
    cold = 1 + v["cold_friction_factor"] * np.exp(-started / v["warm_up_s"]) if cold_start else np.ones_like(dt)

    def fuel_power(p, n):
        bmep = p / (vd * n / 120) * 1e-6
        q = v["enrichment_per_mpa"]
        return (p * (1 + q * bmep) + cold * friction(n)) / v["marginal_efficiency"], \
            (1 + 2 * q * bmep) / v["marginal_efficiency"]

    traction = (vb > 0) & (work > 0)
    cut = ~traction & (vb > v["fuel_cut_speed_mps"])
    idle = ~traction & ~cut
    # the engine's speed: in gear under traction and fuel cut, at idle out of gear (-1)
    w = np.where(idle, v["idle_rpm"], rpm) * np.pi / 30
    gear = np.where(idle, -1, gear)
    w_prev = np.concatenate([[v["idle_rpm"] * np.pi / 30], w[:-1]])
    gear_prev = np.concatenate([[-1], gear[:-1]])
    j = v["engine_inertia_kgm2"]
    spin_up = np.maximum(0.5 * j * (w**2 - w_prev**2), 0.0)
    # a fall gives its energy back: all of it in one gear, J w2 (w1 - w2) at a shift (the
    # clutch's friction work is the rest); used in the step and the next traction steps,
    # lost when traction ends
    shifted = (gear != gear_prev) & (gear > 0) & (gear_prev >= 0)
    freed = np.where(w < w_prev, np.where(shifted, j * w * (w_prev - w), 0.5 * j * (w_prev**2 - w**2)), 0.0)
    drive = np.where(work > 0, work, 0.0) / (v["drivetrain_efficiency"] * eta_launch)
    returned = np.zeros_like(drive)
    held = 0.0
    for i in range(len(drive)):
        held += freed[i]
        if traction[i]:
            returned[i] = min(held, drive[i] + spin_up[i])
            held -= returned[i]
        else:
            held = 0.0
    p_e = (drive + spin_up - returned) / dt + v["accessory_w"]
    f_traction, slope = fuel_power(p_e, rpm)
    f_idle = fuel_power(np.float64(v["accessory_w"]), np.float64(v["idle_rpm"]))[0]
    fuel = np.where(traction, f_traction * dt, np.where(cut, 0.0, f_idle * dt))
    marginal = np.where(traction, slope / (v["drivetrain_efficiency"] * eta_launch), 0.0)
    return fuel, np.where(traction, work, 0.0), marginal


def reference_launch_margin(wheel_work_j, marginal, energy_j: float) -> float:
    """The fuel saved per joule of the first ``energy_j`` of every run of traction steps."""
    fuel = work = 0.0
    left = None
    for w, m in zip(wheel_work_j, marginal):
        if w <= 0:
            left = None
            continue
        if left is None:
            left = energy_j
        part = min(w, max(left, 0.0))
        fuel += m * part
        work += part
        left -= part
    return fuel / work if work > 0 else 0.0
