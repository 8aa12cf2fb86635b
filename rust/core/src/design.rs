//! One design, from geometry to what the kernel and the objectives need, with its
//! feasibility checks (MODEL.md sections 5, 6 and 9).

use crate::kernel::{Mechanism, G_MPS2};
use crate::material::StressModel;
use crate::mechanism::{Drivetrain, Hardware};
use crate::spring::ExtensionSpring;
use crate::vehicle::Vehicle;

/// A design: the spring(s) on the drum and the two gear trains.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Design {
    pub spring: ExtensionSpring,
    /// springs in parallel on the drum
    pub n_springs: u32,
    pub drivetrain: Drivetrain,
}

/// Model options that are not swept.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct DesignOptions {
    pub stress_model: StressModel,
    pub hardware: Hardware,
    /// spring package length limit (thesis upper bound 170 in = 4.318 m)
    pub max_spring_length_m: f64,
    /// spring travel limit (thesis upper bound 130 in = 3.302 m)
    pub max_travel_m: f64,
    /// a_comfort, largest acceleration the spring alone may give, m/s² (0.25 g)
    pub comfort_accel_mps2: f64,
}

impl Default for DesignOptions {
    fn default() -> Self {
        DesignOptions {
            stress_model: StressModel::Thesis,
            hardware: Hardware::default(),
            max_spring_length_m: 4.318,
            max_travel_m: 3.302,
            comfort_accel_mps2: 0.25 * G_MPS2,
        }
    }
}

/// The feasibility checks of MODEL.md section 9, in bit order of `violations`.
pub const CHECKS: [&str; 10] = [
    "spring_index",
    "stress",
    "travel",
    "spring_length",
    "clearance_rb",
    "clearance_la",
    "accel_rb",
    "accel_la",
    "bounds",
    "rate",
];

/// Thesis bounds of MODEL.md section 9 (SI).
pub mod bounds {
    pub const AXLE_GEAR_M: (f64, f64) = (0.0508, 0.1524);
    pub const RATIO: (f64, f64) = (0.1, 10.0);
    pub const DRUM_RADIUS_M: (f64, f64) = (0.0254, 0.1524);
    pub const MIN_TRAVEL_M: f64 = 0.0762;
    pub const WIRE_D_M: (f64, f64) = (0.0008, 0.0203);
    pub const COIL_D_M: (f64, f64) = (0.0012, 0.096);
    pub const RATE_N_PER_M: (f64, f64) = (570.0, 22_600.0);
    pub const SPRING_INDEX: (f64, f64) = (4.0, 12.0);
}

/// Which limit sets θmax.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum ThetaLimit {
    Stress,
    Travel,
    Length,
}

/// A design evaluated up to the cycle: the kernel's mechanism and the design's figures.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Evaluated {
    pub mechanism: Mechanism,
    pub spring_rate_n_per_m: f64,
    /// spring deflection at θmax, m
    pub travel_m: f64,
    pub theta_limit: ThetaLimit,
    pub spring_mass_kg: f64,
    pub rbla_mass_kg: f64,
    pub peak_stress_pa: f64,
    pub allowable_stress_pa: f64,
    pub spring_length_m: f64,
    pub spring_index: f64,
    /// a_s at θmax in each mode, R κ θmax / (r_w m_M), m/s²
    pub peak_accel_rb_mps2: f64,
    pub peak_accel_la_mps2: f64,
    /// bit i set: CHECKS[i] fails
    pub violations: u32,
}

/// lo ≤ x ≤ hi up to rounding: a bound given exactly (C = 12 as coil_d = 12 d, then
/// C = coil_d / d) must not fail by an ulp.
fn within(x: f64, (lo, hi): (f64, f64)) -> bool {
    const REL: f64 = 1e-12;
    x >= lo * (1.0 - REL) && x <= hi * (1.0 + REL)
}

