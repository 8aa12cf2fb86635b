//! Design sweeps addressed by index, evaluated in chunks: full-factorial grids (mixed
//! radix, here) and space-filling samples (the `sample` module) behind one [`Space`] trait.
//!
//! A design is never materialised outside the chunk being evaluated: index → levels →
//! [`Design`] → [`Evaluated`] → kernel → objectives, all in Rust. Every design is
//! independent, so a chunk's rows are identical for any thread count or chunk size.

use rayon::prelude::*;

use crate::design::{Design, DesignOptions, Evaluated};
use crate::error::{Error, Result};
use crate::kernel::{simulate_into, KernelCycle, MechanismBatch, Outcomes, Policy};
use crate::material::MATERIALS;
use crate::mechanism::Drivetrain;
use crate::spring::ExtensionSpring;
use crate::vehicle::Vehicle;

/// The grid's dimensions, in the order of the mixed-radix index (the last varies fastest).
pub const DIMENSIONS: [&str; 10] = [
    "material",
    "n_springs",
    "wire_d_m",
    "spring_index",
    "active_coils",
    "drum_radius_m",
    "axle_gear_rb_m",
    "axle_gear_la_m",
    "ratio_rb",
    "ratio_la",
];

/// Checks one value of a dimension: a material index, a whole number of springs ≥ 1, or a
/// finite positive quantity.
pub fn check_level(name: &str, x: f64) -> Result<()> {
    let ok = match name {
        "material" => x >= 0.0 && (x as usize) < MATERIALS.len() && x.fract() == 0.0,
        "n_springs" => x >= 1.0 && x.fract() == 0.0,
        _ => x.is_finite() && x > 0.0,
    };
    if ok {
        Ok(())
    } else {
        Err(Error::arg(name, x, "level outside the dimension's domain"))
    }
}

/// A design space addressed by index: a grid (mixed radix) or a sample (a sequence).
pub trait Space: Sync {
    /// Number of designs.
    fn size(&self) -> Result<u64>;
    /// The value of every [`DIMENSIONS`] entry for design `index`.
    fn decode(&self, index: u64) -> [f64; 10];
}

/// Levels of each dimension of [`DIMENSIONS`] (material as an index into [`MATERIALS`]).
#[derive(Debug, Clone, PartialEq)]
pub struct Grid {
    pub levels: Vec<Vec<f64>>,
}

impl Grid {
    pub fn new(levels: Vec<Vec<f64>>) -> Result<Self> {
        if levels.len() != DIMENSIONS.len() {
            return Err(Error::arg("grid", levels.len(), "needs one level list per dimension"));
        }
        for (name, lv) in DIMENSIONS.iter().zip(&levels) {
            if lv.is_empty() {
                return Err(Error::arg(name, "[]", "needs at least one level"));
            }
            for &x in lv {
                check_level(name, x)?;
            }
        }
        let g = Grid { levels };
        g.size()?;
        Ok(g)
    }

}

impl Space for Grid {
    /// Number of designs, the product of the level counts.
    fn size(&self) -> Result<u64> {
        self.levels.iter().try_fold(1u64, |acc, l| {
            acc.checked_mul(l.len() as u64)
                .ok_or_else(|| Error::arg("grid", "overflow", "more than 2^64 designs"))
        })
    }

    /// Mixed-radix decode of a design index into one level per dimension.
    fn decode(&self, mut index: u64) -> [f64; 10] {
        let mut out = [0.0; 10];
        for d in (0..DIMENSIONS.len()).rev() {
            let n = self.levels[d].len() as u64;
            out[d] = self.levels[d][(index % n) as usize];
            index /= n;
        }
        out
    }
}

/// The design at decoded values (one per [`DIMENSIONS`] entry).
pub fn design_at(levels: [f64; 10]) -> Design {
    let [material, n_springs, wire_d, index_c, coils, drum, da_rb, da_la, r_rb, r_la] = levels;
    Design {
        spring: ExtensionSpring {
            wire_d_m: wire_d,
            coil_d_m: index_c * wire_d,
            active_coils: coils,
            material: &MATERIALS[material as usize],
        },
        n_springs: n_springs as u32,
        drivetrain: Drivetrain {
            ratio_rb: r_rb,
            ratio_la: r_la,
            axle_gear_rb_m: da_rb,
            axle_gear_la_m: da_la,
            drum_radius_m: drum,
        },
    }
}

/// What does not change across a sweep: vehicle, model options, prepared cycle.
pub struct SweepContext {
    pub vehicle: Vehicle,
    pub options: DesignOptions,
    pub cycle: KernelCycle,
    pub policy: Policy,
    /// E_r of the base vehicle on the cycle (thesis eq. 5.3), J
    pub e_r_j: f64,
}

