//! NSGA-II's survival and variation (Deb, Pratap, Agarwal and Meyarivan, IEEE TEVC 6(2),
//! 2002) on whole populations over the unit cube [0, 1]^d, with pymoo's operators and
//! pymoo's NSGA-II defaults (pymoo 0.6's `cross_sbx` and `mut_pm`), parents chosen by binary
//! tournament on Deb's crowded comparison (front, then crowding distance): the
//! optimiser's work per generation that is not the evaluation, here so that a generation of
//! thousands of designs costs less than evaluating them.
//!
//! Constraints follow Deb's rules (Deb 2000, as pymoo's NSGA-II): a feasible design beats an
//! infeasible one, two infeasible ones compare by their total violation CV, two feasible
//! ones by front, then by crowding distance.

use rand::rngs::Xoshiro256PlusPlus;
use rand::{RngExt, SeedableRng};
use rayon::prelude::*;

use crate::pareto::{crowding, fronts, key};

/// The population that survives a generation: the rows kept, best first, and each one's
/// rank (its front among the feasible; after the feasible fronts, each infeasible design a
/// rank of its own, in order of violation) and crowding distance (0 if infeasible).
#[derive(Debug, Clone, PartialEq)]
pub struct Survivors {
    pub index: Vec<usize>,
    pub rank: Vec<u32>,
    pub crowding: Vec<f64>,
}

/// The `size` best of `n` designs with minimised objectives `f` (row-major, `k` per row, no
/// NaN) and total violations `cv` (≤ 0 is feasible): whole fronts while they fit, then the
/// most crowding-distant of the front that does not; if the feasible are too few, the
/// least violating of the rest. Ties keep the designs' order.
pub fn survive(f: &[f64], k: usize, cv: &[f64], size: usize) -> Survivors {
    let n = cv.len();
    assert_eq!(f.len(), n * k, "f must hold n rows of k objectives");
    let ok: Vec<usize> = (0..n).filter(|&i| cv[i] <= 0.0).collect();
    let (mut best, spanned) = if k == 1 { by_value(f, &ok, size) } else { by_fronts(f, k, &ok, size) };
    best.truncate(size);
    if best.len() < size {
        let mut bad: Vec<usize> = (0..n).filter(|&i| !(cv[i] <= 0.0)).collect();
        bad.sort_by(|&a, &b| cv[a].total_cmp(&cv[b]).then(a.cmp(&b)));
        let more = size - best.len();
        best.extend(bad.into_iter().take(more).enumerate().map(|(j, i)| (spanned + j as u32, 0.0, i)));
    }
    Survivors {
        index: best.iter().map(|b| b.2).collect(),
        rank: best.iter().map(|b| b.0).collect(),
        crowding: best.iter().map(|b| b.1).collect(),
    }
}

/// The feasible rows `ok` that fill the population (or all of them), best first, as (front,
/// crowding distance, row), and the number of fronts they span: whole fronts while they
/// fit, then the most crowding-distant of the next.
type Best = (Vec<(u32, f64, usize)>, u32);

fn by_fronts(f: &[f64], k: usize, ok: &[usize], size: usize) -> Best {
    let rows: Vec<f64> = ok.iter().flat_map(|&i| f[i * k..(i + 1) * k].iter().copied()).collect();
    let rank = fronts(&rows, k, usize::MAX);
    let mut size_of = vec![0usize; rank.iter().max().map_or(0, |&r| r as usize + 1)];
    for &r in &rank {
        size_of[r as usize] += 1;
    }
    let mut last = 0;
    let mut filled = 0;
    while last < size_of.len() && filled < size {
        filled += size_of[last];
        last += 1;
    }
    let touched: Vec<usize> = (0..ok.len()).filter(|&j| (rank[j] as usize) < last).collect();
    let touched_rows: Vec<f64> = touched.iter().flat_map(|&j| rows[j * k..(j + 1) * k].iter().copied()).collect();
    let touched_rank: Vec<u32> = touched.iter().map(|&j| rank[j]).collect();
    let distance = crowding(&touched_rows, k, &touched_rank);
    // by front, then crowding distance falling, then row: one integer sort of (front, the
    // distance negated, place in `touched`, which is in row order)
    let mut order: Vec<u128> = (0..touched.len())
        .map(|t| u128::from(touched_rank[t]) << 96 | u128::from(key(-distance[t] + 0.0)) << 32 | t as u128)
        .collect();
    order.sort_unstable();
    let best = order.iter().map(|&o| (o as u32) as usize).map(|t| (touched_rank[t], distance[t], ok[touched[t]])).collect();
    (best, last as u32)
}

