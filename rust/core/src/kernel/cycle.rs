//! A drive cycle prepared for the kernel (docs/model.md sections 3 and 4): per-step forces and
//! which steps each kind of update may take.

use crate::cycle::Steps;
use crate::error::{Error, Result};
use crate::vehicle::RoadLoad;

/// Mechanisms side by side in [`super::braking_work_into`]: one AVX-512 register of f64.
pub(super) const WORK_LANES: usize = 8;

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
    /// Per active step that one side alone can take (thesis model: every step; road
    /// load: `la_only` or `rb_only`): the first later active step where a block whose
    /// springs all sit at that side's end (every one full for RB, empty for LA) may move
    /// again under lockup: the next step of the other side, or a general one. The steps
    /// between are of the same side or standing still and keep every such spring where
    /// it is (see `block::advance_side`). `active.len()` when no such step follows; for a
    /// general step the next one.
    pub idle_until: Vec<usize>,
    /// The terms of [`KernelCycle::braking_work_j`], each (a_i Δx_i, per-kg road force ·
    /// Δx_i, fixed force · Δx_i): summed over the steps where every mechanism brakes (those
    /// of `rb_only` and, in the thesis model, every step with a_i < 0), and one per step
    /// where some may (a_i, the road force per kg or the fixed force negative).
    braking_sure: [f64; 3],
    braking_maybe: Vec<[f64; 3]>,
}

impl KernelCycle {
    /// With no road load (the thesis model), or a road load of C_rr and C_d A with no
    /// bound on the mechanisms' mass (a coast-down line holds at a test mass: use
    /// [`KernelCycle::with_road_forces`]).
    pub fn new(steps: &Steps, road_load: Option<&RoadLoad>) -> Result<Self> {
        match road_load {
            None => Ok(Self::build(steps, None, None)),
            Some(rl) if rl.has_coastdown() => {
                Err(Error::arg("road_load", "a coast-down line", "holds at a test mass: give the forces per step (with_road_forces)"))
            }
            Some(rl) => Ok(Self::build(steps, Some(rl.forces(f64::NAN, &steps.grade_rad, &steps.vbar_mps)), None)),
        }
    }

    /// With road load given per step as F_road = m · per_kg + fixed (a vehicle's
    /// [`crate::Vehicle::road_load`], from C_rr and C_d A or a coast-down line), for
    /// mechanisms of total mass at least `min_mass_kg` (a sweep's base vehicle mass; the
    /// kernel refuses lighter ones): steps where no design can launch then run the RB half
    /// alone.
    pub fn with_road_forces(steps: &Steps, per_kg: Vec<f64>, fixed: Vec<f64>, min_mass_kg: f64) -> Self {
        Self::build(steps, Some((per_kg, fixed)), Some(min_mass_kg))
    }

    /// The cycle with road forces (per kg, fixed) or none, and `rb_only` worked out for a
    /// lower bound on the mass if one is given (else no step is taken to be braking-only).
    fn build(steps: &Steps, forces: Option<(Vec<f64>, Vec<f64>)>, min_mass_kg: Option<f64>) -> Self {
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
        // no mechanism of total mass m ≥ `m_min` can launch in step i, and each brakes:
        // F_M = m_M a + m per_kg + fixed ≤ m (a + per_kg) + fixed for a < 0 (m_M ≥ m),
        // which with a + per_kg ≤ 0 is largest at the smallest mass
        let always_brakes = |i: usize, m_min: f64| {
            let (a, r) = (steps.accel_mps2[i], road[i]);
            a < 0.0 && a + r <= 0.0 && m_min * (a + r) + aero[i] <= 0.0
        };
        let rb_only = active.iter().map(|&i| min_mass_kg.is_some_and(|m| road_load && always_brakes(i, m))).collect();
        // the braking work's terms: summed where every mechanism brakes, kept where some may
        let min_mass = min_mass_kg.unwrap_or(0.0);
        let (mut braking_sure, mut braking_maybe) = ([0.0; 3], Vec::new());
        for i in 0..n {
            let (a, r, f) = (steps.accel_mps2[i], road[i], aero[i]);
            let terms = [a * steps.dx_m[i], r * steps.dx_m[i], f * steps.dx_m[i]];
            if always_brakes(i, min_mass) {
                braking_sure.iter_mut().zip(terms).for_each(|(s, t)| *s += t);
            } else if a < 0.0 || r < 0.0 || f < 0.0 {
                braking_maybe.push(terms);
            }
        }
        let mut c = KernelCycle {
            braking_sure,
            braking_maybe,
            idle_until: Vec::new(),
            rb_only,
            min_mass_kg: min_mass_kg.unwrap_or(0.0),
            la_only,
            accel_mps2: steps.accel_mps2.clone(),
            dx_m: steps.dx_m.clone(),
            road_n_per_kg: road,
            aero_n: aero,
            vbar2: steps.vbar_mps.iter().map(|v| v * v).collect(),
            road_load,
            active,
            reset,
        };
        c.idle_until = c.idle_until();
        c
    }

