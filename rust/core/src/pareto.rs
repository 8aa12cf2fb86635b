//! Non-dominated fronts and NSGA-II's crowding distance, for every front of a population at
//! once: the optimiser's bookkeeping per generation and its running front, here rather than
//! in numpy because that loop is otherwise dominated by them. Objectives are minimised.

use std::collections::BTreeMap;

use rayon::prelude::*;

/// The front of each of the `n` points `f` (row-major, `k` objectives, minimised, no NaN):
/// 0 for the points no other point dominates, 1 for those only points of front 0 dominate,
/// and so on; identical points share a front. Points beyond the first `max_fronts` fronts
/// are not sorted further: they get `u32::MAX` (`max_fronts` = 1 is a non-dominated filter).
///
/// Efficient non-dominated sort with binary search (ENS-BS: Zhang, Tian, Cheng and Jin,
/// IEEE TEVC 19(2), 2015): the points in lexicographic order, so none dominates one before
/// it, each goes to the first front none of whose members dominates it, found by binary
/// search (a point dominated by a member of front j is dominated by one of every front
/// before j). A front answers "does a member dominate p" from its members' smallest second
/// objective in two objectives, from the staircase of their (second, third) objectives in
/// three (O(log n)), by looking at its members otherwise: O(n log n) for k ≤ 3.
pub fn fronts(f: &[f64], k: usize, max_fronts: usize) -> Vec<u32> {
    assert!(k > 0 && f.len() % k == 0, "f must hold rows of k objectives");
    let n = f.len() / k;
    // the values as integers of the same order (−0 as 0, so equal means equal)
    let f: Vec<u64> = f.iter().map(|&x| key(x + 0.0)).collect();
    let row = |i: usize| &f[i * k..(i + 1) * k];
    let order = lexicographic(&f, k);
    let mut rank = vec![u32::MAX; n];
    let mut sorted: Vec<Front> = Vec::new();
    let mut prev: Option<usize> = None;
    for &i in &order {
        let p = row(i);
        if let Some(j) = prev.filter(|&j| row(j) == p) {
            rank[i] = rank[j]; // an identical point: its twin's front
            continue;
        }
        prev = Some(i);
        // the first front none of whose members dominates p: galloping from front 0 (most
        // points of a late population are in the first few), then bisecting
        let m = sorted.len();
        let (mut lo, mut hi, mut step) = (0, m, 1); // fronts before lo dominate p; hi does not, or is m
        while lo < m {
            let probe = (lo + step - 1).min(m - 1);
            if !sorted[probe].dominates(p) {
                hi = probe;
                break;
            }
            lo = probe + 1;
            step *= 2;
        }
        while lo < hi {
            let mid = (lo + hi) / 2;
            if sorted[mid].dominates(p) {
                lo = mid + 1;
            } else {
                hi = mid;
            }
        }
        if lo == sorted.len() {
            if lo == max_fronts {
                continue;
            }
            sorted.push(Front::new(k));
        }
        sorted[lo].add(p);
        rank[i] = lo as u32;
    }
    rank
}

/// The indices of the rows of `f` (`k` integers each) in lexicographic order, ties by index:
/// by the first column as one integer sort, then each run of equal first values by its rows.
fn lexicographic(f: &[u64], k: usize) -> Vec<usize> {
    let n = f.len() / k;
    let mut first: Vec<u128> = (0..n).map(|i| u128::from(f[i * k]) << 64 | i as u128).collect();
    // keys are distinct: the same order on any number of threads
    if n < PARALLEL_FROM {
        first.sort_unstable();
    } else {
        first.par_sort_unstable();
    }
    let mut order: Vec<usize> = first.iter().map(|&x| x as u64 as usize).collect();
    let row = |i: usize| &f[i * k..(i + 1) * k];
    let mut start = 0;
    while start < n {
        let end = (start..n).find(|&j| f[order[j] * k] != f[order[start] * k]).unwrap_or(n);
        if end - start > 1 {
            order[start..end].sort_unstable_by(|&a, &b| row(a).cmp(row(b)).then(a.cmp(&b)));
        }
        start = end;
    }
    order
}

/// Which of the `n` points no other point dominates (identical points all stay).
pub fn nondominated(f: &[f64], k: usize) -> Vec<bool> {
    fronts(f, k, 1).into_iter().map(|r| r == 0).collect()
}

/// One front's members as the question "does one of you dominate p" needs them, where p
/// comes after every member in lexicographic order and differs from each (so a member
/// dominates p if it is no worse in objectives 2..k; objective 1 it already is).
enum Front {
    /// one objective: any member is smaller
    One,
    /// two: the members' smallest second objective
    Two(u64),
    /// three: the staircase of the members' (second, third) objectives
    Three(Stairs),
    /// more: the members' objectives 2..k
    Many(Vec<u64>),
}

