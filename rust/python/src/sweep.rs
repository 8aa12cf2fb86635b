//! Sweeps: the context built once per run (a Python object the chunks reuse), chunks of a
//! grid, a sample or an explicit list of designs as dicts of arrays, and the column table.

use std::collections::HashMap;

use numpy::{IntoPyArray, PyArrayMethods, PyReadonlyArray2};
use pyo3::prelude::*;
use pyo3::types::PyDict;

use rbla_core::context::SweepContext;
use rbla_core::columns::{
    cycle_outcomes, run_columns as core_run_columns, table_columns as core_table_columns, CODE_COLUMNS, CYCLE_COLUMNS,
    DESIGN_COLUMNS, ENGAGEMENT_COLUMNS, FATIGUE_COLUMNS, RUN_COLUMNS,
};
use rbla_core::options::Model;
use rbla_core::sample;
use rbla_core::space::{Grid, Points, Space, Typed};
use rbla_core::sweep::{evaluate, Ids, Wanted};
use rbla_core::error::check_finite;
use rbla_core::{Check, Cycle};

use crate::convert::{self, dict, spring_type, CycleArrays};
use crate::errors::{detached, Res};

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

/// Evaluates designs start..end of a space, GIL released, as a dict of arrays.
fn chunk_dict<'py, S: Space>(
    py: Python<'py>,
    space: &Typed<S>,
    ctx: &Context,
    ids: Ids<'_>,
    columns: Option<Vec<String>>,
    margins: bool,
    feasible_only: bool,
) -> Res<Bound<'py, PyDict>> {
    let wanted = match &columns {
        None => Wanted::all(&ctx.0),
        Some(names) => Wanted::only(&ctx.0, names),
    };
    let wanted = if feasible_only { wanted.feasible_only() } else { wanted };
    let chunk = detached(py, |cancel| evaluate(space, &ctx.0, ids, &wanted, margins, cancel))?;
    let n = chunk.design_id.len();
    // the columns filled (all of them without a selection; an empty chunk has them all)
    let filled = |col: &Vec<f64>| col.len() == n;
    let d = PyDict::new(py);
    d.set_item("design_id", chunk.design_id.into_pyarray(py))?;
    d.set_item("spring_type", chunk.spring_type.into_pyarray(py))?;
    d.set_item("theta_limit", chunk.theta_limit.into_pyarray(py))?;
    d.set_item("material", chunk.material.into_pyarray(py))?;
    d.set_item("n_springs", chunk.n_springs.into_pyarray(py))?;
    for (c, col) in DESIGN_COLUMNS.iter().zip(chunk.floats).filter(|(_, col)| filled(col)) {
        d.set_item(c.name, col.into_pyarray(py))?;
    }
    d.set_item("violations", chunk.violations.into_pyarray(py))?;
    // every cycle's outcomes under their names in the table (the first cycle's array under
    // both of its names, one array)
    let mut arrays: Vec<HashMap<&str, Bound<'py, PyAny>>> = Vec::new();
    for (cols, (n_rb, n_la)) in chunk.outcomes.into_iter().zip(chunk.engagements) {
        let mut c: HashMap<&str, Bound<'py, PyAny>> = CYCLE_COLUMNS
            .iter()
            .zip(cols)
            .filter(|(_, col)| filled(col))
            .map(|(column, col)| (column.name, col.into_pyarray(py).into_any()))
            .collect();
        c.insert(ENGAGEMENT_COLUMNS[0], n_rb.into_pyarray(py).into_any());
        c.insert(ENGAGEMENT_COLUMNS[1], n_la.into_pyarray(py).into_any());
        arrays.push(c);
    }
    let outcomes = PyDict::new(py);
    for (name, k, column) in cycle_outcomes(&ctx.0.cycle_names()) {
        if let Some(a) = arrays.get(k).and_then(|c| c.get(column)) {
            outcomes.set_item(name, a)?;
        }
    }
    d.set_item("outcomes", outcomes)?;
    let run = PyDict::new(py);
    for (c, col) in core_run_columns(&ctx.0.cycle_names()).into_iter().zip(chunk.run).filter(|(_, col)| filled(col)) {
        run.set_item(c.name, col.into_pyarray(py))?;
    }
    d.set_item("run", run)?;
    if margins {
        // a (designs, checks) matrix, checks in CHECKS order
        let flat: Vec<f64> = (0..n).flat_map(|i| chunk.margins.iter().map(move |c| c[i])).collect();
        let m = numpy::PyArray1::from_vec(py, flat).reshape([n, Check::ALL.len()])?;
        d.set_item("margins", m)?;
    }
    Ok(d)
}

