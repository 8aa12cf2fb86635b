//! The thin PyO3 binding of rbla-core: converts arguments, releases the GIL around the
//! work, maps the core's errors to a small exception hierarchy. No physics here.

use numpy::{IntoPyArray, PyArray1, PyReadonlyArray1, PyReadonlyArray2, PyUntypedArrayMethods};
use pyo3::create_exception;
use pyo3::exceptions::PyValueError;
use pyo3::prelude::*;
use pyo3::types::{PyDict, PyList};

use rbla_core::design::{parameter_index, Design, PARAMETERS};
use rbla_core::feasibility::{check_names, Check};
use rbla_core::options::Model;
use rbla_core::launch::{LaunchResistance, LaunchResult, LaunchSetup};
use rbla_core::material::{Material, Strength, MATERIALS};
use rbla_core::spring::{SpringType, ThetaLimit};
use rbla_core::vehicle::VEHICLE_FIELDS;
use rbla_core::{
    kernel, sample, sweep, Cycle, Error, KernelCycle, MechanismBatch, Policy, RoadLoad, Vehicle,
};

create_exception!(
    _core,
    RblaError,
    PyValueError,
    "Base class of rbla_sweep's errors (a ValueError)."
);
create_exception!(
    _core,
    ArgumentError,
    RblaError,
    "An argument outside its domain; the message names it."
);
create_exception!(
    _core,
    CycleError,
    RblaError,
    "A drive cycle that breaks the cycle rules; the message names the row."
);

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
fn detached<T: Send>(
    py: Python<'_>,
    f: impl Send + FnOnce() -> rbla_core::Result<T>,
) -> PyResult<T> {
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
    let c = Cycle::new(
        name,
        time_s.to_vec(),
        speed_mps.to_vec(),
        grade_rad.map(|g| g.to_vec()),
    )?;
    KernelCycle::new(
        &c.steps(),
        road_load.map(|(crr, cda_m2, air_density_kgm3)| RoadLoad {
            crr,
            cda_m2,
            air_density_kgm3,
        }),
    )
}

type Arr<'py> = Bound<'py, PyArray1<f64>>;

/// Parses a cycle CSV text; returns (time_s, speed_mps, grade_rad) arrays.
#[pyfunction]
fn parse_cycle_csv<'py>(
    py: Python<'py>,
    name: &str,
    text: &str,
) -> PyResult<(Arr<'py>, Arr<'py>, Arr<'py>)> {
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
    Cycle::new(
        name,
        slice("time_s", &time_s)?.to_vec(),
        slice("speed_mps", &speed_mps)?.to_vec(),
        g,
    )
    .map(|_| ())
    .map_err(to_py)
}

/// The batched kernel: equal-length mechanism arrays in, a dict of result arrays out.
#[pyfunction]
#[pyo3(signature = (name, time_s, speed_mps, grade_rad, *, wheel_radius_m, mass_kg, kappa,
    theta_max, ratio_rb, ratio_la, inertia_rb, inertia_la, preload_nm, release_efficiency,
    rb_efficiency, policy, road_load=None))]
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
    preload_nm: PyReadonlyArray1<'py, f64>,
    release_efficiency: PyReadonlyArray1<'py, f64>,
    rb_efficiency: PyReadonlyArray1<'py, f64>,
    policy: &str,
    road_load: Option<(f64, f64, f64)>,
) -> PyResult<Bound<'py, PyDict>> {
    let policy: Policy = policy.parse().map_err(to_py)?;
    let (t, v, g) = (
        slice("time_s", &time_s)?,
        slice("speed_mps", &speed_mps)?,
        slice("grade_rad", &grade_rad)?,
    );
    let batch = MechanismBatch {
        preload_nm: slice("preload_nm", &preload_nm)?,
        release_efficiency: slice("release_efficiency", &release_efficiency)?,
        rb_efficiency: slice("rb_efficiency", &rb_efficiency)?,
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
    d.set_item("engage_v2_rb", out.engage_v2_rb.into_pyarray(py))?;
    d.set_item("engage_v2_la", out.engage_v2_la.into_pyarray(py))?;
    Ok(d)
}

