//! The thin PyO3 binding of rbla-core: converts arguments, releases the GIL around the
//! work, maps the core's errors to a small exception hierarchy. No physics here.

use numpy::{IntoPyArray, PyArray1, PyReadonlyArray1};
use pyo3::create_exception;
use pyo3::exceptions::PyValueError;
use pyo3::prelude::*;
use pyo3::types::PyDict;

use rbla_core::design::{violation_names, Design, DesignOptions, ThetaLimit, CHECKS};
use rbla_core::launch::{LaunchResistance, LaunchResult, LaunchSetup};
use rbla_core::material::{Material, StressModel, MATERIALS};
use rbla_core::mechanism::Drivetrain;
use rbla_core::spring::ExtensionSpring;
use rbla_core::sweep::Space as _;
use rbla_core::{kernel, sample, sweep, Cycle, Error, KernelCycle, MechanismBatch, Policy, RoadLoad, Vehicle};

create_exception!(_core, RblaError, PyValueError, "Base class of rbla_sweep's errors (a ValueError).");
create_exception!(_core, ArgumentError, RblaError, "An argument outside its domain; the message names it.");
create_exception!(_core, CycleError, RblaError, "A drive cycle that breaks the cycle rules; the message names the row.");

fn to_py(e: Error) -> PyErr {
    match e {
        Error::InvalidCycle { .. } => CycleError::new_err(e.to_string()),
        Error::InvalidArgument { .. } | Error::LengthMismatch { .. } => {
            ArgumentError::new_err(e.to_string())
        }
    }
}

/// Runs core work with the GIL released and maps its error: the one place long work
/// crosses the boundary.
fn detached<T: Send>(py: Python<'_>, f: impl Send + FnOnce() -> rbla_core::Result<T>) -> PyResult<T> {
    py.detach(f).map_err(to_py)
}

fn slice<'a>(name: &str, a: &'a PyReadonlyArray1<'_, f64>) -> PyResult<&'a [f64]> {
    a.as_slice()
        .map_err(|_| ArgumentError::new_err(format!("{name}: array must be C-contiguous")))
}

fn kernel_cycle(
    name: &str,
    time_s: &[f64],
    speed_mps: &[f64],
    grade_rad: Option<&[f64]>,
    road_load: Option<(f64, f64, f64)>,
) -> rbla_core::Result<KernelCycle> {
    let c = Cycle::new(name, time_s.to_vec(), speed_mps.to_vec(), grade_rad.map(|g| g.to_vec()))?;
    KernelCycle::new(
        &c.steps(),
        road_load.map(|(crr, cda_m2, air_density_kgm3)| RoadLoad {
            crr,
            cda_m2,
            air_density_kgm3,
        }),
    )
}

/// Parses a cycle CSV text; returns (time_s, speed_mps, grade_rad) arrays.
#[pyfunction]
fn parse_cycle_csv<'py>(
    py: Python<'py>,
    name: &str,
    text: &str,
) -> PyResult<(Bound<'py, PyArray1<f64>>, Bound<'py, PyArray1<f64>>, Bound<'py, PyArray1<f64>>)> {
    let c = detached(py, || Cycle::from_csv_str(name, text))?;
    Ok((
        c.time_s.into_pyarray(py),
        c.speed_mps.into_pyarray(py),
        c.grade_rad.into_pyarray(py),
    ))
}

/// Validates cycle arrays (raises CycleError).
#[pyfunction]
#[pyo3(signature = (name, time_s, speed_mps, grade_rad=None))]
fn validate_cycle(
    name: &str,
    time_s: PyReadonlyArray1<'_, f64>,
    speed_mps: PyReadonlyArray1<'_, f64>,
    grade_rad: Option<PyReadonlyArray1<'_, f64>>,
) -> PyResult<()> {
    let g = match &grade_rad {
        Some(g) => Some(slice("grade_rad", g)?.to_vec()),
        None => None,
    };
    Cycle::new(name, slice("time_s", &time_s)?.to_vec(), slice("speed_mps", &speed_mps)?.to_vec(), g)
        .map(|_| ())
        .map_err(to_py)
}

