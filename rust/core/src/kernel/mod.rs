//! The drive-cycle kernel of docs/model.md section 4: many mechanisms over one cycle.
//!
//! Designs are processed in blocks (`Simd::lanes`: 32 on AVX-512, 16 on AVX2; structure
//! of arrays, branch-free updates on explicit SIMD lanes, see `lane.rs`), blocks are spread
//! over rayon threads. Each design is independent, so results are bit-identical for any
//! thread count, batch size, order or lane width.
//!
//! - `cycle`: the cycle prepared for the kernel (forces per step, which steps are one-sided)
//! - `batch`: mechanisms in, outcomes out
//! - `coeffs`: per-design constants of the update
//! - `step`: the RB and the LA half-update, written once, and the general step
//! - `block`: a block's state and its run over the cycle
//! - `simd`: the lanes and the dispatch
//! - `trace`: one design's history, from the same updates

mod batch;
mod block;
mod coeffs;
mod cycle;
pub mod lane;
mod simd;
mod step;
mod trace;

use rayon::prelude::*;

pub use batch::{Mechanism, MechanismBatch, Outcome, Outcomes, OutcomesMut, Valid, MECHANISM_FIELDS};
pub use cycle::KernelCycle;
pub use simd::{braking_work_into, simd, Simd};
pub use step::{ENGAGE_TOL_RAD, MODE_IDLE, MODE_LA, MODE_RB};
pub use trace::{trace, Trace};

use crate::error::{check_finite, Cancel, Error, Result};
use coeffs::Coeffs;
use block::MAX_LANES;
use simd::run_block_dispatch;

/// How the clutches act (docs/model.md section 4).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
pub enum Policy {
    /// Clutches are locked or open; the RBLA never brakes or pushes harder than asked.
    Lockup,
    /// Lossless torque modulation: the spring takes or gives at most the step's energy.
    Ideal,
}

impl std::str::FromStr for Policy {
    type Err = Error;
    fn from_str(s: &str) -> Result<Self> {
        match s {
            "lockup" => Ok(Policy::Lockup),
            "ideal" => Ok(Policy::Ideal),
            _ => Err(Error::arg("policy", s, "must be 'lockup' or 'ideal'")),
        }
    }
}

/// Designs per rayon task: large enough to amortise scheduling, small enough to balance;
/// a multiple of every block's size.
const TASK_DESIGNS: usize = 1024;

/// Simulates every mechanism of a batch validated once ([`MechanismBatch::validated`]: a
/// sweep runs one batch over several cycles) over `cyc`, writing into `out` (all slices of
/// the batch's length). Once `cancel` is set, the tasks not yet started are skipped and
/// the result is [`Error::Cancelled`].
pub fn simulate_valid(
    cyc: &KernelCycle,
    valid: &Valid<'_>,
    wheel_radius_m: f64,
    policy: Policy,
    out: OutcomesMut<'_>,
    cancel: &Cancel,
) -> Result<()> {
    let batch = &valid.0;
    check_finite("wheel_radius_m", wheel_radius_m, true)?;
    // one branch-free pass; the search for the culprit only on failure
    let lightest = batch.mass_kg.iter().fold(f64::INFINITY, |a, &m| a.min(m));
    if lightest < cyc.min_mass_kg {
        let i = batch.mass_kg.iter().position(|&m| m < cyc.min_mass_kg).expect("a mass below the bound");
        let why = format!("below the {} kg the cycle was prepared for", cyc.min_mass_kg);
        return Err(Error::arg(&format!("mass_kg[{i}]"), batch.mass_kg[i], &why));
    }
    let n = batch.len();
    let lens = [
        out.e_rb_j.len(),
        out.e_la_j.len(),
        out.theta_end_rad.len(),
        out.n_rb_engagements.len(),
        out.n_la_engagements.len(),
        out.engage_v2_rb.len(),
        out.engage_v2_la.len(),
    ];
    if lens.iter().any(|&l| l != n) {
        return Err(Error::LengthMismatch {
            name: "outputs".into(),
            len: lens[0],
            expected: n,
        });
    }
    let lanes = simd().lanes();
    debug_assert_eq!(TASK_DESIGNS % lanes, 0);
    out.e_rb_j
        .par_chunks_mut(TASK_DESIGNS)
        .zip(out.e_la_j.par_chunks_mut(TASK_DESIGNS))
        .zip(out.theta_end_rad.par_chunks_mut(TASK_DESIGNS))
        .zip(out.n_rb_engagements.par_chunks_mut(TASK_DESIGNS))
        .zip(out.n_la_engagements.par_chunks_mut(TASK_DESIGNS))
        .zip(out.engage_v2_rb.par_chunks_mut(TASK_DESIGNS))
        .zip(out.engage_v2_la.par_chunks_mut(TASK_DESIGNS))
        .enumerate()
        .for_each(|(task, ((((((e_rb, e_la), th), n_rb), n_la), v2_rb), v2_la))| {
            if cancel.check().is_err() {
                return;
            }
            let start = task * TASK_DESIGNS;
            let len = e_rb.len();
            for b in (0..len).step_by(lanes) {
                let valid = lanes.min(len - b);
                let mut coeffs = [Coeffs::default(); MAX_LANES];
                for (j, cj) in coeffs[..lanes].iter_mut().enumerate() {
                    // pad a short last block with copies of its last design
                    let idx = start + b + j.min(valid - 1);
                    *cj = Coeffs::new(&batch.get(idx), wheel_radius_m);
                }
                let mut res = [Outcome::default(); MAX_LANES];
                run_block_dispatch(cyc, policy, &coeffs[..lanes], &mut res[..lanes]);
                for (j, r) in res.iter().take(valid).enumerate() {
                    e_rb[b + j] = r.e_rb_j;
                    e_la[b + j] = r.e_la_j;
                    th[b + j] = r.theta_end_rad;
                    n_rb[b + j] = r.n_rb_engagements;
                    n_la[b + j] = r.n_la_engagements;
                    v2_rb[b + j] = r.engage_v2_rb;
                    v2_la[b + j] = r.engage_v2_la;
                }
            }
        });
    cancel.check()
}

/// Simulates a batch and returns owned outputs.
pub fn simulate(
    cyc: &KernelCycle,
    batch: &MechanismBatch<'_>,
    wheel_radius_m: f64,
    policy: Policy,
) -> Result<Outcomes> {
    let mut out = Outcomes::zeros(batch.len());
    simulate_valid(cyc, &batch.validated()?, wheel_radius_m, policy, out.as_mut(), &Cancel::new())?;
    Ok(out)
}