impl Front {
    fn new(k: usize) -> Self {
        match k {
            1 => Front::One,
            2 => Front::Two(u64::MAX),
            3 => Front::Three(Stairs::Few(Vec::new())),
            _ => Front::Many(Vec::new()),
        }
    }

    fn dominates(&self, p: &[u64]) -> bool {
        match self {
            Front::One => true,
            Front::Two(min) => *min <= p[1],
            Front::Three(stairs) => stairs.below(p[1]).is_some_and(|z| z <= p[2]),
            Front::Many(members) => {
                let tail = &p[1..];
                members.chunks_exact(tail.len()).any(|q| q.iter().zip(tail).all(|(a, b)| a <= b))
            }
        }
    }

    fn add(&mut self, p: &[u64]) {
        match self {
            Front::One => {}
            Front::Two(min) => *min = (*min).min(p[1]),
            Front::Three(stairs) => stairs.add(p[1], p[2]),
            Front::Many(members) => members.extend_from_slice(&p[1..]),
        }
    }
}

/// A staircase of (y, z) steps, z falling as y rises: a sorted vector while it is short (the
/// usual case, where it beats a tree), a B-tree once it is long (where inserting into the
/// vector would move half of it each time).
enum Stairs {
    Few(Vec<(u64, u64)>),
    Many(BTreeMap<u64, u64>),
}

/// Steps past which a staircase is a tree.
const FEW_STEPS: usize = 512;

impl Stairs {
    /// The z of the last step at or before y.
    fn below(&self, y: u64) -> Option<u64> {
        match self {
            Stairs::Few(v) => v[..v.partition_point(|&(s, _)| s <= y)].last().map(|&(_, z)| z),
            Stairs::Many(t) => t.range(..=y).next_back().map(|(_, &z)| z),
        }
    }

    /// A step at (y, z) no step covers, replacing the steps it covers (y and z at least its
    /// own): a run from y on.
    fn add(&mut self, y: u64, z: u64) {
        match self {
            Stairs::Few(v) => {
                let from = v.partition_point(|&(s, _)| s < y);
                let to = from + v[from..].iter().take_while(|&&(_, w)| w >= z).count();
                v.splice(from..to, [(y, z)]);
                if v.len() > FEW_STEPS {
                    *self = Stairs::Many(v.iter().copied().collect());
                }
            }
            Stairs::Many(t) => {
                let covered: Vec<u64> = t.range(y..).take_while(|(_, &w)| w >= z).map(|(&s, _)| s).collect();
                for s in covered {
                    t.remove(&s);
                }
                t.insert(y, z);
            }
        }
    }
}

/// An f64 (not NaN, −0 already made 0) as a u64 of the same order.
pub(crate) fn key(x: f64) -> u64 {
    let b = x.to_bits();
    if b >> 63 == 1 {
        !b
    } else {
        b | 1 << 63
    }
}

/// Fewest points [`crowding`] spreads over threads (a population of the optimiser, a few
/// thousand points, runs on the calling thread).
pub const PARALLEL_FROM: usize = 1 << 14;

/// Crowding distance of each of the `n` points `f` (row-major, `k` objectives) within its
/// front `rank`: per objective, the gap between a point's neighbours in its front over the
/// front's range, averaged over the objectives; a front's end points, and every point of a
/// front of one or two, are infinitely far; a front of zero range in an objective adds 0.
/// Ties in an objective keep the points' order (a stable sort), as numpy's lexsort does.
/// No value may be NaN.
pub fn crowding(f: &[f64], k: usize, rank: &[u32]) -> Vec<f64> {
    let n = rank.len();
    assert_eq!(f.len(), n * k, "f must hold n rows of k objectives");
    assert!(n < 1 << 32, "at most 2^32 points");
    // per objective (in parallel for a large population: a small one's rayon round trip
    // costs more than its sorts, and waits behind any other work of the pool): (front,
    // value, point) packed in one integer, so that one integer sort orders by front, then
    // value, ties by the point's index: lexsort's order (−0 and 0 tie); the gaps are then
    // summed in the objectives' order, as in sequence
    let gaps_of = |m: usize| {
        let value = |i: usize| f[i * k + m];
        let mut order: Vec<u128> =
            (0..n).map(|i| u128::from(rank[i]) << 96 | u128::from(key(value(i) + 0.0)) << 32 | i as u128).collect();
        order.sort_unstable();
        let point = |j: usize| (order[j] as u32) as usize;
        let mut gap = vec![0.0; n];
        let mut first = 0;
        while first < n {
            let r = order[first] >> 96;
            let last = (first..n).find(|&j| order[j] >> 96 != r).unwrap_or(n) - 1;
            let span = value(point(last)) - value(point(first));
            for j in first..=last {
                gap[point(j)] = if j == first || j == last {
                    f64::INFINITY
                } else if span > 0.0 {
                    (value(point(j + 1)) - value(point(j - 1))) / span
                } else {
                    0.0
                };
            }
            first = last + 1;
        }
        gap
    };
    let gaps: Vec<Vec<f64>> =
        if n < PARALLEL_FROM { (0..k).map(gaps_of).collect() } else { (0..k).into_par_iter().map(gaps_of).collect() };
    let mut total = vec![0.0; n];
    for gap in &gaps {
        for (t, g) in total.iter_mut().zip(gap) {
            *t += g;
        }
    }
    let mut size = vec![0usize; rank.iter().max().map_or(0, |&r| r as usize + 1)];
    for &r in rank {
        size[r as usize] += 1;
    }
    total
        .iter()
        .zip(rank)
        .map(|(&d, &r)| if size[r as usize] <= 2 { f64::INFINITY } else { d / k as f64 })
        .collect()
}

