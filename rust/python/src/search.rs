//! The optimiser's bookkeeping that runs per generation (rbla_core::pareto).

use numpy::{IntoPyArray, PyArray1, PyReadonlyArray1, PyReadonlyArray2, PyUntypedArrayMethods};
use pyo3::prelude::*;

use crate::errors::{argument, detached, Res};

/// NSGA-II's crowding distance of each row of `f` (n, k) within its front `rank` (n).
#[pyfunction]
pub fn crowding<'py>(
    py: Python<'py>,
    f: PyReadonlyArray2<'py, f64>,
    rank: PyReadonlyArray1<'py, i64>,
) -> Res<Bound<'py, PyArray1<f64>>> {
    let (n, k) = (f.shape()[0], f.shape()[1]);
    if rank.len() != n {
        return Err(argument(format!("rank: {} values for {n} points", rank.len())));
    }
    let rank: Vec<u32> = rank
        .as_array()
        .iter()
        .enumerate()
        .map(|(i, &r)| u32::try_from(r).map_err(|_| argument(format!("rank[{i}]: {r} is not a front number"))))
        .collect::<Res<_>>()?;
    let values: Vec<f64> = f.as_array().iter().copied().collect(); // row-major
    Ok(detached(py, |_| Ok(rbla_core::pareto::crowding(&values, k, &rank)))?.into_pyarray(py))
}
