//! One step of docs/model.md section 4 for `L::WIDTH` designs, branch-free (selects only), so
//! the same code serves scalar and SIMD lanes.
//!
//! Each half of the update, RB and LA, is written once ([`rb_update`], [`la_update`]), for
//! either policy. What differs between the models is only how the demanded force enters
//! (a [`Demand`]): from the forces F_M = m_M a_i + F_road with road load ([`Road`]), or
//! from a_i alone through constants folded per design in the thesis model ([`Thesis`]).
//! The general step ([`step`]), the one-sided steps of the batch driver and the trace all
//! call these two.

use super::coeffs::CoeffLanes;
use crate::kernel::lane::Lane;

/// Mode codes of a step: what the mechanism did.
pub const MODE_IDLE: u8 = 0;
pub const MODE_RB: u8 = 1;
pub const MODE_LA: u8 = 2;

/// A step is *engaged* when it moves the countershaft by more than this (docs/model.md
/// section 4 says θ' ≠ θ). At a clutch-release tie (θ already at θ_cap, or the spring
/// just balancing the demand) two correct evaluations of the same formula can differ by an
/// ulp; a nanoradian threshold keeps such rounding moves from counting as engagements,
/// while any physical engagement moves the shaft by orders of magnitude more.
pub const ENGAGE_TOL_RAD: f64 = 1e-9;

/// How a step's demanded force enters the updates; θ is the shifted angle φ throughout
/// (see [`super::coeffs`]).
pub(super) trait Demand<L: Lane> {
    /// lockup RB: θ_cap, where the clutch opens: the spring's force at the road
    /// R_RB κ φ / (η_RB r_w) meets |F_RB|
    fn cap_rb(&self, c: &CoeffLanes<L>) -> L;
    /// ideal RB: θ² + 2 η_RB E_b / κ, E_b = |F_RB| Δx
    fn radicand_rb(&self, c: &CoeffLanes<L>, theta2: L, dx: L) -> L;
    /// lockup LA: the clutch may lock, R_LA κ_LA θ / r_w ≤ F_LA
    fn locks_la(&self, c: &CoeffLanes<L>, theta: L) -> L::Mask;
    /// ideal LA: θ² − 2 E_d / κ_LA, E_d = F_LA Δx
    fn radicand_la(&self, c: &CoeffLanes<L>, theta2: L, dx: L) -> L;
}

/// The road-load model: F_M = m_M a_i + m · road_n_per_kg + aero_n (section 4).
#[derive(Clone, Copy)]
pub(super) struct Road<L> {
    pub accel: L,
    pub road_n_per_kg: L,
    pub aero_n: L,
}

impl<L: Lane> Road<L> {
    #[inline(always)]
    fn road(&self, c: &CoeffLanes<L>) -> L {
        c.m.mul(self.road_n_per_kg).add(self.aero_n)
    }
    #[inline(always)]
    pub fn f_rb(&self, c: &CoeffLanes<L>) -> L {
        c.m_rb.mul(self.accel).add(self.road(c))
    }
    #[inline(always)]
    pub fn f_la(&self, c: &CoeffLanes<L>) -> L {
        c.m_la.mul(self.accel).add(self.road(c))
    }
}

impl<L: Lane> Demand<L> for Road<L> {
    #[inline(always)]
    fn cap_rb(&self, c: &CoeffLanes<L>) -> L {
        L::splat(0.0).sub(self.f_rb(c)).mul(c.cap_rb)
    }
    #[inline(always)]
    fn radicand_rb(&self, c: &CoeffLanes<L>, theta2: L, dx: L) -> L {
        theta2.sub(c.ideal_rb.mul(self.f_rb(c)).mul(dx))
    }
    #[inline(always)]
    fn locks_la(&self, c: &CoeffLanes<L>, theta: L) -> L::Mask {
        c.force_la.mul(theta).le(self.f_la(c))
    }
    #[inline(always)]
    fn radicand_la(&self, c: &CoeffLanes<L>, theta2: L, dx: L) -> L {
        theta2.sub(c.two_over_kappa_la.mul(self.f_la(c)).mul(dx))
    }
}

/// The thesis model (no road load): F_M = m_M a_i, folded into per-design constants;
/// `adx` is a_i Δx_i.
#[derive(Clone, Copy)]
pub(super) struct Thesis<L> {
    pub accel: L,
    pub adx: L,
}

