//! Space-filling samples of the design space, addressed by index like a grid: design i
//! is computed from (i, dimension, seed) alone, so no sample is ever stored.
//!
//! - `sobol`: Owen-scrambled Sobol points (Burley, "Practical Hash-based Owen Scrambling",
//!   JCGT 2020, via the `sobol_burley` crate), up to 2^32 points.
//! - `lhs`: Latin hypercube: in each dimension, design i falls in stratum π_d(i) of n, π_d a
//!   pseudo-random permutation computed on the fly (Kensler, "Correlated Multi-Jittered
//!   Sampling", Pixar TM 13-01, 2013), jittered within the stratum.
//! - `random`: independent uniform values from a counter-based hash (SplitMix64, Steele,
//!   Lea and Flood, OOPSLA 2014).

use crate::error::{Error, Result};
use crate::sweep::{check_level, Space, DIMENSIONS};

#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Method {
    Sobol,
    Lhs,
    Random,
}

impl std::str::FromStr for Method {
    type Err = Error;
    fn from_str(s: &str) -> Result<Self> {
        match s {
            "sobol" => Ok(Method::Sobol),
            "lhs" => Ok(Method::Lhs),
            "random" => Ok(Method::Random),
            _ => Err(Error::arg("method", s, "must be 'sobol', 'lhs' or 'random'")),
        }
    }
}

/// How one dimension is sampled from u ∈ [0, 1).
#[derive(Debug, Clone, PartialEq)]
pub enum Range {
    /// lo + u (hi − lo), or geometric between lo and hi with `log`
    Continuous { lo: f64, hi: f64, log: bool },
    /// a whole number in lo..=hi, each equally likely
    Integer { lo: f64, hi: f64 },
    /// one of the values, each equally likely
    Choice(Vec<f64>),
}

impl Range {
    fn at(&self, u: f64) -> f64 {
        match self {
            Range::Continuous { lo, hi, log: false } => lo + u * (hi - lo),
            Range::Continuous { lo, hi, log: true } => lo * (hi / lo).powf(u),
            Range::Integer { lo, hi } => (lo + (u * (hi - lo + 1.0)).floor()).min(*hi),
            Range::Choice(v) => v[((u * v.len() as f64) as usize).min(v.len() - 1)],
        }
    }
}

/// `n` designs drawn by `method` with `seed` from one [`Range`] per [`DIMENSIONS`] entry.
#[derive(Debug, Clone, PartialEq)]
pub struct Sample {
    pub ranges: Vec<Range>,
    pub n: u64,
    pub method: Method,
    pub seed: u32,
}

impl Sample {
    pub fn new(ranges: Vec<Range>, n: u64, method: Method, seed: u32) -> Result<Self> {
        if ranges.len() != DIMENSIONS.len() {
            return Err(Error::arg("sample", ranges.len(), "needs one range per dimension"));
        }
        if n == 0 {
            return Err(Error::arg("n", n, "must be >= 1"));
        }
        if method != Method::Random && n > u32::MAX as u64 + 1 {
            return Err(Error::arg("n", n, "sobol and lhs take at most 2^32 designs"));
        }
        for (name, r) in DIMENSIONS.iter().zip(&ranges) {
            match r {
                Range::Continuous { lo, hi, .. } | Range::Integer { lo, hi } => {
                    check_level(name, *lo)?;
                    check_level(name, *hi)?;
                    if lo > hi {
                        return Err(Error::arg(name, format!("{lo}:{hi}"), "range is reversed"));
                    }
                }
                Range::Choice(v) if v.is_empty() => {
                    return Err(Error::arg(name, "[]", "needs at least one value"))
                }
                Range::Choice(v) => v.iter().try_for_each(|&x| check_level(name, x))?,
            }
        }
        Ok(Sample { ranges, n, method, seed })
    }

    /// u ∈ [0, 1) of design `index` in dimension `dim`.
    pub fn unit(&self, index: u64, dim: u32) -> f64 {
        match self.method {
            Method::Sobol => sobol_burley::sample(index as u32, dim, self.seed) as f64,
            Method::Lhs => {
                let n = self.n as u32; // n ≤ 2^32 checked in new; n = 2^32 wraps to 0 below
                let p = mix32(self.seed, dim);
                let stratum = if n == 0 { index as u32 } else { permute(index as u32, n, p) };
                let jitter = unit_f64(splitmix64(((self.seed as u64) << 32 | dim as u64) ^ index.rotate_left(17)));
                (stratum as f64 + jitter) / self.n as f64
            }
            Method::Random => unit_f64(splitmix64(
                splitmix64(self.seed as u64 ^ (dim as u64) << 40) ^ index,
            )),
        }
    }
}

impl Space for Sample {
    fn size(&self) -> Result<u64> {
        Ok(self.n)
    }
    fn decode(&self, index: u64) -> [f64; 10] {
        std::array::from_fn(|d| self.ranges[d].at(self.unit(index, d as u32)))
    }
}

