//! NSGA-II's crowding distance (Deb, Pratap, Agarwal and Meyarivan, IEEE TEVC 6(2), 2002,
//! section III-B), for every front of a ranked population at once: the optimiser's
//! bookkeeping per generation, here rather than in numpy because it is that loop's largest
//! cost after the ranking.

/// Crowding distance of each of the `n` points `f` (row-major, `k` objectives) within its
/// front `rank`: per objective, the gap between a point's neighbours in its front over the
/// front's range, averaged over the objectives; a front's end points, and every point of a
/// front of one or two, are infinitely far; a front of zero range in an objective adds 0.
/// Ties in an objective keep the points' order (a stable sort), as numpy's lexsort does.
pub fn crowding(f: &[f64], k: usize, rank: &[u32]) -> Vec<f64> {
    let n = rank.len();
    assert_eq!(f.len(), n * k, "f must hold n rows of k objectives");
    let mut total = vec![0.0; n];
    // (front, value, point) per objective: one cache-friendly sort, ties by the point's index
    // (so the order is lexsort's, a stable sort by front then value; −0 and 0 tie)
    let mut keys: Vec<(u32, f64, u32)> = Vec::with_capacity(n);
    for m in 0..k {
        keys.clear();
        keys.extend((0..n).map(|i| (rank[i], f[i * k + m], i as u32)));
        keys.sort_unstable_by(|a, b| {
            a.0.cmp(&b.0).then(a.1.partial_cmp(&b.1).unwrap_or(std::cmp::Ordering::Equal)).then(a.2.cmp(&b.2))
        });
        let mut first = 0;
        while first < n {
            let r = keys[first].0;
            let last = (first..n).find(|&j| keys[j].0 != r).unwrap_or(n) - 1;
            let span = keys[last].1 - keys[first].1;
            for j in first..=last {
                total[keys[j].2 as usize] += if j == first || j == last {
                    f64::INFINITY
                } else if span > 0.0 {
                    (keys[j + 1].1 - keys[j - 1].1) / span
                } else {
                    0.0
                };
            }
            first = last + 1;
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
