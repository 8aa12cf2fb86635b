//! The kernel's inputs and outputs: one mechanism, a batch of them as structure of
//! arrays, and what each did over the cycle.

use crate::error::{check_finite, Error, Result};
use rayon::prelude::*;

/// One mechanism as the kernel sees it (docs/model.md section 2).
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
    /// τ0, the countershaft torque the spring already carries as it starts to wind (an
    /// extension spring's initial tension), N·m: torque = τ0 + κ θ for θ > 0
    pub preload_nm: f64,
    /// η_LA, the share of the energy the spring releases in LA that reaches the wheel
    /// (its hysteresis and the LA train's meshes; docs/model.md section 4, losses): torque at the
    /// wheel from η_LA (τ0 + κ θ)
    pub release_efficiency: f64,
    /// η_RB, the share of the work taken from the wheel in RB that the spring stores (the
    /// RB train's mesh): winding takes force R (τ0 + κ θ) / (η_RB r_w) at the wheel
    pub rb_efficiency: f64,
}

impl Mechanism {
    /// Whether [`MechanismBatch::validate`] would take this mechanism (the same rules, for
    /// one design while it is in cache).
    pub fn is_valid(&self) -> bool {
        let positive = |v: f64| (v.abs() < f64::INFINITY) & (v > 0.0);
        let non_negative = |v: f64| (v.abs() < f64::INFINITY) & (v >= 0.0);
        positive(self.mass_kg)
            & positive(self.kappa)
            & non_negative(self.theta_max)
            & positive(self.ratio_rb)
            & positive(self.ratio_la)
            & non_negative(self.inertia_rb)
            & non_negative(self.inertia_la)
            & non_negative(self.preload_nm)
            & positive(self.release_efficiency)
            & positive(self.rb_efficiency)
            & (self.release_efficiency <= 1.0)
            & (self.rb_efficiency <= 1.0)
    }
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
    pub preload_nm: &'a [f64],
    pub release_efficiency: &'a [f64],
    pub rb_efficiency: &'a [f64],
}

/// A mechanism's figures in field order (the columns of [`MechanismBatch::from_columns`]).
pub const MECHANISM_FIELDS: [&str; 10] = [
    "mass_kg",
    "kappa",
    "theta_max",
    "ratio_rb",
    "ratio_la",
    "inertia_rb",
    "inertia_la",
    "preload_nm",
    "release_efficiency",
    "rb_efficiency",
];

impl<'a> MechanismBatch<'a> {
    /// A batch over the columns in field order ([`MECHANISM_FIELDS`]).
    pub fn from_columns(c: &'a [Vec<f64>; 10]) -> Self {
        MechanismBatch {
            mass_kg: &c[0],
            kappa: &c[1],
            theta_max: &c[2],
            ratio_rb: &c[3],
            ratio_la: &c[4],
            inertia_rb: &c[5],
            inertia_la: &c[6],
            preload_nm: &c[7],
            release_efficiency: &c[8],
            rb_efficiency: &c[9],
        }
    }

    pub fn len(&self) -> usize {
        self.kappa.len()
    }

    pub fn is_empty(&self) -> bool {
        self.kappa.is_empty()
    }

    /// `rows` (designs of the batch) reordered so that neighbours fill and empty their
    /// springs over similar travel: by the axle's turn that fills the spring, θmax / R_RB, in
    /// tenths of its logarithm, then by the turn that empties it, θmax / R_LA (ties by row).
    /// A kernel block whose designs move alike more often has every lane full, empty or on
    /// one side, and skips or halves its step: 1.2–1.3x the kernel's speed on designs drawn
    /// at random. The outcomes are the same for any order.
    pub fn group_alike(&self, rows: &mut [usize]) {
        assert!(self.len() <= u32::MAX as usize, "at most 2^32 designs");
        // one integer per row, sorted once: the tenth (offset to be unsigned), the empty
        // turn to a sixteenth of an octave (the top bits of its order-preserving bits), the row
        let mut keyed: Vec<u64> = rows
            .iter()
            .map(|&i| {
                let (fill, empty) = (self.theta_max[i] / self.ratio_rb[i], self.theta_max[i] / self.ratio_la[i]);
                let tenth = if fill > 0.0 { (10.0 * fill.ln()).round().clamp(-32768.0, 32767.0) as i16 } else { i16::MIN };
                u64::from(tenth as u16 ^ 1 << 15) << 48 | crate::pareto::key(empty + 0.0) >> 48 << 32 | i as u64
            })
            .collect();
        keyed.par_sort_unstable();
        for (r, k) in rows.iter_mut().zip(keyed) {
            *r = (k & 0xffff_ffff) as usize;
        }
    }

