//! One mechanism's step-by-step history, from the same updates as the batch kernel.

use super::batch::{Mechanism, MechanismBatch};
use super::coeffs::{CoeffLanes, Coeffs};
use super::cycle::KernelCycle;
use super::step::{la_update, rb_update, step, Road, Thesis, ENGAGE_TOL_RAD, MODE_IDLE, MODE_LA, MODE_RB};
use super::Policy;
use crate::error::{check_finite, Result};

/// One design's history, one entry per step: θ after the step, the mode it acted in
/// ([`MODE_IDLE`], [`MODE_RB`], [`MODE_LA`]) and the spring energy ½ κ θ² after the step.
#[derive(Debug, Clone, Default, PartialEq)]
pub struct Trace {
    pub theta_rad: Vec<f64>,
    pub mode: Vec<u8>,
    pub spring_energy_j: Vec<f64>,
}

/// The step-by-step history of one mechanism, from the same updates as the batch kernel.
pub fn trace(
    cyc: &KernelCycle,
    mech: &Mechanism,
    wheel_radius_m: f64,
    policy: Policy,
) -> Result<Trace> {
    check_finite("wheel_radius_m", wheel_radius_m, true)?;
    fn one(v: &f64) -> &[f64] {
        std::slice::from_ref(v)
    }
    MechanismBatch {
        mass_kg: one(&mech.mass_kg),
        kappa: one(&mech.kappa),
        theta_max: one(&mech.theta_max),
        ratio_rb: one(&mech.ratio_rb),
        ratio_la: one(&mech.ratio_la),
        inertia_rb: one(&mech.inertia_rb),
        inertia_la: one(&mech.inertia_la),
        preload_nm: one(&mech.preload_nm),
        release_efficiency: one(&mech.release_efficiency),
        rb_efficiency: one(&mech.rb_efficiency),
    }
    .validate()?;
    let c = CoeffLanes::<f64>::load(&[Coeffs::new(mech, wheel_radius_m)]);
    let mut t = Trace::default();
    let mut theta = c.theta0; // φ: the spring starts empty
    for i in 0..cyc.len() {
        let (a, dx) = (cyc.accel_mps2[i], cyc.dx_m[i]);
        let t2 = theta * theta;
        // the same updates as the batch kernel takes for this model and step
        let (new, rb) = if cyc.road_load {
            let demand = Road { accel: a, road_n_per_kg: cyc.road_n_per_kg[i], aero_n: cyc.aero_n[i] };
            let (new, rb, _) = match policy {
                Policy::Ideal => step::<f64, true>(&c, &demand, theta, t2, dx),
                Policy::Lockup => step::<f64, false>(&c, &demand, theta, t2, dx),
            };
            (new, rb)
        } else {
            let demand = Thesis { accel: a, adx: a * dx };
            let new = match (a < 0.0, policy) {
                _ if a == 0.0 => theta, // no force demanded: idle
                (true, Policy::Lockup) => rb_update::<f64, false>(&c, &demand, theta, t2, dx),
                (true, Policy::Ideal) => rb_update::<f64, true>(&c, &demand, theta, t2, dx),
                (false, Policy::Lockup) => la_update::<f64, false>(&c, &demand, theta, t2, dx),
                (false, Policy::Ideal) => la_update::<f64, true>(&c, &demand, theta, t2, dx),
            };
            (new, a < 0.0)
        };
        let mode = match ((new - theta).abs() > ENGAGE_TOL_RAD, rb) {
            (false, _) => MODE_IDLE,
            (true, true) => MODE_RB,
            (true, false) => MODE_LA,
        };
        theta = new;
        t.theta_rad.push(theta - c.theta0);
        t.mode.push(mode);
        t.spring_energy_j
            .push(0.5 * mech.kappa * (theta * theta - c.theta0_sq));
    }
    Ok(t)
}