/// One mechanism's step-by-step history: dict of theta_rad, mode, spring_energy_j.
#[pyfunction]
#[pyo3(signature = (name, time_s, speed_mps, grade_rad, *, wheel_radius_m, mass_kg, kappa,
    theta_max, ratio_rb, ratio_la, inertia_rb, inertia_la, preload_nm=0.0, release_efficiency=1.0,
    rb_efficiency=1.0, policy="lockup", road_load=None))]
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
    preload_nm: f64,
    release_efficiency: f64,
    rb_efficiency: f64,
    policy: &str,
    road_load: Option<(f64, f64, f64)>,
) -> PyResult<Bound<'py, PyDict>> {
    let policy: Policy = policy.parse().map_err(to_py)?;
    let (t, v, g) = (
        slice("time_s", &time_s)?,
        slice("speed_mps", &speed_mps)?,
        slice("grade_rad", &grade_rad)?,
    );
    let mech = kernel::Mechanism {
        mass_kg,
        kappa,
        theta_max,
        ratio_rb,
        ratio_la,
        inertia_rb,
        inertia_la,
        preload_nm,
        release_efficiency,
        rb_efficiency,
    };
    let tr = detached(py, || {
        let cyc = kernel_cycle(name, t, v, Some(g), road_load)?;
        kernel::trace(&cyc, &mech, wheel_radius_m, policy)
    })?;
    trace_dict(py, tr)
}

/// A trace as a dict of theta_rad, mode, spring_energy_j.
fn trace_dict(py: Python<'_>, tr: kernel::Trace) -> PyResult<Bound<'_, PyDict>> {
    let d = PyDict::new(py);
    d.set_item("theta_rad", tr.theta_rad.into_pyarray(py))?;
    d.set_item("mode", tr.mode.into_pyarray(py))?;
    d.set_item("spring_energy_j", tr.spring_energy_j.into_pyarray(py))?;
    Ok(d)
}

/// Rainflow cycles as a dict of arrays range, mean, count.
fn counted_dict<'py>(py: Python<'py>, c: &[rbla_core::fatigue::Counted]) -> PyResult<Bound<'py, PyDict>> {
    let d = PyDict::new(py);
    let col = |f: fn(&rbla_core::fatigue::Counted) -> f64| c.iter().map(f).collect::<Vec<_>>().into_pyarray(py);
    d.set_item("range", col(|x| x.range))?;
    d.set_item("mean", col(|x| x.mean))?;
    d.set_item("count", col(|x| x.count))?;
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
    let s = LaunchSetup {
        mass_kg,
        wheel_radius_m,
        inertia_kgm2,
        stiffness_n_per_m,
        drum_radius_m,
        ratio,
        deflection_m,
    };
    let res = LaunchResistance {
        crr,
        cda_m2,
        air_density_kgm3,
        grade_rad,
    };
    let r = detached(py, || {
        if integrate {
            s.integrate(&res, steps)
        } else {
            s.closed_form()
        }
    })?;
    launch_dict(py, r)
}

/// A vehicle from a dict with every key of VEHICLE_FIELDS (None for "not given", the
/// coast-down coefficients) and a name.
fn vehicle_from(d: &Bound<'_, PyDict>) -> PyResult<Vehicle> {
    let mut v = Vehicle::thesis_sedan();
    v.name = match d.get_item("name")? {
        Some(n) => n.extract()?,
        None => "custom".into(),
    };
    for k in VEHICLE_FIELDS {
        let item = d.get_item(k)?.ok_or_else(|| ArgumentError::new_err(format!("vehicle: missing key {k}")))?;
        let x = if item.is_none() {
            f64::NAN
        } else {
            item.extract::<f64>().map_err(|_| ArgumentError::new_err(format!("vehicle.{k}: must be a number")))?
        };
        v.set_field(k, x);
    }
    v.validate().map_err(to_py)?;
    Ok(v)
}

