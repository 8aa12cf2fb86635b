//! The second pass of a chunk: the validated mechanisms over each drive cycle (the kernel,
//! docs/model.md section 4) and the objectives of each design on each cycle and over the
//! run (docs/model.md section 7), as the chunk's cycle and run columns.

use rayon::prelude::*;

use super::{Chunk, Ids, Wanted};
use crate::columns::{cycle_row, run_columns, run_row, CycleRow, ForCycle, RunCycle, RunRow, CYCLE_COLUMNS};
use crate::context::SweepContext;
use crate::error::{Cancel, Error, Result};
use crate::kernel::{braking_work_into, simulate_valid, MechanismBatch, Outcomes, Valid};

/// Designs of the objectives' parallel blocks in [`drive`].
const EVAL_BLOCK: usize = 8192;

/// Designs a task of the braking work takes (a multiple of the kernel's work lanes).
const OFFERED_TASK: usize = 1024;

/// What the drive cycles give a chunk: per cycle the [`CYCLE_COLUMNS`] and the engagements,
/// and the run's columns, in the chunk's rows (NaN where a design was not simulated).
pub(super) struct Driven {
    pub outcomes: Vec<Vec<Vec<f64>>>,
    pub run: Vec<Vec<f64>>,
    pub engagements: Vec<(Vec<u32>, Vec<u32>)>,
}

/// The chunk's `valid` mechanisms over the context's cycles, into the `wanted` columns;
/// `ordered`: a chunk's neighbouring designs are alike (a grid's), else they are gathered in
/// groups of alike designs for the kernel's blocks.
pub(super) fn drive(
    ctx: &SweepContext,
    ids: Ids<'_>,
    wanted: &Wanted,
    chunk: &Chunk,
    valid: Valid<'_>,
    ordered: bool,
    cancel: &Cancel,
) -> Result<Driven> {
    let n = chunk.design_id.len();
    let column = |name: &str| chunk.float(name).expect("a design column");
    let simulated = simulated_rows(chunk, &valid, wanted.feasible_only, ordered);
    let (rbla, j_cs) = (column("rbla_mass_kg"), column("countershaft_inertia_kgm2"));
    let gathered = simulated.as_ref().map(|s| {
        let pick = |c: &[f64]| s.iter().map(|&i| c[i]).collect::<Vec<f64>>();
        (valid.0.columns().map(|(_, c, _)| pick(c)), [rbla, j_cs].map(pick))
    });
    let (valid, rbla, j_cs) = match &gathered {
        None => (valid, rbla, j_cs),
        // gathered from columns that passed validation
        Some((mechanisms, [rbla, j_cs])) => (Valid(MechanismBatch::from_columns(mechanisms)), &rbla[..], &j_cs[..]),
    };
    let batch = &valid.0;
    let for_cycle = |i: usize| ForCycle {
        mass_kg: batch.mass_kg[i],
        inertia_rb: batch.inertia_rb[i],
        rbla_mass_kg: rbla[i],
        countershaft_inertia_kgm2: j_cs[i],
        ratio_rb: batch.ratio_rb[i],
        ratio_la: batch.ratio_la[i],
        rb_efficiency: batch.rb_efficiency[i],
        release_efficiency: batch.release_efficiency[i],
    };
    let offered = offered_work(ctx, batch.len(), &for_cycle);
    let mut outs = Vec::with_capacity(ctx.cycles.len());
    for cyc in &ctx.cycles {
        let mut out = Outcomes::zeros(batch.len());
        simulate_valid(&cyc.kernel, &valid, ctx.vehicle.chassis.wheel_radius_m, ctx.policy, out.as_mut(), cancel).map_err(|e| match e {
            Error::Cancelled => e,
            _ => Error::arg("design", ids.get(0), &e.to_string()),
        })?;
        outs.push(out);
    }
    let (mut outcomes, mut run) = objectives(ctx, wanted, batch.len(), &for_cycle, &outs, &offered);
    let engagements = outs.into_iter().map(|o| (o.n_rb_engagements, o.n_la_engagements));
    let Some(s) = &simulated else {
        return Ok(Driven { outcomes, run, engagements: engagements.collect() });
    };
    // back to every row: NaN, and no engagement, where a design was not simulated
    let spread_all = |cols: &mut Vec<Vec<f64>>, on: &[bool]| {
        for (col, _) in cols.iter_mut().zip(on).filter(|(_, &on)| on) {
            *col = spread_rows(col, s, n, f64::NAN);
        }
    };
    for (cols, on) in outcomes.iter_mut().zip(&wanted.cycles) {
        spread_all(cols, on);
    }
    spread_all(&mut run, &wanted.run);
    let engagements = engagements.map(|(rb, la)| (spread_rows(&rb, s, n, 0), spread_rows(&la, s, n, 0))).collect();
    Ok(Driven { outcomes, run, engagements })
}

