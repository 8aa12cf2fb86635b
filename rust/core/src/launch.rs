//! A pure launch (docs/model.md section 8): a spring wound to θ0 releases through the LA train
//! into a vehicle at rest. Closed form (thesis eqs. 3.10–3.27, level road, no drag) and a
//! fixed-step RK4 integration of the same launch with optional drag, rolling resistance
//! and grade.

use nalgebra::Vector2;

use crate::error::{check_finite, Result};
use crate::units::G_MPS2;

/// A linear spring on a drum driving a vehicle through one gear train.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct LaunchSetup {
    /// m, vehicle mass (with the RBLA), kg
    pub mass_kg: f64,
    /// r_w, wheel rolling radius, m
    pub wheel_radius_m: f64,
    /// J, rotational inertia reflected to the axle, kg·m²
    pub inertia_kgm2: f64,
    /// k, linear spring rate, N/m
    pub stiffness_n_per_m: f64,
    /// r_d, drum radius, m
    pub drum_radius_m: f64,
    /// R, countershaft/axle speed ratio of the LA train
    pub ratio: f64,
    /// x_s0, spring deflection at release, m
    pub deflection_m: f64,
}

/// What a launch achieves, up to the spring's full release.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct LaunchResult {
    pub top_speed_mps: f64,
    pub peak_accel_mps2: f64,
    /// spring force at release, k x_s0, N
    pub peak_force_n: f64,
    /// vehicle travel to full release, m
    pub distance_m: f64,
    /// time to full release, s
    pub duration_s: f64,
}

/// Resistances for the integrated launch.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct LaunchResistance {
    pub crr: f64,
    pub cda_m2: f64,
    pub air_density_kgm3: f64,
    pub grade_rad: f64,
}

impl LaunchSetup {
    pub fn validate(&self) -> Result<()> {
        check_finite("mass_kg", self.mass_kg, true)?;
        check_finite("wheel_radius_m", self.wheel_radius_m, true)?;
        check_finite("inertia_kgm2", self.inertia_kgm2, false)?;
        check_finite("stiffness_n_per_m", self.stiffness_n_per_m, true)?;
        check_finite("drum_radius_m", self.drum_radius_m, true)?;
        check_finite("ratio", self.ratio, true)?;
        check_finite("deflection_m", self.deflection_m, false)
    }

    /// r_w² m + J, the launch's inertia seen at the axle, kg·m²
    fn axle_inertia(&self) -> f64 {
        self.wheel_radius_m * self.wheel_radius_m * self.mass_kg + self.inertia_kgm2
    }

    /// The closed form of docs/model.md section 8.
    pub fn closed_form(&self) -> Result<LaunchResult> {
        self.validate()?;
        let (rw, k, rd, r, x0) = (
            self.wheel_radius_m,
            self.stiffness_n_per_m,
            self.drum_radius_m,
            self.ratio,
            self.deflection_m,
        );
        let ia = self.axle_inertia();
        Ok(LaunchResult {
            top_speed_mps: rw * x0 * (k / ia).sqrt(),
            peak_accel_mps2: r * rd * rw * k * x0 / ia,
            peak_force_n: k * x0,
            distance_m: x0 * rw / (r * rd),
            duration_s: std::f64::consts::FRAC_PI_2 * (ia / (r * r * rd * rd * k)).sqrt(),
        })
    }