/// A vehicle preset as a dict (NaN fields, the coast-down ones not given, as None).
#[pyfunction]
fn vehicle_preset<'py>(py: Python<'py>, name: &str) -> PyResult<Bound<'py, PyDict>> {
    let v = Vehicle::preset(name).map_err(to_py)?;
    let d = PyDict::new(py);
    d.set_item("name", &v.name)?;
    for k in VEHICLE_FIELDS {
        let x = v.field(k).expect("a vehicle field");
        if x.is_nan() {
            d.set_item(k, py.None())?;
        } else {
            d.set_item(k, x)?;
        }
    }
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

/// The material table as dicts (the documentation and `rbla-sweep materials` read it).
#[pyfunction]
fn material_table(py: Python<'_>) -> PyResult<Vec<Bound<'_, PyDict>>> {
    MATERIALS
        .iter()
        .map(|m| {
            let d = PyDict::new(py);
            d.set_item("name", m.name)?;
            d.set_item("youngs_modulus_pa", m.youngs_modulus_pa)?;
            d.set_item("shear_modulus_pa", m.shear_modulus_pa)?;
            d.set_item("density_kgm3", m.density_kgm3)?;
            d.set_item("size_min_m", m.size_range_m.0)?;
            d.set_item("size_max_m", m.size_range_m.1)?;
            d.set_item("relative_cost", m.relative_cost)?;
            match m.strength {
                Strength::Wire {
                    pieces,
                    bending_fraction,
                } => {
                    d.set_item("kind", "wire")?;
                    d.set_item("strength_pieces", pieces.to_vec())?;
                    d.set_item("bending_fraction", bending_fraction)?;
                }
                Strength::Elastomer {
                    static_strain,
                    fatigue_strain,
                    hysteresis_loss,
                } => {
                    d.set_item("kind", "elastomer")?;
                    d.set_item("static_strain", static_strain)?;
                    d.set_item("fatigue_strain", fatigue_strain)?;
                    d.set_item("hysteresis_loss", hysteresis_loss)?;
                }
            }
            Ok(d)
        })
        .collect()
}

/// The parameters a spring type is swept over, in its grid order.
#[pyfunction]
fn spring_parameters(spring_type: &str) -> PyResult<Vec<&'static str>> {
    Ok(spring_type
        .parse::<SpringType>()
        .map_err(to_py)?
        .parameters())
}

/// A design's parameters from a dict of its type's parameters (material by name), indexed
/// like PARAMETERS; names the missing, unknown or bad one.
fn design_point(t: SpringType, params: &Bound<'_, PyDict>) -> PyResult<[f64; 15]> {
    let names = t.parameters();
    if let Some(extra) = params
        .keys()
        .iter()
        .map(|k| k.to_string())
        .find(|k| !names.contains(&k.as_str()))
    {
        return Err(ArgumentError::new_err(format!(
            "{extra}: not a parameter of a {} spring; its parameters: {}",
            t.name(),
            names.join(", ")
        )));
    }
    let mut p = [f64::NAN; 15];
    for name in &names {
        let item = params.get_item(name)?.ok_or_else(|| {
            ArgumentError::new_err(format!("{name}: missing (a {} spring needs it)", t.name()))
        })?;
        let x = if *name == "material" {
            let m: String = item
                .extract()
                .map_err(|_| ArgumentError::new_err("material: must be a name"))?;
            Material::index(&m).map_err(to_py)? as f64
        } else {
            let x: f64 = item
                .extract()
                .map_err(|_| ArgumentError::new_err(format!("{name}: must be a number")))?;
            rbla_core::sweep::check_level(name, x).map_err(|_| {
                let need = if *name == "n_springs" {
                    "a whole number >= 1"
                } else {
                    "a finite number > 0"
                };
                ArgumentError::new_err(format!("{name}: must be {need} (got {x})"))
            })?;
            x
        };
        p[parameter_index(name).expect("a parameter")] = x;
    }
    Ok(p)
}

