//! Sweeps: the context built once per run (a Python object the chunks reuse), the
//! evaluation of a space's designs (whose chunks space.rs hands out as the run's table and
//! search.rs reads as the optimiser's batches), and the column table.

use pyo3::prelude::*;
use pyo3::types::PyDict;

use rbla_core::context::SweepContext;
use rbla_core::columns::{
    run_columns as core_run_columns, table as layout, table_columns as core_table_columns, CODE_COLUMNS,
    CYCLE_COLUMNS, DESIGN_COLUMNS, FATIGUE_COLUMNS, RUN_COLUMNS,
};
use rbla_core::options::Model;
use rbla_core::space::{Space, Typed};
use rbla_core::sweep::{evaluate, Chunk, Ids, Wanted};
use rbla_core::error::check_finite;
use rbla_core::Cycle;

use crate::convert::{self, dict, CycleArrays};
use crate::errors::{detached, Res};
use crate::table::{table, Table};

/// What every chunk of a run shares, prepared once: the vehicle, the model's options, each
/// cycle ready for the kernel (with the base vehicle's fuel under the physical model).
/// `model` is "thesis" (no road load, lossless, the thesis metric) or "physical" (the
/// vehicle's road load, mesh and lock-up losses, the fuel model). `limits`: (name, values)
/// pairs of the space's limits (`LIMIT_NAMES`; the thesis' without them).
#[pyclass(frozen, name = "SweepContext", module = "rbla_sweep._core")]
pub struct Context(pub SweepContext);

#[pymethods]
impl Context {
    #[new]
    #[pyo3(signature = (vehicle, cycles, *, model="thesis", policy="lockup", stress_model="material", safety_factor=1.0, travel_m=None, limits=None))]
    #[allow(clippy::too_many_arguments)]
    fn new(
        py: Python<'_>,
        vehicle: &Bound<'_, PyDict>,
        cycles: Vec<CycleArrays<'_>>,
        model: &str,
        policy: &str,
        stress_model: &str,
        safety_factor: f64,
        travel_m: Option<f64>,
        limits: Option<Vec<(String, Vec<f64>)>>,
    ) -> Res<Self> {
        if let Some(x) = travel_m {
            check_finite("travel_m", x, true)?;
        }
        let v = convert::vehicle(vehicle)?;
        let model: Model = model.parse()?;
        let (policy, stress_model) = (policy.parse()?, stress_model.parse()?);
        let cycles = cycles.iter().map(convert::cycle).collect::<Res<Vec<Cycle>>>()?;
        let mut ctx = detached(py, |_| SweepContext::new(v, model, stress_model, safety_factor, &cycles, policy))?;
        ctx.options.travel_m = travel_m;
        for (name, values) in limits.unwrap_or_default() {
            ctx.options.set_limit(&name, &values)?;
        }
        Ok(Context(ctx))
    }

    /// The names of the context's cycles, in order.
    #[getter]
    fn cycles(&self) -> Vec<String> {
        self.0.cycles.iter().map(|c| c.name.clone()).collect()
    }

    /// "thesis" or "physical".
    #[getter]
    fn model(&self) -> &'static str {
        self.0.model.name()
    }
}

/// Evaluates designs of a space, GIL released, into the `columns` wanted (every one by
/// default), with each check's margin if `margins`.
pub fn evaluated<S: Space>(
    py: Python<'_>,
    space: &Typed<S>,
    ctx: &Context,
    ids: Ids<'_>,
    columns: Option<&[String]>,
    margins: bool,
    feasible_only: bool,
) -> Res<Chunk> {
    let wanted = match columns {
        None => Wanted::all(&ctx.0),
        Some(names) => Wanted::only(&ctx.0, names),
    };
    let wanted = if feasible_only { wanted.feasible_only() } else { wanted };
    let wanted = if margins { wanted.with_margins() } else { wanted };
    Ok(detached(py, |cancel| evaluate(space, &ctx.0, ids, &wanted, cancel))?)
}

/// A table of no rows with every column of a run of `model` over the cycles named.
#[pyfunction]
pub fn empty_table(cycles: Vec<String>, model: &str) -> Res<Table> {
    let names: Vec<&str> = cycles.iter().map(String::as_str).collect();
    table(Chunk::empty(&names), &names, model.parse()?, None)
}

/// The columns of the table of a run of `model` over the cycles named that are never null.
#[pyfunction]
pub fn required_columns(cycles: Vec<String>, model: &str) -> Res<Vec<String>> {
    let names: Vec<&str> = cycles.iter().map(String::as_str).collect();
    Ok(layout(&names, model.parse()?).into_iter().filter(|c| !c.nullable).map(|c| c.name).collect())
}

/// The run columns of a run over the cycles named (EPA combined, worst cycle).
#[pyfunction]
pub fn run_columns(cycles: Vec<String>) -> Vec<&'static str> {
    let names: Vec<&str> = cycles.iter().map(String::as_str).collect();
    core_run_columns(&names).iter().map(|c| c.name).collect()
}

/// Every column of the table of a run over the cycles named, in its order.
#[pyfunction]
pub fn table_columns(cycles: Vec<String>) -> Vec<String> {
    let names: Vec<&str> = cycles.iter().map(String::as_str).collect();
    core_table_columns(&names)
}

/// Every output column the core defines, as dicts of name, unit, meaning, kind ("code",
/// "design", "cycle", "run" or "fatigue"), physical_only (null under the thesis model) and
/// saving (a saving against the base vehicle: ≤ 0 is worse than no RBLA).
#[pyfunction]
pub fn column_table(py: Python<'_>) -> Res<Vec<Bound<'_, PyDict>>> {
    let row = |name: &'static str, unit: &'static str, meaning: &'static str, kind: &'static str, (physical, saving)| {
        let d = dict(py, [("name", name), ("unit", unit), ("meaning", meaning), ("kind", kind)])?;
        d.set_item("physical_only", physical)?;
        d.set_item("saving", saving)?;
        Res::Ok(d)
    };
    let mut out = Vec::new();
    for c in &CODE_COLUMNS {
        out.push(row(c.name, c.unit, c.meaning, "code", (false, false))?);
    }
    for c in &DESIGN_COLUMNS {
        out.push(row(c.name, c.unit, c.meaning, "design", (c.physical_only, c.saving))?);
    }
    for c in &CYCLE_COLUMNS {
        out.push(row(c.name, c.unit, c.meaning, "cycle", (c.physical_only, c.saving))?);
    }
    for c in &RUN_COLUMNS {
        out.push(row(c.name, c.unit, c.meaning, "run", (c.physical_only, c.saving))?);
    }
    for c in &FATIGUE_COLUMNS {
        out.push(row(c.name, c.unit, c.meaning, "fatigue", (false, false))?);
    }
    Ok(out)
}
