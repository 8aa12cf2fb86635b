//! A block of designs run over the cycle: the running state, the step of each
//! kind the cycle asks for (general, or one side only), the outcome.

use super::batch::Outcome;
use super::coeffs::{CoeffLanes, Coeffs};
use super::cycle::KernelCycle;
use super::step::{la_update, rb_update, sides, step, Demand, Road, Thesis, ENGAGE_TOL_RAD};
use crate::kernel::lane::Lane;

/// Vector registers per quantity of a block's state (the K of [`run_block`]). θ's update
/// is a chain (add, min, max) from step to step; independent chains hide its latency, and
/// more than four spill the state's registers. Chosen with the criterion throughput bench
/// (same-session comparisons): on AVX2 lanes 2 gave 1.54 M designs/s, 4 gave
/// 1.72–2.08 M, 8 gave 1.55–1.62 M (spills); on AVX-512 2 and 4 were within noise on
/// the machine of 2026-12-14, and on an Intel Xeon (Skylake-SP, a 512-bit add 2.33 ns;
/// 2026-12-19) 4 against 2 gave 1.51–1.69 against 1.29–1.41 M designs/s (thesis,
/// lockup), 0.75–0.83 against 0.61–0.66 M (road load, lockup), the builds alternated.
pub(super) const REGISTERS: usize = 4;

/// Designs a block holds on scalar lanes.
pub(super) const SCALAR_LANES: usize = 16;

/// The most designs a block holds ([`super::Simd::lanes`] on the widest lanes).
pub(super) const MAX_LANES: usize = REGISTERS * 8;
const _: () = assert!(SCALAR_LANES <= MAX_LANES);

/// The running state of a block: K lanes of each quantity.
struct BlockState<L: Lane, const K: usize> {
    theta: [L; K],
    theta2: [L; K],        // θ²
    s_rb: [L; K],          // Σ (θ'² − θ²) over RB steps
    s_la: [L; K],          // Σ (θ² − θ'²) over LA steps
    prev_rb: [L::Mask; K], // the previous step was an engaged RB step
    prev_la: [L::Mask; K],
    n_rb: [L; K],
    n_la: [L; K],
    v2_rb: [L; K], // Σ v̄² at engagement starts (road load only)
    v2_la: [L; K],
}

/// Advances every lane of a block by one step, general form (road load): either side may
/// act, masked per lane.
#[inline(always)]
#[allow(clippy::needless_range_loop)] // k indexes several per-lane arrays at once
fn advance<L: Lane, const K: usize, const IDEAL: bool>(
    st: &mut BlockState<L, K>,
    cl: &[CoeffLanes<L>; K],
    demand: &Road<L>,
    dx: L,
    vbar2: L,
) {
    let (one, tol) = (L::splat(1.0), L::splat(ENGAGE_TOL_RAD));
    for k in 0..K {
        let th = st.theta[k];
        let (new, rb, la) = step::<L, IDEAL>(&cl[k], demand, th, st.theta2[k], dx);
        let new2 = new.mul(new);
        let d = new2.sub(st.theta2[k]);
        st.s_rb[k] = st.s_rb[k].add_where(rb, d);
        st.s_la[k] = st.s_la[k].sub(L::keep(la, d));
        // engaged: |θ' − θ| > tol; an engaged step that is not RB is LA
        let engaged = new.sub(th).abs().gt(tol);
        let eng_rb = L::and(engaged, rb);
        let eng_la = L::andnot(rb, engaged);
        let (start_rb, start_la) = (L::andnot(st.prev_rb[k], eng_rb), L::andnot(st.prev_la[k], eng_la));
        st.n_rb[k] = st.n_rb[k].add_where(start_rb, one);
        st.n_la[k] = st.n_la[k].add_where(start_la, one);
        st.v2_rb[k] = st.v2_rb[k].add_where(start_rb, vbar2);
        st.v2_la[k] = st.v2_la[k].add_where(start_la, vbar2);
        st.prev_rb[k] = eng_rb;
        st.prev_la[k] = eng_la;
        st.theta[k] = new;
        st.theta2[k] = new2;
    }
}

