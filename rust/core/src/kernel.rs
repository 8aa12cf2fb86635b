//! The drive-cycle kernel of MODEL.md section 4: many mechanisms over one cycle.
//!
//! Designs are processed in blocks of `LANES` (structure of arrays, branch-free lane
//! updates that LLVM vectorises), blocks are spread over rayon threads. Each design is
//! independent, so results are bit-identical for any thread count, batch size or order.
//! The physics of one step lives in one place, [`step`], shared by the batched kernel and
//! the single-design trace.

use rayon::prelude::*;

use crate::cycle::Steps;
use crate::error::{check_finite, Error, Result};

/// Standard gravity, m/s² (CGPM 1901).
pub const G_MPS2: f64 = 9.80665;

/// How the clutches act (MODEL.md section 4).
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

/// Road-load coefficients (MODEL.md section 4):
/// F_road = C_rr m g cos ψ + ½ ρ_a C_d A v̄² + m g sin ψ.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct RoadLoad {
    pub crr: f64,
    pub cda_m2: f64,
    pub air_density_kgm3: f64,
}

impl RoadLoad {
    pub fn validate(&self) -> Result<()> {
        check_finite("road_load.crr", self.crr, false)?;
        check_finite("road_load.cda_m2", self.cda_m2, false)?;
        check_finite("road_load.air_density_kgm3", self.air_density_kgm3, false)
    }
}

/// A cycle prepared for the kernel: per step the acceleration a_i, travel Δx_i, the road
/// force per kg of vehicle mass g (C_rr cos ψ + sin ψ) and the aerodynamic force
/// ½ ρ C_d A v̄² (both zero in the thesis model).
#[derive(Debug, Clone)]
pub struct KernelCycle {
    pub accel_mps2: Vec<f64>,
    pub dx_m: Vec<f64>,
    pub road_n_per_kg: Vec<f64>,
    pub aero_n: Vec<f64>,
    pub road_load: bool,
}

impl KernelCycle {
    pub fn new(steps: &Steps, road_load: Option<RoadLoad>) -> Result<Self> {
        let n = steps.len();
        let (road, aero) = match road_load {
            None => (vec![0.0; n], vec![0.0; n]),
            Some(rl) => {
                rl.validate()?;
                let road = steps
                    .grade_rad
                    .iter()
                    .map(|&psi| G_MPS2 * (rl.crr * psi.cos() + psi.sin()))
                    .collect();
                let aero = steps
                    .vbar_mps
                    .iter()
                    .map(|&v| 0.5 * rl.air_density_kgm3 * rl.cda_m2 * v * v)
                    .collect();
                (road, aero)
            }
        };
        Ok(KernelCycle {
            accel_mps2: steps.accel_mps2.clone(),
            dx_m: steps.dx_m.clone(),
            road_n_per_kg: road,
            aero_n: aero,
            road_load: road_load.is_some(),
        })
    }

    pub fn len(&self) -> usize {
        self.dx_m.len()
    }
    pub fn is_empty(&self) -> bool {
        self.dx_m.is_empty()
    }
}

/// One mechanism as the kernel sees it (MODEL.md section 2).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Mechanism {
    /// m, total vehicle mass including the RBLA, kg
    pub mass_kg: f64,
    /// κ, countershaft stiffness, N·m/rad
    pub kappa: f64,
    /// θmax, largest wind-up, rad
    pub theta_max: f64,
    /// R_RB, R_LA: countershaft/axle speed ratios
    pub ratio_rb: f64,
    pub ratio_la: f64,
    /// J_RB, J_LA: rotational inertia reflected to the axle in each mode, kg·m²
    pub inertia_rb: f64,
    pub inertia_la: f64,
}

/// A batch of mechanisms as structure of arrays, all of one length.
#[derive(Debug, Clone, Copy)]
pub struct MechanismBatch<'a> {
    pub mass_kg: &'a [f64],
    pub kappa: &'a [f64],
    pub theta_max: &'a [f64],
    pub ratio_rb: &'a [f64],
    pub ratio_la: &'a [f64],
    pub inertia_rb: &'a [f64],
    pub inertia_la: &'a [f64],
}

impl<'a> MechanismBatch<'a> {
    /// A batch over seven columns in field order (mass_kg, kappa, theta_max, ratio_rb,
    /// ratio_la, inertia_rb, inertia_la).
    pub fn from_columns(c: &'a [Vec<f64>; 7]) -> Self {
        MechanismBatch {
            mass_kg: &c[0],
            kappa: &c[1],
            theta_max: &c[2],
            ratio_rb: &c[3],
            ratio_la: &c[4],
            inertia_rb: &c[5],
            inertia_la: &c[6],
        }
    }

