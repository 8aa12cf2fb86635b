//! Fatigue of chosen designs over a context's first cycle (the sweep's second pass; one
//! design in detail is design.rs's).

use numpy::{IntoPyArray, PyReadonlyArray1, PyReadonlyArray2, PyUntypedArrayMethods};
use pyo3::prelude::*;
use pyo3::types::PyDict;

use rbla_core::params::{Params, PARAMETERS};
use rbla_core::space::check_level;
use rbla_core::spring::SpringType;
use rbla_core::sweep::fatigue_of;
use rbla_core::design::damage_per_run;

use crate::errors::{argument, detached, Res};
use crate::sweep::Context;

/// Fatigue per run of designs given as spring-type codes and a matrix of parameters (one
/// row per design, columns like PARAMETERS, materials as codes), in parallel.
#[pyfunction]
pub fn fatigue_batch<'py>(
    py: Python<'py>,
    spring_type: PyReadonlyArray1<'py, u8>,
    params: PyReadonlyArray2<'py, f64>,
    context: &Context,
) -> Res<Bound<'py, PyDict>> {
    let p = params.as_array();
    if p.ncols() != PARAMETERS.len() || p.nrows() != spring_type.len() {
        return Err(argument(format!("params: expected {} rows of {} columns", spring_type.len(), PARAMETERS.len())));
    }
    let designs = spring_type
        .as_array()
        .iter()
        .zip(p.rows())
        .enumerate()
        .map(|(i, (&code, row))| {
            let t = *SpringType::ALL
                .get(code as usize)
                .ok_or_else(|| argument(format!("spring_type[{i}]: no type with code {code}")))?;
            let point = Params::from_values(&std::array::from_fn(|j| row[j]));
            // the type's own parameters must lie in their domains (a material code indexes
            // the material table)
            for name in t.parameters() {
                let x = point.get(name).expect("a parameter");
                check_level(name, x).map_err(|e| e.renamed(&format!("params[{i}].{name}")))?;
            }
            Ok((t, point))
        })
        .collect::<Res<Vec<_>>>()?;
    let res = detached(py, |cancel| fatigue_of(&context.0, &designs, cancel))?;
    let col = |i: usize| res.iter().map(|damage| damage.get(i).copied().unwrap_or(f64::NAN)).collect::<Vec<_>>();
    let d = PyDict::new(py);
    d.set_item("body_damage", col(0).into_pyarray(py))?;
    d.set_item("hook_damage", col(1).into_pyarray(py))?;
    d.set_item("damage_per_run", res.iter().map(|damage| damage_per_run(damage)).collect::<Vec<_>>().into_pyarray(py))?;
    Ok(d)
}
