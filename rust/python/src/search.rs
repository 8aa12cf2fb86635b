//! The optimiser's work per generation: its batches of designs evaluated, and the ranking
//! and breeding (rbla_core::pareto, rbla_core::nsga2), arrays in, arrays out, each argument
//! checked and named.

use std::collections::HashMap;
use std::mem::take;

use numpy::{IntoPyArray, PyArray1, PyArray2, PyArrayMethods, PyReadonlyArray1, PyReadonlyArray2, PyUntypedArrayMethods};
use pyo3::prelude::*;
use pyo3::types::PyDict;

use rbla_core::columns::{table as layout, Source};
use rbla_core::nsga2::{self, Variation};
use rbla_core::pareto;
use rbla_core::sweep::Ids;
use rbla_core::Check;

use crate::errors::{argument, Res};
use crate::space::points;
use crate::sweep::{evaluated, Context};

/// The optimiser's evaluation of given designs (one (spring type, designs matrix) part per
/// type, each row a design's parameters in its type's order, material as an index into
/// the material table): a dict of "values" (designs, objectives) of the table's columns
/// named `objectives`, "violations" (the failing checks' bits) and "margins" (designs,
/// checks): each check's signed margin (≤ 0 passes, −inf where it does not apply), in
/// CHECKS order.
#[pyfunction]
pub fn search_batch<'py>(
    py: Python<'py>,
    parts: Vec<(String, PyReadonlyArray2<'py, f64>)>,
    context: &Context,
    objectives: Vec<String>,
) -> Res<Bound<'py, PyDict>> {
    let space = points(parts)?;
    let mut chunk = evaluated(py, &space, context, Ids::Range(0, space.size()), Some(&objectives), true, false)?;
    let n = chunk.design_id.len();
    let sources: HashMap<String, Source> =
        layout(&context.0.cycle_names(), context.0.model).into_iter().map(|c| (c.name, c.source)).collect();
    let mut values = vec![0.0; n * objectives.len()];
    for (j, name) in objectives.iter().enumerate() {
        // read, not moved: two names may be one column (the first cycle's, plain and NAME_CYCLE)
        let column: Option<&[f64]> = match sources.get(name) {
            Some(Source::Design(i)) => Some(&chunk.floats[*i]),
            Some(Source::Cycle(k, i)) => Some(&chunk.outcomes[*k][*i]),
            Some(Source::Run(i)) => Some(&chunk.run[*i]),
            _ => None,
        };
        let column = column
            .filter(|c| c.len() == n)
            .ok_or_else(|| argument(format!("objectives: {name:?} is not a computed number column of the table")))?;
        for (i, &x) in column.iter().enumerate() {
            values[i * objectives.len() + j] = x;
        }
    }
    let d = PyDict::new(py);
    d.set_item("values", numpy::PyArray1::from_vec(py, values).reshape([n, objectives.len()])?)?;
    d.set_item("violations", take(&mut chunk.violations).into_pyarray(py))?;
    // a (designs, checks) matrix, checks in CHECKS order
    let flat: Vec<f64> = (0..n).flat_map(|i| chunk.margins.iter().map(move |c| c[i])).collect();
    d.set_item("margins", numpy::PyArray1::from_vec(py, flat).reshape([n, Check::ALL.len()])?)?;
    Ok(d)
}

/// A matrix's rows (row-major) and width, every value a number.
fn rows(name: &str, a: &PyReadonlyArray2<'_, f64>) -> Res<(Vec<f64>, usize)> {
    let values: Vec<f64> = a.as_array().iter().copied().collect();
    if let Some(i) = values.iter().position(|x| x.is_nan()) {
        return Err(argument(format!("{name}: row {} holds NaN", i / a.shape()[1].max(1))));
    }
    Ok((values, a.shape()[1]))
}

/// Front numbers given as int64, checked against the rows they belong to.
fn ranks(rank: &PyReadonlyArray1<'_, i64>, n: usize) -> Res<Vec<u32>> {
    if rank.len() != n {
        return Err(argument(format!("rank: {} values for {n} points", rank.len())));
    }
    rank.as_array()
        .iter()
        .enumerate()
        .map(|(i, &r)| u32::try_from(r).map_err(|_| argument(format!("rank[{i}]: {r} is not a front number"))))
        .collect()
}