/// Evaluates one design of a spring type: `params` holds that type's parameters (material
/// by name). Returns its mechanism, masses, stress, checks and figures.
#[pyfunction]
#[pyo3(signature = (spring_type, params, *, vehicle, stress_model="material", safety_factor=1.0))]
fn evaluate_design<'py>(
    py: Python<'py>,
    spring_type: &str,
    params: &Bound<'py, PyDict>,
    vehicle: &Bound<'py, PyDict>,
    stress_model: &str,
    safety_factor: f64,
) -> PyResult<Bound<'py, PyDict>> {
    let t: SpringType = spring_type.parse().map_err(to_py)?;
    let v = vehicle_from(vehicle)?;
    // the design alone (no cycle): the thesis model's lossless trains
    let opts = Model::Thesis.options(stress_model.parse().map_err(to_py)?, safety_factor).map_err(to_py)?;
    let p = design_point(t, params)?;
    let e = Design::from_parameters(t, &p).evaluate(&v, &opts);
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
        ("preload_nm", m.preload_nm),
        ("release_efficiency", m.release_efficiency),
        ("rb_efficiency", m.rb_efficiency),
        (
            "spring_rate_n_per_m",
            if t.on_drum() { e.spring_rate } else { f64::NAN },
        ),
        (
            "spring_rate_nm_per_rad",
            if t.on_drum() { f64::NAN } else { e.spring_rate },
        ),
        ("travel_m", e.travel_m),
        ("spring_mass_kg", e.spring_mass_kg),
        ("rbla_mass_kg", e.rbla_mass_kg),
        ("peak_stress_pa", e.peak_stress_pa),
        ("allowable_stress_pa", e.allowable_stress_pa),
        ("safety_factor", e.safety_factor),
        ("spring_length_m", e.spring_length_m),
        ("spring_index", e.spring_index),
        ("capacity_j", e.capacity_j),
        ("energy_density_j_per_kg", e.energy_density_j_per_kg),
        ("spring_cost_index", e.spring_cost_index),
        ("peak_accel_rb_mps2", e.peak_accel_rb_mps2),
        ("peak_accel_la_mps2", e.peak_accel_la_mps2),
        ("clearance_rb_m", e.clearance_rb_m),
        ("clearance_la_m", e.clearance_la_m),
    ] {
        d.set_item(k, x)?;
    }
    d.set_item("spring_type", t.name())?;
    d.set_item("theta_limit", e.theta_limit.name())?;
    d.set_item("feasible", e.violations().is_empty())?;
    d.set_item("violations", e.violations().names())?;
    // each check that applies to the design: (value, limit, margin), margin ≤ 0 passes
    let checks = PyDict::new(py);
    for (c, f) in Check::ALL.iter().zip(&e.checks.figures) {
        if f.margin != f64::NEG_INFINITY {
            checks.set_item(c.name(), (f.value, f.limit, f.margin))?;
        }
    }
    d.set_item("checks", checks)?;
    Ok(d)
}

/// The thesis fuel-economy metric (eqs. 5.5–5.6), mpg.
#[pyfunction]
fn thesis_mpg(
    vehicle: &Bound<'_, PyDict>,
    e_la_j: f64,
    e_r_j: f64,
    rbla_mass_kg: f64,
) -> PyResult<f64> {
    Ok(vehicle_from(vehicle)?.thesis_mpg(e_la_j, e_r_j, rbla_mass_kg))
}

/// A cycle from Python: (name, time_s, speed_mps, grade_rad).
type CycleArrays<'py> = (String, PyReadonlyArray1<'py, f64>, PyReadonlyArray1<'py, f64>, PyReadonlyArray1<'py, f64>);