/// Advances every lane by one road-load step that is not one-sided for every design.
/// Under lockup a block none of whose lanes may launch ([`sides`]) takes the RB step of
/// [`advance_side`] instead, and one none of whose lanes may brake the LA step: a lane that
/// may not act keeps θ exactly there as well (RB half: θ = θmax, or F_RB ≥ 0 so
/// θ_cap ≤ 0 ≤ θ; LA half: θ = θ0, or F_LA ≤ 0 < R_LA κ_LA θ / r_w so the clutch stays
/// open), adds an exact 0 to its sum and does not engage, so the bits are the general
/// step's. Not under ideal modulation, whose RB half would unwind a lane with F_RB ≥ 0.
/// In a grid's blocks most such steps are one-sided.
#[inline(always)]
fn advance_road<L: Lane, const K: usize, const IDEAL: bool>(
    st: &mut BlockState<L, K>,
    cl: &[CoeffLanes<L>; K],
    demand: &Road<L>,
    dx: L,
    vbar2: L,
) {
    if !IDEAL {
        let (mut rb_any, mut la_any) = (L::none(), L::none());
        for (c, &th) in cl.iter().zip(&st.theta) {
            let (rb, la) = sides(c, demand, th);
            rb_any = L::or(rb_any, rb);
            la_any = L::or(la_any, la);
        }
        if !L::any(la_any) {
            advance_side::<L, K, IDEAL, true>(st, cl, demand, dx, Some(vbar2));
            st.prev_la = [L::none(); K];
            return;
        }
        if !L::any(rb_any) {
            advance_side::<L, K, IDEAL, false>(st, cl, demand, dx, Some(vbar2));
            st.prev_rb = [L::none(); K];
            return;
        }
    }
    advance::<L, K, IDEAL>(st, cl, demand, dx, vbar2);
}

/// Advances every lane by one step in which only one side can act (`RB`): a thesis-model
/// step (the sign of a_i decides the side for every design) or a road-load step in which no
/// design can brake (`KernelCycle::la_only`) or launch (`KernelCycle::rb_only`). The half
/// update is that of [`step`], the same operations in the same order, so the result is the
/// general step's bit for bit; the masks drop out, because a lane that cannot act keeps θ
/// (its θ'² − θ² is exactly 0), and the side moves θ one way only, so θ' − θ (RB) or
/// θ − θ' (LA) is |θ' − θ|. `vbar2` (road load) sums v̄² at engagement starts. Returns
/// true (under lockup) when every lane already sits at its side's end and none moved.
#[inline(always)]
fn advance_side<L: Lane, const K: usize, const IDEAL: bool, const RB: bool>(
    st: &mut BlockState<L, K>,
    cl: &[CoeffLanes<L>; K],
    demand: &impl Demand<L>,
    dx: L,
    vbar2: Option<L>,
) -> bool {
    let (one, tol) = (L::splat(1.0), L::splat(ENGAGE_TOL_RAD));
    let (s, n, prev, v2) = if RB {
        (&mut st.s_rb, &mut st.n_rb, &mut st.prev_rb, &mut st.v2_rb)
    } else {
        (&mut st.s_la, &mut st.n_la, &mut st.prev_la, &mut st.v2_la)
    };
    if !IDEAL {
        // Every lane already where its side takes θ (RB: full, θ = θmax; LA: empty, θ = θ0):
        // the lockup update gives θ' = θ exactly (RB: max(θ, x) with x ≤ θmax = θ; LA:
        // max(θ0, θ − R_LA Δx / r_w) = θ0 = θ, locked or not; θ never leaves [θ0, θmax], so
        // ≤ θ0 is = θ0), at this step and at every later one of this side, so no lane moves
        // (below) and the caller passes over those steps. Known before the update is
        // computed; in a grid's blocks three fifths of the one-sided steps are such.
        let at_end = |k: usize| if RB { cl[k].theta_max.le(st.theta[k]) } else { st.theta[k].le(cl[k].theta0) };
        let idle = (1..K).fold(at_end(0), |m, k| L::and(m, at_end(k)));
        if L::all(idle) {
            *prev = [L::none(); K];
            return true;
        }
    }
    // (a loop, not `array::from_fn`, whose closure is not inlined into the SIMD code)
    let mut new = st.theta;
    for k in 0..K {
        new[k] = if RB {
            rb_update::<L, IDEAL>(&cl[k], demand, st.theta[k], st.theta2[k], dx)
        } else {
            la_update::<L, IDEAL>(&cl[k], demand, st.theta[k], st.theta2[k], dx)
        };
    }
    // No lane of the block moved (θ' = θ exactly: a full spring braking, an empty one
    // launching, a clutch that will not engage at this step's force): θ'² − θ² is an exact
    // 0 (θ² is kept as θ·θ), so the sums and counts stay as they are and nothing engages.
    // In a grid's blocks another fifth of the one-sided steps are such.
    let moved = (1..K).fold(new[0].ne(st.theta[0]), |m, k| L::or(m, new[k].ne(st.theta[k])));
    if !L::any(moved) {
        *prev = [L::none(); K];
        return false;
    }
    for k in 0..K {
        let (th, th2, new) = (st.theta[k], st.theta2[k], new[k]);
        let new2 = new.mul(new);
        let d = new2.sub(th2);
        s[k] = if RB { s[k].add(d) } else { s[k].sub(d) };
        let engaged = if RB { new.sub(th) } else { th.sub(new) }.gt(tol);
        let start = L::andnot(prev[k], engaged);
        n[k] = n[k].add_where(start, one);
        if let Some(v) = vbar2 {
            v2[k] = v2[k].add_where(start, v);
        }
        prev[k] = engaged;
        st.theta[k] = new;
        st.theta2[k] = new2;
    }
    false
}