    /// (name, values, strictly positive?) of each column, in field order.
    pub(crate) fn columns(&self) -> [(&'static str, &'a [f64], bool); 10] {
        [
            ("mass_kg", self.mass_kg, true),
            ("kappa", self.kappa, true),
            ("theta_max", self.theta_max, false),
            ("ratio_rb", self.ratio_rb, true),
            ("ratio_la", self.ratio_la, true),
            ("inertia_rb", self.inertia_rb, false),
            ("inertia_la", self.inertia_la, false),
            ("preload_nm", self.preload_nm, false),
            ("release_efficiency", self.release_efficiency, true),
            ("rb_efficiency", self.rb_efficiency, true),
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
            // a hot path: branch-free passes over blocks of the column on every thread (they
            // vectorise), and only on failure the search for the first bad element and the
            // formatting
            let all_ok = values.par_chunks(1 << 14).all(|block| {
                if positive {
                    block.iter().fold(true, |ok, &v| ok & (v.abs() < f64::INFINITY) & (v > 0.0))
                } else {
                    block.iter().fold(true, |ok, &v| ok & (v.abs() < f64::INFINITY) & (v >= 0.0))
                }
            });
            if !all_ok {
                let ok = |v: f64| v.is_finite() && if positive { v > 0.0 } else { v >= 0.0 };
                let i = values.iter().position(|&v| !ok(v)).expect("a bad element");
                check_finite(&format!("{name}[{i}]"), values[i], positive)?;
            }
        }
        for (name, eff) in [("release_efficiency", self.release_efficiency), ("rb_efficiency", self.rb_efficiency)] {
            if !eff.iter().fold(true, |ok, &e| ok & (e <= 1.0)) {
                let i = eff.iter().position(|&e| e > 1.0).expect("an efficiency above 1");
                let name = format!("{name}[{i}]");
                return Err(Error::arg(&name, eff[i], "must be <= 1 (a train creates no energy)"));
            }
        }
        Ok(())
    }

    /// The batch, if [`MechanismBatch::validate`] passes.
    pub fn validated(self) -> Result<Valid<'a>> {
        self.validate()?;
        Ok(Valid(self))
    }

    /// The first mechanism [`MechanismBatch::validate`] would refuse, and the column at fault.
    pub fn first_invalid(&self) -> Option<(usize, &'static str)> {
        (0..self.len()).find_map(|i| {
            let one = |c: &'a [f64]| &c[i..=i];
            let single = MechanismBatch {
                mass_kg: one(self.mass_kg),
                kappa: one(self.kappa),
                theta_max: one(self.theta_max),
                ratio_rb: one(self.ratio_rb),
                ratio_la: one(self.ratio_la),
                inertia_rb: one(self.inertia_rb),
                inertia_la: one(self.inertia_la),
                preload_nm: one(self.preload_nm),
                release_efficiency: one(self.release_efficiency),
                rb_efficiency: one(self.rb_efficiency),
            };
            let bad = single.columns().into_iter().find(|(_, v, positive)| {
                let v = v[0];
                !(v.is_finite() && if *positive { v > 0.0 } else { v >= 0.0 })
            });
            bad.map(|(name, _, _)| (i, name))
        })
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
            preload_nm: self.preload_nm[i],
            release_efficiency: self.release_efficiency[i],
            rb_efficiency: self.rb_efficiency[i],
        }
    }
}

/// A batch that has passed [`MechanismBatch::validate`] (or whose every mechanism passed
/// [`Mechanism::is_valid`], which a sweep checks as it builds them).
#[derive(Debug, Clone, Copy)]
pub struct Valid<'a>(pub(crate) MechanismBatch<'a>);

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
    /// Σ v̄² over the steps that start an engagement of each mode, m²/s² (road load only;
    /// the clutch lock-up loss of docs/model.md section 4 is ½ J_cs (R / r_w)² times it)
    pub engage_v2_rb: f64,
    pub engage_v2_la: f64,
}

/// Kernel outputs as structure of arrays (mutable slices the caller owns).
pub struct OutcomesMut<'a> {
    pub e_rb_j: &'a mut [f64],
    pub e_la_j: &'a mut [f64],
    pub theta_end_rad: &'a mut [f64],
    pub n_rb_engagements: &'a mut [u32],
    pub n_la_engagements: &'a mut [u32],
    pub engage_v2_rb: &'a mut [f64],
    pub engage_v2_la: &'a mut [f64],
}

/// Owned outputs of a batch run.
#[derive(Debug, Clone, Default, PartialEq)]
pub struct Outcomes {
    pub e_rb_j: Vec<f64>,
    pub e_la_j: Vec<f64>,
    pub theta_end_rad: Vec<f64>,
    pub n_rb_engagements: Vec<u32>,
    pub n_la_engagements: Vec<u32>,
    pub engage_v2_rb: Vec<f64>,
    pub engage_v2_la: Vec<f64>,
}

