//! Design sweeps addressed by index, evaluated in chunks: full-factorial grids (mixed
//! radix, here) and space-filling samples (the `sample` module) behind one [`Space`] trait.
//!
//! A design is never materialised outside the chunk being evaluated: index → levels →
//! [`Design`] → [`Evaluated`] → kernel → objectives, all in Rust. Every design is
//! independent, so a chunk's rows are identical for any thread count or chunk size.

use rayon::prelude::*;

use crate::design::{Design, Evaluated, PARAMETERS};
use crate::options::DesignOptions;
use crate::error::{Error, Result};
use crate::fuel::FuelTable;
use crate::kernel::{simulate_into, KernelCycle, MechanismBatch, Outcomes, Policy};
use crate::material::MATERIALS;
use crate::spring::SpringType;
use crate::vehicle::Vehicle;

/// The union of every type's parameters, the output's parameter columns.
pub const DIMENSIONS: [&str; 15] = PARAMETERS;

/// Most dimensions of one spring type's space.
pub const MAX_DIMS: usize = 10;

/// Checks one value of a dimension: a material index, a whole number of springs ≥ 1, or a
/// finite positive quantity.
pub fn check_level(name: &str, x: f64) -> Result<()> {
    let ok = match name {
        "material" => x >= 0.0 && (x as usize) < MATERIALS.len() && x.fract() == 0.0,
        "n_springs" => x >= 1.0 && x.fract() == 0.0 && x <= u32::MAX as f64,
        _ => x.is_finite() && x > 0.0,
    };
    if ok {
        Ok(())
    } else {
        Err(Error::arg(name, x, "level outside the dimension's domain"))
    }
}

/// The dimension names of one type's space, checked against the number given.
fn type_dimensions(t: SpringType, given: usize, what: &str) -> Result<Vec<&'static str>> {
    let names = t.parameters();
    if names.len() != given {
        let msg = format!(
            "{} takes one {what} per parameter ({})",
            t.name(),
            names.join(", ")
        );
        return Err(Error::arg("spring_type", t.name(), &msg));
    }
    Ok(names)
}

/// One spring type's design space addressed by index: a grid (mixed radix) or a sample
/// (a sequence), over that type's [`SpringType::parameters`].
pub trait Space: Sync {
    /// Number of designs.
    fn size(&self) -> Result<u64>;
    /// The value of each dimension for design `index`, written to `out[..dims]`.
    fn decode(&self, index: u64, out: &mut [f64; MAX_DIMS]);
}

/// Levels of each dimension of one type (material as an index into [`MATERIALS`]).
#[derive(Debug, Clone, PartialEq)]
pub struct Grid {
    pub levels: Vec<Vec<f64>>,
}