/// [`by_fronts`] in one objective, by one sort: the fronts are the distinct values in
/// order; a front of one or two rows is infinitely crowding-distant, and of more (a tie)
/// its first and last row are, the rest 0 (what [`crowding`] gives a front of no range).
fn by_value(f: &[f64], ok: &[usize], size: usize) -> Best {
    let mut order: Vec<u128> = ok.iter().map(|&i| u128::from(key(f[i] + 0.0)) << 64 | i as u128).collect();
    order.sort_unstable();
    let row = |j: usize| order[j] as u64 as usize;
    let mut best = Vec::with_capacity(size.min(order.len()));
    let (mut start, mut front) = (0, 0);
    while start < order.len() && best.len() < size {
        let end = start + order[start..].iter().take_while(|&&o| o >> 64 == order[start] >> 64).count();
        best.push((front, f64::INFINITY, row(start)));
        if end - start > 1 {
            best.push((front, f64::INFINITY, row(end - 1)));
        }
        best.extend((start + 1..(end - 1).max(start + 1)).map(|j| (front, 0.0, row(j))));
        front += 1;
        start = end;
    }
    (best, front)
}

/// The variation's settings: pymoo's NSGA-II defaults.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Variation {
    /// simulated binary crossover: distribution index, probability per mating, per variable,
    /// and of exchanging the two children per variable (the latter 0 in `no_exchange` of the
    /// matings)
    pub sbx_eta: f64,
    pub sbx_prob: f64,
    pub sbx_prob_var: f64,
    pub sbx_prob_bin: f64,
    pub sbx_no_exchange: f64,
    /// polynomial mutation: distribution index, probability per child; per variable it is
    /// min(0.5, 1/d)
    pub pm_eta: f64,
    pub pm_prob: f64,
}

impl Default for Variation {
    fn default() -> Self {
        Variation {
            sbx_eta: 15.0,
            sbx_prob: 0.9,
            sbx_prob_var: 0.5,
            sbx_prob_bin: 0.5,
            sbx_no_exchange: 0.5,
            pm_eta: 20.0,
            pm_prob: 0.9,
        }
    }
}

/// `n` children of the population `x` (row-major, `d` variables in [0, 1]) with the ranks
/// and crowding distances [`survive`] gave it: parents by binary tournament, simulated
/// binary crossover, polynomial mutation. The matings run in blocks of [`BLOCK`], in
/// parallel, each block from its own stream of `seed`: the same seed gives the same
/// children on any number of threads.
pub fn offspring(x: &[f64], d: usize, rank: &[u32], crowd: &[f64], n: usize, seed: u64, v: &Variation) -> Vec<f64> {
    let m = rank.len();
    assert!(m > 0 && d > 0 && x.len() == m * d && crowd.len() == m, "a population of m rows of d variables");
    let matings = n.div_ceil(2);
    let mut out = vec![0.0; matings * 2 * d];
    let mate_block = |(b, block): (usize, &mut [f64])| {
        let mut rng = Xoshiro256PlusPlus::seed_from_u64(seed.wrapping_add((b as u64).wrapping_mul(0x9E37_79B9_7F4A_7C15)));
        for pair in block.chunks_exact_mut(2 * d) {
            mate(x, d, rank, crowd, v, &mut rng, pair);
        }
    };
    if matings <= BLOCK {
        // one block: on the calling thread (a rayon round trip costs more, and waits behind
        // any other work of the pool)
        out.chunks_mut(BLOCK * 2 * d).enumerate().for_each(mate_block);
    } else {
        out.par_chunks_mut(BLOCK * 2 * d).enumerate().for_each(mate_block);
    }
    out.truncate(n * d);
    out
}

/// Matings per block of [`offspring`]'s random streams.
pub const BLOCK: usize = 512;