/// SplitMix64's output function (Steele, Lea, Flood 2014).
fn splitmix64(x: u64) -> u64 {
    let mut z = x.wrapping_add(0x9e37_79b9_7f4a_7c15);
    z = (z ^ (z >> 30)).wrapping_mul(0xbf58_476d_1ce4_e5b9);
    z = (z ^ (z >> 27)).wrapping_mul(0x94d0_49bb_1331_11eb);
    z ^ (z >> 31)
}

/// The top 53 bits as a float in [0, 1).
fn unit_f64(x: u64) -> f64 {
    (x >> 11) as f64 * (1.0 / (1u64 << 53) as f64)
}

fn mix32(seed: u32, dim: u32) -> u32 {
    (splitmix64((seed as u64) << 32 | dim as u64) >> 32) as u32
}

/// A pseudo-random permutation of 0..l evaluated at i (Kensler 2013, listing 3): a hash
/// that is a bijection on the next power of two, with cycle-walking into 0..l.
pub fn permute(mut i: u32, l: u32, p: u32) -> u32 {
    let mut w = l - 1;
    w |= w >> 1;
    w |= w >> 2;
    w |= w >> 4;
    w |= w >> 8;
    w |= w >> 16;
    loop {
        i ^= p;
        i = i.wrapping_mul(0xe170_893d);
        i ^= p >> 16;
        i ^= (i & w) >> 4;
        i ^= p >> 8;
        i = i.wrapping_mul(0x0929_eb3f);
        i ^= p >> 23;
        i ^= (i & w) >> 1;
        i = i.wrapping_mul(1 | p >> 27);
        i = i.wrapping_mul(0x6935_fa69);
        i ^= (i & w) >> 11;
        i = i.wrapping_mul(0x74dc_b303);
        i ^= (i & w) >> 2;
        i = i.wrapping_mul(0x9e50_1cc3);
        i ^= (i & w) >> 2;
        i = i.wrapping_mul(0xc860_a3df);
        i &= w;
        i ^= i >> 5;
        if i < l {
            break;
        }
    }
    ((i as u64 + p as u64) % l as u64) as u32
}

#[cfg(test)]
mod tests {
    use super::*;

    fn unit_ranges() -> Vec<Range> {
        (0..10)
            .map(|d| match d {
                0 => Range::Choice(vec![0.0, 1.0, 2.0]),
                1 => Range::Integer { lo: 1.0, hi: 8.0 },
                _ => Range::Continuous { lo: 1.0, hi: 2.0, log: false },
            })
            .collect()
    }

    #[test]
    fn permute_is_a_bijection() {
        for l in [1u32, 2, 3, 7, 64, 100, 1000, 4097] {
            for p in [0u32, 1, 0xdead_beef] {
                let mut seen = vec![false; l as usize];
                for i in 0..l {
                    let j = permute(i, l, p) as usize;
                    assert!(!seen[j], "l={l} p={p}: {j} twice");
                    seen[j] = true;
                }
            }
        }
    }

    #[test]
    fn lhs_puts_one_design_in_each_stratum() {
        let n = 500u64;
        let s = Sample::new(unit_ranges(), n, Method::Lhs, 3).unwrap();
        for dim in 2..10u32 {
            let mut hit = vec![0u32; n as usize];
            for i in 0..n {
                let u = s.unit(i, dim);
                assert!((0.0..1.0).contains(&u));
                hit[(u * n as f64) as usize] += 1;
            }
            assert!(hit.iter().all(|&h| h == 1), "dimension {dim}");
        }
    }

    #[test]
    fn values_stay_in_their_ranges_and_depend_on_the_seed() {
        for method in [Method::Sobol, Method::Lhs, Method::Random] {
            let s = Sample::new(unit_ranges(), 300, method, 1).unwrap();
            let t = Sample::new(unit_ranges(), 300, method, 2).unwrap();
            let mut differs = false;
            for i in 0..300 {
                let v = s.decode(i);
                assert!([0.0, 1.0, 2.0].contains(&v[0]));
                assert!(v[1] >= 1.0 && v[1] <= 8.0 && v[1].fract() == 0.0);
                assert!(v[2..].iter().all(|&x| (1.0..2.0).contains(&x)));
                assert_eq!(v, s.decode(i), "decoding is a pure function of the index");
                differs |= v != t.decode(i);
            }
            assert!(differs, "{method:?}: the seed changes the sample");
        }
    }

    #[test]
    fn bad_samples_are_errors() {
        assert!(Sample::new(unit_ranges(), 0, Method::Sobol, 0).is_err());
        let mut r = unit_ranges();
        r[5] = Range::Continuous { lo: 2.0, hi: 1.0, log: true };
        assert!(Sample::new(r, 10, Method::Sobol, 0).is_err());
    }
}
