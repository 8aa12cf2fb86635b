//! The lanes the kernel runs on (AVX-512, AVX2 or scalar) and the dispatch of a block to
//! them.

use super::block::{run_block, REGISTERS, SCALAR_LANES};
use super::coeffs::Coeffs;
use super::cycle::{KernelCycle, WORK_LANES};
use super::{Outcome, Policy};
use crate::kernel::lane::Lane;
#[cfg(target_arch = "x86_64")]
use crate::kernel::lane::{F64x4, F64x8};

/// Lane implementations the kernel can run on, widest first.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Simd {
    Avx512,
    Avx2,
    Scalar,
}

impl Simd {
    /// Designs a block holds on these lanes: [`REGISTERS`] of the lane width (32 on
    /// AVX-512, 16 on AVX2), or [`SCALAR_LANES`].
    pub fn lanes(self) -> usize {
        match self {
            Simd::Avx512 => REGISTERS * 8,
            Simd::Avx2 => REGISTERS * 4,
            Simd::Scalar => SCALAR_LANES,
        }
    }
}

/// The lanes in use: the widest the CPU has, or the one `RBLA_SIMD` (avx512, avx2,
/// scalar) asks for if the CPU has it, read once. All give identical results; the variable
/// lets tests and users check that, or step around a CPU's AVX-512 down-clocking.
pub fn simd() -> Simd {
    static CHOICE: std::sync::OnceLock<Simd> = std::sync::OnceLock::new();
    *CHOICE.get_or_init(|| {
        #[cfg(target_arch = "x86_64")]
        {
            let has512 = std::arch::is_x86_feature_detected!("avx512f");
            let has2 = std::arch::is_x86_feature_detected!("avx2");
            let best = if has512 {
                Simd::Avx512
            } else if has2 {
                Simd::Avx2
            } else {
                Simd::Scalar
            };
            match std::env::var("RBLA_SIMD").as_deref() {
                Ok("scalar") => Simd::Scalar,
                Ok("avx2") if has2 => Simd::Avx2,
                _ => best,
            }
        }
        #[cfg(not(target_arch = "x86_64"))]
        {
            Simd::Scalar
        }
    })
}

/// Runs one block of `simd().lanes()` designs on the lanes [`simd`] chose.
pub(super) fn run_block_dispatch(cyc: &KernelCycle, policy: Policy, c: &[Coeffs], out: &mut [Outcome]) {
    match simd() {
        // SAFETY: simd() picks these only where the CPU has the feature.
        #[cfg(target_arch = "x86_64")]
        Simd::Avx512 => unsafe { run_block_avx512(cyc, policy, c, out) },
        #[cfg(target_arch = "x86_64")]
        Simd::Avx2 => unsafe { run_block_avx2(cyc, policy, c, out) },
        _ => run_block_policy::<f64, SCALAR_LANES>(cyc, policy, c, out),
    }
}

/// [`KernelCycle::braking_work_j`] of many mechanisms: `out[i]` that of (`mass_kg[i]`,
/// `m_rb[i]`), each bit for bit the one mechanism's (the same terms summed in the same
/// order), eight mechanisms side by side so that each term is one vector
/// operation on the lanes [`simd`] chose.
pub fn braking_work_into(cyc: &KernelCycle, mass_kg: &[f64], m_rb: &[f64], out: &mut [f64]) {
    assert!(mass_kg.len() == out.len() && m_rb.len() == out.len(), "one mass and one m_RB a mechanism");
    let whole = out.len() / WORK_LANES * WORK_LANES;
    braking_work_dispatch(cyc, &mass_kg[..whole], &m_rb[..whole], &mut out[..whole]);
    for i in whole..out.len() {
        out[i] = cyc.braking_work_j(mass_kg[i], m_rb[i]);
    }
}

/// [`braking_work_into`] on whole groups of lanes.
fn braking_work_dispatch(cyc: &KernelCycle, mass_kg: &[f64], m_rb: &[f64], out: &mut [f64]) {
    match simd() {
        // SAFETY: simd() picks these only where the CPU has the feature.
        #[cfg(target_arch = "x86_64")]
        Simd::Avx512 => unsafe { braking_work_avx512(cyc, mass_kg, m_rb, out) },
        #[cfg(target_arch = "x86_64")]
        Simd::Avx2 => unsafe { braking_work_avx2(cyc, mass_kg, m_rb, out) },
        _ => cyc.braking_work_lanes(mass_kg, m_rb, out),
    }
}

/// The braking work on AVX lanes (no FMA: the scalar values bit for bit).
#[cfg(target_arch = "x86_64")]
#[target_feature(enable = "avx2")]
unsafe fn braking_work_avx2(cyc: &KernelCycle, mass_kg: &[f64], m_rb: &[f64], out: &mut [f64]) {
    cyc.braking_work_lanes(mass_kg, m_rb, out)
}

/// The braking work on AVX-512 lanes (no FMA: the scalar values bit for bit).
#[cfg(target_arch = "x86_64")]
#[target_feature(enable = "avx512f")]
unsafe fn braking_work_avx512(cyc: &KernelCycle, mass_kg: &[f64], m_rb: &[f64], out: &mut [f64]) {
    cyc.braking_work_lanes(mass_kg, m_rb, out)
}

#[inline(always)]
fn run_block_policy<L: Lane, const K: usize>(cyc: &KernelCycle, policy: Policy, c: &[Coeffs], out: &mut [Outcome]) {
    match (policy, cyc.road_load) {
        (Policy::Lockup, false) => run_block::<L, K, false, false>(cyc, c, out),
        (Policy::Lockup, true) => run_block::<L, K, false, true>(cyc, c, out),
        (Policy::Ideal, false) => run_block::<L, K, true, false>(cyc, c, out),
        (Policy::Ideal, true) => run_block::<L, K, true, true>(cyc, c, out),
    }
}

/// The block on AVX lanes (no FMA: results equal the scalar lanes bit for bit).
#[cfg(target_arch = "x86_64")]
#[target_feature(enable = "avx2")]
unsafe fn run_block_avx2(
    cyc: &KernelCycle,
    policy: Policy,
    c: &[Coeffs],
    out: &mut [Outcome],
) {
    run_block_policy::<F64x4, REGISTERS>(cyc, policy, c, out)
}

/// The block on AVX-512 lanes (no FMA: results equal the scalar lanes bit for bit).
#[cfg(target_arch = "x86_64")]
#[target_feature(enable = "avx512f")]
unsafe fn run_block_avx512(
    cyc: &KernelCycle,
    policy: Policy,
    c: &[Coeffs],
    out: &mut [Outcome],
) {
    run_block_policy::<F64x8, REGISTERS>(cyc, policy, c, out)
}