/// The batched kernel: equal-length mechanism arrays in, a dict of result arrays out.
#[pyfunction]
#[pyo3(signature = (name, time_s, speed_mps, grade_rad, *, wheel_radius_m, mass_kg, kappa,
    theta_max, ratio_rb, ratio_la, inertia_rb, inertia_la, policy, road_load=None))]
#[allow(clippy::too_many_arguments)]
fn simulate<'py>(
    py: Python<'py>,
    name: &str,
    time_s: PyReadonlyArray1<'py, f64>,
    speed_mps: PyReadonlyArray1<'py, f64>,
    grade_rad: PyReadonlyArray1<'py, f64>,
    wheel_radius_m: f64,
    mass_kg: PyReadonlyArray1<'py, f64>,
    kappa: PyReadonlyArray1<'py, f64>,
    theta_max: PyReadonlyArray1<'py, f64>,
    ratio_rb: PyReadonlyArray1<'py, f64>,
    ratio_la: PyReadonlyArray1<'py, f64>,
    inertia_rb: PyReadonlyArray1<'py, f64>,
    inertia_la: PyReadonlyArray1<'py, f64>,
    policy: &str,
    road_load: Option<(f64, f64, f64)>,
) -> PyResult<Bound<'py, PyDict>> {
    let policy: Policy = policy.parse().map_err(to_py)?;
    let (t, v, g) = (slice("time_s", &time_s)?, slice("speed_mps", &speed_mps)?, slice("grade_rad", &grade_rad)?);
    let batch = MechanismBatch {
        mass_kg: slice("mass_kg", &mass_kg)?,
        kappa: slice("kappa", &kappa)?,
        theta_max: slice("theta_max", &theta_max)?,
        ratio_rb: slice("ratio_rb", &ratio_rb)?,
        ratio_la: slice("ratio_la", &ratio_la)?,
        inertia_rb: slice("inertia_rb", &inertia_rb)?,
        inertia_la: slice("inertia_la", &inertia_la)?,
    };
    let out = detached(py, || {
        let cyc = kernel_cycle(name, t, v, Some(g), road_load)?;
        kernel::simulate(&cyc, &batch, wheel_radius_m, policy)
    })?;
    let d = PyDict::new(py);
    d.set_item("e_rb_j", out.e_rb_j.into_pyarray(py))?;
    d.set_item("e_la_j", out.e_la_j.into_pyarray(py))?;
    d.set_item("theta_end_rad", out.theta_end_rad.into_pyarray(py))?;
    d.set_item("n_rb_engagements", out.n_rb_engagements.into_pyarray(py))?;
    d.set_item("n_la_engagements", out.n_la_engagements.into_pyarray(py))?;
    Ok(d)
}

/// One mechanism's step-by-step history: dict of theta_rad, mode, spring_energy_j.
#[pyfunction]
#[pyo3(signature = (name, time_s, speed_mps, grade_rad, *, wheel_radius_m, mass_kg, kappa,
    theta_max, ratio_rb, ratio_la, inertia_rb, inertia_la, policy, road_load=None))]
#[allow(clippy::too_many_arguments)]
fn trace<'py>(
    py: Python<'py>,
    name: &str,
    time_s: PyReadonlyArray1<'py, f64>,
    speed_mps: PyReadonlyArray1<'py, f64>,
    grade_rad: PyReadonlyArray1<'py, f64>,
    wheel_radius_m: f64,
    mass_kg: f64,
    kappa: f64,
    theta_max: f64,
    ratio_rb: f64,
    ratio_la: f64,
    inertia_rb: f64,
    inertia_la: f64,
    policy: &str,
    road_load: Option<(f64, f64, f64)>,
) -> PyResult<Bound<'py, PyDict>> {
    let policy: Policy = policy.parse().map_err(to_py)?;
    let (t, v, g) = (slice("time_s", &time_s)?, slice("speed_mps", &speed_mps)?, slice("grade_rad", &grade_rad)?);
    let mech = kernel::Mechanism { mass_kg, kappa, theta_max, ratio_rb, ratio_la, inertia_rb, inertia_la };
    let tr = detached(py, || {
        let cyc = kernel_cycle(name, t, v, Some(g), road_load)?;
        kernel::trace(&cyc, &mech, wheel_radius_m, policy)
    })?;
    let d = PyDict::new(py);
    d.set_item("theta_rad", tr.theta_rad.into_pyarray(py))?;
    d.set_item("mode", tr.mode.into_pyarray(py))?;
    d.set_item("spring_energy_j", tr.spring_energy_j.into_pyarray(py))?;
    Ok(d)
}