/// One mating: two parents by tournament, their two children into `pair` (2d values).
fn mate(x: &[f64], d: usize, rank: &[u32], crowd: &[f64], v: &Variation, rng: &mut Xoshiro256PlusPlus, pair: &mut [f64]) {
    let m = rank.len();
    let mut tournament = || {
        let (a, b) = (rng.random_range(0..m), rng.random_range(0..m));
        let a_wins = if rank[a] != rank[b] {
            rank[a] < rank[b]
        } else if crowd[a] != crowd[b] {
            crowd[a] > crowd[b]
        } else {
            rng.random::<f64>() < 0.5
        };
        if a_wins {
            a
        } else {
            b
        }
    };
    let (a, b) = (tournament(), tournament());
    let (c1, c2) = pair.split_at_mut(d);
    c1.copy_from_slice(&x[a * d..(a + 1) * d]);
    c2.copy_from_slice(&x[b * d..(b + 1) * d]);
    let prob_bin = if rng.random::<f64>() < v.sbx_no_exchange { 0.0 } else { v.sbx_prob_bin };
    if rng.random::<f64>() < v.sbx_prob {
        for j in 0..d {
            if rng.random::<f64>() < v.sbx_prob_var {
                sbx(&mut c1[j], &mut c2[j], v.sbx_eta, prob_bin, rng);
            }
        }
    }
    let pm_prob_var = (1.0 / d as f64).min(0.5);
    for c in [c1, c2] {
        if rng.random::<f64>() < v.pm_prob {
            for y in c.iter_mut() {
                if rng.random::<f64>() < pm_prob_var {
                    *y = pm(*y, v.pm_eta, rng.random());
                }
            }
        }
    }
    for y in pair.iter_mut() {
        *y = y.clamp(0.0, 1.0);
    }
}

/// Simulated binary crossover of one variable of two parents in [0, 1] (Deb and Agrawal,
/// Complex Systems 9, 1995, with the bounded spread of Deb and Goyal 1996), as pymoo's
/// `cross_sbx`: parents closer than 1e-14 stay.
fn sbx(p1: &mut f64, p2: &mut f64, eta: f64, prob_bin: f64, rng: &mut Xoshiro256PlusPlus) {
    let (x1, x2) = (*p1, *p2);
    if (x1 - x2).abs() <= 1e-14 {
        return;
    }
    let (y1, y2) = (x1.min(x2), x1.max(x2));
    let delta = y2 - y1;
    let u: f64 = rng.random();
    let betaq = |beta: f64| {
        let alpha = 2.0 - 1.0 / power(beta, eta + 1.0);
        if u <= 1.0 / alpha {
            (u * alpha).powf(1.0 / (eta + 1.0))
        } else {
            (1.0 / (2.0 - u * alpha)).powf(1.0 / (eta + 1.0))
        }
    };
    let low = 0.5 * ((y1 + y2) - betaq(1.0 + 2.0 * y1 / delta) * delta);
    let high = 0.5 * ((y1 + y2) + betaq(1.0 + 2.0 * (1.0 - y2) / delta) * delta);
    // each child at its parent's side, then exchanged with probability prob_bin; pymoo
    // XORs the exchange with x1 > x2, which this keeps
    let (mut c1, mut c2) = if x1 < x2 { (low, high) } else { (high, low) };
    if (rng.random::<f64>() < prob_bin) ^ (x1 > x2) {
        std::mem::swap(&mut c1, &mut c2);
    }
    *p1 = c1.clamp(0.0, 1.0);
    *p2 = c2.clamp(0.0, 1.0);
}

/// Polynomial mutation of one variable in [0, 1] (Deb and Goyal 1996), as pymoo's `mut_pm`,
/// with the uniform draw `u`.
fn pm(y: f64, eta: f64, u: f64) -> f64 {
    let root = 1.0 / (eta + 1.0);
    let deltaq = if u <= 0.5 {
        let val = 2.0 * u + (1.0 - 2.0 * u) * power(1.0 - y, eta + 1.0);
        val.powf(root) - 1.0
    } else {
        let val = 2.0 * (1.0 - u) + 2.0 * (u - 0.5) * power(y, eta + 1.0);
        1.0 - val.powf(root)
    };
    (y + deltaq).clamp(0.0, 1.0)
}

