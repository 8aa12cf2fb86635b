"""A plain-numpy reference of the cycle kernel, written from docs/model.md section 4 line by
line (vectorised over designs, looping over steps). The Rust kernel is held to it.

Preload and hysteresis are written here in the spring's own terms (torque τ0 + κ θ,
energy E(θ) = τ0 θ + ½ κ θ², a release delivering η_h of the energy it takes from the
spring), not in the kernel's shifted angle, so the two forms check each other."""

from __future__ import annotations

import numpy as np

G = 9.80665


def reference_kernel(
    time_s, speed_mps, grade_rad, *, wheel_radius_m, mass_kg, kappa, theta_max,
    ratio_rb, ratio_la, inertia_rb, inertia_la, preload_nm=0.0, release_efficiency=1.0,
    rb_efficiency=1.0, policy="lockup", road_load=None,
):
    arrays = np.broadcast_arrays(*(np.asarray(a, dtype=float) for a in (
        mass_kg, kappa, theta_max, ratio_rb, ratio_la, inertia_rb, inertia_la, preload_nm,
        release_efficiency, rb_efficiency)))
    m, k, tmax, r_rb, r_la, j_rb, j_la, tau0, eta, eta_rb = (np.atleast_1d(a) for a in arrays)

    def energy(th):
        return tau0 * th + 0.5 * k * th**2

    def angle(e):
        # θ with E(θ) = e ≥ 0: the root of ½ κ θ² + τ0 θ − e, in the form without cancellation
        den = tau0 + np.sqrt(tau0**2 + 2 * k * e)
        return np.divide(2 * e, den, out=np.zeros_like(den), where=den > 0)  # e = τ0 = 0: θ = 0

    rw = wheel_radius_m
    m_rb = m + j_rb / rw**2  # section 2: m_M = m + J_M / r_w²
    m_la = m + j_la / rw**2
    n = m.shape[0]
    theta = np.zeros(n)
    e_rb = np.zeros(n)
    e_la = np.zeros(n)
    n_rb = np.zeros(n, dtype=np.int64)
    n_la = np.zeros(n, dtype=np.int64)
    v2_rb = np.zeros(n)  # Σ v̄² at engagement starts, road load only
    v2_la = np.zeros(n)
    prev = np.zeros(n, dtype=np.int64)  # 0 none, 1 RB, 2 LA engaged in the previous step
    t = np.asarray(time_s, dtype=float)
    v = np.asarray(speed_mps, dtype=float)
    g = np.asarray(grade_rad, dtype=float)
    for i in range(1, len(t)):
        dt = t[i] - t[i - 1]
        a = (v[i] - v[i - 1]) / dt
        dx = 0.5 * (v[i] + v[i - 1]) * dt
        vbar = dx / dt
        if road_load is None:
            f_road = 0.0
        else:
            psi = g[i]
            f_road = (road_load["crr"] * m * G * np.cos(psi)
                      + 0.5 * road_load["air_density_kgm3"] * road_load["cda_m2"] * vbar**2
                      + m * G * np.sin(psi))
        f_rb = m_rb * a + f_road
        f_la = m_la * a + f_road
        rb = (f_rb < 0) & (theta < tmax)
        la = ~rb & (f_la > 0) & (theta > 0)
        new = theta.copy()
        # RB step
        full = theta + r_rb * dx / rw
        if policy == "lockup":
            # the clutch opens where the force to wind the spring through the train,
            # R (τ0 + κ θ) / (η_RB r_w), meets the demand
            with np.errstate(divide="ignore", invalid="ignore"):
                cap = (eta_rb * np.abs(f_rb) * rw / r_rb - tau0) / k
            cand = np.maximum(theta, np.minimum(np.minimum(full, tmax), cap))
        else:
            e_b = np.abs(f_rb) * dx  # the spring stores at most η_RB of it
            cand = np.minimum(np.minimum(full, tmax), angle(energy(theta) + eta_rb * e_b))
        new = np.where(rb, cand, new)
        # LA step
        full = np.maximum(0.0, theta - r_la * dx / rw)
        if policy == "lockup":
            # unloading torque η (τ0 + κ θ) must not out-push the demand
            cand = np.where(r_la * eta * (tau0 + k * theta) / rw <= f_la, full, theta)
        else:
            # deliver at most E_d: take at most E_d / η from the spring
            e_d = f_la * dx
            cand = np.maximum(full, angle(np.maximum(0.0, energy(theta) - e_d / eta)))
        new = np.where(la, cand, new)
        e_rb += np.where(rb, energy(new) - energy(theta), 0.0)
        e_la += np.where(la, eta * (energy(theta) - energy(new)), 0.0)
        engaged = np.abs(new - theta) > 1e-9  # kernel.rs ENGAGE_TOL_RAD
        mode = np.where(engaged, np.where(rb, 1, 2), 0)
        start_rb, start_la = (mode == 1) & (prev != 1), (mode == 2) & (prev != 2)
        n_rb += start_rb
        n_la += start_la
        if road_load is not None:
            v2_rb += np.where(start_rb, vbar**2, 0.0)
            v2_la += np.where(start_la, vbar**2, 0.0)
        prev = mode
        theta = new
    return {
        "e_rb_j": e_rb,
        "e_la_j": e_la,
        "theta_end_rad": theta,
        "n_rb_engagements": n_rb,
        "n_la_engagements": n_la,
        "engage_v2_rb": v2_rb,
        "engage_v2_la": v2_la,
    }


def random_mechanisms(rng: np.random.Generator, n: int) -> dict[str, np.ndarray]:
    """Random mechanisms spanning the thesis design space and beyond."""
    return {
        "mass_kg": rng.uniform(800.0, 3000.0, n),
        "kappa": np.exp(rng.uniform(np.log(0.1), np.log(2000.0), n)),
        "theta_max": rng.uniform(0.0, 150.0, n),
        "ratio_rb": np.exp(rng.uniform(np.log(0.1), np.log(10.0), n)),
        "ratio_la": np.exp(rng.uniform(np.log(0.1), np.log(10.0), n)),
        "inertia_rb": rng.uniform(0.0, 20.0, n),
        "inertia_la": rng.uniform(0.0, 20.0, n),
        # a third without preload, the rest up to 300 N·m; half lossless, half η in 0.5..1
        "preload_nm": np.where(rng.uniform(size=n) < 1 / 3, 0.0, rng.uniform(0.0, 300.0, n)),
        "release_efficiency": np.where(rng.uniform(size=n) < 0.5, 1.0, rng.uniform(0.5, 1.0, n)),
        "rb_efficiency": np.where(rng.uniform(size=n) < 0.5, 1.0, rng.uniform(0.8, 1.0, n)),
    }