fn launch_dict<'py>(py: Python<'py>, r: LaunchResult) -> PyResult<Bound<'py, PyDict>> {
    let d = PyDict::new(py);
    d.set_item("top_speed_mps", r.top_speed_mps)?;
    d.set_item("peak_accel_mps2", r.peak_accel_mps2)?;
    d.set_item("peak_force_n", r.peak_force_n)?;
    d.set_item("distance_m", r.distance_m)?;
    d.set_item("duration_s", r.duration_s)?;
    Ok(d)
}

/// Pure launch: closed form, or RK4 with `integrate=True` (MODEL.md section 8).
#[pyfunction]
#[pyo3(signature = (*, mass_kg, wheel_radius_m, inertia_kgm2, stiffness_n_per_m, drum_radius_m,
    ratio, deflection_m, integrate=false, crr=0.0, cda_m2=0.0, air_density_kgm3=1.2,
    grade_rad=0.0, steps=2000))]
#[allow(clippy::too_many_arguments)]
fn launch<'py>(
    py: Python<'py>,
    mass_kg: f64,
    wheel_radius_m: f64,
    inertia_kgm2: f64,
    stiffness_n_per_m: f64,
    drum_radius_m: f64,
    ratio: f64,
    deflection_m: f64,
    integrate: bool,
    crr: f64,
    cda_m2: f64,
    air_density_kgm3: f64,
    grade_rad: f64,
    steps: usize,
) -> PyResult<Bound<'py, PyDict>> {
    let s = LaunchSetup { mass_kg, wheel_radius_m, inertia_kgm2, stiffness_n_per_m, drum_radius_m, ratio, deflection_m };
    let res = LaunchResistance { crr, cda_m2, air_density_kgm3, grade_rad };
    let r = detached(py, || if integrate { s.integrate(&res, steps) } else { s.closed_form() })?;
    launch_dict(py, r)
}

fn vehicle_from(d: &Bound<'_, PyDict>) -> PyResult<Vehicle> {
    let get = |k: &str| -> PyResult<f64> {
        d.get_item(k)?
            .ok_or_else(|| ArgumentError::new_err(format!("vehicle: missing key {k}")))?
            .extract::<f64>()
            .map_err(|_| ArgumentError::new_err(format!("vehicle.{k}: must be a number")))
    };
    let v = Vehicle {
        name: match d.get_item("name")? {
            Some(n) => n.extract()?,
            None => "custom".into(),
        },
        mass_kg: get("mass_kg")?,
        wheel_radius_m: get("wheel_radius_m")?,
        wheel_inertia_kgm2: get("wheel_inertia_kgm2")?,
        base_mpg: get("base_mpg")?,
        mpg_penalty_per_lb: get("mpg_penalty_per_lb")?,
    };
    v.validate().map_err(to_py)?;
    Ok(v)
}

/// A vehicle preset as a dict.
#[pyfunction]
fn vehicle_preset<'py>(py: Python<'py>, name: &str) -> PyResult<Bound<'py, PyDict>> {
    let v = Vehicle::preset(name).map_err(to_py)?;
    let d = PyDict::new(py);
    d.set_item("name", v.name)?;
    d.set_item("mass_kg", v.mass_kg)?;
    d.set_item("wheel_radius_m", v.wheel_radius_m)?;
    d.set_item("wheel_inertia_kgm2", v.wheel_inertia_kgm2)?;
    d.set_item("base_mpg", v.base_mpg)?;
    d.set_item("mpg_penalty_per_lb", v.mpg_penalty_per_lb)?;
    Ok(d)
}

#[pyfunction]
fn vehicle_presets() -> Vec<String> {
    Vehicle::presets().into_iter().map(|v| v.name).collect()
}

