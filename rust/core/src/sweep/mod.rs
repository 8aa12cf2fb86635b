//! A sweep's work: designs `start..end` of a space evaluated into one chunk of columns, all
//! in Rust (index → [`Params`] → [`Design`] → [`crate::design::Evaluated`] → kernel → the
//! columns of [`crate::columns`]) in two passes: the designs (`designs.rs`: parameters to
//! mechanism, figures and checks) and the drive cycles (`cycles.rs`: the kernel and the
//! objectives). Every design is independent, so a chunk's rows are identical for any thread
//! count or chunk size.

mod cycles;
mod designs;

use rayon::prelude::*;

use crate::columns::{cycle_column, run_columns, CYCLE_COLUMNS, DESIGN_COLUMNS};
use crate::context::SweepContext;
use crate::design::Design;
use crate::error::{Cancel, Error, Result};
use crate::kernel::MECHANISM_FIELDS;
use crate::params::Params;
use crate::space::{Space, Typed};
use crate::spring::SpringType;

/// One evaluated chunk of a sweep, structure of arrays.
#[derive(Debug, Clone, PartialEq, Default)]
pub struct Chunk {
    pub design_id: Vec<i64>,
    /// [`SpringType::code`]
    pub spring_type: Vec<u8>,
    pub material: Vec<u8>,
    /// index into [`crate::load_path::ROPE_MATERIALS`], [`NO_ROPE`] for a spring without a drum
    pub rope_material: Vec<u8>,
    pub n_springs: Vec<u32>,
    /// index into [`ThetaLimit::ALL`]
    pub theta_limit: Vec<u8>,
    pub violations: Vec<u32>,
    /// the columns of [`DESIGN_COLUMNS`], in that order
    pub floats: Vec<Vec<f64>>,
    /// per cycle of the context: the columns of [`CYCLE_COLUMNS`], and the engagements
    pub outcomes: Vec<Vec<Vec<f64>>>,
    pub engagements: Vec<(Vec<u32>, Vec<u32>)>,
    /// the columns of [`run_columns`] of the context's cycles, in that order
    pub run: Vec<Vec<f64>>,
    /// if asked for: each check's signed margin (≤ 0 passes, −∞ where the check does not
    /// apply), one column per [`crate::Check::ALL`]
    pub margins: Vec<Vec<f64>>,
}

impl Chunk {
    /// A chunk of no designs with every column, of a run over cycles named `names` (an
    /// empty table's columns).
    pub fn empty(names: &[&str]) -> Chunk {
        Chunk {
            floats: vec![Vec::new(); DESIGN_COLUMNS.len()],
            outcomes: vec![vec![Vec::new(); CYCLE_COLUMNS.len()]; names.len()],
            engagements: vec![(Vec::new(), Vec::new()); names.len()],
            run: vec![Vec::new(); run_columns(names).len()],
            ..Chunk::default()
        }
    }

    /// The design column called `name`.
    pub fn float(&self, name: &str) -> Option<&[f64]> {
        DESIGN_COLUMNS.iter().position(|c| c.name == name).map(|i| &self.floats[i][..])
    }
}

/// Most designs one chunk may hold.
pub const MAX_CHUNK: u64 = 1 << 22;

/// The rope material code of a spring without a drum (null in the table).
pub const NO_ROPE: u8 = u8::MAX;

/// Which designs of a space a chunk evaluates: a range of design ids, or listed ones (the
/// rows of a front).
#[derive(Debug, Clone, Copy)]
pub enum Ids<'a> {
    Range(u64, u64),
    List(&'a [u64]),
}

impl Ids<'_> {
    fn len(&self) -> usize {
        match *self {
            Ids::Range(start, end) => (end - start) as usize,
            Ids::List(ids) => ids.len(),
        }
    }

    fn get(&self, j: usize) -> u64 {
        match *self {
            Ids::Range(start, _) => start + j as u64,
            Ids::List(ids) => ids[j],
        }
    }

    /// Checked before anything is allocated (about 0.5 kB a design).
    fn check(&self, size: u64) -> Result<()> {
        let (shown, bad) = match *self {
            Ids::Range(start, end) => (format!("{start}..{end}"), start > end || end > size),
            Ids::List(ids) => (format!("{} ids", ids.len()), ids.iter().any(|&i| i >= size)),
        };
        if bad {
            return Err(Error::arg("range", shown, &format!("must lie within 0..{size}")));
        }
        if self.len() as u64 > MAX_CHUNK {
            return Err(Error::arg("range", shown, &format!("at most {MAX_CHUNK} designs a chunk")));
        }
        Ok(())
    }
}