impl Design {
    /// Reduces the design to the countershaft (MODEL.md section 2) and runs the checks.
    pub fn evaluate(&self, vehicle: &Vehicle, opts: &DesignOptions) -> Evaluated {
        let hw = &opts.hardware;
        let t = &self.drivetrain;
        let n = self.n_springs as f64;
        let rd = t.drum_radius_m;
        let lin = self.spring.linear(opts.stress_model);
        let body_length = lin.length_m - lin.max_deflection_m;
        // θmax: the stress limit unless the travel or package length binds first (section 6)
        let length_room = opts.max_spring_length_m - body_length;
        let (travel, theta_limit) = [
            (lin.max_deflection_m, ThetaLimit::Stress),
            (opts.max_travel_m, ThetaLimit::Travel),
            (length_room, ThetaLimit::Length),
        ]
        .into_iter()
        .fold((f64::INFINITY, ThetaLimit::Stress), |best, c| if c.0 < best.0 { c } else { best });
        let travel = travel.max(0.0);
        // strap on drum: κ = n k r_d², θ = x / r_d (section 2)
        let kappa = n * lin.rate_n_per_m * rd * rd;
        let theta_max = travel / rd;
        // a spring whose one end moves at the strap speed u carries ⅓ m_s u² of kinetic
        // energy (Rayleigh): J_spring,rot = ⅓ m_s r_d² per spring
        let spring_mass = n * lin.mass_kg;
        let j_spring = spring_mass * rd * rd / 3.0;
        let mp = t.mass_properties(hw, vehicle.wheel_inertia_kgm2, j_spring);
        let rbla_mass = mp.hardware_mass_kg + spring_mass;
        let mass = vehicle.mass_kg + rbla_mass;
        let rw = vehicle.wheel_radius_m;
        let rw2 = rw * rw;
        let accel = |ratio: f64, inertia: f64| ratio * kappa * theta_max / (rw * (mass + inertia / rw2));
        let peak_accel_rb = accel(t.ratio_rb, mp.inertia_rb);
        let peak_accel_la = accel(t.ratio_la, mp.inertia_la);
        let stress = self.spring.shear_stress_pa(lin.rate_n_per_m * travel);
        let (clear_rb, clear_la) = t.clearance_margins_m(hw);
        let failing = [
            !within(lin.index, bounds::SPRING_INDEX),
            stress > lin.allowable_stress_pa * (1.0 + 1e-12),
            travel < bounds::MIN_TRAVEL_M, // travel ≥ 0 here (clamped above)
            body_length > opts.max_spring_length_m,
            clear_rb < 0.0,
            clear_la < 0.0,
            peak_accel_rb > opts.comfort_accel_mps2,
            peak_accel_la > opts.comfort_accel_mps2,
            !(within(t.ratio_rb, bounds::RATIO)
                && within(t.ratio_la, bounds::RATIO)
                && within(t.axle_gear_rb_m, bounds::AXLE_GEAR_M)
                && within(t.axle_gear_la_m, bounds::AXLE_GEAR_M)
                && within(rd, bounds::DRUM_RADIUS_M)
                && within(self.spring.wire_d_m, bounds::WIRE_D_M)
                && within(self.spring.coil_d_m, bounds::COIL_D_M)),
            !within(lin.rate_n_per_m, bounds::RATE_N_PER_M),
        ];
        let violations = failing
            .iter()
            .enumerate()
            .fold(0u32, |acc, (i, &f)| acc | ((f as u32) << i));
        Evaluated {
            mechanism: Mechanism {
                mass_kg: mass,
                kappa,
                theta_max,
                ratio_rb: t.ratio_rb,
                ratio_la: t.ratio_la,
                inertia_rb: mp.inertia_rb,
                inertia_la: mp.inertia_la,
            },
            spring_rate_n_per_m: lin.rate_n_per_m,
            travel_m: travel,
            theta_limit,
            spring_mass_kg: spring_mass,
            rbla_mass_kg: rbla_mass,
            peak_stress_pa: stress,
            allowable_stress_pa: lin.allowable_stress_pa,
            spring_length_m: body_length + travel,
            spring_index: lin.index,
            peak_accel_rb_mps2: peak_accel_rb,
            peak_accel_la_mps2: peak_accel_la,
            violations,
        }
    }
}

/// Names of the failing checks of a `violations` bit set, comma-separated.
pub fn violation_names(violations: u32) -> String {
    CHECKS
        .iter()
        .enumerate()
        .filter(|(i, _)| violations & (1 << i) != 0)
        .map(|(_, n)| *n)
        .collect::<Vec<_>>()
        .join(",")
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn bounds_hold_up_to_rounding() {
        // a spring index one ulp above its bound passes
        assert!(within(12.0 * (1.0 + f64::EPSILON), bounds::SPRING_INDEX));
        assert!(!within(12.001, bounds::SPRING_INDEX));
        assert!(!within(3.999, bounds::SPRING_INDEX));
    }
}