#[pyfunction]
fn materials() -> Vec<&'static str> {
    MATERIALS.iter().map(|m| m.name).collect()
}

/// Evaluates one extension-spring design: its mechanism, masses, stress and checks.
#[pyfunction]
#[pyo3(signature = (*, vehicle, wire_d_m, coil_d_m, active_coils, material, n_springs,
    drum_radius_m, ratio_rb, ratio_la, axle_gear_rb_m, axle_gear_la_m, stress_model="thesis"))]
#[allow(clippy::too_many_arguments)]
fn evaluate_extension<'py>(
    py: Python<'py>,
    vehicle: &Bound<'py, PyDict>,
    wire_d_m: f64,
    coil_d_m: f64,
    active_coils: f64,
    material: &str,
    n_springs: u32,
    drum_radius_m: f64,
    ratio_rb: f64,
    ratio_la: f64,
    axle_gear_rb_m: f64,
    axle_gear_la_m: f64,
    stress_model: &str,
) -> PyResult<Bound<'py, PyDict>> {
    let v = vehicle_from(vehicle)?;
    let positive = [
        ("wire_d_m", wire_d_m),
        ("coil_d_m", coil_d_m),
        ("active_coils", active_coils),
        ("drum_radius_m", drum_radius_m),
        ("ratio_rb", ratio_rb),
        ("ratio_la", ratio_la),
        ("axle_gear_rb_m", axle_gear_rb_m),
        ("axle_gear_la_m", axle_gear_la_m),
    ];
    for (n, x) in positive {
        rbla_core::error::check_finite(n, x, true).map_err(to_py)?;
    }
    if n_springs == 0 {
        return Err(ArgumentError::new_err("n_springs: must be >= 1 (got 0)"));
    }
    if coil_d_m <= wire_d_m {
        return Err(ArgumentError::new_err(format!(
            "coil_d_m: mean coil diameter must exceed the wire diameter {wire_d_m} (got {coil_d_m})"
        )));
    }
    let opts = DesignOptions { stress_model: stress_model.parse::<StressModel>().map_err(to_py)?, ..Default::default() };
    let design = Design {
        spring: ExtensionSpring { wire_d_m, coil_d_m, active_coils, material: Material::by_name(material).map_err(to_py)? },
        n_springs,
        drivetrain: Drivetrain { ratio_rb, ratio_la, axle_gear_rb_m, axle_gear_la_m, drum_radius_m },
    };
    let e = design.evaluate(&v, &opts);
    let d = PyDict::new(py);
    let m = e.mechanism;
    for (k, x) in [
        ("mass_kg", m.mass_kg),
        ("kappa", m.kappa),
        ("theta_max", m.theta_max),
        ("ratio_rb", m.ratio_rb),
        ("ratio_la", m.ratio_la),
        ("inertia_rb", m.inertia_rb),
        ("inertia_la", m.inertia_la),
        ("spring_rate_n_per_m", e.spring_rate_n_per_m),
        ("travel_m", e.travel_m),
        ("spring_mass_kg", e.spring_mass_kg),
        ("rbla_mass_kg", e.rbla_mass_kg),
        ("peak_stress_pa", e.peak_stress_pa),
        ("allowable_stress_pa", e.allowable_stress_pa),
        ("spring_length_m", e.spring_length_m),
        ("spring_index", e.spring_index),
        ("peak_accel_rb_mps2", e.peak_accel_rb_mps2),
        ("peak_accel_la_mps2", e.peak_accel_la_mps2),
    ] {
        d.set_item(k, x)?;
    }
    let limit = match e.theta_limit {
        ThetaLimit::Stress => "stress",
        ThetaLimit::Travel => "travel",
        ThetaLimit::Length => "length",
    };
    d.set_item("theta_limit", limit)?;
    d.set_item("feasible", e.violations == 0)?;
    d.set_item("violations", violation_names(e.violations))?;
    Ok(d)
}

/// The thesis fuel-economy metric (eqs. 5.5–5.6), mpg.
#[pyfunction]
fn thesis_mpg(vehicle: &Bound<'_, PyDict>, e_la_j: f64, e_r_j: f64, rbla_mass_kg: f64) -> PyResult<f64> {
    Ok(vehicle_from(vehicle)?.thesis_mpg(e_la_j, e_r_j, rbla_mass_kg))
}