impl Grid {
    pub fn new(t: SpringType, levels: Vec<Vec<f64>>) -> Result<Self> {
        let names = type_dimensions(t, levels.len(), "level list")?;
        for (name, lv) in names.iter().zip(&levels) {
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
    fn decode(&self, mut index: u64, out: &mut [f64; MAX_DIMS]) {
        for d in (0..self.levels.len()).rev() {
            let n = self.levels[d].len() as u64;
            out[d] = self.levels[d][(index % n) as usize];
            index /= n;
        }
    }
}

/// A design space of several spring types: each type's own space, indexed one after the
/// other in the order given (design ids `start..start + size` of each part).
pub struct Typed<S> {
    parts: Vec<(SpringType, S)>,
    /// index of the first design of each part, then the total
    starts: Vec<u64>,
    /// per part: where each of its dimensions goes in [`PARAMETERS`]
    slots: Vec<Vec<usize>>,
}

impl<S: Space> Typed<S> {
    pub fn new(parts: Vec<(SpringType, S)>) -> Result<Self> {
        if parts.is_empty() {
            return Err(Error::arg(
                "spring_type",
                "[]",
                "needs at least one spring type",
            ));
        }
        let mut starts = vec![0u64];
        for (i, (t, space)) in parts.iter().enumerate() {
            if parts[..i].iter().any(|(u, _)| u == t) {
                return Err(Error::arg("spring_type", t.name(), "given twice"));
            }
            let total = starts[i]
                .checked_add(space.size()?)
                .ok_or_else(|| Error::arg("grid", "overflow", "more than 2^64 designs"))?;
            starts.push(total);
        }
        let slots = parts
            .iter()
            .map(|(t, _)| {
                t.parameters()
                    .iter()
                    .map(|p| {
                        PARAMETERS
                            .iter()
                            .position(|q| q == p)
                            .expect("a type's parameters are in PARAMETERS")
                    })
                    .collect()
            })
            .collect();
        Ok(Typed {
            parts,
            starts,
            slots,
        })
    }

    pub fn size(&self) -> u64 {
        self.starts[self.parts.len()]
    }

    /// Each part's type and design count.
    pub fn sizes(&self) -> Vec<(SpringType, u64)> {
        self.parts
            .iter()
            .enumerate()
            .map(|(i, (t, _))| (*t, self.starts[i + 1] - self.starts[i]))
            .collect()
    }

    /// The type of design `index` and its parameters indexed like [`PARAMETERS`] (NaN
    /// where its type has no such parameter).
    pub fn point(&self, index: u64) -> (SpringType, [f64; 15]) {
        let part = self.starts.partition_point(|&s| s <= index) - 1;
        let (t, space) = &self.parts[part];
        let mut local = [0.0; MAX_DIMS];
        space.decode(index - self.starts[part], &mut local);
        let mut p = [f64::NAN; 15];
        for (&slot, &x) in self.slots[part].iter().zip(&local) {
            p[slot] = x;
        }
        (*t, p)
    }
}

/// What does not change across a sweep: vehicle, model options, prepared cycle.
pub struct SweepContext {
    pub vehicle: Vehicle,
    pub options: DesignOptions,
    /// every design runs each cycle
    pub cycles: Vec<CycleContext>,
    pub policy: Policy,
}

/// One cycle of a sweep, prepared once.
pub struct CycleContext {
    pub name: String,
    pub kernel: KernelCycle,
    /// E_r of the base vehicle on the cycle (thesis eq. 5.3), J
    pub e_r_j: f64,
    /// the physical model: the base vehicle's fuel against mass (None: the thesis model)
    pub fuel: Option<FuelTable>,
}

impl CycleContext {
    /// The thesis model on `cycle`: no road load, the thesis metric.
    pub fn thesis(vehicle: &Vehicle, cycle: &crate::Cycle) -> CycleContext {
        CycleContext {
            name: cycle.name.clone(),
            kernel: KernelCycle::new(&cycle.steps(), None).expect("no road load to check"),
            e_r_j: vehicle.mass_kg * cycle.positive_ke_per_kg(),
            fuel: None,
        }
    }

    /// The physical model on `cycle`: the vehicle's road load in the kernel and its fuel
    /// tabulated up to 3 t of RBLA (beyond, linear).
    pub fn physical(vehicle: &Vehicle, cycle: &crate::Cycle) -> CycleContext {
        let steps = cycle.steps();
        let (per_kg, fixed) = vehicle.road_load(&steps.grade_rad, &steps.vbar_mps);
        CycleContext {
            name: cycle.name.clone(),
            kernel: KernelCycle::with_road_forces(&steps, per_kg, fixed, vehicle.mass_kg),
            e_r_j: vehicle.mass_kg * cycle.positive_ke_per_kg(),
            fuel: Some(FuelTable::new(vehicle, &steps, 3000.0, 301)),
        }
    }
}

/// The float columns of a chunk that come from the design, in output order: the
/// parameters (NaN where a type has none), the mechanism, the design's figures.
pub const FLOAT_COLUMNS: [&str; 36] = [
    "wire_d_m",
    "coil_d_m",
    "spring_index",
    "active_coils",
    "strip_thickness_m",
    "strip_width_m",
    "strip_length_m",
    "cord_d_m",
    "cord_length_m",
    "drum_radius_m",
    "axle_gear_rb_m",
    "axle_gear_la_m",
    "ratio_rb",
    "ratio_la",
    "kappa",
    "theta_max",
    "preload_nm",
    "release_efficiency",
    "rb_efficiency",
    "inertia_rb",
    "inertia_la",
    "countershaft_inertia_kgm2",
    "spring_rate_n_per_m",
    "spring_rate_nm_per_rad",
    "travel_m",
    "spring_mass_kg",
    "rbla_mass_kg",
    "peak_stress_pa",
    "allowable_stress_pa",
    "safety_factor",
    "spring_length_m",
    "capacity_j",
    "energy_density_j_per_kg",
    "spring_cost_index",
    "peak_accel_rb_mps2",
    "peak_accel_la_mps2",
];

/// The outcome columns of each cycle: E_RB at the spring and at the wheel, E_LA at the
/// wheel and at the spring, the thesis metric, and with the physical model the lock-up
/// losses, E_LA at the wheel after them, and fuel (NaN in the thesis model).
pub const OUTCOME_COLUMNS: [&str; 13] = [
    "e_rb_j",
    "e_la_j",
    "e_rb_wheel_j",
    "e_la_spring_j",
    "gain",
    "mpg",
    "mpg_gain_pct",
    "clutch_loss_j",
    "e_la_net_j",
    "fuel_j",
    "fuel_l_per_100km",
    "phys_mpg",
    "fuel_saved_pct",
];

/// One evaluated chunk of a sweep, structure of arrays.
#[derive(Debug, Clone, PartialEq, Default)]
pub struct Chunk {
    pub design_id: Vec<i64>,
    /// [`SpringType::code`]
    pub spring_type: Vec<u8>,
    pub material: Vec<u8>,
    pub n_springs: Vec<u32>,
    /// index into [`crate::spring::ThetaLimit::ALL`]
    pub theta_limit: Vec<u8>,
    pub violations: Vec<u32>,
    /// the columns of [`FLOAT_COLUMNS`], in that order
    pub floats: Vec<Vec<f64>>,
    /// per cycle of the context: the columns of [`OUTCOME_COLUMNS`], and the engagements
    pub outcomes: Vec<Vec<Vec<f64>>>,
    pub engagements: Vec<(Vec<u32>, Vec<u32>)>,
}

/// Evaluates designs `start..end` of a design space.
pub fn evaluate_range<S: Space>(
    space: &Typed<S>,
    ctx: &SweepContext,
    start: u64,
    end: u64,
) -> Result<Chunk> {
    let size = space.size();
    if start > end || end > size {
        return Err(Error::arg(
            "range",
            format!("{start}..{end}"),
            &format!("must lie within 0..{size}"),
        ));
    }
    let n = (end - start) as usize;
    let mut floats: Vec<Vec<f64>> = (0..FLOAT_COLUMNS.len()).map(|_| Vec::with_capacity(n)).collect();
    let mut mass_kg = Vec::with_capacity(n);
    let mut chunk = Chunk {
        design_id: (start..end).map(|i| i as i64).collect(),
        spring_type: Vec::with_capacity(n),
        material: Vec::with_capacity(n),
        n_springs: Vec::with_capacity(n),
        theta_limit: Vec::with_capacity(n),
        violations: Vec::with_capacity(n),
        ..Default::default()
    };
    let limit_code = |l| crate::spring::ThetaLimit::ALL.iter().position(|x| *x == l).unwrap_or(0) as u8;
    // evaluate blocks in parallel into one reused row buffer (cache-sized, no fresh pages per
    // chunk), then append each block to the columns, the columns in parallel
    struct Row {
        values: [f64; 36],
        mass_kg: f64,
        codes: (u8, u8, u32, u8, u32), // spring type, material, n_springs, θ limit, violations
    }
    let mut rows: Vec<Row> = Vec::with_capacity(EVAL_BLOCK);
    for block in (start..end).step_by(EVAL_BLOCK) {
        let len = (end - block).min(EVAL_BLOCK as u64) as usize;
        (0..len)
            .into_par_iter()
            .map(|j| {
                let (t, p) = space.point(block + j as u64);
                let e = Design::from_parameters(t, &p).evaluate(&ctx.vehicle, &ctx.options);
                let codes = (e.spring_type.code(), p[0] as u8, p[1] as u32, limit_code(e.theta_limit), e.violations().bits());
                Row { values: design_values(&p, &e), mass_kg: e.mechanism.mass_kg, codes }
            })
            .collect_into_vec(&mut rows);
        floats
            .par_iter_mut()
            .enumerate()
            .for_each(|(c, col)| col.extend(rows.iter().map(|r| r.values[c])));
        mass_kg.extend(rows.iter().map(|r| r.mass_kg));
        chunk.spring_type.extend(rows.iter().map(|r| r.codes.0));
        chunk.material.extend(rows.iter().map(|r| r.codes.1));
        chunk.n_springs.extend(rows.iter().map(|r| r.codes.2));
        chunk.theta_limit.extend(rows.iter().map(|r| r.codes.3));
        chunk.violations.extend(rows.iter().map(|r| r.codes.4));
    }
    let column = |name: &str| &floats[FLOAT_COLUMNS.iter().position(|c| *c == name).expect("a float column")][..];
    let batch = MechanismBatch {
        mass_kg: &mass_kg,
        kappa: column("kappa"),
        theta_max: column("theta_max"),
        ratio_rb: column("ratio_rb"),
        ratio_la: column("ratio_la"),
        inertia_rb: column("inertia_rb"),
        inertia_la: column("inertia_la"),
        preload_nm: column("preload_nm"),
        release_efficiency: column("release_efficiency"),
        rb_efficiency: column("rb_efficiency"),
    };
    let rbla = column("rbla_mass_kg");
    let j_cs = column("countershaft_inertia_kgm2");
    let (r_rb, r_la) = (column("ratio_rb"), column("ratio_la"));
    let v = &ctx.vehicle;
    let rw2 = v.wheel_radius_m * v.wheel_radius_m;
    for cyc in &ctx.cycles {
        let mut out = Outcomes::zeros(n);
        simulate_into(&cyc.kernel, &batch, v.wheel_radius_m, ctx.policy, out.as_mut())
            .map_err(|e| Error::arg("design", start, &e.to_string()))?;
        let mpg: Vec<f64> = rbla.iter().zip(&out.e_la_j).map(|(&m, &e)| v.thesis_mpg(e, cyc.e_r_j, m)).collect();
        let gain_pct = mpg.iter().map(|&m| 100.0 * (m / v.base_mpg - 1.0)).collect();
        let gain = out.e_la_j.iter().map(|e| e / cyc.e_r_j).collect();
        let (eta_rb, eta_la) = (column("rb_efficiency"), column("release_efficiency"));
        let rb_wheel = out.e_rb_j.iter().zip(eta_rb).map(|(e, n)| e / n).collect();
        let la_spring = out.e_la_j.iter().zip(eta_la).map(|(e, n)| e / n).collect();
        let mut cols = vec![out.e_rb_j.clone(), out.e_la_j.clone(), rb_wheel, la_spring, gain, mpg, gain_pct];
        match &cyc.fuel {
            None => cols.extend((0..6).map(|_| vec![f64::NAN; n])),
            Some(table) => {
                // lock-up loss ½ J_cs (R v̄ / r_w)² per engagement (MODEL.md section 4,
                // losses): the LA one comes out of what the spring delivers, the RB one out of
                // the braking the brakes would otherwise do
                let half = |r: f64, j: f64, v2: f64| 0.5 * j * r * r / rw2 * v2;
                let loss_la: Vec<f64> = (0..n).map(|i| half(r_la[i], j_cs[i], out.engage_v2_la[i])).collect();
                let loss = (0..n).map(|i| loss_la[i] + half(r_rb[i], j_cs[i], out.engage_v2_rb[i])).collect();
                let net: Vec<f64> = (0..n).map(|i| (out.e_la_j[i] - loss_la[i]).max(0.0)).collect();
                // LA work at the wheel replaces engine work at the margin (MODEL.md section 7);
                // the RBLA's mass costs what the heavier base vehicle burns
                let per_j = 1.0 / (v.drivetrain_efficiency * v.marginal_efficiency);
                let fuel: Vec<f64> = (0..n).map(|i| table.fuel_at(v.mass_kg + rbla[i]) - net[i] * per_j).collect();
                let base = table.base;
                let gallons = |f: f64| f / (v.fuel_kwh_per_gal * crate::units::J_PER_KWH);
                let l_100 = fuel.iter().map(|&f| gallons(f) * crate::units::L_PER_GAL / (base.distance_m / 1e5)).collect();
                let phys_mpg = fuel.iter().map(|&f| base.distance_m / crate::units::M_PER_MILE / gallons(f)).collect();
                let saved = fuel.iter().map(|&f| 100.0 * (1.0 - f / base.fuel_j)).collect();
                cols.extend([loss, net, fuel, l_100, phys_mpg, saved]);
            }
        }
        debug_assert_eq!(cols.len(), OUTCOME_COLUMNS.len());
        chunk.outcomes.push(cols);
        chunk.engagements.push((out.n_rb_engagements, out.n_la_engagements));
    }
    chunk.floats = floats;
    Ok(chunk)
}

/// Designs evaluated per parallel block of [`evaluate_range`].
const EVAL_BLOCK: usize = 8192;

/// A design's values of the [`FLOAT_COLUMNS`], in their order.
fn design_values(p: &[f64; 15], e: &Evaluated) -> [f64; 36] {
    let m = &e.mechanism;
    let (on_drum, on_shaft) = if e.spring_type.on_drum() { (e.spring_rate, f64::NAN) } else { (f64::NAN, e.spring_rate) };
    // parameters in PARAMETERS order: material, n_springs, wire_d_m, spring_index, …
    [
        p[2], p[2] * p[3], p[3], p[4], p[5], p[6], p[7], p[8], p[9], p[10], p[11], p[12], m.ratio_rb, m.ratio_la,
        m.kappa, m.theta_max, m.preload_nm, m.release_efficiency, m.rb_efficiency, m.inertia_rb, m.inertia_la,
        e.countershaft_inertia_kgm2, on_drum, on_shaft, e.travel_m, e.spring_mass_kg, e.rbla_mass_kg,
        e.peak_stress_pa, e.allowable_stress_pa, e.safety_factor, e.spring_length_m, e.capacity_j,
        e.energy_density_j_per_kg, e.spring_cost_index, e.peak_accel_rb_mps2, e.peak_accel_la_mps2,
    ]
}

/// One design's history over the context's first cycle (its model: road load or not).
pub fn trace_of(ctx: &SweepContext, t: SpringType, p: &[f64; 15]) -> Result<crate::kernel::Trace> {
    let e = Design::from_parameters(t, p).evaluate(&ctx.vehicle, &ctx.options);
    crate::kernel::trace(&ctx.cycles[0].kernel, &e.mechanism, ctx.vehicle.wheel_radius_m, ctx.policy)
}

/// The second pass of a sweep, for chosen designs (the Pareto front): each design's
/// history over the context's first cycle and its fatigue damage per run (see
/// [`crate::fatigue`]), in parallel.
pub fn fatigue_of(
    ctx: &SweepContext,
    designs: &[(SpringType, [f64; 15])],
) -> Result<Vec<crate::design::Fatigue>> {
    designs
        .par_iter()
        .map(|(t, p)| {
            let tr = trace_of(ctx, *t, p)?;
            Ok(Design::from_parameters(*t, p).fatigue(&ctx.options, &tr.theta_rad))
        })
        .collect()
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn chunk_columns_hold_what_their_names_say() {
        let path = format!(
            "{}/python/rbla_sweep/data/cycles/udds.csv",
            env!("CARGO_MANIFEST_DIR")
        );
        let c =
            crate::Cycle::from_csv_str("udds", &std::fs::read_to_string(path).unwrap()).unwrap();
        let vehicle = Vehicle::preset("thesis-sedan").unwrap();
        let ctx = SweepContext {
            cycles: vec![CycleContext::thesis(&vehicle, &c)],
            vehicle,
            options: DesignOptions::default(),
            policy: Policy::Lockup,
        };
        for t in SpringType::ALL {
            // two levels per parameter, distinct across parameters
            let levels = t
                .parameters()
                .iter()
                .enumerate()
                .map(|(i, p)| match *p {
                    "material" => vec![if t == SpringType::Elastomer { 6.0 } else { 1.0 }],
                    "n_springs" => vec![2.0, 3.0],
                    _ => vec![0.01 * (i + 1) as f64, 0.011 * (i + 1) as f64],
                })
                .collect();
            let space = Typed::new(vec![(t, Grid::new(t, levels).unwrap())]).unwrap();
            let chunk = evaluate_range(&space, &ctx, 0, space.size()).unwrap();
            let col =
                |name: &str| &chunk.floats[FLOAT_COLUMNS.iter().position(|c| *c == name).unwrap()];
            for i in 0..space.size() as usize {
                let (_, p) = space.point(i as u64);
                let e = Design::from_parameters(t, &p).evaluate(&ctx.vehicle, &ctx.options);
                for (j, name) in t.parameters().iter().enumerate().skip(2) {
                    let want = p[crate::design::parameter_index(name).unwrap()];
                    assert_eq!(
                        col(name)[i].to_bits(),
                        want.to_bits(),
                        "{} {name} (#{j})",
                        t.name()
                    );
                }
                assert_eq!(col("kappa")[i], e.mechanism.kappa);
                assert_eq!(col("spring_mass_kg")[i], e.spring_mass_kg);
                assert_eq!(col("safety_factor")[i].to_bits(), e.safety_factor.to_bits());
                assert_eq!(col("peak_accel_la_mps2")[i], e.peak_accel_la_mps2);
                let out = |name: &str| chunk.outcomes[0][OUTCOME_COLUMNS.iter().position(|c| *c == name).unwrap()][i];
                assert!(out("mpg_gain_pct").is_finite() && out("e_la_j") <= out("e_rb_j"));
                assert!(out("fuel_j").is_nan(), "the thesis model has no fuel");
            }
        }
    }
}