    /// The braking work the cycle offers at the wheels of a mechanism of total mass
    /// `mass_kg` and effective mass `m_rb` with its RB clutch locked: Σ max(0, −F_RB,i) Δx_i
    /// with F_RB,i = m_RB a_i + F_road,i (docs/model.md section 4), J. The kernel can take
    /// braking work in exactly these steps (F_RB,i < 0), each at most |F_RB,i| Δx_i, so no
    /// design's braking work taken at the wheel exceeds it. In the thesis model (no road
    /// load) it is m_RB Σ ½ max(0, v_{i−1}² − v_i²), eq. 5.4 at m_RB.
    /// `mass_kg` must be at least the smallest mass the cycle was built for.
    pub fn braking_work_j(&self, mass_kg: f64, m_rb: f64) -> f64 {
        let [a, road, fixed] = self.braking_sure;
        // four sums side by side: the steps' terms are independent
        let mut sums = [-(m_rb * a + mass_kg * road + fixed), 0.0, 0.0, 0.0];
        for chunk in self.braking_maybe.chunks(4) {
            for (sum, [a, road, fixed]) in sums.iter_mut().zip(chunk) {
                *sum += (-(m_rb * a + mass_kg * road + fixed)).max(0.0);
            }
        }
        (sums[0] + sums[1]) + (sums[2] + sums[3])
    }

    /// [`super::braking_work_into`] on whole groups of [`WORK_LANES`]: the lanes are
    /// plain arrays, written as [`KernelCycle::braking_work_j`] is, which the compiler
    /// makes vector operations (inlined where the lanes' target feature is on).
    #[inline(always)]
    pub(super) fn braking_work_lanes(&self, mass_kg: &[f64], m_rb: &[f64], out: &mut [f64]) {
        const W: usize = WORK_LANES;
        for ((m, r), o) in mass_kg.chunks_exact(W).zip(m_rb.chunks_exact(W)).zip(out.chunks_exact_mut(W)) {
            let (m, r): (&[f64; W], &[f64; W]) = (m.try_into().unwrap(), r.try_into().unwrap());
            let [a, road, fixed] = self.braking_sure;
            let mut sums = [[0.0; W]; 4];
            for l in 0..W {
                sums[0][l] = -(r[l] * a + m[l] * road + fixed);
            }
            for chunk in self.braking_maybe.chunks(4) {
                for (sum, &[a, road, fixed]) in sums.iter_mut().zip(chunk) {
                    for l in 0..W {
                        sum[l] += (-(r[l] * a + m[l] * road + fixed)).max(0.0);
                    }
                }
            }
            for l in 0..W {
                o[l] = (sums[0][l] + sums[1][l]) + (sums[2][l] + sums[3][l]);
            }
        }
    }