impl<L: Lane, const K: usize> BlockState<L, K> {
    /// Every spring empty (φ = θ0), nothing engaged or counted.
    #[inline(always)]
    fn start(cl: &[CoeffLanes<L>; K]) -> Self {
        let zero = L::splat(0.0);
        BlockState {
            theta: std::array::from_fn(|k| cl[k].theta0),
            theta2: std::array::from_fn(|k| cl[k].theta0_sq),
            s_rb: [zero; K],
            s_la: [zero; K],
            prev_rb: [L::none(); K],
            prev_la: [L::none(); K],
            n_rb: [zero; K],
            n_la: [zero; K],
            v2_rb: [zero; K],
            v2_la: [zero; K],
        }
    }

    /// No run of engaged steps open on either side.
    #[inline(always)]
    fn end_runs(&mut self) {
        self.prev_rb = [L::none(); K];
        self.prev_la = [L::none(); K];
    }

    /// Each lane's outcome into `out` (coefficients `c`, lane by lane).
    #[inline(always)]
    fn store(&self, c: &[Coeffs], out: &mut [Outcome]) {
        let mut buf = [[0.0f64; MAX_LANES]; 7];
        for k in 0..K {
            let at = k * L::WIDTH;
            let lanes = [self.theta[k], self.s_rb[k], self.s_la[k], self.n_rb[k], self.n_la[k], self.v2_rb[k], self.v2_la[k]];
            for (b, v) in buf.iter_mut().zip(lanes) {
                v.store(&mut b[at..]);
            }
        }
        let [theta, s_rb, s_la, n_rb, n_la, v2_rb, v2_la] = buf;
        for (j, (o, c)) in out.iter_mut().zip(c).enumerate() {
            // E = ½ κ Σ(φ'² − φ²); κ = 2 / two_over_kappa, κ_LA = 2 / two_over_kappa_la
            *o = Outcome {
                e_rb_j: s_rb[j] / c.two_over_kappa,
                e_la_j: s_la[j] / c.two_over_kappa_la,
                theta_end_rad: theta[j] - c.theta0,
                n_rb_engagements: n_rb[j] as u32,
                n_la_engagements: n_la[j] as u32,
                engage_v2_rb: v2_rb[j],
                engage_v2_la: v2_la[j],
            };
        }
    }
}