/// x^e, by repeated multiplication where e is a small whole number (the distribution
/// indices' usual case: half the operators' powers, and the costliest part of breeding).
fn power(x: f64, e: f64) -> f64 {
    if e.fract() == 0.0 && (1.0..=64.0).contains(&e) {
        x.powi(e as i32)
    } else {
        x.powf(e)
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use proptest::prelude::*;

    #[test]
    fn whole_fronts_then_the_most_distant_then_the_least_violating() {
        // feasible: front 0 = {0, 1, 2} (a line), front 1 = {3}; infeasible 4 (cv 2), 5 (cv 1)
        let f = [0.0, 2.0, 1.0, 1.0, 2.0, 0.0, 3.0, 3.0, 0.0, 0.0, 0.0, 0.0];
        let cv = [0.0, 0.0, 0.0, 0.0, 2.0, 1.0];
        let s = survive(&f, 2, &cv, 2);
        assert_eq!(s.index, vec![0, 2]); // the ends of front 0 are infinitely far, 1 is not
        let s = survive(&f, 2, &cv, 5);
        assert_eq!(s.index, vec![0, 2, 1, 3, 5]);
        assert_eq!(s.rank, vec![0, 0, 0, 1, 2]);
        assert_eq!(s.crowding[4], 0.0);
        assert_eq!(survive(&f, 2, &cv, 9).index.len(), 6);
    }

    #[test]
    fn a_mutation_moves_toward_the_side_its_draw_picks_and_stays_in_bounds() {
        assert!(pm(0.5, 20.0, 0.1) < 0.5 && pm(0.5, 20.0, 0.9) > 0.5);
        assert_eq!(pm(0.0, 20.0, 0.0), 0.0);
        assert_eq!(pm(1.0, 20.0, 1.0), 1.0);
    }

    #[test]
    fn the_children_do_not_depend_on_the_threads() {
        let (m, d, n) = (50, 4, 3 * BLOCK * 2 + 7);
        let x: Vec<f64> = (0..m * d).map(|i| (i as f64 * 0.618).fract()).collect();
        let rank: Vec<u32> = (0..m as u32).map(|i| i % 4).collect();
        let crowd: Vec<f64> = (0..m).map(|i| (i % 7) as f64).collect();
        let on = |threads| {
            let pool = rayon::ThreadPoolBuilder::new().num_threads(threads).build().unwrap();
            pool.install(|| offspring(&x, d, &rank, &crowd, n, 11, &Variation::default()))
        };
        assert_eq!(on(1), on(3));
    }

    proptest! {
        #[test]
        fn children_stay_in_the_cube_and_repeat_with_the_seed(
            m in 1usize..30, d in 1usize..6, n in 1usize..40, seed: u64,
            cells in prop::collection::vec(0.0f64..=1.0, 180),
        ) {
            let x: Vec<f64> = cells.iter().cycle().take(m * d).copied().collect();
            let rank: Vec<u32> = (0..m as u32).map(|i| i % 3).collect();
            let crowd: Vec<f64> = (0..m).map(|i| i as f64).collect();
            let a = offspring(&x, d, &rank, &crowd, n, seed, &Variation::default());
            prop_assert_eq!(a.len(), n * d);
            prop_assert!(a.iter().all(|y| (0.0..=1.0).contains(y)));
            prop_assert_eq!(a, offspring(&x, d, &rank, &crowd, n, seed, &Variation::default()));
        }

        #[test]
        fn crossover_puts_one_child_each_side_of_the_parents_mean(x1 in 0.0f64..=1.0, x2 in 0.0f64..=1.0, seed: u64) {
            let (mut c1, mut c2) = (x1, x2);
            sbx(&mut c1, &mut c2, 15.0, 0.5, &mut Xoshiro256PlusPlus::seed_from_u64(seed));
            prop_assert!((0.0..=1.0).contains(&c1) && (0.0..=1.0).contains(&c2));
            let mean = 0.5 * (x1 + x2);
            prop_assert!(c1.min(c2) <= mean + 1e-15 && c1.max(c2) >= mean - 1e-15);
        }
    }
}