    pub fn len(&self) -> usize {
        self.kappa.len()
    }
    pub fn is_empty(&self) -> bool {
        self.kappa.is_empty()
    }

    fn columns(&self) -> [(&'static str, &'a [f64], bool); 7] {
        // (name, values, strictly positive?)
        [
            ("mass_kg", self.mass_kg, true),
            ("kappa", self.kappa, true),
            ("theta_max", self.theta_max, false),
            ("ratio_rb", self.ratio_rb, true),
            ("ratio_la", self.ratio_la, true),
            ("inertia_rb", self.inertia_rb, false),
            ("inertia_la", self.inertia_la, false),
        ]
    }

    /// Checks lengths and domains; the error names the argument and the index.
    pub fn validate(&self) -> Result<()> {
        let n = self.len();
        for (name, values, positive) in self.columns() {
            if values.len() != n {
                return Err(Error::LengthMismatch {
                    name: name.to_string(),
                    len: values.len(),
                    expected: n,
                });
            }
            for (i, &v) in values.iter().enumerate() {
                check_finite(&format!("{name}[{i}]"), v, positive)?;
            }
        }
        Ok(())
    }

    pub fn get(&self, i: usize) -> Mechanism {
        Mechanism {
            mass_kg: self.mass_kg[i],
            kappa: self.kappa[i],
            theta_max: self.theta_max[i],
            ratio_rb: self.ratio_rb[i],
            ratio_la: self.ratio_la[i],
            inertia_rb: self.inertia_rb[i],
            inertia_la: self.inertia_la[i],
        }
    }
}

/// What one design did over the cycle.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct Outcome {
    /// E_RB, energy stored in the spring while braking, J
    pub e_rb_j: f64,
    /// E_LA, energy the spring gave back while launching, J
    pub e_la_j: f64,
    /// θ at the end of the cycle, rad
    pub theta_end_rad: f64,
    pub n_rb_engagements: u32,
    pub n_la_engagements: u32,
}

/// Kernel outputs as structure of arrays (mutable slices the caller owns).
pub struct OutcomesMut<'a> {
    pub e_rb_j: &'a mut [f64],
    pub e_la_j: &'a mut [f64],
    pub theta_end_rad: &'a mut [f64],
    pub n_rb_engagements: &'a mut [u32],
    pub n_la_engagements: &'a mut [u32],
}

/// Owned outputs of a batch run.
#[derive(Debug, Clone, Default, PartialEq)]
pub struct Outcomes {
    pub e_rb_j: Vec<f64>,
    pub e_la_j: Vec<f64>,
    pub theta_end_rad: Vec<f64>,
    pub n_rb_engagements: Vec<u32>,
    pub n_la_engagements: Vec<u32>,
}

impl Outcomes {
    pub fn zeros(n: usize) -> Self {
        Outcomes {
            e_rb_j: vec![0.0; n],
            e_la_j: vec![0.0; n],
            theta_end_rad: vec![0.0; n],
            n_rb_engagements: vec![0; n],
            n_la_engagements: vec![0; n],
        }
    }
    pub fn as_mut(&mut self) -> OutcomesMut<'_> {
        OutcomesMut {
            e_rb_j: &mut self.e_rb_j,
            e_la_j: &mut self.e_la_j,
            theta_end_rad: &mut self.theta_end_rad,
            n_rb_engagements: &mut self.n_rb_engagements,
            n_la_engagements: &mut self.n_la_engagements,
        }
    }
    pub fn get(&self, i: usize) -> Outcome {
        Outcome {
            e_rb_j: self.e_rb_j[i],
            e_la_j: self.e_la_j[i],
            theta_end_rad: self.theta_end_rad[i],
            n_rb_engagements: self.n_rb_engagements[i],
            n_la_engagements: self.n_la_engagements[i],
        }
    }
}

/// Per-design constants of the step update, derived once from a [`Mechanism`].
#[derive(Debug, Clone, Copy, Default)]
struct Coeffs {
    /// m (road load acts on the total mass)
    m: f64,
    /// m_M = m + J_M / r_w² (MODEL.md section 2)
    m_rb: f64,
    m_la: f64,
    /// countershaft angle per metre of travel, R / r_w
    g_rb: f64,
    g_la: f64,
    theta_max: f64,
    /// lockup RB: θ_cap = |F| r_w / (R_RB κ) = |F| · cap_rb
    cap_rb: f64,
    /// lockup LA: the spring's force at the road per rad, R_LA κ / r_w
    force_la: f64,
    /// ideal policy: 2 / κ
    two_over_kappa: f64,
}

