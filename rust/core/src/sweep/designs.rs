//! The first pass of a chunk: each design from its parameters to its mechanism, figures
//! and checks (docs/model.md sections 5, 6 and 9), written into the chunk's design columns,
//! and the mechanisms validated for the kernel.

use rayon::prelude::*;

use super::{Chunk, Ids, Wanted};
use crate::columns::DESIGN_COLUMNS;
use crate::context::SweepContext;
use crate::design::{Design, Evaluated};
use crate::error::{Cancel, Error, Result};
use crate::feasibility::Check;
use crate::kernel::{MechanismBatch, Valid};
use crate::options::DesignOptions;
use crate::params::Params;
use crate::space::{Cursor, Space, Typed};
use crate::spring::{Limits, Spring, ThetaLimit};
use super::NO_ROPE;

/// Designs a rayon task evaluates in one run, in order (and between two looks at the
/// cancel flag).
const EVAL_RUN: usize = 512;

/// One task's run of a chunk's rows: where it starts, and its part of each column filled.
struct Run<'a> {
    at: usize,
    floats: Vec<&'a mut [f64]>,
    /// spring type, material, rope material, n_springs, θ limit, violations
    codes: (&'a mut [u8], &'a mut [u8], &'a mut [u8], &'a mut [u32], &'a mut [u8], &'a mut [u32]),
}

/// The designs `ids` evaluated into a chunk's design columns (the `wanted` ones, each
/// check's margin if wanted); with them each design's mass, and whether every mechanism
/// is one the kernel takes (checked while each design is in cache). One body, over 80
/// lines: each task writes a design's values into its rows of every column while the
/// design is in cache, and the columns' slices are split among the tasks here.
pub(super) fn evaluate_designs<S: Space>(
    space: &Typed<S>,
    ctx: &SweepContext,
    ids: Ids<'_>,
    wanted: &Wanted,
    cancel: &Cancel,
) -> Result<(Chunk, Vec<f64>, bool)> {
    let margins = wanted.margins;
    let n = ids.len();
    let zeros = |on: bool| if on { vec![0.0; n] } else { Vec::new() };
    let mut floats: Vec<Vec<f64>> = wanted.design.iter().map(|&on| zeros(on)).collect();
    let mut mass_kg = vec![0.0; n];
    let mut margin_cols: Vec<Vec<f64>> = Check::ALL.iter().map(|_| zeros(margins)).collect();
    let mut chunk = Chunk {
        design_id: (0..n).map(|j| ids.get(j) as i64).collect(),
        spring_type: vec![0; n],
        material: vec![0; n],
        rope_material: vec![0; n],
        n_springs: vec![0; n],
        theta_limit: vec![0; n],
        violations: vec![0; n],
        ..Default::default()
    };
    let limit_code = |l| ThetaLimit::ALL.iter().position(|x| *x == l).unwrap_or(0) as u8;
    // Each rayon task evaluates a run of designs in order and writes each design's values
    // straight into its rows of the columns filled: the wanted design columns, the mass and
    // (if asked) the margins; the columns are split into runs, one per task.
    let on: Vec<usize> = (0..DESIGN_COLUMNS.len()).filter(|&c| wanted.design[c]).collect();
    let mut filled: Vec<&mut Vec<f64>> = floats.iter_mut().zip(&wanted.design).filter(|(_, &on)| on).map(|(c, _)| c).collect();
    filled.push(&mut mass_kg);
    if margins {
        filled.extend(margin_cols.iter_mut());
    }
    let mut float_runs: Vec<_> = filled.into_iter().map(|c| c.chunks_mut(EVAL_RUN)).collect();
    let mut code_runs = (
        chunk.spring_type.chunks_mut(EVAL_RUN),
        chunk.material.chunks_mut(EVAL_RUN),
        chunk.rope_material.chunks_mut(EVAL_RUN),
        chunk.n_springs.chunks_mut(EVAL_RUN),
        chunk.theta_limit.chunks_mut(EVAL_RUN),
        chunk.violations.chunks_mut(EVAL_RUN),
    );
    let runs: Vec<Run<'_>> = (0..n.div_ceil(EVAL_RUN))
        .map(|r| Run {
            at: r * EVAL_RUN,
            floats: float_runs.iter_mut().map(|c| c.next().expect("a run of each column")).collect(),
            codes: (
                code_runs.0.next().expect("a run"),
                code_runs.1.next().expect("a run"),
                code_runs.2.next().expect("a run"),
                code_runs.3.next().expect("a run"),
                code_runs.4.next().expect("a run"),
                code_runs.5.next().expect("a run"),
            ),
        })
        .collect();
    let all_valid = runs
        .into_par_iter()
        .map(|run| {
            cancel.check()?;
            let Run { at, mut floats, codes: (types, materials, ropes, springs, limits, violations) } = run;
            let (mut cursor, mut last) = (Cursor::default(), SpringLimits::default());
            // what the kernel's batch validation would say of each mechanism, checked here
            // while the design is in cache instead of in a pass over the chunk's columns
            let mut valid = true;
            for j in 0..types.len() {
                // a task takes its designs in order: a grid's next one by counting up
                let (t, p) = space.point_from(&mut cursor, ids.get(at + j));
                let d = Design::from_parameters(t, &p);
                let e = d.evaluate_with(&last.of(&d, &ctx.options), &ctx.vehicle, &ctx.options);
                let values = design_values(&p, &e);
                for (col, &c) in floats.iter_mut().zip(&on) {
                    col[j] = values[c];
                }
                floats[on.len()][j] = e.mechanism.mass_kg;
                if margins {
                    for (col, m) in floats[on.len() + 1..].iter_mut().zip(e.checks.margins()) {
                        col[j] = m;
                    }
                }
                (types[j], materials[j], springs[j]) = (t.code(), p.material as u8, p.n_springs as u32);
                ropes[j] = if t.on_drum() { p.rope_material as u8 } else { NO_ROPE };
                (limits[j], violations[j]) = (limit_code(e.theta_limit), e.violations().bits());
                valid &= e.mechanism.is_valid();
            }
            Ok(valid)
        })
        .try_reduce(|| true, |a, b| Ok(a && b))?;
    if margins {
        chunk.margins = margin_cols;
    }
    chunk.floats = floats;
    Ok((chunk, mass_kg, all_valid))
}