/// Active step `j` of a cycle with road load: whether every spring of the block ends it at
/// its side's end (see [`run_block`]).
#[inline(always)]
fn road_step<L: Lane, const K: usize, const IDEAL: bool>(cyc: &KernelCycle, j: usize, st: &mut BlockState<L, K>, cl: &[CoeffLanes<L>; K]) -> bool {
    let i = cyc.active[j];
    // standing still (a sixth of UDDS), under lockup: neither half moves θ whatever the
    // forces (RB: max(θ, min(θ + 0, …)) = θ; LA: max(θ0, θ − 0) = θ, locked or not), so
    // nothing changes and nothing engages
    let still = !IDEAL && cyc.dx_m[i] == 0.0;
    if cyc.reset[j] || still {
        st.end_runs();
    }
    if still {
        return false;
    }
    let (dx, vbar2) = (L::splat(cyc.dx_m[i]), L::splat(cyc.vbar2[i]));
    let demand = Road {
        accel: L::splat(cyc.accel_mps2[i]),
        road_n_per_kg: L::splat(cyc.road_n_per_kg[i]),
        aero_n: L::splat(cyc.aero_n[i]),
    };
    // a one-sided step ends any run of engaged steps of the other side
    if cyc.la_only[j] {
        st.prev_rb = [L::none(); K];
        advance_side::<L, K, IDEAL, false>(st, cl, &demand, dx, Some(vbar2))
    } else if cyc.rb_only[j] {
        st.prev_la = [L::none(); K];
        advance_side::<L, K, IDEAL, true>(st, cl, &demand, dx, Some(vbar2))
    } else {
        advance_road::<L, K, IDEAL>(st, cl, &demand, dx, vbar2);
        false
    }
}

/// Active step `j` of the thesis model (one side, by the sign of a_i; zero-acceleration
/// steps are not active): whether every spring of the block ends it at that side's end.
#[inline(always)]
fn thesis_step<L: Lane, const K: usize, const IDEAL: bool>(cyc: &KernelCycle, j: usize, st: &mut BlockState<L, K>, cl: &[CoeffLanes<L>; K]) -> bool {
    let i = cyc.active[j];
    let accel = cyc.accel_mps2[i];
    let demand = Thesis { accel: L::splat(accel), adx: L::splat(accel * cyc.dx_m[i]) };
    let dx = L::splat(cyc.dx_m[i]);
    if accel < 0.0 {
        if cyc.reset[j] {
            st.prev_rb = [L::none(); K];
        }
        advance_side::<L, K, IDEAL, true>(st, cl, &demand, dx, None)
    } else {
        if cyc.reset[j] {
            st.prev_la = [L::none(); K];
        }
        advance_side::<L, K, IDEAL, false>(st, cl, &demand, dx, None)
    }
}

/// Runs a block of `K · L::WIDTH` designs (the length of `c` and `out`) over the cycle.
/// Every spring of the block at the end of a one-sided step's side stays there, and nothing
/// engages, until the cycle's next step of the other side or a general one
/// (`KernelCycle::idle_until`), which is where the loop goes on, with no run of engaged
/// steps open (this side's ended at the idle step; the other side's is ended by a one-sided
/// road step and, in the thesis model, at the next step, whose sign differs from the one
/// before it: stated here all the same, which also compiles to 5 % fewer instructions).
#[inline(always)]
pub(super) fn run_block<L: Lane, const K: usize, const IDEAL: bool, const ROAD: bool>(
    cyc: &KernelCycle,
    c: &[Coeffs],
    out: &mut [Outcome],
) {
    let lanes = K * L::WIDTH;
    assert!(c.len() == lanes && out.len() == lanes && lanes <= MAX_LANES);
    let cl: [CoeffLanes<L>; K] = std::array::from_fn(|k| CoeffLanes::load(&c[k * L::WIDTH..]));
    let mut st = BlockState::<L, K>::start(&cl);
    let mut j = 0;
    while j < cyc.active.len() {
        let at_end = if ROAD { road_step::<L, K, IDEAL>(cyc, j, &mut st, &cl) } else { thesis_step::<L, K, IDEAL>(cyc, j, &mut st, &cl) };
        if at_end {
            st.end_runs();
            j = cyc.idle_until[j];
        } else {
            j += 1;
        }
    }
    st.store(c, out);
}