/// Which output columns a chunk fills. The mechanism's design columns are filled always
/// (the kernel reads them); a run that keeps only its front asks for the few it tallies.
#[derive(Debug, Clone, PartialEq)]
pub struct Wanted {
    design: Vec<bool>,
    cycles: Vec<Vec<bool>>,
    run: Vec<bool>,
    /// the drive-cycle outcomes of the feasible designs only (NaN, and no engagements, for
    /// the others): what a run that keeps feasible rows or the front reads
    feasible_only: bool,
    /// each check's signed margin as well (the optimiser's constraints)
    margins: bool,
}

/// The design columns the kernel and the objectives read: the mechanism's (its mass is
/// the vehicle's and the RBLA's, [`MECHANISM_FIELDS`]) and what the cycle columns add.
fn read_by_the_cycles(name: &str) -> bool {
    MECHANISM_FIELDS.contains(&name) || ["rbla_mass_kg", "countershaft_inertia_kgm2"].contains(&name)
}

impl Wanted {
    /// Every column.
    pub fn all(ctx: &SweepContext) -> Wanted {
        let runs = run_columns(&ctx.cycle_names()).len();
        Wanted {
            design: vec![true; DESIGN_COLUMNS.len()],
            cycles: vec![vec![true; CYCLE_COLUMNS.len()]; ctx.cycles.len()],
            run: vec![true; runs],
            feasible_only: false,
            margins: false,
        }
    }

    /// The columns named as a run's table names them (a cycle column plain for the first
    /// cycle, `NAME_CYCLE` for any), and the mechanism's; other names are ignored.
    pub fn only(ctx: &SweepContext, names: &[String]) -> Wanted {
        let named = |n: &str| names.iter().any(|x| x == n);
        let cycles = ctx.cycle_names();
        Wanted {
            design: DESIGN_COLUMNS.iter().map(|c| named(c.name) || read_by_the_cycles(c.name)).collect(),
            cycles: cycles
                .iter()
                .enumerate()
                .map(|(k, cyc)| {
                    CYCLE_COLUMNS.iter().map(|c| (k == 0 && named(c.name)) || named(&cycle_column(c.name, cyc))).collect()
                })
                .collect(),
            run: run_columns(&cycles).iter().map(|c| named(c.name)).collect(),
            feasible_only: false,
            margins: false,
        }
    }

    /// The same columns, the drive cycles run for the feasible designs only: a sweep that
    /// keeps no infeasible row reads nothing else of them (each design's outcome does not
    /// depend on the others in its batch, so the feasible rows are unchanged).
    pub fn feasible_only(self) -> Wanted {
        Wanted { feasible_only: true, ..self }
    }

    /// The same columns with each check's margin.
    pub fn with_margins(self) -> Wanted {
        Wanted { margins: true, ..self }
    }
}

/// Evaluates designs `start..end` of a design space into every column; stops with
/// [`Error::Cancelled`] between blocks once `cancel` is set.
pub fn evaluate_range<S: Space>(
    space: &Typed<S>,
    ctx: &SweepContext,
    start: u64,
    end: u64,
    cancel: &Cancel,
) -> Result<Chunk> {
    evaluate(space, ctx, Ids::Range(start, end), &Wanted::all(ctx), cancel)
}

/// Evaluates the designs `ids` of a design space into the `wanted` columns (the others
/// stay empty); stops with [`Error::Cancelled`] between blocks once `cancel` is set.
pub fn evaluate<S: Space>(
    space: &Typed<S>,
    ctx: &SweepContext,
    ids: Ids<'_>,
    wanted: &Wanted,
    cancel: &Cancel,
) -> Result<Chunk> {
    ids.check(space.size())?;
    let (mut chunk, mass_kg, all_valid) = designs::evaluate_designs(space, ctx, ids, wanted, cancel)?;
    let valid = designs::validated(space, ids, &chunk, &mass_kg, all_valid)?;
    let driven = cycles::drive(ctx, ids, wanted, &chunk, valid, S::ORDERED, cancel)?;
    (chunk.outcomes, chunk.run, chunk.engagements) = (driven.outcomes, driven.run, driven.engagements);
    Ok(chunk)
}

