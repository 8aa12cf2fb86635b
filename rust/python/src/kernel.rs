//! The cycle kernel, the launch model and rainflow counting, for arrays from Python.

use std::collections::HashMap;

use numpy::{IntoPyArray, PyArray1, PyReadonlyArray1};
use pyo3::prelude::*;
use pyo3::types::PyDict;

use rbla_core::fatigue::Counted;
use rbla_core::launch::{LaunchResistance, LaunchSetup};
use rbla_core::{kernel, Cycle, MechanismBatch, Outcomes};

use crate::convert::{self, dict, slice};
use crate::errors::{argument, detached, Res};

type Arr<'py> = Bound<'py, PyArray1<f64>>;

/// Parses a cycle CSV text; returns (time_s, speed_mps, grade_rad) arrays.
#[pyfunction]
#[pyo3(signature = (name, text, columns=None))]
pub fn parse_cycle_csv<'py>(
    py: Python<'py>,
    name: &str,
    text: &str,
    columns: Option<Vec<(String, String)>>,
) -> Res<(Arr<'py>, Arr<'py>, Arr<'py>)> {
    let c = detached(py, |_| Cycle::from_csv_columns(name, text, columns.as_deref()))?;
    Ok((c.time_s.into_pyarray(py), c.speed_mps.into_pyarray(py), c.grade_rad.into_pyarray(py)))
}

/// Validates cycle arrays (raises CycleError).
#[pyfunction]
#[pyo3(signature = (name, time_s, speed_mps, grade_rad=None))]
pub fn validate_cycle(
    name: &str,
    time_s: PyReadonlyArray1<'_, f64>,
    speed_mps: PyReadonlyArray1<'_, f64>,
    grade_rad: Option<PyReadonlyArray1<'_, f64>>,
) -> Res<()> {
    let g = match &grade_rad {
        Some(g) => Some(slice("grade_rad", g)?.to_vec()),
        None => None,
    };
    Cycle::new(name, slice("time_s", &time_s)?.to_vec(), slice("speed_mps", &speed_mps)?.to_vec(), g)?;
    Ok(())
}

/// The batched kernel: a drive (`convert::drive`) and a dict of equal-length mechanism
/// arrays (`kernel::MECHANISM_FIELDS`) in, a dict of result arrays out.
#[pyfunction]
pub fn simulate<'py>(
    py: Python<'py>,
    drive: &Bound<'py, PyDict>,
    mechanisms: HashMap<String, PyReadonlyArray1<'py, f64>>,
) -> Res<Bound<'py, PyDict>> {
    let drive = convert::drive(drive)?;
    let columns = convert::mechanism_columns(&mechanisms, "mechanisms", |name, a| Ok(slice(name, a)?.to_vec()))?;
    let batch = MechanismBatch::from_columns(&columns);
    let out = detached(py, |cancel| {
        let mut out = Outcomes::zeros(batch.len());
        let cycle = drive.kernel_cycle()?;
        kernel::simulate_valid(&cycle, &batch.validated()?, drive.wheel_radius_m, drive.policy, out.as_mut(), cancel)?;
        Ok(out)
    })?;
    let d = PyDict::new(py);
    d.set_item("e_rb_j", out.e_rb_j.into_pyarray(py))?;
    d.set_item("e_la_j", out.e_la_j.into_pyarray(py))?;
    d.set_item("theta_end_rad", out.theta_end_rad.into_pyarray(py))?;
    d.set_item("n_rb_engagements", out.n_rb_engagements.into_pyarray(py))?;
    d.set_item("n_la_engagements", out.n_la_engagements.into_pyarray(py))?;
    d.set_item("engage_v2_rb", out.engage_v2_rb.into_pyarray(py))?;
    d.set_item("engage_v2_la", out.engage_v2_la.into_pyarray(py))?;
    Ok(d)
}

/// One mechanism's step-by-step history under a drive (`convert::drive`): its figures
/// (`kernel::MECHANISM_FIELDS`) as a dict of numbers in, a dict of theta_rad, mode,
/// spring_energy_j out.
#[pyfunction]
pub fn trace<'py>(py: Python<'py>, drive: &Bound<'py, PyDict>, mechanism: HashMap<String, f64>) -> Res<Bound<'py, PyDict>> {
    let drive = convert::drive(drive)?;
    let columns = convert::mechanism_columns(&mechanism, "mechanism", |_, &x| Ok(vec![x]))?;
    let mech = MechanismBatch::from_columns(&columns).get(0);
    let tr = detached(py, |_| kernel::trace(&drive.kernel_cycle()?, &mech, drive.wheel_radius_m, drive.policy))?;
    trace_dict(py, tr)
}