fn typed_grid(parts: Vec<(String, Vec<Vec<f64>>)>) -> Res<Typed<Grid>> {
    let parts = parts
        .into_iter()
        .map(|(t, levels)| {
            let t = spring_type(&t)?;
            Ok((t, Grid::new(t, levels)?))
        })
        .collect::<Res<Vec<_>>>()?;
    Ok(Typed::new(parts)?)
}

/// Evaluates designs start..end of a grid: one (spring type, level lists) part per type,
/// level lists in the type's parameter order. `columns`: only these output columns (and
/// the mechanism's); `ids`: these designs instead of start..end; `feasible_only`: the
/// drive cycles run for the feasible designs only, the others' outcome columns NaN and
/// their engagements 0 (for a run that keeps no infeasible row).
#[pyfunction]
#[pyo3(signature = (parts, context, start, end, *, columns=None, ids=None, feasible_only=false))]
#[allow(clippy::too_many_arguments)]
pub fn grid_chunk<'py>(
    py: Python<'py>,
    parts: Vec<(String, Vec<Vec<f64>>)>,
    context: &Context,
    start: u64,
    end: u64,
    columns: Option<Vec<String>>,
    ids: Option<Vec<u64>>,
    feasible_only: bool,
) -> Res<Bound<'py, PyDict>> {
    let which = ids.as_deref().map_or(Ids::Range(start, end), Ids::List);
    chunk_dict(py, &typed_grid(parts)?, context, which, columns, false, feasible_only)
}

/// Evaluates designs start..end of a sample: one (spring type, designs, ranges) part per
/// type, ranges in the type's parameter order; `columns`, `ids` and `feasible_only` as for
/// `grid_chunk`.
#[pyfunction]
#[pyo3(signature = (parts, method, seed, context, start, end, *, columns=None, ids=None, feasible_only=false))]
#[allow(clippy::too_many_arguments)]
pub fn sample_chunk<'py>(
    py: Python<'py>,
    parts: Vec<(String, u64, Vec<Bound<'py, PyAny>>)>,
    method: &str,
    seed: u32,
    context: &Context,
    start: u64,
    end: u64,
    columns: Option<Vec<String>>,
    ids: Option<Vec<u64>>,
    feasible_only: bool,
) -> Res<Bound<'py, PyDict>> {
    let method: sample::Method = method.parse()?;
    let parts = parts
        .into_iter()
        .map(|(t, n, ranges)| {
            let t = spring_type(&t)?;
            let names = t.parameters();
            let ranges = names.iter().zip(&ranges).map(|(d, r)| convert::sample_range(d, r)).collect::<Res<Vec<_>>>()?;
            Ok((t, sample::Sample::new(t, ranges, n, method, seed)?))
        })
        .collect::<Res<Vec<_>>>()?;
    let which = ids.as_deref().map_or(Ids::Range(start, end), Ids::List);
    chunk_dict(py, &Typed::new(parts)?, context, which, columns, false, feasible_only)
}

/// Evaluates given designs: one (spring type, designs matrix) part per type, each row a design's
/// parameters in its type's order (material as an index into the material table); the
/// rows a sweep writes, design_id numbering the designs in the order given, and with
/// `margins` a (designs, checks) matrix of each check's signed margin (≤ 0 passes, −inf
/// where it does not apply); `columns` as for `grid_chunk`.
#[pyfunction]
#[pyo3(signature = (parts, context, *, margins=false, columns=None))]
pub fn designs_chunk<'py>(
    py: Python<'py>,
    parts: Vec<(String, PyReadonlyArray2<'py, f64>)>,
    context: &Context,
    margins: bool,
    columns: Option<Vec<String>>,
) -> Res<Bound<'py, PyDict>> {
    let parts = parts
        .into_iter()
        .map(|(t, designs)| {
            let t = spring_type(&t)?;
            let rows: Vec<Vec<f64>> = designs.as_array().rows().into_iter().map(|r| r.to_vec()).collect();
            Ok((t, Points::new(t, &rows)?))
        })
        .collect::<Res<Vec<_>>>()?;
    let space = Typed::new(parts)?;
    let n = space.size();
    chunk_dict(py, &space, context, Ids::Range(0, n), columns, margins, false)
}

/// Number of designs of each part of a grid; validates the levels.
#[pyfunction]
pub fn grid_size(parts: Vec<(String, Vec<Vec<f64>>)>) -> Res<Vec<u64>> {
    Ok(typed_grid(parts)?.sizes().into_iter().map(|(_, n)| n).collect())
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