/// What every sweep chunk shares: vehicle, model options, the prepared cycle.
fn sweep_context(
    vehicle: &Bound<'_, PyDict>,
    cycle: (&str, &[f64], &[f64], &[f64]),
    policy: &str,
    stress_model: &str,
) -> PyResult<sweep::SweepContext> {
    let veh = vehicle_from(vehicle)?;
    let (name, t, v, g) = cycle;
    let c = Cycle::new(name, t.to_vec(), v.to_vec(), Some(g.to_vec())).map_err(to_py)?;
    let e_r_j = veh.mass_kg * c.positive_ke_per_kg();
    Ok(sweep::SweepContext {
        vehicle: veh,
        options: DesignOptions { stress_model: stress_model.parse().map_err(to_py)?, ..Default::default() },
        cycle: KernelCycle::new(&c.steps(), None).map_err(to_py)?,
        policy: policy.parse().map_err(to_py)?,
        e_r_j,
    })
}

/// Evaluates designs start..end of a space, GIL released, as a dict of arrays.
fn chunk_dict<'py>(
    py: Python<'py>,
    space: &dyn sweep::Space,
    ctx: &sweep::SweepContext,
    start: u64,
    end: u64,
) -> PyResult<Bound<'py, PyDict>> {
    let chunk = detached(py, || sweep::evaluate_range(space, ctx, start, end))?;
    let d = PyDict::new(py);
    d.set_item("design_id", chunk.design_id.into_pyarray(py))?;
    d.set_item("material", chunk.material.into_pyarray(py))?;
    d.set_item("n_springs", chunk.n_springs.into_pyarray(py))?;
    for (name, col) in sweep::FLOAT_COLUMNS.iter().zip(chunk.floats) {
        d.set_item(*name, col.into_pyarray(py))?;
    }
    d.set_item("n_rb_engagements", chunk.n_rb_engagements.into_pyarray(py))?;
    d.set_item("n_la_engagements", chunk.n_la_engagements.into_pyarray(py))?;
    d.set_item("violations", chunk.violations.into_pyarray(py))?;
    Ok(d)
}

/// A sample dimension from Python: ("range", lo, hi, log), ("integer", lo, hi) or
/// ("choice", [values]).
fn sample_range(name: &str, spec: &Bound<'_, PyAny>) -> PyResult<sample::Range> {
    let kind: String = spec.get_item(0)?.extract()?;
    let num = |i: usize| -> PyResult<f64> { spec.get_item(i)?.extract() };
    match kind.as_str() {
        "range" => Ok(sample::Range::Continuous { lo: num(1)?, hi: num(2)?, log: spec.get_item(3)?.extract()? }),
        "integer" => Ok(sample::Range::Integer { lo: num(1)?, hi: num(2)? }),
        "choice" => Ok(sample::Range::Choice(spec.get_item(1)?.extract()?)),
        _ => Err(ArgumentError::new_err(format!("{name}: unknown sample dimension kind {kind:?}"))),
    }
}

/// Evaluates designs start..end of a grid (one level list per sweep::DIMENSIONS entry).
#[pyfunction]
#[pyo3(signature = (levels, *, vehicle, name, time_s, speed_mps, grade_rad, policy, stress_model, start, end))]
#[allow(clippy::too_many_arguments)]
fn grid_chunk<'py>(
    py: Python<'py>,
    levels: Vec<Vec<f64>>,
    vehicle: &Bound<'py, PyDict>,
    name: &str,
    time_s: PyReadonlyArray1<'py, f64>,
    speed_mps: PyReadonlyArray1<'py, f64>,
    grade_rad: PyReadonlyArray1<'py, f64>,
    policy: &str,
    stress_model: &str,
    start: u64,
    end: u64,
) -> PyResult<Bound<'py, PyDict>> {
    let cyc = (name, slice("time_s", &time_s)?, slice("speed_mps", &speed_mps)?, slice("grade_rad", &grade_rad)?);
    let ctx = sweep_context(vehicle, cyc, policy, stress_model)?;
    let grid = sweep::Grid::new(levels).map_err(to_py)?;
    chunk_dict(py, &grid, &ctx, start, end)
}

