//! Vehicle presets and the base vehicle's fuel (the physical model without an RBLA).

use pyo3::prelude::*;
use pyo3::IntoPyObjectExt;
use pyo3::types::{PyBool, PyDict, PyList, PyTuple};
use toml::{Table, Value};

use rbla_core::error::check_finite;
use numpy::IntoPyArray;
use rbla_core::vehicle::fuel::{cycle_fuel_steps, StepFuel};
use rbla_core::vehicle::engine::{CALIBRATION_FIELDS, GASOLINE};
use rbla_core::vehicle::file::{VehicleFile, COMPONENTS, RECORDS};
use rbla_core::vehicle::{Powertrain, VEHICLE_FIELDS};
use rbla_core::Vehicle;

use crate::convert::{self, dict, CycleArrays};
use crate::errors::{argument, Res};

/// A vehicle preset as a dict (see [`vehicle_dict`]).
#[pyfunction]
pub fn vehicle_preset<'py>(py: Python<'py>, name: &str) -> Res<Bound<'py, PyDict>> {
    vehicle_dict(py, &Vehicle::preset(name)?, &Table::new())
}

/// A vehicle as a dict: its name, every field (NaN, not given, as None), its duty cycles and
/// any records of its file.
fn vehicle_dict<'py>(py: Python<'py>, v: &Vehicle, records: &Table) -> Res<Bound<'py, PyDict>> {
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
    d.set_item("duty_cycles", &v.duty_cycles)?;
    for (k, x) in records {
        d.set_item(k, py_value(py, x)?)?;
    }
    Ok(d)
}

/// A vehicle given as a table of its file's keys (a dict: a preset to start from, any of its
/// fields flat or in their component's tables, its duty cycles, records), as
/// [`vehicle_dict`]; `name` when it names none. Errors name the key.
#[pyfunction]
pub fn vehicle_from_table<'py>(py: Python<'py>, table: &Bound<'py, PyDict>, name: &str) -> Res<Bound<'py, PyDict>> {
    // a field given as None is not given: TOML has no None, the core takes those apart
    let mut not_given = Vec::new();
    let mut t = Table::new();
    for (k, x) in table.iter() {
        let k: String = k.extract().map_err(|_| argument(format!("vehicle: keys must be strings (got {k})")))?;
        if x.is_none() {
            not_given.push(k);
        } else if let (true, Ok(fields)) = (COMPONENTS.contains(&k.as_str()), x.cast::<PyDict>()) {
            let mut c = Table::new();
            for (f, y) in fields.iter() {
                let f: String = f.extract().map_err(|_| argument(format!("vehicle.{k}: keys must be strings (got {f})")))?;
                if y.is_none() {
                    not_given.push(f);
                } else {
                    c.insert(f, toml_value(&y)?);
                }
            }
            t.insert(k, Value::Table(c));
        } else {
            t.insert(k, toml_value(&x)?);
        }
    }
    let f = VehicleFile::from_table(t, &not_given, name)?;
    vehicle_dict(py, &f.vehicle, &f.records)
}

/// A vehicle file's text, as [`vehicle_dict`]; `name` when the file names none.
#[pyfunction]
pub fn vehicle_from_toml<'py>(py: Python<'py>, text: &str, name: &str) -> Res<Bound<'py, PyDict>> {
    let f = VehicleFile::from_toml(text, name)?;
    vehicle_dict(py, &f.vehicle, &f.records)
}

/// A resolved vehicle's dict (with any records) as the text of its file: every component's
/// fields in its table.
#[pyfunction]
pub fn vehicle_to_toml(vehicle: &Bound<'_, PyDict>) -> Res<String> {
    let mut records = Table::new();
    for (record, _) in RECORDS {
        if let Some(x) = vehicle.get_item(record)? {
            records.insert(record.to_string(), toml_value(&x)?);
        }
    }
    Ok(VehicleFile { vehicle: convert::vehicle(vehicle)?, records }.to_toml())
}

/// A Python value as a TOML value: a dict a table (string keys), a list or tuple an array,
/// a bool, an integer, a float, a string; None (inside a record) NaN; anything else its repr
/// (a string, which a number field refuses by name).
fn toml_value(x: &Bound<'_, PyAny>) -> Res<Value> {
    Ok(if x.is_none() {
        Value::Float(f64::NAN)
    } else if let Ok(b) = x.cast::<PyBool>() {
        Value::Boolean(b.is_true())
    } else if let Ok(d) = x.cast::<PyDict>() {
        let mut t = Table::new();
        for (k, y) in d.iter() {
            let k: String = k.extract().map_err(|_| argument(format!("vehicle: keys must be strings (got {k})")))?;
            t.insert(k, toml_value(&y)?);
        }
        Value::Table(t)
    } else if let Ok(s) = x.extract::<String>() {
        Value::String(s)
    } else if x.cast::<PyList>().is_ok() || x.cast::<PyTuple>().is_ok() {
        Value::Array(x.try_iter()?.map(|y| toml_value(&y?)).collect::<Res<_>>()?)
    } else if let Ok(i) = x.extract::<i64>() {
        Value::Integer(i)
    } else if let Ok(f) = x.extract::<f64>() {
        Value::Float(f)
    } else {
        Value::String(x.repr()?.to_string())
    })
}

/// A TOML value as Python's: a table a dict, an array a list, a date its text.
fn py_value<'py>(py: Python<'py>, x: &Value) -> Res<Bound<'py, PyAny>> {
    Ok(match x {
        Value::String(s) => s.into_bound_py_any(py)?,
        Value::Integer(i) => i.into_bound_py_any(py)?,
        Value::Float(f) => f.into_bound_py_any(py)?,
        Value::Boolean(b) => b.into_bound_py_any(py)?,
        Value::Datetime(d) => d.to_string().into_bound_py_any(py)?,
        Value::Array(a) => PyList::new(py, a.iter().map(|y| py_value(py, y)).collect::<Res<Vec<_>>>()?)?.into_any(),
        Value::Table(t) => {
            let d = PyDict::new(py);
            for (k, y) in t {
                d.set_item(k, py_value(py, y)?)?;
            }
            d.into_any()
        }
    })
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
    let m = mass_kg.unwrap_or(v.chassis.mass_kg);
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
    vehicle_dict(py, &v, &Table::new())
}