#[cfg(test)]
mod tests {
    use super::*;
    use proptest::prelude::*;

    /// Fronts by their definition: peel off the points no remaining point dominates.
    fn peeled(f: &[f64], k: usize) -> Vec<u32> {
        let n = f.len() / k;
        let row = |i: usize| &f[i * k..(i + 1) * k];
        let dominates = |a: &[f64], b: &[f64]| a.iter().zip(b).all(|(x, y)| x <= y) && a != b;
        let mut rank = vec![u32::MAX; n];
        for r in 0.. {
            let left: Vec<usize> = (0..n).filter(|&i| rank[i] == u32::MAX).collect();
            if left.is_empty() {
                break;
            }
            let front: Vec<usize> =
                left.iter().copied().filter(|&i| !left.iter().any(|&j| dominates(row(j), row(i)))).collect();
            for i in front {
                rank[i] = r;
            }
        }
        rank
    }

    #[test]
    fn long_staircases_are_trees_and_keep_the_fronts() {
        // (second, third) near a line: most points' steps stay, so the staircases pass
        // FEW_STEPS and become trees, and the noise makes later points cover earlier steps
        let n = 4 * FEW_STEPS;
        let mut state = 7u64;
        let mut uniform = || {
            state = state.wrapping_mul(6_364_136_223_846_793_005).wrapping_add(1_442_695_040_888_963_407);
            (state >> 11) as f64 / (1u64 << 53) as f64
        };
        let mut f = Vec::with_capacity(3 * n);
        for _ in 0..n {
            let a = uniform();
            f.extend([uniform(), a + 0.002 * uniform(), 1.0 - a + 0.002 * uniform()]);
        }
        let want = peeled(&f, 3);
        assert_eq!(fronts(&f, 3, usize::MAX), want);
        assert!(want.iter().filter(|&&r| r == 0).count() > FEW_STEPS);
    }

    proptest! {
        // few distinct values, so ties and identical points are common; −0 and 0 both occur
        #[test]
        fn fronts_are_the_peeled_fronts(k in 1usize..6, cells in prop::collection::vec(-3i8..4, 0..240)) {
            let n = cells.len() / k;
            let f: Vec<f64> = cells[..n * k].iter().map(|&c| if c == 3 { -0.0 } else { f64::from(c) / 2.0 }).collect();
            let want = peeled(&f, k);
            prop_assert_eq!(&fronts(&f, k, usize::MAX), &want);
            let cut: Vec<u32> = want.iter().map(|&r| if r < 2 { r } else { u32::MAX }).collect();
            prop_assert_eq!(fronts(&f, k, 2), cut);
            prop_assert_eq!(nondominated(&f, k), want.iter().map(|&r| r == 0).collect::<Vec<_>>());
        }
    }

    #[test]
    fn by_hand() {
        // one front of four points on a line in two objectives: ends infinite, the inner
        // ones (2 − 0)/3 in each objective, averaged
        let f = [0.0, 3.0, 1.0, 2.0, 2.0, 1.0, 3.0, 0.0];
        let d = crowding(&f, 2, &[0, 0, 0, 0]);
        assert!(d[0].is_infinite() && d[3].is_infinite());
        assert!((d[1] - 2.0 / 3.0).abs() < 1e-15 && (d[2] - 2.0 / 3.0).abs() < 1e-15);
        // fronts of one and two are infinitely far; a zero range adds nothing
        let d = crowding(&[0.0, 1.0, 5.0, 5.0, 5.0, 5.0], 1, &[0, 1, 1, 2, 2, 2]);
        assert!(d[..3].iter().all(|x| x.is_infinite()));
        assert_eq!(&d[3..], &[f64::INFINITY, 0.0, f64::INFINITY]);
    }
}