/// Evaluates designs start..end of an n-design sample (one range per DIMENSIONS entry).
#[pyfunction]
#[pyo3(signature = (ranges, n, method, seed, *, vehicle, name, time_s, speed_mps, grade_rad,
    policy, stress_model, start, end))]
#[allow(clippy::too_many_arguments)]
fn sample_chunk<'py>(
    py: Python<'py>,
    ranges: Vec<Bound<'py, PyAny>>,
    n: u64,
    method: &str,
    seed: u32,
    vehicle: &Bound<'py, PyDict>,
    name: &str,
    time_s: PyReadonlyArray1<'py, f64>,
    speed_mps: PyReadonlyArray1<'py, f64>,
    grade_rad: PyReadonlyArray1<'py, f64>,
    policy: &str,
    stress_model: &str,
    start: u64,
    end: u64,
) -> PyResult<Bound<'py, PyDict>> {
    let cyc = (name, slice("time_s", &time_s)?, slice("speed_mps", &speed_mps)?, slice("grade_rad", &grade_rad)?);
    let ctx = sweep_context(vehicle, cyc, policy, stress_model)?;
    let ranges = sweep::DIMENSIONS
        .iter()
        .zip(&ranges)
        .map(|(d, r)| sample_range(d, r))
        .collect::<PyResult<Vec<_>>>()?;
    let s = sample::Sample::new(ranges, n, method.parse().map_err(to_py)?, seed).map_err(to_py)?;
    chunk_dict(py, &s, &ctx, start, end)
}

/// Number of designs of a grid; validates the levels.
#[pyfunction]
fn grid_size(levels: Vec<Vec<f64>>) -> PyResult<u64> {
    sweep::Grid::new(levels).and_then(|g| g.size()).map_err(to_py)
}

/// The SIMD lanes the kernel runs on: "avx512", "avx2" or "scalar" (see RBLA_SIMD).
#[pyfunction]
fn simd() -> &'static str {
    match kernel::simd() {
        kernel::Simd::Avx512 => "avx512",
        kernel::Simd::Avx2 => "avx2",
        kernel::Simd::Scalar => "scalar",
    }
}

#[pymodule]
fn _core(m: &Bound<'_, PyModule>) -> PyResult<()> {
    let py = m.py();
    m.add("RblaError", py.get_type::<RblaError>())?;
    m.add("ArgumentError", py.get_type::<ArgumentError>())?;
    m.add("CycleError", py.get_type::<CycleError>())?;
    m.add("CHECKS", CHECKS.to_vec())?;
    m.add("__version__", env!("CARGO_PKG_VERSION"))?;
    m.add_function(wrap_pyfunction!(parse_cycle_csv, m)?)?;
    m.add_function(wrap_pyfunction!(validate_cycle, m)?)?;
    m.add_function(wrap_pyfunction!(simulate, m)?)?;
    m.add_function(wrap_pyfunction!(trace, m)?)?;
    m.add_function(wrap_pyfunction!(launch, m)?)?;
    m.add_function(wrap_pyfunction!(vehicle_preset, m)?)?;
    m.add_function(wrap_pyfunction!(vehicle_presets, m)?)?;
    m.add_function(wrap_pyfunction!(materials, m)?)?;
    m.add_function(wrap_pyfunction!(evaluate_extension, m)?)?;
    m.add_function(wrap_pyfunction!(thesis_mpg, m)?)?;
    m.add_function(wrap_pyfunction!(grid_chunk, m)?)?;
    m.add_function(wrap_pyfunction!(sample_chunk, m)?)?;
    m.add_function(wrap_pyfunction!(grid_size, m)?)?;
    m.add_function(wrap_pyfunction!(simd, m)?)?;
    m.add("DIMENSIONS", sweep::DIMENSIONS.to_vec())?;
    m.add("FLOAT_COLUMNS", sweep::FLOAT_COLUMNS.to_vec())?;
    Ok(())
}