    /// Integrates the launch with fixed-step RK4 on the state (x, v) until the spring is
    /// fully released (or `steps` steps of the closed-form duration × 4 have passed).
    ///
    /// m_eff dv/dt = F_s(x) − C_rr m g cos ψ − m g sin ψ − ½ ρ C_d A v², with
    /// F_s = R κ θ / r_w, θ = θ0 − R x / r_w (docs/model.md section 2), m_eff = m + J / r_w².
    pub fn integrate(&self, res: &LaunchResistance, steps: usize) -> Result<LaunchResult> {
        self.validate()?;
        check_finite("crr", res.crr, false)?;
        check_finite("cda_m2", res.cda_m2, false)?;
        check_finite("air_density_kgm3", res.air_density_kgm3, false)?;
        check_finite("grade_rad", res.grade_rad.abs(), false)?;
        let steps = steps.max(10);
        let cf = self.closed_form()?;
        let rw = self.wheel_radius_m;
        let kappa = self.stiffness_n_per_m * self.drum_radius_m * self.drum_radius_m;
        let theta0 = self.deflection_m / self.drum_radius_m;
        let m = self.mass_kg;
        let m_eff = m + self.inertia_kgm2 / (rw * rw);
        let x_release = cf.distance_m;
        let resist_const = m * G_MPS2 * (res.crr * res.grade_rad.cos() + res.grade_rad.sin());
        let drag = 0.5 * res.air_density_kgm3 * res.cda_m2;
        let spring_force =
            |x: f64| self.ratio * kappa * (theta0 - self.ratio * x / rw).max(0.0) / rw;
        let accel = |y: &Vector2<f64>| -> f64 {
            let net = spring_force(y[0]) - resist_const - drag * y[1] * y[1];
            // a vehicle at rest stays at rest if the spring cannot overcome the resistance
            if y[1] <= 0.0 && net <= 0.0 {
                0.0
            } else {
                net / m_eff
            }
        };
        let f = |y: &Vector2<f64>| Vector2::new(y[1], accel(y));
        let dt = cf.duration_s / steps as f64;
        let mut y = Vector2::new(0.0, 0.0);
        let mut t = 0.0;
        let mut top = 0.0f64;
        let mut peak_a = accel(&y);
        for _ in 0..4 * steps {
            let k1 = f(&y);
            let k2 = f(&(y + k1 * (0.5 * dt)));
            let k3 = f(&(y + k2 * (0.5 * dt)));
            let k4 = f(&(y + k3 * dt));
            let next = y + (k1 + k2 * 2.0 + k3 * 2.0 + k4) * (dt / 6.0);
            if next[0] >= x_release {
                // full release inside this step
                let s = release_within(&y, &next, dt, x_release);
                let (v0, v1) = (y[1], next[1]);
                let v_release = v0 + s * (v1 - v0);
                top = top.max(v_release);
                t += s * dt;
                return Ok(LaunchResult {
                    top_speed_mps: top,
                    peak_accel_mps2: peak_a,
                    peak_force_n: self.stiffness_n_per_m * self.deflection_m,
                    distance_m: x_release,
                    duration_s: t,
                });
            }
            y = next;
            t += dt;
            top = top.max(y[1]);
            peak_a = peak_a.max(accel(&y));
        }
        // The spring never fully released (resistance balanced it): report where it stopped.
        Ok(LaunchResult {
            top_speed_mps: top,
            peak_accel_mps2: peak_a,
            peak_force_n: self.stiffness_n_per_m * self.deflection_m,
            distance_m: y[0],
            duration_s: t,
        })
    }
}

/// Where in a step from state `y` to `next` (x, v; of `dt`) x reaches `x_release`, as a
/// fraction of the step: on the cubic Hermite interpolant of x(t) (endpoint slopes v), by
/// bisection.
fn release_within(y: &Vector2<f64>, next: &Vector2<f64>, dt: f64, x_release: f64) -> f64 {
    let (x0, x1, v0, v1) = (y[0], next[0], y[1], next[1]);
    let hermite = |s: f64| {
        let (s2, s3) = (s * s, s * s * s);
        (2.0 * s3 - 3.0 * s2 + 1.0) * x0 + (s3 - 2.0 * s2 + s) * dt * v0 + (-2.0 * s3 + 3.0 * s2) * x1 + (s3 - s2) * dt * v1
    };
    let (mut lo, mut hi) = (0.0, 1.0);
    for _ in 0..60 {
        let mid = 0.5 * (lo + hi);
        if hermite(mid) < x_release {
            lo = mid;
        } else {
            hi = mid;
        }
    }
    0.5 * (lo + hi)
}

#[cfg(test)]
mod tests {
    use super::*;

    fn thesis_like() -> LaunchSetup {
        LaunchSetup {
            mass_kg: 907.2,
            wheel_radius_m: 0.3048,
            inertia_kgm2: 2.0,
            stiffness_n_per_m: 5000.0,
            drum_radius_m: 0.05,
            ratio: 2.0,
            deflection_m: 1.0,
        }
    }

    #[test]
    fn rk4_matches_closed_form_without_drag() {
        let s = thesis_like();
        let cf = s.closed_form().unwrap();
        let rk = s.integrate(&LaunchResistance::default(), 2000).unwrap();
        for (a, b) in [
            (cf.top_speed_mps, rk.top_speed_mps),
            (cf.peak_accel_mps2, rk.peak_accel_mps2),
            (cf.distance_m, rk.distance_m),
            (cf.duration_s, rk.duration_s),
        ] {
            assert!((a - b).abs() <= 1e-6 * a.abs(), "{a} vs {b}");
        }
    }

    #[test]
    fn drag_slows_the_launch() {
        let s = thesis_like();
        let free = s.integrate(&LaunchResistance::default(), 2000).unwrap();
        let res = LaunchResistance {
            crr: 0.01,
            cda_m2: 0.7,
            air_density_kgm3: 1.2,
            grade_rad: 0.0,
        };
        let dragged = s.integrate(&res, 2000).unwrap();
        assert!(dragged.top_speed_mps < free.top_speed_mps);
        assert!(dragged.duration_s > free.duration_s);
    }
}