/// The float columns of a chunk, in output order.
pub const FLOAT_COLUMNS: [&str; 26] = [
    "wire_d_m",
    "coil_d_m",
    "spring_index",
    "active_coils",
    "drum_radius_m",
    "axle_gear_rb_m",
    "axle_gear_la_m",
    "ratio_rb",
    "ratio_la",
    "kappa",
    "theta_max",
    "inertia_rb",
    "inertia_la",
    "spring_rate_n_per_m",
    "travel_m",
    "spring_mass_kg",
    "rbla_mass_kg",
    "peak_stress_pa",
    "spring_length_m",
    "peak_accel_rb_mps2",
    "peak_accel_la_mps2",
    "e_rb_j",
    "e_la_j",
    "gain",
    "mpg",
    "mpg_gain_pct",
];

/// One evaluated chunk of a sweep, structure of arrays.
#[derive(Debug, Clone, PartialEq, Default)]
pub struct Chunk {
    pub design_id: Vec<i64>,
    pub material: Vec<u8>,
    pub n_springs: Vec<u32>,
    pub violations: Vec<u32>,
    pub n_rb_engagements: Vec<u32>,
    pub n_la_engagements: Vec<u32>,
    /// the columns of [`FLOAT_COLUMNS`], in that order
    pub floats: Vec<Vec<f64>>,
}

/// Evaluates designs `start..end` of a design space.
pub fn evaluate_range(space: &dyn Space, ctx: &SweepContext, start: u64, end: u64) -> Result<Chunk> {
    let size = space.size()?;
    if start > end || end > size {
        return Err(Error::arg("range", format!("{start}..{end}"), &format!("must lie within 0..{size}")));
    }
    // (design, its evaluation, its material code)
    let rows: Vec<(Design, Evaluated, u8)> = (start..end)
        .into_par_iter()
        .map(|i| {
            let levels = space.decode(i);
            let d = design_at(levels);
            (d, d.evaluate(&ctx.vehicle, &ctx.options), levels[0] as u8)
        })
        .collect();
    let n = rows.len();
    let col = |f: fn(&(Design, Evaluated, u8)) -> f64| -> Vec<f64> { rows.iter().map(f).collect() };
    let mech = [
        col(|r| r.1.mechanism.mass_kg),
        col(|r| r.1.mechanism.kappa),
        col(|r| r.1.mechanism.theta_max),
        col(|r| r.1.mechanism.ratio_rb),
        col(|r| r.1.mechanism.ratio_la),
        col(|r| r.1.mechanism.inertia_rb),
        col(|r| r.1.mechanism.inertia_la),
    ];
    let batch = MechanismBatch::from_columns(&mech);
    let mut out = Outcomes::zeros(n);
    simulate_into(&ctx.cycle, &batch, ctx.vehicle.wheel_radius_m, ctx.policy, out.as_mut())
        .map_err(|e| Error::arg("design", start, &e.to_string()))?;
    let v = &ctx.vehicle;
    let mpg: Vec<f64> = rows
        .iter()
        .zip(&out.e_la_j)
        .map(|(r, &e_la)| v.thesis_mpg(e_la, ctx.e_r_j, r.1.rbla_mass_kg))
        .collect();
    let mpg_gain_pct: Vec<f64> = mpg.iter().map(|&m| 100.0 * (m / v.base_mpg - 1.0)).collect();
    let gain: Vec<f64> = out.e_la_j.iter().map(|e| e / ctx.e_r_j).collect();
    let [_, kappa, theta_max, ratio_rb, ratio_la, inertia_rb, inertia_la] = mech;
    let floats = vec![
        col(|r| r.0.spring.wire_d_m),
        col(|r| r.0.spring.coil_d_m),
        col(|r| r.1.spring_index),
        col(|r| r.0.spring.active_coils),
        col(|r| r.0.drivetrain.drum_radius_m),
        col(|r| r.0.drivetrain.axle_gear_rb_m),
        col(|r| r.0.drivetrain.axle_gear_la_m),
        ratio_rb,
        ratio_la,
        kappa,
        theta_max,
        inertia_rb,
        inertia_la,
        col(|r| r.1.spring_rate_n_per_m),
        col(|r| r.1.travel_m),
        col(|r| r.1.spring_mass_kg),
        col(|r| r.1.rbla_mass_kg),
        col(|r| r.1.peak_stress_pa),
        col(|r| r.1.spring_length_m),
        col(|r| r.1.peak_accel_rb_mps2),
        col(|r| r.1.peak_accel_la_mps2),
        out.e_rb_j,
        out.e_la_j,
        gain,
        mpg,
        mpg_gain_pct,
    ];
    debug_assert_eq!(floats.len(), FLOAT_COLUMNS.len());
    Ok(Chunk {
        design_id: (start..end).map(|i| i as i64).collect(),
        material: rows.iter().map(|r| r.2).collect(),
        n_springs: rows.iter().map(|r| r.0.n_springs).collect(),
        violations: rows.iter().map(|r| r.1.violations).collect(),
        n_rb_engagements: out.n_rb_engagements,
        n_la_engagements: out.n_la_engagements,
        floats,
    })
}