/// The rows of a chunk the cycles run: all (None), or the feasible ones alone when only they
/// are kept; a space whose neighbours are not alike (a sample, a list) in groups of alike
/// designs for the kernel's blocks.
fn simulated_rows(chunk: &Chunk, valid: &Valid<'_>, feasible_only: bool, ordered: bool) -> Option<Vec<usize>> {
    let n = chunk.design_id.len();
    let mut simulated: Option<Vec<usize>> = if feasible_only {
        let s: Vec<usize> = (0..n).filter(|&i| chunk.violations[i] == 0).collect();
        (s.len() < n).then_some(s)
    } else {
        None
    };
    if !ordered {
        let mut rows = simulated.take().unwrap_or_else(|| (0..n).collect());
        valid.0.group_alike(&mut rows);
        simulated = Some(rows);
    }
    simulated
}

/// The braking work each cycle offers each of `m` designs, many designs at once.
fn offered_work(ctx: &SweepContext, m: usize, for_cycle: &(impl Fn(usize) -> ForCycle + Sync)) -> Vec<Vec<f64>> {
    let (mass, m_rb): (Vec<f64>, Vec<f64>) = (0..m)
        .map(|i| {
            let d = for_cycle(i);
            (d.mass_kg, d.m_rb(ctx.vehicle.chassis.wheel_radius_m))
        })
        .unzip();
    ctx.cycles
        .iter()
        .map(|cyc| {
            let mut out = vec![0.0; m];
            out.par_chunks_mut(OFFERED_TASK)
                .zip(mass.par_chunks(OFFERED_TASK).zip(m_rb.par_chunks(OFFERED_TASK)))
                .for_each(|(o, (mass, m_rb))| braking_work_into(&cyc.kernel, mass, m_rb, o));
            out
        })
        .collect()
}

/// The wanted cycle and run columns of each of `m` designs from its outcome on each cycle
/// (`outs`) and the braking work offered it, block by block through reused row buffers.
fn objectives(
    ctx: &SweepContext,
    wanted: &Wanted,
    m: usize,
    for_cycle: &(impl Fn(usize) -> ForCycle + Sync),
    outs: &[Outcomes],
    offered: &[Vec<f64>],
) -> (Vec<Vec<Vec<f64>>>, Vec<Vec<f64>>) {
    let runs = run_columns(&ctx.cycle_names());
    let run_cycles = RunCycle::of(&ctx.cycles);
    let columns = |on: &[bool]| on.iter().map(|&on| if on { Vec::with_capacity(m) } else { Vec::new() }).collect::<Vec<Vec<f64>>>();
    let mut outcomes: Vec<Vec<Vec<f64>>> = wanted.cycles.iter().map(|on| columns(on)).collect();
    let mut run = columns(&wanted.run);
    let mut rows: Vec<Vec<CycleRow>> = ctx.cycles.iter().map(|_| Vec::with_capacity(EVAL_BLOCK)).collect();
    let mut run_rows: Vec<RunRow> = Vec::with_capacity(EVAL_BLOCK);
    for b in (0..m).step_by(EVAL_BLOCK) {
        let e = (b + EVAL_BLOCK).min(m);
        for (k, cyc) in ctx.cycles.iter().enumerate() {
            let out = &outs[k];
            (b..e).into_par_iter().map(|i| cycle_row(&ctx.vehicle, cyc, &for_cycle(i), &out.get(i), offered[k][i])).collect_into_vec(&mut rows[k]);
            let block = &rows[k];
            let on = &wanted.cycles[k];
            outcomes[k]
                .par_iter_mut()
                .zip(CYCLE_COLUMNS.par_iter())
                .zip(on.par_iter())
                .filter(|(_, &on)| on)
                .for_each(|((col, c), _)| col.extend(block.iter().map(c.value)));
        }
        if wanted.run.iter().any(|&on| on) {
            (0..e - b)
                .into_par_iter()
                .map_init(Vec::new, |design, j| {
                    design.clear();
                    design.extend(rows.iter().map(|r| r[j]));
                    run_row(&run_cycles, design)
                })
                .collect_into_vec(&mut run_rows);
            run.par_iter_mut()
                .zip(runs.par_iter())
                .zip(wanted.run.par_iter())
                .filter(|(_, &on)| on)
                .for_each(|((col, c), _)| col.extend(run_rows.iter().map(c.value)));
        }
    }
    (outcomes, run)
}

/// `values` of rows `at` (each at most once, in any order) of `n` rows, `fill` in the others.
fn spread_rows<T: Copy>(values: &[T], at: &[usize], n: usize, fill: T) -> Vec<T> {
    let mut out = vec![fill; n];
    for (&i, &v) in at.iter().zip(values) {
        out[i] = v;
    }
    out
}