/// What every sweep chunk shares: vehicle, model options, the prepared cycles. `model` is
/// "thesis" (no road load, lossless, the thesis metric) or "physical" (the vehicle's road
/// load, mesh and lock-up losses, the fuel model).
fn sweep_context(
    vehicle: &Bound<'_, PyDict>,
    cycles: &[CycleArrays<'_>],
    model: &str,
    policy: &str,
    stress_model: &str,
    safety_factor: f64,
) -> PyResult<sweep::SweepContext> {
    let veh = vehicle_from(vehicle)?;
    let model: Model = model.parse().map_err(to_py)?;
    let physical = model == Model::Physical;
    if cycles.is_empty() {
        return Err(ArgumentError::new_err("cycle: at least one"));
    }
    let options = model.options(stress_model.parse().map_err(to_py)?, safety_factor).map_err(to_py)?;
    let contexts = cycles
        .iter()
        .map(|(name, t, v, g)| {
            let c = Cycle::new(name, slice("time_s", t)?.to_vec(), slice("speed_mps", v)?.to_vec(), Some(slice("grade_rad", g)?.to_vec()))
                .map_err(to_py)?;
            Ok(if physical { sweep::CycleContext::physical(&veh, &c) } else { sweep::CycleContext::thesis(&veh, &c) })
        })
        .collect::<PyResult<Vec<_>>>()?;
    Ok(sweep::SweepContext { vehicle: veh, options, cycles: contexts, policy: policy.parse().map_err(to_py)? })
}

/// Evaluates designs start..end of a space, GIL released, as a dict of arrays.
fn chunk_dict<'py, S: sweep::Space>(
    py: Python<'py>,
    space: &sweep::Typed<S>,
    ctx: &sweep::SweepContext,
    start: u64,
    end: u64,
) -> PyResult<Bound<'py, PyDict>> {
    let chunk = detached(py, || sweep::evaluate_range(space, ctx, start, end))?;
    let d = PyDict::new(py);
    d.set_item("design_id", chunk.design_id.into_pyarray(py))?;
    d.set_item("spring_type", chunk.spring_type.into_pyarray(py))?;
    d.set_item("theta_limit", chunk.theta_limit.into_pyarray(py))?;
    d.set_item("material", chunk.material.into_pyarray(py))?;
    d.set_item("n_springs", chunk.n_springs.into_pyarray(py))?;
    for (name, col) in sweep::FLOAT_COLUMNS.iter().zip(chunk.floats) {
        d.set_item(*name, col.into_pyarray(py))?;
    }
    d.set_item("violations", chunk.violations.into_pyarray(py))?;
    // per cycle, in the context's order: a dict of OUTCOME_COLUMNS and the engagements
    let per_cycle = PyList::empty(py);
    for (cols, (n_rb, n_la)) in chunk.outcomes.into_iter().zip(chunk.engagements) {
        let c = PyDict::new(py);
        for (name, col) in sweep::OUTCOME_COLUMNS.iter().zip(cols) {
            c.set_item(*name, col.into_pyarray(py))?;
        }
        c.set_item("n_rb_engagements", n_rb.into_pyarray(py))?;
        c.set_item("n_la_engagements", n_la.into_pyarray(py))?;
        per_cycle.append(c)?;
    }
    d.set_item("cycles", per_cycle)?;
    Ok(d)
}

/// A sample dimension from Python: ("range", lo, hi, log), ("integer", lo, hi) or
/// ("choice", [values]).
fn sample_range(name: &str, spec: &Bound<'_, PyAny>) -> PyResult<sample::Range> {
    // any malformed spec (short, wrong types) is an ArgumentError naming the dimension
    let bad = |_| {
        ArgumentError::new_err(format!(
            "{name}: a sample dimension is (\"range\", lo, hi, log), (\"integer\", lo, hi) or (\"choice\", [values])"
        ))
    };
    let item = |i: usize| spec.get_item(i).map_err(bad);
    let kind: String = item(0)?.extract().map_err(bad)?;
    let num = |i: usize| -> PyResult<f64> { item(i)?.extract().map_err(bad) };
    match kind.as_str() {
        "range" => Ok(sample::Range::Continuous {
            lo: num(1)?,
            hi: num(2)?,
            log: item(3)?.extract().map_err(bad)?,
        }),
        "integer" => Ok(sample::Range::Integer {
            lo: num(1)?,
            hi: num(2)?,
        }),
        "choice" => Ok(sample::Range::Choice(item(1)?.extract().map_err(bad)?)),
        _ => Err(ArgumentError::new_err(format!(
            "{name}: unknown sample dimension kind {kind:?}"
        ))),
    }
}