/// NSGA-II's crowding distance of each row of `f` (n, k) within its front `rank` (n).
#[pyfunction]
pub fn crowding<'py>(
    py: Python<'py>,
    f: PyReadonlyArray2<'py, f64>,
    rank: PyReadonlyArray1<'py, i64>,
) -> Res<Bound<'py, PyArray1<f64>>> {
    let rank = ranks(&rank, f.shape()[0])?;
    let (values, k) = rows("f", &f)?;
    Ok(py.detach(|| pareto::crowding(&values, k, &rank)).into_pyarray(py))
}

/// The front of each row of `f` (n, k), objectives minimised: 0 for the non-dominated, and
/// so on; -1 beyond the first `max_fronts` fronts.
#[pyfunction]
#[pyo3(signature = (f, max_fronts=None))]
pub fn fronts<'py>(
    py: Python<'py>,
    f: PyReadonlyArray2<'py, f64>,
    max_fronts: Option<usize>,
) -> Res<Bound<'py, PyArray1<i64>>> {
    let (values, k) = rows("f", &f)?;
    if k == 0 {
        return Err(argument("f: no objectives (0 columns)"));
    }
    let r = py.detach(|| pareto::fronts(&values, k, max_fronts.unwrap_or(usize::MAX)));
    Ok(r.into_iter().map(|r| if r == u32::MAX { -1 } else { i64::from(r) }).collect::<Vec<_>>().into_pyarray(py))
}

/// NSGA-II's survivors of the rows of `f` (n, k) with total violations `cv` (n): their
/// indices (best first), fronts and crowding distances.
#[pyfunction]
pub fn nsga2_survive<'py>(
    py: Python<'py>,
    f: PyReadonlyArray2<'py, f64>,
    cv: PyReadonlyArray1<'py, f64>,
    size: usize,
) -> Res<(Bound<'py, PyArray1<i64>>, Bound<'py, PyArray1<i64>>, Bound<'py, PyArray1<f64>>)> {
    let (values, k) = rows("f", &f)?;
    let cv = cv.as_array().to_vec();
    if cv.len() != f.shape()[0] || k == 0 {
        return Err(argument(format!("cv: {} values for {} rows of {k} objectives", cv.len(), f.shape()[0])));
    }
    if let Some(i) = cv.iter().position(|x| x.is_nan()) {
        return Err(argument(format!("cv[{i}]: NaN")));
    }
    let s = py.detach(|| nsga2::survive(&values, k, &cv, size));
    Ok((
        s.index.iter().map(|&i| i as i64).collect::<Vec<_>>().into_pyarray(py),
        s.rank.iter().map(|&r| i64::from(r)).collect::<Vec<_>>().into_pyarray(py),
        s.crowding.into_pyarray(py),
    ))
}

/// `n` children (n, d) of the population `x` (m, d) in [0, 1] with its fronts and crowding
/// distances, from `seed`: binary tournament, SBX, polynomial mutation (pymoo's defaults).
#[pyfunction]
pub fn nsga2_offspring<'py>(
    py: Python<'py>,
    x: PyReadonlyArray2<'py, f64>,
    rank: PyReadonlyArray1<'py, i64>,
    crowding: PyReadonlyArray1<'py, f64>,
    n: usize,
    seed: u64,
) -> Res<Bound<'py, PyArray2<f64>>> {
    let (values, d) = rows("x", &x)?;
    let m = x.shape()[0];
    if m == 0 || d == 0 {
        return Err(argument(format!("x: a population of {m} rows of {d} variables has no parents")));
    }
    if let Some(i) = values.iter().position(|v| !(0.0..=1.0).contains(v)) {
        return Err(argument(format!("x: row {} is outside the unit cube ({})", i / d, values[i])));
    }
    let rank = ranks(&rank, m)?;
    let crowd = crowding.as_array().to_vec();
    if crowd.len() != m {
        return Err(argument(format!("crowding: {} values for {m} points", crowd.len())));
    }
    let children = py.detach(|| nsga2::offspring(&values, d, &rank, &crowd, n, seed, &Variation::default()));
    Ok(numpy::ndarray::Array2::from_shape_vec((n, d), children).expect("n rows of d").into_pyarray(py))
}
