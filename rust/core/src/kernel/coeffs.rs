//! Per-design constants of the step update, derived once per design (scalar) and loaded
//! into lanes per block.

use super::batch::Mechanism;
use crate::kernel::lane::Lane;

/// Per-design constants of the step update, derived once from a [`Mechanism`].
///
/// The kernel works in the shifted angle φ = θ + θ0, θ0 = τ0 / κ, in which the winding
/// torque is κ φ and the stored energy ½ κ (φ² − θ0²): a preloaded spring is a linear one
/// whose travel runs from θ0 to θmax + θ0, so every update of docs/model.md section 4 keeps its
/// form with 0 replaced by θ0. Unloading (LA) uses κ_LA = η_h κ.
#[derive(Debug, Clone, Copy, Default)]
pub(super) struct Coeffs {
    /// m (road load acts on the total mass)
    pub m: f64,
    /// m_M = m + J_M / r_w² (docs/model.md section 2)
    pub m_rb: f64,
    pub m_la: f64,
    /// countershaft angle per metre of travel, R / r_w
    pub g_rb: f64,
    pub g_la: f64,
    /// θ0 and θ0², the start of travel in φ
    pub theta0: f64,
    pub theta0_sq: f64,
    /// θmax + θ0, the end of travel in φ
    pub theta_max: f64,
    /// lockup RB: θ_cap = |F| r_w / (R_RB κ) = |F| · cap_rb
    pub cap_rb: f64,
    /// lockup LA: the spring's force at the road per rad, R_LA κ_LA / r_w
    pub force_la: f64,
    /// 2 / κ and 2 / κ_LA (energies); ideal RB: the spring takes η_RB E_b, 2 η_RB / κ
    pub two_over_kappa: f64,
    pub two_over_kappa_la: f64,
    pub ideal_rb: f64,
    /// thesis model (F_M = m_M a): θ_cap = a · cap_a_rb, lock-up iff θ ≤ a · lock_a_la,
    /// 2 E_b / κ = a Δx · ideal_a_rb, 2 E_d / κ = a Δx · ideal_a_la
    pub cap_a_rb: f64,
    pub lock_a_la: f64,
    pub ideal_a_rb: f64,
    pub ideal_a_la: f64,
}

impl Coeffs {
    pub fn new(m: &Mechanism, wheel_radius_m: f64) -> Self {
        let rw2 = wheel_radius_m * wheel_radius_m;
        let g_rb = m.ratio_rb / wheel_radius_m;
        let g_la = m.ratio_la / wheel_radius_m;
        let m_rb = m.mass_kg + m.inertia_rb / rw2;
        let m_la = m.mass_kg + m.inertia_la / rw2;
        let theta0 = m.preload_nm / m.kappa;
        let kappa_la = m.release_efficiency * m.kappa;
        Coeffs {
            m: m.mass_kg,
            m_rb,
            m_la,
            g_rb,
            g_la,
            theta0,
            theta0_sq: theta0 * theta0,
            theta_max: m.theta_max + theta0,
            // the clutch opens where R κ φ / (η_RB r_w) meets |F|
            cap_rb: m.rb_efficiency / (g_rb * m.kappa),
            force_la: g_la * kappa_la,
            two_over_kappa: 2.0 / m.kappa,
            two_over_kappa_la: 2.0 / kappa_la,
            ideal_rb: 2.0 * m.rb_efficiency / m.kappa,
            // |F_RB| r_w / (R_RB κ) with F_RB = m_RB a < 0
            cap_a_rb: -m_rb * m.rb_efficiency / (g_rb * m.kappa),
            // R_LA κ_LA φ / r_w ≤ m_LA a
            lock_a_la: m_la / (g_la * kappa_la),
            ideal_a_rb: -2.0 * m_rb * m.rb_efficiency / m.kappa,
            ideal_a_la: 2.0 * m_la / kappa_la,
        }
    }
}

/// The per-design constants of `Lane::WIDTH` designs, one lane each.
#[derive(Clone, Copy)]
pub(super) struct CoeffLanes<L> {
    pub m: L,
    pub m_rb: L,
    pub m_la: L,
    pub g_rb: L,
    pub g_la: L,
    pub theta0: L,
    pub theta0_sq: L,
    pub theta_max: L,
    pub cap_rb: L,
    pub force_la: L,
    pub two_over_kappa_la: L,
    pub ideal_rb: L,
    pub cap_a_rb: L,
    pub lock_a_la: L,
    pub ideal_a_rb: L,
    pub ideal_a_la: L,
}

impl<L: Lane> CoeffLanes<L> {
    /// Lanes from the first `L::WIDTH` designs of `c`.
    #[inline(always)]
    pub fn load(c: &[Coeffs]) -> Self {
        let field = |f: fn(&Coeffs) -> f64| {
            let mut buf = [0.0; 8]; // the widest lane
            for (b, cj) in buf.iter_mut().zip(&c[..L::WIDTH]) {
                *b = f(cj);
            }
            L::load(&buf)
        };
        CoeffLanes {
            m: field(|c| c.m),
            m_rb: field(|c| c.m_rb),
            m_la: field(|c| c.m_la),
            g_rb: field(|c| c.g_rb),
            g_la: field(|c| c.g_la),
            theta0: field(|c| c.theta0),
            theta0_sq: field(|c| c.theta0_sq),
            theta_max: field(|c| c.theta_max),
            cap_rb: field(|c| c.cap_rb),
            force_la: field(|c| c.force_la),
            two_over_kappa_la: field(|c| c.two_over_kappa_la),
            ideal_rb: field(|c| c.ideal_rb),
            cap_a_rb: field(|c| c.cap_a_rb),
            lock_a_la: field(|c| c.lock_a_la),
            ideal_a_rb: field(|c| c.ideal_a_rb),
            ideal_a_la: field(|c| c.ideal_a_la),
        }
    }
}