/// A trace as a dict of theta_rad, mode, spring_energy_j.
pub fn trace_dict(py: Python<'_>, tr: kernel::Trace) -> Res<Bound<'_, PyDict>> {
    let d = PyDict::new(py);
    d.set_item("theta_rad", tr.theta_rad.into_pyarray(py))?;
    d.set_item("mode", tr.mode.into_pyarray(py))?;
    d.set_item("spring_energy_j", tr.spring_energy_j.into_pyarray(py))?;
    Ok(d)
}

/// Rainflow cycles as a dict of arrays range, mean, count.
pub fn counted_dict<'py>(py: Python<'py>, c: &[Counted]) -> Res<Bound<'py, PyDict>> {
    let col = |f: fn(&Counted) -> f64| c.iter().map(f).collect::<Vec<_>>().into_pyarray(py);
    dict(py, [("range", col(|x| x.range)), ("mean", col(|x| x.mean)), ("count", col(|x| x.count))])
}

/// Rainflow counting (ASTM E1049-85) of a history: arrays range, mean, count.
#[pyfunction]
pub fn rainflow<'py>(py: Python<'py>, series: PyReadonlyArray1<'py, f64>) -> Res<Bound<'py, PyDict>> {
    counted_dict(py, &rbla_core::fatigue::rainflow(slice("series", &series)?))
}

/// Pure launch: closed form, or RK4 with `integrate=True` (docs/model.md section 8).
/// `setup`: the fields of `LaunchSetup` and, for the integration, the resistance
/// (crr, cda_m2, air_density_kgm3, grade_rad: none, in air of 1.2 kg/m³, if not given).
#[pyfunction]
#[pyo3(signature = (setup, *, integrate=false, steps=2000))]
pub fn launch<'py>(py: Python<'py>, setup: HashMap<String, f64>, integrate: bool, steps: usize) -> Res<Bound<'py, PyDict>> {
    const KNOWN: [&str; 11] = ["mass_kg", "wheel_radius_m", "inertia_kgm2", "stiffness_n_per_m", "drum_radius_m", "ratio",
        "deflection_m", "crr", "cda_m2", "air_density_kgm3", "grade_rad"];
    if let Some(k) = setup.keys().find(|k| !KNOWN.contains(&k.as_str())) {
        return Err(argument(format!("setup: unknown key {k:?} (known: {})", KNOWN.join(", "))));
    }
    let get = |k: &str| setup.get(k).copied().ok_or_else(|| argument(format!("setup: missing {k}")));
    let or = |k: &str, default: f64| setup.get(k).copied().unwrap_or(default);
    let s = LaunchSetup {
        mass_kg: get("mass_kg")?,
        wheel_radius_m: get("wheel_radius_m")?,
        inertia_kgm2: get("inertia_kgm2")?,
        stiffness_n_per_m: get("stiffness_n_per_m")?,
        drum_radius_m: get("drum_radius_m")?,
        ratio: get("ratio")?,
        deflection_m: get("deflection_m")?,
    };
    let res = LaunchResistance {
        crr: or("crr", 0.0),
        cda_m2: or("cda_m2", 0.0),
        air_density_kgm3: or("air_density_kgm3", 1.2),
        grade_rad: or("grade_rad", 0.0),
    };
    let r = detached(py, |_| if integrate { s.integrate(&res, steps) } else { s.closed_form() })?;
    dict(py, [
        ("top_speed_mps", r.top_speed_mps),
        ("peak_accel_mps2", r.peak_accel_mps2),
        ("peak_force_n", r.peak_force_n),
        ("distance_m", r.distance_m),
        ("duration_s", r.duration_s),
    ])
}

/// The SIMD lanes the kernel runs on: "avx512", "avx2" or "scalar" (see RBLA_SIMD).
#[pyfunction]
pub fn simd() -> &'static str {
    match kernel::simd() {
        kernel::Simd::Avx512 => "avx512",
        kernel::Simd::Avx2 => "avx2",
        kernel::Simd::Scalar => "scalar",
    }
}