fn typed_grid(parts: Vec<(String, Vec<Vec<f64>>)>) -> PyResult<sweep::Typed<sweep::Grid>> {
    let parts = parts
        .into_iter()
        .map(|(t, levels)| {
            let t: SpringType = t.parse().map_err(to_py)?;
            Ok((t, sweep::Grid::new(t, levels).map_err(to_py)?))
        })
        .collect::<PyResult<Vec<_>>>()?;
    sweep::Typed::new(parts).map_err(to_py)
}

/// Evaluates designs start..end of a grid: one (spring type, level lists) part per type,
/// level lists in the type's parameter order.
#[pyfunction]
#[pyo3(signature = (parts, *, vehicle, cycles, model, policy, stress_model,
    safety_factor, start, end))]
#[allow(clippy::too_many_arguments)]
fn grid_chunk<'py>(
    py: Python<'py>,
    parts: Vec<(String, Vec<Vec<f64>>)>,
    vehicle: &Bound<'py, PyDict>,
    cycles: Vec<CycleArrays<'py>>,
    model: &str,
    policy: &str,
    stress_model: &str,
    safety_factor: f64,
    start: u64,
    end: u64,
) -> PyResult<Bound<'py, PyDict>> {
    let ctx = sweep_context(vehicle, &cycles, model, policy, stress_model, safety_factor)?;
    chunk_dict(py, &typed_grid(parts)?, &ctx, start, end)
}

/// Evaluates designs start..end of a sample: one (spring type, designs, ranges) part per
/// type, ranges in the type's parameter order.
#[pyfunction]
#[pyo3(signature = (parts, method, seed, *, vehicle, cycles, model,
    policy, stress_model, safety_factor, start, end))]
#[allow(clippy::too_many_arguments)]
fn sample_chunk<'py>(
    py: Python<'py>,
    parts: Vec<(String, u64, Vec<Bound<'py, PyAny>>)>,
    method: &str,
    seed: u32,
    vehicle: &Bound<'py, PyDict>,
    cycles: Vec<CycleArrays<'py>>,
    model: &str,
    policy: &str,
    stress_model: &str,
    safety_factor: f64,
    start: u64,
    end: u64,
) -> PyResult<Bound<'py, PyDict>> {
    let ctx = sweep_context(vehicle, &cycles, model, policy, stress_model, safety_factor)?;
    let method: sample::Method = method.parse().map_err(to_py)?;
    let parts = parts
        .into_iter()
        .map(|(t, n, ranges)| {
            let t: SpringType = t.parse().map_err(to_py)?;
            let ranges = t
                .parameters()
                .iter()
                .zip(&ranges)
                .map(|(d, r)| sample_range(d, r))
                .collect::<PyResult<Vec<_>>>()?;
            Ok((
                t,
                sample::Sample::new(t, ranges, n, method, seed).map_err(to_py)?,
            ))
        })
        .collect::<PyResult<Vec<_>>>()?;
    let space = sweep::Typed::new(parts).map_err(to_py)?;
    chunk_dict(py, &space, &ctx, start, end)
}

/// Number of designs of each part of a grid; validates the levels.
#[pyfunction]
fn grid_size(parts: Vec<(String, Vec<Vec<f64>>)>) -> PyResult<Vec<u64>> {
    Ok(typed_grid(parts)?
        .sizes()
        .into_iter()
        .map(|(_, n)| n)
        .collect())
}

/// Fatigue per run of designs given as spring-type codes and a matrix of parameters (one
/// row per design, columns like PARAMETERS, materials as codes), in parallel.
#[pyfunction]
#[pyo3(signature = (spring_type, params, *, vehicle, cycles, model, policy,
    stress_model, safety_factor))]
