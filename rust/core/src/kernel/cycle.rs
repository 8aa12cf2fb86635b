//! A drive cycle prepared for the kernel (MODEL.md sections 3 and 4): per-step forces and
//! which steps each kind of update may take.

use super::RoadLoad;
use crate::cycle::Steps;
use crate::error::Result;
use crate::units::G_MPS2;

/// A cycle prepared for the kernel: per step the acceleration a_i, travel Δx_i, the road
/// force per kg of vehicle mass g (C_rr cos ψ + sin ψ) and the aerodynamic force
/// ½ ρ C_d A v̄² (both zero in the thesis model).
#[derive(Debug, Clone)]
pub struct KernelCycle {
    pub accel_mps2: Vec<f64>,
    pub dx_m: Vec<f64>,
    pub road_n_per_kg: Vec<f64>,
    pub aero_n: Vec<f64>,
    /// v̄_i², for the clutch lock-up loss of an engagement (road load only)
    pub vbar2: Vec<f64>,
    pub road_load: bool,
    /// Steps the batched kernel runs. In the thesis model a step with a_i = 0 demands no
    /// force, so it is idle for every design (section 3) and is skipped.
    pub active: Vec<usize>,
    /// Per active step: no run of engaged steps of this step's side can continue into it,
    /// because the step before it was skipped (idle) or, in the thesis model, acted on the
    /// other side (a different sign of a_i). Used by the engagement count.
    pub reset: Vec<bool>,
    /// Per active step (road load): no design can brake (a_i ≥ 0 and the road force is
    /// not negative, so F_RB ≥ 0 for every mass), and the step runs the LA half alone.
    pub la_only: Vec<bool>,
    /// Per active step (road load, when built with a lower bound on the total mass): no
    /// design can launch (a_i + F_road/m ≤ 0 for every m ≥ `min_mass_kg`), and the step
    /// runs the RB half alone.
    pub rb_only: Vec<bool>,
    /// the lower bound on every mechanism's total mass that `rb_only` assumes, kg
    pub min_mass_kg: f64,
}

impl KernelCycle {
    pub fn new(steps: &Steps, road_load: Option<RoadLoad>) -> Result<Self> {
        match road_load {
            None => Ok(Self::build(steps, None)),
            Some(rl) => {
                rl.validate()?;
                let road = steps.grade_rad.iter().map(|&psi| G_MPS2 * (rl.crr * psi.cos() + psi.sin())).collect();
                let aero = steps.vbar_mps.iter().map(|&v| 0.5 * rl.air_density_kgm3 * rl.cda_m2 * v * v).collect();
                Ok(Self::build(steps, Some((road, aero))))
            }
        }
    }

    /// With road load given per step as F_road = m · per_kg + fixed (a vehicle's
    /// [`crate::Vehicle::road_load`], from C_rr and C_d A or a coast-down line), for
    /// mechanisms of total mass at least `min_mass_kg` (a sweep's base vehicle mass; the
    /// kernel refuses lighter ones): steps where no design can launch then run the RB half
    /// alone.
    pub fn with_road_forces(steps: &Steps, per_kg: Vec<f64>, fixed: Vec<f64>, min_mass_kg: f64) -> Self {
        let mut c = Self::build(steps, Some((per_kg, fixed)));
        c.min_mass_kg = min_mass_kg;
        // F_LA = m_LA a + m per_kg + fixed ≤ m (a + per_kg) + fixed for a < 0 (m_LA ≥ m),
        // which with a + per_kg ≤ 0 is largest at the smallest mass
        c.rb_only = c
            .active
            .iter()
            .map(|&i| {
                let (a, r) = (steps.accel_mps2[i], c.road_n_per_kg[i]);
                a < 0.0 && a + r <= 0.0 && min_mass_kg * (a + r) + c.aero_n[i] <= 0.0
            })
            .collect();
        c
    }

    fn build(steps: &Steps, forces: Option<(Vec<f64>, Vec<f64>)>) -> Self {
        let n = steps.len();
        let road_load = forces.is_some();
        let (road, aero) = forces.unwrap_or_else(|| (vec![0.0; n], vec![0.0; n]));
        let can_act = |i: usize| road_load || steps.accel_mps2[i] != 0.0;
        let active: Vec<usize> = (0..n).filter(|&i| can_act(i)).collect();
        let sign = |i: usize| steps.accel_mps2[i] < 0.0;
        let reset = active
            .iter()
            .map(|&i| i == 0 || !can_act(i - 1) || (!road_load && sign(i) != sign(i - 1)))
            .collect();
        let la_only = active
            .iter()
            .map(|&i| road_load && steps.accel_mps2[i] >= 0.0 && road[i] >= 0.0 && aero[i] >= 0.0)
            .collect();
        KernelCycle {
            rb_only: vec![false; active.len()],
            min_mass_kg: 0.0,
            la_only,
            accel_mps2: steps.accel_mps2.clone(),
            dx_m: steps.dx_m.clone(),
            road_n_per_kg: road,
            aero_n: aero,
            vbar2: steps.vbar_mps.iter().map(|v| v * v).collect(),
            road_load,
            active,
            reset,
        }
    }

    pub fn len(&self) -> usize {
        self.dx_m.len()
    }
    pub fn is_empty(&self) -> bool {
        self.dx_m.is_empty()
    }
}