impl Outcomes {
    pub fn zeros(n: usize) -> Self {
        Outcomes {
            e_rb_j: vec![0.0; n],
            e_la_j: vec![0.0; n],
            theta_end_rad: vec![0.0; n],
            n_rb_engagements: vec![0; n],
            n_la_engagements: vec![0; n],
            engage_v2_rb: vec![0.0; n],
            engage_v2_la: vec![0.0; n],
        }
    }
    /// What design `i` did.
    pub fn get(&self, i: usize) -> Outcome {
        Outcome {
            e_rb_j: self.e_rb_j[i],
            e_la_j: self.e_la_j[i],
            theta_end_rad: self.theta_end_rad[i],
            n_rb_engagements: self.n_rb_engagements[i],
            n_la_engagements: self.n_la_engagements[i],
            engage_v2_rb: self.engage_v2_rb[i],
            engage_v2_la: self.engage_v2_la[i],
        }
    }
    pub fn as_mut(&mut self) -> OutcomesMut<'_> {
        OutcomesMut {
            e_rb_j: &mut self.e_rb_j,
            e_la_j: &mut self.e_la_j,
            theta_end_rad: &mut self.theta_end_rad,
            n_rb_engagements: &mut self.n_rb_engagements,
            n_la_engagements: &mut self.n_la_engagements,
            engage_v2_rb: &mut self.engage_v2_rb,
            engage_v2_la: &mut self.engage_v2_la,
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn alike_designs_are_grouped_and_every_row_kept() {
        // θmax / R_RB (the fill) in four groups a tenth of a logarithm wide, and zero travel
        let theta_max = [4.0, 0.0, 1.0, 4.1, 1.02, 0.0, 2.0, 4.0];
        let ratio_rb = [1.0, 1.0, 1.0, 1.0, 1.0, 2.0, 1.0, 1.0];
        let ratio_la = [1.0, 1.0, 1.0, 1.0, 1.0, 1.0, 1.0, 2.0];
        let ones = vec![1.0; 8];
        let c = [&ones, &ones, &theta_max.to_vec(), &ratio_rb.to_vec(), &ratio_la.to_vec(), &ones, &ones, &ones, &ones, &ones]
            .map(|v| v.clone());
        let batch = MechanismBatch::from_columns(&c);
        let mut rows: Vec<usize> = (0..8).collect();
        batch.group_alike(&mut rows);
        // no travel first, then by fill; within a tenth by the empty turn θmax / R_LA, then row
        assert_eq!(rows, [1, 5, 2, 4, 6, 7, 0, 3]);
        let mut some = vec![6, 0, 2];
        batch.group_alike(&mut some);
        assert_eq!(some, [2, 6, 0]);
    }

    /// A mechanism's own check says what the batch validation of a batch of one says, for
    /// every kind of bad value in every field.
    #[test]
    fn a_mechanism_is_valid_exactly_when_its_batch_of_one_is() {
        let good = Mechanism {
            mass_kg: 1000.0,
            kappa: 10.0,
            theta_max: 5.0,
            ratio_rb: 0.5,
            ratio_la: 0.4,
            inertia_rb: 1.0,
            inertia_la: 1.0,
            preload_nm: 0.0,
            release_efficiency: 0.9,
            rb_efficiency: 1.0,
        };
        let batch_ok = |m: &Mechanism| {
            let c = [
                vec![m.mass_kg],
                vec![m.kappa],
                vec![m.theta_max],
                vec![m.ratio_rb],
                vec![m.ratio_la],
                vec![m.inertia_rb],
                vec![m.inertia_la],
                vec![m.preload_nm],
                vec![m.release_efficiency],
                vec![m.rb_efficiency],
            ];
            MechanismBatch::from_columns(&c).validate().is_ok()
        };
        assert!(good.is_valid() && batch_ok(&good));
        for field in 0..10 {
            for bad in [0.0, -1.0, 1.5, f64::NAN, f64::INFINITY, f64::NEG_INFINITY, 1e300, -0.0] {
                let mut m = good;
                let slot = match field {
                    0 => &mut m.mass_kg,
                    1 => &mut m.kappa,
                    2 => &mut m.theta_max,
                    3 => &mut m.ratio_rb,
                    4 => &mut m.ratio_la,
                    5 => &mut m.inertia_rb,
                    6 => &mut m.inertia_la,
                    7 => &mut m.preload_nm,
                    8 => &mut m.release_efficiency,
                    _ => &mut m.rb_efficiency,
                };
                *slot = bad;
                assert_eq!(m.is_valid(), batch_ok(&m), "field {field} = {bad}");
            }
        }
    }
}
