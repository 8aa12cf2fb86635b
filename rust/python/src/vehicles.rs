//! Vehicle presets and the base vehicle's fuel (the physical model without an RBLA).

use pyo3::prelude::*;
use pyo3::types::PyDict;

use rbla_core::error::check_finite;
use numpy::IntoPyArray;
use rbla_core::vehicle::fuel::{cycle_fuel_steps, StepFuel};
use rbla_core::vehicle::engine::{CALIBRATION_FIELDS, GASOLINE};
use rbla_core::vehicle::{Powertrain, VEHICLE_FIELDS};
use rbla_core::Vehicle;

use crate::convert::{self, dict, CycleArrays};
use crate::errors::{argument, Res};

/// A vehicle preset as a dict (NaN fields, the coast-down ones not given, as None).
#[pyfunction]
pub fn vehicle_preset<'py>(py: Python<'py>, name: &str) -> Res<Bound<'py, PyDict>> {
    vehicle_dict(py, &Vehicle::preset(name)?)
}

/// A vehicle as a dict: its name and every field (NaN as None).
fn vehicle_dict<'py>(py: Python<'py>, v: &Vehicle) -> Res<Bound<'py, PyDict>> {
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
pub fn vehicle_presets() -> Vec<String> {
    Vehicle::presets().into_iter().map(|v| v.name).collect()
}

/// The base vehicle's fuel over a cycle (the physical model, no RBLA): fuel and its
/// bookkeeping, mpg and L/100 km; at `mass_kg` if given, else the vehicle's own mass.
#[pyfunction]
#[pyo3(signature = (vehicle, cycle, mass_kg=None, per_step=false))]
pub fn baseline<'py>(
    py: Python<'py>,
    vehicle: &Bound<'py, PyDict>,
    cycle: CycleArrays<'py>,
    mass_kg: Option<f64>,
    per_step: bool,
) -> Res<Bound<'py, PyDict>> {
    let v = convert::vehicle(vehicle)?;
    let c = convert::cycle(&cycle)?;
    let m = mass_kg.unwrap_or(v.mass_kg);
    check_finite("mass_kg", m, true)?;
    let mut steps = Vec::new();
    let u = cycle_fuel_steps(&v, &c.steps(), m, per_step.then_some(&mut steps));
    rbla_core::context::check_base_fuel(&v, &c.name, u.fuel_j)?;
    let d = dict(py, [
        ("fuel_j", u.fuel_j),
        ("mpg", u.mpg(&v)),
        ("l_per_100km", u.l_per_100km(&v)),
        ("distance_m", u.distance_m),
        ("wheel_work_j", u.wheel_work_j),
        ("engine_work_j", u.engine_work_j),
        ("launch_loss_j", u.launch_loss_j),
        ("inertia_j", u.inertia_j),
        ("inertia_returned_j", u.inertia_returned_j),
        ("accessory_j", u.accessory_j),
        ("friction_j", u.friction_j),
        ("enrichment_j", u.enrichment_j),
        ("idle_s", u.idle_s),
        ("traction_s", u.traction_s),
        ("cut_s", u.cut_s),
        ("mass_kg", m),
    ])?;
    if per_step {
        // each step's fuel, wheel work and marginal fuel per wheel joule (step i runs from
        // sample i to i + 1)
        let column = |f: fn(&StepFuel) -> f64| steps.iter().map(f).collect::<Vec<_>>().into_pyarray(py);
        d.set_item("step_fuel_j", column(|s| s.fuel_j))?;
        d.set_item("step_wheel_work_j", column(|s| s.wheel_work_j))?;
        d.set_item("step_marginal", column(|s| s.marginal))?;
    }
    Ok(d)
}

/// The gasoline calibration of the fuel model as a dict (rbla_core::vehicle::engine::GASOLINE).
pub fn gasoline_calibration() -> std::collections::HashMap<&'static str, f64> {
    CALIBRATION_FIELDS.into_iter().map(|k| (k, GASOLINE.field(k).expect("a calibration field"))).collect()
}

/// A Test Car List car: `vehicle` (its mass and road load) with the gasoline engine and
/// transmission `engine` (a dict of displacement_l, rated_power_w, rated_rpm, gears,
/// top_gear_rpm_per_mps, converter: 1 with a torque converter, else 0; manual: 1 for a
/// gearbox the driver shifts, else 0) under the fitted
/// calibration, or under `calibration` (a dict that replaces some of its fields: the fit's
/// entry point); see `Vehicle::test_car`.
#[pyfunction]
#[pyo3(signature = (vehicle, engine, calibration=None))]
pub fn test_car<'py>(
    py: Python<'py>,
    vehicle: &Bound<'py, PyDict>,
    engine: &Bound<'py, PyDict>,
    calibration: Option<&Bound<'py, PyDict>>,
) -> Res<Bound<'py, PyDict>> {
    let get = |d: &Bound<'py, PyDict>, what: &str, k: &str| -> Res<f64> {
        let item = d.get_item(k)?.ok_or_else(|| argument(format!("{what}: missing key {k}")))?;
        item.extract::<f64>().map_err(|_| argument(format!("{what}.{k}: must be a number")))
    };
    let mut cal = GASOLINE;
    if let Some(c) = calibration {
        for k in c.keys() {
            let k: String = k.extract().map_err(|_| argument("calibration: keys must be strings"))?;
            let x = get(c, "calibration", &k)?;
            if !cal.set_field(&k, x)? {
                return Err(argument(format!("calibration.{k}: unknown; known: {}", CALIBRATION_FIELDS.join(", "))));
            }
        }
    }
    let e = |k| get(engine, "engine", k);
    let powertrain = Powertrain {
        displacement_l: e("displacement_l")?,
        rated_power_w: e("rated_power_w")?,
        rated_rpm: e("rated_rpm")?,
        gears: e("gears")?,
        top_gear_rpm_per_mps: e("top_gear_rpm_per_mps")?,
        converter: e("converter")? != 0.0,
        manual: e("manual")? != 0.0,
    };
    let v = convert::vehicle(vehicle)?.test_car(&cal, powertrain);
    v.validate()?;
    vehicle_dict(py, &v)
}
