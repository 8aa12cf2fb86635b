//! Vehicle presets and the base vehicle's fuel (the physical model without an RBLA).

use pyo3::prelude::*;
use pyo3::types::PyDict;

use rbla_core::error::check_finite;
use rbla_core::fuel::cycle_fuel;
use rbla_core::vehicle::VEHICLE_FIELDS;
use rbla_core::Vehicle;

use crate::convert::{self, dict, CycleArrays};
use crate::errors::Res;

/// A vehicle preset as a dict (NaN fields, the coast-down ones not given, as None).
#[pyfunction]
pub fn vehicle_preset<'py>(py: Python<'py>, name: &str) -> Res<Bound<'py, PyDict>> {
    let v = Vehicle::preset(name)?;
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
#[pyo3(signature = (vehicle, cycle, mass_kg=None))]
pub fn baseline<'py>(
    py: Python<'py>,
    vehicle: &Bound<'py, PyDict>,
    cycle: CycleArrays<'py>,
    mass_kg: Option<f64>,
) -> Res<Bound<'py, PyDict>> {
    let v = convert::vehicle(vehicle)?;
    let c = convert::cycle(&cycle)?;
    let m = mass_kg.unwrap_or(v.mass_kg);
    check_finite("mass_kg", m, true)?;
    let u = cycle_fuel(&v, &c.steps(), m);
    dict(py, [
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
    ])
}

/// Fuel power at no-load idle of a gasoline engine of `litres` displacement, W (the
/// presets' rule, DOE VTO Fact #861), for 0.5 to 10 litres.
#[pyfunction]
pub fn gasoline_idle_fuel_w(litres: f64) -> Res<f64> {
    if !(0.5..=10.0).contains(&litres) {
        return Err(crate::errors::argument(format!("displacement_l: must lie in 0.5..10 litres (got {litres})")));
    }
    Ok(rbla_core::vehicle::gasoline_idle_fuel_w(litres))
}