impl Coeffs {
    fn new(m: &Mechanism, wheel_radius_m: f64) -> Self {
        let rw2 = wheel_radius_m * wheel_radius_m;
        let g_rb = m.ratio_rb / wheel_radius_m;
        let g_la = m.ratio_la / wheel_radius_m;
        Coeffs {
            m: m.mass_kg,
            m_rb: m.mass_kg + m.inertia_rb / rw2,
            m_la: m.mass_kg + m.inertia_la / rw2,
            g_rb,
            g_la,
            theta_max: m.theta_max,
            cap_rb: 1.0 / (g_rb * m.kappa),
            force_la: g_la * m.kappa,
            two_over_kappa: 2.0 / m.kappa,
        }
    }
}

/// min and max as plain selects (they vectorise to minpd/maxpd; std's f64::min carries
/// NaN handling that inputs here never need: they are validated finite).
#[inline(always)]
fn fmin(a: f64, b: f64) -> f64 {
    if a < b {
        a
    } else {
        b
    }
}
#[inline(always)]
fn fmax(a: f64, b: f64) -> f64 {
    if a > b {
        a
    } else {
        b
    }
}

/// Mode codes of a step: what the mechanism did.
pub const MODE_IDLE: u8 = 0;
pub const MODE_RB: u8 = 1;
pub const MODE_LA: u8 = 2;

/// One step of MODEL.md section 4 for one design: returns the new θ and whether the
/// step was RB-possible (else LA-possible if `la`). `IDEAL` selects the policy.
/// Written branch-free (selects, no early returns) so a loop over lanes vectorises.
#[inline(always)]
fn step<const IDEAL: bool>(
    c: &Coeffs,
    theta: f64,
    accel: f64,
    dx: f64,
    road_n_per_kg: f64,
    aero_n: f64,
) -> (f64, bool, bool) {
    let road = c.m * road_n_per_kg + aero_n;
    // F_M,i = m_M a_i + F_road (section 4)
    let f_rb = c.m_rb * accel + road;
    let f_la = c.m_la * accel + road;
    let rb = (f_rb < 0.0) & (theta < c.theta_max);
    let la = !rb & (f_la > 0.0) & (theta > 0.0);

    // RB: θ_full = θ + R_RB Δx / r_w
    let full_rb = theta + c.g_rb * dx;
    let theta_rb = if IDEAL {
        // E_b = |F_RB| Δx; θ' = min(θ_full, θmax, √(θ² + 2 E_b / κ))
        let lim = (theta * theta - c.two_over_kappa * f_rb * dx).sqrt();
        fmin(fmin(full_rb, c.theta_max), lim)
    } else {
        // θ' = max(θ, min(θ_full, θmax, θ_cap)), θ_cap = |F_RB| r_w / (R_RB κ)
        let cap = -f_rb * c.cap_rb;
        fmax(fmin(fmin(full_rb, c.theta_max), cap), theta)
    };

    // LA: θ_full = max(0, θ − R_LA Δx / r_w)
    let full_la = fmax(theta - c.g_la * dx, 0.0);
    let theta_la = if IDEAL {
        // E_d = F_LA Δx; θ' = max(θ_full, √(max(0, θ² − 2 E_d / κ)))
        let lim = fmax(theta * theta - c.two_over_kappa * f_la * dx, 0.0).sqrt();
        fmax(full_la, lim)
    } else if c.force_la * theta <= f_la {
        // the clutch locks only if R_LA κ θ / r_w ≤ F_LA
        full_la
    } else {
        theta
    };

    let new = if rb {
        theta_rb
    } else if la {
        theta_la
    } else {
        theta
    };
    (new, rb, la)
}

/// A step is *engaged* when it moves the countershaft by more than this (MODEL.md
/// section 4 says θ' ≠ θ). At a clutch-release tie (θ already at θ_cap, or the spring
/// just balancing the demand) two correct evaluations of the same formula can differ by an
/// ulp; a nanoradian threshold keeps such rounding moves from counting as engagements,
/// while any physical engagement moves the shaft by orders of magnitude more.
pub const ENGAGE_TOL_RAD: f64 = 1e-9;

/// Designs per block (measured best of 4, 8, 16, 64 with the criterion throughput bench).
pub const LANES: usize = 8;