#[allow(clippy::too_many_arguments)]
fn fatigue_batch<'py>(
    py: Python<'py>,
    spring_type: PyReadonlyArray1<'py, u8>,
    params: PyReadonlyArray2<'py, f64>,
    vehicle: &Bound<'py, PyDict>,
    cycles: Vec<CycleArrays<'py>>,
    model: &str,
    policy: &str,
    stress_model: &str,
    safety_factor: f64,
) -> PyResult<Bound<'py, PyDict>> {
    let ctx = sweep_context(vehicle, &cycles, model, policy, stress_model, safety_factor)?;
    let p = params.as_array();
    if p.ncols() != PARAMETERS.len() || p.nrows() != spring_type.len() {
        return Err(ArgumentError::new_err(format!(
            "params: expected {} rows of {} columns",
            spring_type.len(),
            PARAMETERS.len()
        )));
    }
    let designs = spring_type
        .as_array()
        .iter()
        .zip(p.rows())
        .enumerate()
        .map(|(i, (&code, row))| {
            let t = *SpringType::ALL.get(code as usize).ok_or_else(|| {
                ArgumentError::new_err(format!("spring_type[{i}]: no type with code {code}"))
            })?;
            let point: [f64; 15] = std::array::from_fn(|j| row[j]);
            // the type's own parameters must lie in their domains (a material code indexes
            // the material table)
            for name in t.parameters() {
                let x = point[parameter_index(name).expect("a parameter")];
                rbla_core::sweep::check_level(name, x)
                    .map_err(|e| ArgumentError::new_err(format!("params[{i}].{e}")))?;
            }
            Ok((t, point))
        })
        .collect::<PyResult<Vec<_>>>()?;
    let res = detached(py, || sweep::fatigue_of(&ctx, &designs))?;
    let d = PyDict::new(py);
    let col = |i: usize| {
        res.iter()
            .map(|f| f.damage.get(i).copied().unwrap_or(f64::NAN))
            .collect::<Vec<_>>()
    };
    d.set_item("body_damage", col(0).into_pyarray(py))?;
    d.set_item("hook_damage", col(1).into_pyarray(py))?;
    d.set_item(
        "damage_per_run",
        res.iter()
            .map(|f| f.damage_per_run())
            .collect::<Vec<_>>()
            .into_pyarray(py),
    )?;
    Ok(d)
}

/// One design in detail: its fatigue over the cycle (damage per stress, the body's stress
/// history and rainflow cycles).
#[pyfunction]
#[pyo3(signature = (spring_type, params, *, vehicle, cycles, model, policy,
    stress_model, safety_factor))]
#[allow(clippy::too_many_arguments)]
fn fatigue_detail<'py>(
    py: Python<'py>,
    spring_type: &str,
    params: &Bound<'py, PyDict>,
    vehicle: &Bound<'py, PyDict>,
    cycles: Vec<CycleArrays<'py>>,
    model: &str,
    policy: &str,
    stress_model: &str,
    safety_factor: f64,
) -> PyResult<Bound<'py, PyDict>> {
    let t: SpringType = spring_type.parse().map_err(to_py)?;
    let p = design_point(t, params)?;
    let ctx = sweep_context(vehicle, &cycles, model, policy, stress_model, safety_factor)?;
    let (f, tr) = detached(py, || {
        let tr = sweep::trace_of(&ctx, t, &p)?;
        Ok((Design::from_parameters(t, &p).fatigue(&ctx.options, &tr.theta_rad), tr))
    })?;
    let d = trace_dict(py, tr)?;
    d.set_item("damage", f.damage.clone())?;
    d.set_item("stress_pa", f.stress_pa.into_pyarray(py))?;
    d.set_item("cycles", counted_dict(py, &f.cycles)?)?;
    Ok(d)
}

/// Rainflow counting (ASTM E1049-85) of a history: arrays range, mean, count.
#[pyfunction]
fn rainflow<'py>(
    py: Python<'py>,
    series: PyReadonlyArray1<'py, f64>,
) -> PyResult<Bound<'py, PyDict>> {
    counted_dict(py, &rbla_core::fatigue::rainflow(slice("series", &series)?))
}