/// The chunk's mechanisms as the kernel takes them, validated (every design, whichever are
/// simulated: the same error for any `wanted`); an invalid one named by what the user gave,
/// the design's parameters, not the kernel's inputs.
pub(super) fn validated<'a, S: Space>(
    space: &Typed<S>,
    ids: Ids<'_>,
    chunk: &'a Chunk,
    mass_kg: &'a [f64],
    all_valid: bool,
) -> Result<Valid<'a>> {
    let column = |name: &str| chunk.float(name).expect("a design column");
    let batch = MechanismBatch {
        mass_kg,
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
    let invalid = |e: Error| match batch.first_invalid() {
        None => Error::arg("design", ids.get(0), &e.to_string()),
        Some((i, column)) => {
            // name what the user gave: the design's parameters, not the kernel's inputs
            let (t, p) = space.point(ids.get(i));
            let given: Vec<String> = t
                .parameters()
                .iter()
                .map(|&n| match n {
                    "material" => format!("material={}", crate::material::MATERIALS[p.material as usize].name),
                    "rope_material" => format!("rope_material={}", crate::load_path::ROPE_MATERIALS[p.rope_material as usize].name),
                    _ => format!("{n}={}", short(p.get(n).unwrap_or(f64::NAN))),
                })
                .collect();
            let why = format!(
                "the {} spring with {} cannot be evaluated (its {column} is not a finite positive number): \
                 the parameters lie outside what the model computes",
                t.name(),
                given.join(", ")
            );
            Error::arg("design_id", ids.get(i), &why)
        }
    };
    if all_valid {
        Ok(Valid(batch))
    } else {
        batch.validated().map_err(invalid)
    }
}

/// The spring limits of the design evaluated last on a rayon task. A grid's gear-train and
/// reeving dimensions vary fastest, so runs of hundreds of designs share a spring and drum:
/// their limits on the drum (the spring's stress, travel and geometry, a third of a design's
/// evaluation) are worked out once per run and reeved for each design, the same values as
/// [`Design::limits`] afresh.
#[derive(Default)]
struct SpringLimits(Option<(Spring, f64, Limits)>);

impl SpringLimits {
    fn of(&mut self, d: &Design, opts: &DesignOptions) -> Limits {
        let key = (d.spring, d.drivetrain.drum_radius_m);
        if !matches!(&self.0, Some((spring, drum, _)) if (*spring, *drum) == key) {
            self.0 = Some((key.0, key.1, d.spring.limits(key.1, opts)));
        }
        self.0.as_ref().expect("set above").2.reeved(d.drivetrain.rope_parts)
    }
}

/// A number as a user would write it: plain in 1e-3..1e6, else in exponent form.
fn short(x: f64) -> String {
    if x == 0.0 || (1e-3..1e6).contains(&x.abs()) {
        format!("{x}")
    } else {
        format!("{x:e}")
    }
}

/// A design's values of the [`DESIGN_COLUMNS`], in their order.
fn design_values(p: &Params, e: &Evaluated) -> [f64; DESIGN_COLUMNS.len()] {
    std::array::from_fn(|c| (DESIGN_COLUMNS[c].value)(p, e))
}