/// Runs `LANES` designs (a block) over the cycle; `n_valid` ≤ LANES of them are real.
#[inline(always)]
fn run_block<const IDEAL: bool, const ROAD: bool>(
    cyc: &KernelCycle,
    c: &[Coeffs; LANES],
    out: &mut [Outcome; LANES],
) {
    // transpose to structure of arrays so each field loads as contiguous lanes
    let field = |f: fn(&Coeffs) -> f64| -> [f64; LANES] { std::array::from_fn(|j| f(&c[j])) };
    let (m, m_rb, m_la) = (field(|c| c.m), field(|c| c.m_rb), field(|c| c.m_la));
    let (g_rb, g_la, theta_max) = (field(|c| c.g_rb), field(|c| c.g_la), field(|c| c.theta_max));
    let (cap_rb, force_la, two_over_kappa) =
        (field(|c| c.cap_rb), field(|c| c.force_la), field(|c| c.two_over_kappa));
    let mut theta = [0.0f64; LANES];
    let mut s_rb = [0.0f64; LANES]; // Σ (θ'² − θ²) over RB steps
    let mut s_la = [0.0f64; LANES]; // Σ (θ² − θ'²) over LA steps
    let mut prev = [0.0f64; LANES]; // engaged mode of the previous step (0, 1, 2)
    let mut n_rb = [0.0f64; LANES];
    let mut n_la = [0.0f64; LANES];
    for i in 0..cyc.len() {
        let a = cyc.accel_mps2[i];
        let dx = cyc.dx_m[i];
        let (road, aero) = if ROAD {
            (cyc.road_n_per_kg[i], cyc.aero_n[i])
        } else {
            (0.0, 0.0)
        };
        for j in 0..LANES {
            let th = theta[j];
            let cj = Coeffs {
                m: m[j],
                m_rb: m_rb[j],
                m_la: m_la[j],
                g_rb: g_rb[j],
                g_la: g_la[j],
                theta_max: theta_max[j],
                cap_rb: cap_rb[j],
                force_la: force_la[j],
                two_over_kappa: two_over_kappa[j],
            };
            let (new, rb, la) = step::<IDEAL>(&cj, th, a, dx, road, aero);
            let d = new * new - th * th;
            let engaged = (new - th).abs() > ENGAGE_TOL_RAD;
            s_rb[j] += if rb { d } else { 0.0 };
            s_la[j] -= if la { d } else { 0.0 };
            let mode = if engaged {
                if rb {
                    1.0
                } else {
                    2.0
                }
            } else {
                0.0
            };
            n_rb[j] += if (mode == 1.0) & (prev[j] != 1.0) { 1.0 } else { 0.0 };
            n_la[j] += if (mode == 2.0) & (prev[j] != 2.0) { 1.0 } else { 0.0 };
            prev[j] = mode;
            theta[j] = new;
        }
    }
    for j in 0..LANES {
        // E = ½ κ Σ(θ'² − θ²); κ = 2 / two_over_kappa
        let half_kappa = 1.0 / c[j].two_over_kappa;
        out[j] = Outcome {
            e_rb_j: half_kappa * s_rb[j],
            e_la_j: half_kappa * s_la[j],
            theta_end_rad: theta[j],
            n_rb_engagements: n_rb[j] as u32,
            n_la_engagements: n_la[j] as u32,
        };
    }
}

fn run_block_dispatch(
    cyc: &KernelCycle,
    policy: Policy,
    c: &[Coeffs; LANES],
    out: &mut [Outcome; LANES],
) {
    #[cfg(target_arch = "x86_64")]
    {
        if std::arch::is_x86_feature_detected!("avx2") {
            // SAFETY: the CPU supports AVX2 (checked just above).
            unsafe { run_block_avx2(cyc, policy, c, out) };
            return;
        }
    }
    run_block_generic(cyc, policy, c, out);
}

#[inline(always)]
fn run_block_generic(
    cyc: &KernelCycle,
    policy: Policy,
    c: &[Coeffs; LANES],
    out: &mut [Outcome; LANES],
) {
    match (policy, cyc.road_load) {
        (Policy::Lockup, false) => run_block::<false, false>(cyc, c, out),
        (Policy::Lockup, true) => run_block::<false, true>(cyc, c, out),
        (Policy::Ideal, false) => run_block::<true, false>(cyc, c, out),
        (Policy::Ideal, true) => run_block::<true, true>(cyc, c, out),
    }
}

/// The same code compiled for AVX2 (no FMA: results equal the generic build bit for bit).
#[cfg(target_arch = "x86_64")]
#[target_feature(enable = "avx2")]
unsafe fn run_block_avx2(
    cyc: &KernelCycle,
    policy: Policy,
    c: &[Coeffs; LANES],
    out: &mut [Outcome; LANES],
) {
    run_block_generic(cyc, policy, c, out)
}