/// One design's history over the context's first cycle (its model: road load or not).
pub fn trace_of(ctx: &SweepContext, t: SpringType, p: &Params) -> Result<crate::kernel::Trace> {
    let e = Design::from_parameters(t, p).evaluate(&ctx.vehicle, &ctx.options);
    crate::kernel::trace(&ctx.cycles[0].kernel, &e.mechanism, ctx.vehicle.chassis.wheel_radius_m, ctx.policy)
}

/// The second pass of a sweep, for chosen designs (the Pareto front): each design's
/// history over the context's first cycle and, from it, the fatigue damage per run of each
/// of its stresses (see [`crate::fatigue`]; the body's, then an extension spring's hook), in
/// parallel. The histories are dropped as each design is done: a front of 35,000 designs
/// held them as 0.5 GB.
pub fn fatigue_of(ctx: &SweepContext, designs: &[(SpringType, Params)], cancel: &Cancel) -> Result<Vec<Vec<f64>>> {
    designs
        .par_iter()
        .map(|(t, p)| {
            cancel.check()?;
            let tr = trace_of(ctx, *t, p)?;
            Ok(Design::from_parameters(*t, p).fatigue(&ctx.options, &tr.theta_rad).damage)
        })
        .collect()
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::context::CycleContext;
    use crate::columns::run_columns;
    use crate::options::DesignOptions;
    use crate::space::{Grid, Points};
    use crate::vehicle::Vehicle;

    /// The shipped UDDS.
    fn udds() -> crate::Cycle {
        let path = format!("{}/python/rbla_sweep/data/cycles/udds.csv", env!("CARGO_MANIFEST_DIR"));
        crate::Cycle::from_csv_str("udds", &std::fs::read_to_string(path).unwrap()).unwrap()
    }

    /// A lockup context of `model` on the vehicle preset over UDDS.
    fn udds_context(preset: &str, model: crate::Model) -> SweepContext {
        let v = Vehicle::preset(preset).unwrap();
        SweepContext::new(v, model, crate::material::StressModel::Material, 1.0, &[udds()], crate::Policy::Lockup).unwrap()
    }

    #[test]
    fn chunk_columns_hold_what_their_names_say() {
        let c = udds();
        let vehicle = Vehicle::preset("thesis-sedan").unwrap();
        let ctx = SweepContext {
            cycles: vec![CycleContext::thesis(&vehicle, &c)],
            vehicle,
            model: crate::Model::Thesis,
            options: DesignOptions::default(),
            policy: crate::Policy::Lockup,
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
                    "rope_parts" => vec![1.0, 3.0],
                    "rope_material" => vec![0.0, 1.0],
                    "ropes" => vec![1.0, 2.0],
                    _ => vec![0.01 * (i + 1) as f64, 0.011 * (i + 1) as f64],
                })
                .collect();
            let space = Typed::new(vec![(t, Grid::new(t, levels).unwrap())]).unwrap();
            let chunk = evaluate_range(&space, &ctx, 0, space.size(), &Cancel::new()).unwrap();
            let col = |name: &str| chunk.float(name).unwrap();
            for i in 0..space.size() as usize {
                let (_, p) = space.point(i as u64);
                let e = Design::from_parameters(t, &p).evaluate(&ctx.vehicle, &ctx.options);
                // the rope material a name column's code
                let rope = if t.on_drum() { p.rope_material as u8 } else { NO_ROPE };
                assert_eq!(chunk.rope_material[i], rope);
                for (j, name) in t.parameters().iter().enumerate().skip(2).filter(|(_, n)| **n != "rope_material") {
                    let want = p.get(name).unwrap();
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
                let out = |name: &str| chunk.outcomes[0][CYCLE_COLUMNS.iter().position(|c| c.name == name).unwrap()][i];
                assert!(out("mpg_gain_pct").is_finite() && out("e_la_j") <= out("e_rb_j"));
                assert!(out("fuel_j").is_nan(), "the thesis model has no fuel");
            }
        }
    }

    /// A grid of 648 torsion springs, feasible and not, over a wide range of gear trains.
    fn torsion_grid() -> Typed<Grid> {
        let t = SpringType::Torsion;
        let levels = t
            .parameters()
            .iter()
            .map(|&p| match p {
                "material" => vec![0.0, 1.0],
                "n_springs" => vec![4.0],
                "wire_d_m" => vec![0.0008, 0.0127],
                "spring_index" => vec![4.0, 8.0, 12.0],
                "active_coils" => vec![3.0, 24.5, 200.0],
                "axle_gear_rb_m" | "axle_gear_la_m" => vec![0.0508, 0.1524],
                "ratio_rb" | "ratio_la" => vec![0.1, 1.0, 10.0],
                _ => unreachable!("a torsion spring's parameters"),
            })
            .collect();
        Typed::new(vec![(t, Grid::new(t, levels).unwrap())]).unwrap()
    }

    #[test]
    fn feasible_only_simulates_the_feasible_designs_alone() {
        let ctx = udds_context("midsize-sedan", crate::Model::Physical);
        let space = torsion_grid();
        let ids = Ids::Range(0, space.size());
        let every = evaluate(&space, &ctx, ids, &Wanted::all(&ctx), &Cancel::new()).unwrap();
        let some = evaluate(&space, &ctx, ids, &Wanted::all(&ctx).feasible_only(), &Cancel::new()).unwrap();
        let ok: Vec<bool> = every.violations.iter().map(|&v| v == 0).collect();
        assert!(ok.iter().any(|&f| f) && ok.iter().any(|&f| !f), "a mix of feasible and infeasible designs");
        let bits = |c: &Chunk| c.floats.iter().map(|col| col.iter().map(|x| x.to_bits()).collect::<Vec<_>>()).collect::<Vec<_>>();
        assert!(bits(&some) == bits(&every) && some.violations == every.violations, "the design columns unchanged");
        let (a, b) = (&every.outcomes[0], &some.outcomes[0]);
        for (col_a, col_b) in a.iter().zip(b) {
            for (i, &f) in ok.iter().enumerate() {
                if f {
                    assert_eq!(col_a[i].to_bits(), col_b[i].to_bits());
                } else {
                    assert!(col_b[i].is_nan());
                }
            }
        }
        let (rb_a, rb_b) = (&every.engagements[0].0, &some.engagements[0].0);
        assert!(ok.iter().enumerate().all(|(i, &f)| if f { rb_a[i] == rb_b[i] } else { rb_b[i] == 0 }));
    }

    #[test]
    fn a_list_of_designs_gives_the_rows_the_same_designs_have_in_a_grid() {
        // a list's designs are grouped for the kernel's blocks (Space::ORDERED), a grid's
        // are taken in order: each design's row is the same, whatever order it is given in
        let ctx = udds_context("midsize-sedan", crate::Model::Physical);
        let grid = torsion_grid();
        let t = SpringType::Torsion;
        let order: Vec<u64> = (0..grid.size()).rev().collect();
        let rows: Vec<Vec<f64>> = order
            .iter()
            .map(|&i| {
                let (_, p) = grid.point(i);
                t.parameters().iter().map(|name| p.get(name).unwrap()).collect()
            })
            .collect();
        let list = Typed::new(vec![(t, Points::new(t, &rows).unwrap())]).unwrap();
        for wanted in [Wanted::all(&ctx), Wanted::all(&ctx).feasible_only()] {
            let a = evaluate(&grid, &ctx, Ids::Range(0, grid.size()), &wanted, &Cancel::new()).unwrap();
            let b = evaluate(&list, &ctx, Ids::Range(0, list.size()), &wanted, &Cancel::new()).unwrap();
            let columns = |c: &Chunk| c.outcomes[0].iter().chain(&c.run).cloned().collect::<Vec<_>>();
            let (ca, cb) = (columns(&a), columns(&b));
            assert!(ca.iter().any(|col| !col.is_empty()));
            for (col_a, col_b) in ca.iter().zip(&cb) {
                for (j, &i) in order.iter().enumerate() {
                    assert_eq!(col_a[i as usize].to_bits(), col_b[j].to_bits());
                }
            }
            let (ea, eb) = (&a.engagements[0], &b.engagements[0]);
            for (j, &i) in order.iter().enumerate() {
                assert_eq!((ea.0[i as usize], ea.1[i as usize]), (eb.0[j], eb.1[j]));
            }
        }
    }

    #[test]
    fn a_set_cancel_flag_stops_the_work() {
        let ctx = udds_context("thesis-sedan", crate::Model::Thesis);
        let t = SpringType::Torsion;
        let levels = t.parameters().iter().map(|_| vec![1.0]).collect();
        let space = Typed::new(vec![(t, Grid::new(t, levels).unwrap())]).unwrap();
        let cancel = Cancel::new();
        assert!(evaluate_range(&space, &ctx, 0, 1, &cancel).is_ok());
        cancel.set();
        assert_eq!(evaluate_range(&space, &ctx, 0, 1, &cancel), Err(Error::Cancelled));
        assert!(run_columns(&ctx.cycle_names()).is_empty());
    }
}