    /// [`KernelCycle::idle_until`] from the steps' sides.
    fn idle_until(&self) -> Vec<usize> {
        // the side of an active step: Some(true) RB alone, Some(false) LA alone, None
        // general; a standing road-load step (Δx = 0) moves no spring under lockup and
        // is passed over
        let side = |j: usize| {
            let i = self.active[j];
            if !self.road_load {
                Some(self.accel_mps2[i] < 0.0)
            } else if self.rb_only[j] || self.la_only[j] {
                Some(self.rb_only[j])
            } else {
                None
            }
        };
        let still = |j: usize| self.road_load && self.dx_m[self.active[j]] == 0.0;
        let n = self.active.len();
        let mut until: Vec<usize> = (1..=n).collect(); // a general step: the next
        // from the end: the first later step that is neither standing nor of j's side
        let (mut after_rb, mut after_la) = (n, n);
        for j in (0..n).rev() {
            match side(j) {
                Some(true) => until[j] = after_rb,
                Some(false) => until[j] = after_la,
                None => {}
            }
            if !still(j) {
                match side(j) {
                    Some(true) => after_la = j,
                    Some(false) => after_rb = j,
                    None => (after_rb, after_la) = (j, j),
                }
            }
        }
        until
    }

    pub fn len(&self) -> usize {
        self.dx_m.len()
    }
    pub fn is_empty(&self) -> bool {
        self.dx_m.is_empty()
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::cycle::Cycle;

    fn steps(speed_mps: &[f64]) -> Steps {
        let t = (0..speed_mps.len()).map(|i| i as f64).collect();
        Cycle::new("test", t, speed_mps.to_vec(), None).unwrap().steps()
    }

    #[test]
    fn idle_runs_end_at_the_next_step_of_the_other_side() {
        // thesis: a = −1, −1, 0, −1, +1, +1, −1; the 0 is not active
        let c = KernelCycle::new(&steps(&[5.0, 4.0, 3.0, 3.0, 2.0, 3.0, 4.0, 3.0]), None).unwrap();
        assert_eq!(c.active, [0, 1, 3, 4, 5, 6]);
        assert_eq!(c.idle_until, [3, 3, 3, 5, 5, 6]);
        // road load: a = 0, 2, 2, 0, −1, −3, 0, 1, Δx = 0 at steps 0 and 6; sides LA LA LA
        // LA, general (the road's pull at step 4 outweighs a), RB, LA, LA: the standing
        // steps are passed over, a general step ends every idle run
        let s = steps(&[0.0, 0.0, 2.0, 4.0, 4.0, 3.0, 0.0, 0.0, 1.0]);
        let mut per_kg = vec![0.1; s.len()];
        per_kg[4] = 1.5;
        let c = KernelCycle::with_road_forces(&s, per_kg, vec![1.0; s.len()], 1000.0);
        assert_eq!(c.la_only, [true, true, true, true, false, false, true, true]);
        assert_eq!(c.rb_only, [false, false, false, false, false, true, false, false]);
        assert_eq!(c.idle_until, [4, 4, 4, 4, 5, 7, 8, 8]);
    }

    #[test]
    fn the_braking_work_of_many_is_each_ones_bit_for_bit() {
        // a cycle that speeds up, brakes and climbs and falls (a negative road force: steps
        // whose sign depends on the mass), then masses from the smallest the cycle takes up;
        // every count of mechanisms, whole groups of lanes and a remainder
        let v: Vec<f64> = (0..200).map(|i| 14.0 + 10.0 * (i as f64 * 0.37).sin() + 3.0 * (i as f64 * 1.9).cos()).collect();
        let s = steps(&v);
        let per_kg: Vec<f64> = (0..s.len()).map(|i| 0.09 + 0.8 * (i as f64 * 0.23).sin()).collect();
        let aero: Vec<f64> = (0..s.len()).map(|i| 40.0 + 30.0 * (i as f64 * 0.11).cos()).collect();
        let c = KernelCycle::with_road_forces(&s, per_kg, aero, 900.0);
        assert!(c.braking_maybe.len() > 8, "the test wants steps whose sign depends on the mass");
        for n in [0, 1, 7, 8, 9, 16, 37] {
            let mass: Vec<f64> = (0..n).map(|i| 900.0 + 13.7 * i as f64).collect();
            let m_rb: Vec<f64> = mass.iter().enumerate().map(|(i, m)| m + 0.5 + 3.1 * i as f64).collect();
            let mut out = vec![f64::NAN; n];
            crate::kernel::braking_work_into(&c, &mass, &m_rb, &mut out);
            for i in 0..n {
                assert_eq!(out[i].to_bits(), c.braking_work_j(mass[i], m_rb[i]).to_bits(), "{n} mechanisms, the {i}th");
            }
        }
    }
}