/// The base vehicle's fuel over a cycle (the physical model, no RBLA): fuel and its
/// bookkeeping, mpg and L/100 km; at `mass_kg` if given, else the vehicle's own mass.
#[pyfunction]
#[pyo3(signature = (vehicle, cycle, mass_kg=None))]
fn baseline<'py>(
    py: Python<'py>,
    vehicle: &Bound<'py, PyDict>,
    cycle: CycleArrays<'py>,
    mass_kg: Option<f64>,
) -> PyResult<Bound<'py, PyDict>> {
    let v = vehicle_from(vehicle)?;
    let (name, t, sp, g) = &cycle;
    let c = Cycle::new(name, slice("time_s", t)?.to_vec(), slice("speed_mps", sp)?.to_vec(), Some(slice("grade_rad", g)?.to_vec()))
        .map_err(to_py)?;
    let m = mass_kg.unwrap_or(v.mass_kg);
    rbla_core::error::check_finite("mass_kg", m, true).map_err(to_py)?;
    let u = rbla_core::fuel::cycle_fuel(&v, &c.steps(), m);
    let d = PyDict::new(py);
    for (k, x) in [
        ("fuel_j", u.fuel_j),
        ("mpg", u.mpg(&v)),
        ("l_per_100km", u.l_per_100km(&v)),
        ("distance_m", u.distance_m),
        ("wheel_work_j", u.wheel_work_j),
        ("engine_work_j", u.engine_work_j),
        ("intercept_j", u.intercept_j),
        ("accessory_j", u.accessory_j),
        ("idle_s", u.idle_s),
        ("traction_s", u.traction_s),
        ("mass_kg", m),
    ] {
        d.set_item(k, x)?;
    }
    Ok(d)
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
    m.add("CHECKS", check_names())?;
    m.add("__version__", env!("CARGO_PKG_VERSION"))?;
    m.add_function(wrap_pyfunction!(parse_cycle_csv, m)?)?;
    m.add_function(wrap_pyfunction!(validate_cycle, m)?)?;
    m.add_function(wrap_pyfunction!(simulate, m)?)?;
    m.add_function(wrap_pyfunction!(trace, m)?)?;
    m.add_function(wrap_pyfunction!(launch, m)?)?;
    m.add_function(wrap_pyfunction!(vehicle_preset, m)?)?;
    m.add_function(wrap_pyfunction!(vehicle_presets, m)?)?;
    m.add_function(wrap_pyfunction!(materials, m)?)?;
    m.add_function(wrap_pyfunction!(material_table, m)?)?;
    m.add_function(wrap_pyfunction!(spring_parameters, m)?)?;
    m.add_function(wrap_pyfunction!(evaluate_design, m)?)?;
    m.add_function(wrap_pyfunction!(thesis_mpg, m)?)?;
    m.add_function(wrap_pyfunction!(grid_chunk, m)?)?;
    m.add_function(wrap_pyfunction!(sample_chunk, m)?)?;
    m.add_function(wrap_pyfunction!(grid_size, m)?)?;
    m.add_function(wrap_pyfunction!(simd, m)?)?;
    m.add_function(wrap_pyfunction!(fatigue_batch, m)?)?;
    m.add_function(wrap_pyfunction!(fatigue_detail, m)?)?;
    m.add_function(wrap_pyfunction!(rainflow, m)?)?;
    m.add_function(wrap_pyfunction!(baseline, m)?)?;
    m.add("OUTCOME_COLUMNS", sweep::OUTCOME_COLUMNS.to_vec())?;
    m.add("VEHICLE_FIELDS", VEHICLE_FIELDS.to_vec())?;
    m.add("DIMENSIONS", sweep::DIMENSIONS.to_vec())?;
    m.add("PARAMETERS", PARAMETERS.to_vec())?;
    m.add(
        "SPRING_TYPES",
        SpringType::ALL.iter().map(|t| t.name()).collect::<Vec<_>>(),
    )?;
    m.add(
        "THETA_LIMITS",
        ThetaLimit::ALL.iter().map(|t| t.name()).collect::<Vec<_>>(),
    )?;
    m.add("FLOAT_COLUMNS", sweep::FLOAT_COLUMNS.to_vec())?;
    Ok(())
}