impl<L: Lane> Demand<L> for Thesis<L> {
    #[inline(always)]
    fn cap_rb(&self, c: &CoeffLanes<L>) -> L {
        self.accel.mul(c.cap_a_rb)
    }
    #[inline(always)]
    fn radicand_rb(&self, c: &CoeffLanes<L>, theta2: L, _dx: L) -> L {
        theta2.add(self.adx.mul(c.ideal_a_rb))
    }
    #[inline(always)]
    fn locks_la(&self, c: &CoeffLanes<L>, theta: L) -> L::Mask {
        theta.le(self.accel.mul(c.lock_a_la))
    }
    #[inline(always)]
    fn radicand_la(&self, c: &CoeffLanes<L>, theta2: L, _dx: L) -> L {
        theta2.sub(self.adx.mul(c.ideal_a_la))
    }
}

/// The RB half: θ_full = θ + R_RB Δx / r_w, then
/// lockup θ' = max(θ, min(θ_full, θmax, θ_cap)); ideal θ' = min(θ_full, θmax, √(θ² + 2 η_RB E_b / κ)).
/// `theta2` is θ² (kept by the caller).
#[inline(always)]
pub(super) fn rb_update<L: Lane, const IDEAL: bool>(
    c: &CoeffLanes<L>,
    demand: &impl Demand<L>,
    theta: L,
    theta2: L,
    dx: L,
) -> L {
    let full = theta.add(c.g_rb.mul(dx));
    if IDEAL {
        full.min(c.theta_max).min(demand.radicand_rb(c, theta2, dx).sqrt())
    } else {
        // min(θmax, θ_cap) first: it does not depend on θ, so the chain from θ to θ' is one
        // add, one min and one max (min is exact: the order gives the same value)
        full.min(c.theta_max.min(demand.cap_rb(c))).max(theta)
    }
}

/// The LA half: θ_full = max(0, θ − R_LA Δx / r_w) (0 is θ0 in φ), then
/// lockup θ' = θ_full if the clutch may lock, else θ (the spring waits);
/// ideal θ' = max(θ_full, √(max(0, θ² − 2 E_d / κ_LA))).
#[inline(always)]
pub(super) fn la_update<L: Lane, const IDEAL: bool>(
    c: &CoeffLanes<L>,
    demand: &impl Demand<L>,
    theta: L,
    theta2: L,
    dx: L,
) -> L {
    let full = theta.sub(c.g_la.mul(dx)).max(c.theta0);
    if IDEAL {
        full.max(demand.radicand_la(c, theta2, dx).max(c.theta0_sq).sqrt())
    } else {
        L::select(demand.locks_la(c, theta), full, theta)
    }
}

/// The side each lane may act on in a road-load step: RB where F_RB < 0 and θ < θmax,
/// else LA where F_LA > 0 and θ > 0, else neither (checking RB first settles the rare step
/// where both signs hold). Returns the masks "RB possible" and "LA possible".
#[inline(always)]
pub(super) fn sides<L: Lane>(c: &CoeffLanes<L>, demand: &Road<L>, theta: L) -> (L::Mask, L::Mask) {
    let zero = L::splat(0.0);
    let rb = L::and(demand.f_rb(c).lt(zero), theta.lt(c.theta_max));
    let la = L::andnot(rb, L::and(demand.f_la(c).gt(zero), theta.gt(c.theta0)));
    (rb, la)
}

/// The general step with road load: the RB half where [`sides`] allows it, else the LA
/// half where it allows that, else idle. Returns the new θ and the masks of [`sides`].
#[inline(always)]
pub(super) fn step<L: Lane, const IDEAL: bool>(
    c: &CoeffLanes<L>,
    demand: &Road<L>,
    theta: L,
    theta2: L,
    dx: L,
) -> (L, L::Mask, L::Mask) {
    let (rb, la) = sides(c, demand, theta);
    let theta_rb = rb_update::<L, IDEAL>(c, demand, theta, theta2, dx);
    let theta_la = la_update::<L, IDEAL>(c, demand, theta, theta2, dx);
    let new = L::select(rb, theta_rb, L::select(la, theta_la, theta));
    (new, rb, la)
}