/// Designs per rayon task: large enough to amortise scheduling, small enough to balance.
const TASK_DESIGNS: usize = 64 * LANES;

/// Simulates every mechanism of `batch` over `cyc`, writing into `out` (all slices of the
/// batch's length). Validates the batch first.
pub fn simulate_into(
    cyc: &KernelCycle,
    batch: &MechanismBatch<'_>,
    wheel_radius_m: f64,
    policy: Policy,
    out: OutcomesMut<'_>,
) -> Result<()> {
    check_finite("wheel_radius_m", wheel_radius_m, true)?;
    batch.validate()?;
    let n = batch.len();
    let lens = [
        out.e_rb_j.len(),
        out.e_la_j.len(),
        out.theta_end_rad.len(),
        out.n_rb_engagements.len(),
        out.n_la_engagements.len(),
    ];
    if lens.iter().any(|&l| l != n) {
        return Err(Error::LengthMismatch {
            name: "outputs".into(),
            len: lens[0],
            expected: n,
        });
    }
    out.e_rb_j
        .par_chunks_mut(TASK_DESIGNS)
        .zip(out.e_la_j.par_chunks_mut(TASK_DESIGNS))
        .zip(out.theta_end_rad.par_chunks_mut(TASK_DESIGNS))
        .zip(out.n_rb_engagements.par_chunks_mut(TASK_DESIGNS))
        .zip(out.n_la_engagements.par_chunks_mut(TASK_DESIGNS))
        .enumerate()
        .for_each(|(task, ((((e_rb, e_la), th), n_rb), n_la))| {
            let start = task * TASK_DESIGNS;
            let len = e_rb.len();
            for b in (0..len).step_by(LANES) {
                let valid = LANES.min(len - b);
                let mut coeffs = [Coeffs::default(); LANES];
                for (j, cj) in coeffs.iter_mut().enumerate() {
                    // pad a short last block with copies of its last design
                    let idx = start + b + j.min(valid - 1);
                    *cj = Coeffs::new(&batch.get(idx), wheel_radius_m);
                }
                let mut res = [Outcome::default(); LANES];
                run_block_dispatch(cyc, policy, &coeffs, &mut res);
                for (j, r) in res.iter().take(valid).enumerate() {
                    e_rb[b + j] = r.e_rb_j;
                    e_la[b + j] = r.e_la_j;
                    th[b + j] = r.theta_end_rad;
                    n_rb[b + j] = r.n_rb_engagements;
                    n_la[b + j] = r.n_la_engagements;
                }
            }
        });
    Ok(())
}

/// Simulates a batch and returns owned outputs.
pub fn simulate(
    cyc: &KernelCycle,
    batch: &MechanismBatch<'_>,
    wheel_radius_m: f64,
    policy: Policy,
) -> Result<Outcomes> {
    let mut out = Outcomes::zeros(batch.len());
    simulate_into(cyc, batch, wheel_radius_m, policy, out.as_mut())?;
    Ok(out)
}

/// One design's history, one entry per step: θ after the step, the mode it acted in
/// ([`MODE_IDLE`], [`MODE_RB`], [`MODE_LA`]) and the spring energy ½ κ θ² after the step.
#[derive(Debug, Clone, Default, PartialEq)]
pub struct Trace {
    pub theta_rad: Vec<f64>,
    pub mode: Vec<u8>,
    pub spring_energy_j: Vec<f64>,
}

/// The step-by-step history of one mechanism, from the same [`step`] as the batch kernel.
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
    }
    .validate()?;
    let c = Coeffs::new(mech, wheel_radius_m);
    let mut t = Trace::default();
    let mut theta = 0.0;
    for i in 0..cyc.len() {
        let args = (
            theta,
            cyc.accel_mps2[i],
            cyc.dx_m[i],
            cyc.road_n_per_kg[i],
            cyc.aero_n[i],
        );
        let (new, rb, _) = match policy {
            Policy::Lockup => step::<false>(&c, args.0, args.1, args.2, args.3, args.4),
            Policy::Ideal => step::<true>(&c, args.0, args.1, args.2, args.3, args.4),
        };
        let mode = match ((new - theta).abs() > ENGAGE_TOL_RAD, rb) {
            (false, _) => MODE_IDLE,
            (true, true) => MODE_RB,
            (true, false) => MODE_LA,
        };
        theta = new;
        t.theta_rad.push(theta);
        t.mode.push(mode);
        t.spring_energy_j.push(0.5 * mech.kappa * theta * theta);
    }
    Ok(t)
}
