//! Arguments from Python to the core's types; each error names the argument.

use std::collections::HashMap;

use numpy::PyReadonlyArray1;
use pyo3::prelude::*;
use pyo3::types::PyDict;

use rbla_core::load_path::RopeMaterial;
use rbla_core::material::Material;
use rbla_core::params::{parameter_index, Params};
use rbla_core::sample;
use rbla_core::space::check_level;
use rbla_core::spring::SpringType;
use rbla_core::vehicle::VEHICLE_FIELDS;
use rbla_core::kernel::MECHANISM_FIELDS;
use rbla_core::{Cycle, KernelCycle, Policy, RoadLoad, Vehicle};

use crate::errors::{argument, Res};

/// A contiguous float array's values.
pub fn slice<'a>(name: &str, a: &'a PyReadonlyArray1<'_, f64>) -> Res<&'a [f64]> {
    a.as_slice().map_err(|_| argument(format!("{name}: array must be C-contiguous")))
}

/// A cycle from Python: (name, time_s, speed_mps, grade_rad).
/// (name, time_s, speed_mps, grade_rad, cold_start), as `Cycle.arrays()` gives it.
pub type CycleArrays<'py> = (String, PyReadonlyArray1<'py, f64>, PyReadonlyArray1<'py, f64>, PyReadonlyArray1<'py, f64>, bool);

/// A checked cycle from its arrays.
pub fn cycle(c: &CycleArrays<'_>) -> Res<Cycle> {
    let (name, t, v, g, cold_start) = c;
    let grade = Some(slice("grade_rad", g)?.to_vec());
    Ok(Cycle::new(name, slice("time_s", t)?.to_vec(), slice("speed_mps", v)?.to_vec(), grade)?.with_cold_start(*cold_start))
}

/// A mechanism dict's columns in field order ([`MECHANISM_FIELDS`]), each value made a
/// column by `column`; `what` names the argument in an error (a key missing or unknown).
pub fn mechanism_columns<T>(
    d: &HashMap<String, T>,
    what: &str,
    column: impl Fn(&str, &T) -> Res<Vec<f64>>,
) -> Res<[Vec<f64>; 10]> {
    if let Some(k) = d.keys().find(|k| !MECHANISM_FIELDS.contains(&k.as_str())) {
        return Err(argument(format!("{what}: unknown key {k:?} (known: {})", MECHANISM_FIELDS.join(", "))));
    }
    let mut columns: [Vec<f64>; 10] = Default::default();
    for (c, name) in columns.iter_mut().zip(MECHANISM_FIELDS) {
        *c = column(name, d.get(name).ok_or_else(|| argument(format!("{what}: missing {name}")))?)?;
    }
    Ok(columns)
}

/// How the kernel drives a mechanism: over a cycle, on wheels of a radius, under a clutch
/// policy, against the road load (none under the thesis model).
pub struct Drive {
    cycle: Cycle,
    road_load: Option<RoadLoad>,
    pub wheel_radius_m: f64,
    pub policy: Policy,
}

impl Drive {
    /// The cycle prepared for the kernel, with the road load.
    pub fn kernel_cycle(&self) -> rbla_core::Result<KernelCycle> {
        KernelCycle::new(&self.cycle.steps(), self.road_load.as_ref())
    }
}

/// A drive from a dict of "cycle" (as `Cycle.arrays()` gives it), "wheel_radius_m",
/// "policy" and "road_load" ((crr, cda_m2, air_density_kgm3), or None).
pub fn drive(d: &Bound<'_, PyDict>) -> Res<Drive> {
    let item = |k: &str| -> Res<Bound<'_, PyAny>> {
        d.get_item(k)?.ok_or_else(|| argument(format!("drive: missing {k}")))
    };
    let bad = |k: &str, what: &str| argument(format!("drive.{k}: must be {what}"));
    let arrays: CycleArrays = item("cycle")?.extract().map_err(|_| bad("cycle", "a cycle's arrays"))?;
    let wheel_radius_m: f64 = item("wheel_radius_m")?.extract().map_err(|_| bad("wheel_radius_m", "a number"))?;
    let policy: String = item("policy")?.extract().map_err(|_| bad("policy", "a name"))?;
    let road: Option<(f64, f64, f64)> = item("road_load")?.extract().map_err(|_| bad("road_load", "three numbers or None"))?;
    Ok(Drive {
        cycle: cycle(&arrays)?,
        road_load: road.map(|(crr, cda_m2, air_density_kgm3)| RoadLoad::from_drag_area(crr, cda_m2, air_density_kgm3)).transpose()?,
        wheel_radius_m,
        policy: policy.parse()?,
    })
}

/// A vehicle from a resolved vehicle's dict: every key of VEHICLE_FIELDS (None for "not
/// given": the coast-down line, the gear spread, the package), a name and any duty cycles.
pub fn vehicle(d: &Bound<'_, PyDict>) -> Res<Vehicle> {
    let mut v = Vehicle::thesis_sedan();
    v.name = match d.get_item("name")? {
        Some(n) => n.extract().map_err(|_| argument("vehicle.name: must be a string"))?,
        None => "custom".into(),
    };
    if let Some(cycles) = d.get_item("duty_cycles")? {
        v.duty_cycles = cycles.extract().map_err(|_| argument("vehicle.duty_cycles: must be a list of cycle names or paths"))?;
    }
    for k in VEHICLE_FIELDS {
        let item = d.get_item(k)?.ok_or_else(|| argument(format!("vehicle: missing key {k}")))?;
        let x = if item.is_none() {
            f64::NAN
        } else {
            item.extract::<f64>().map_err(|_| argument(format!("vehicle.{k}: must be a number")))?
        };
        v.set_field(k, x)?;
    }
    v.validate()?;
    Ok(v)
}

/// A drum design's rope parameter as the thesis lays its rope out: one rope of steel, straight.
fn straight_rope(name: &str) -> Option<f64> {
    match name {
        "rope_parts" | "ropes" => Some(1.0),
        "rope_material" => Some(0.0),
        _ => None,
    }
}

/// A design's parameters from a dict of its type's parameters (material by name); names
/// the missing, unknown or bad one.
pub fn design_params(t: SpringType, params: &Bound<'_, PyDict>) -> Res<Params> {
    let names = t.parameters();
    if let Some(extra) = params.keys().iter().map(|k| k.to_string()).find(|k| !names.contains(&k.as_str())) {
        let msg = format!("{extra}: not a parameter of a {} spring; its parameters: {}", t.name(), names.join(", "));
        return Err(argument(msg));
    }
    let mut p = Params::UNSET.values();
    for name in &names {
        let Some(item) = params.get_item(name)? else {
            // a drum design given without its rope runs one straight to the spring, of steel
            // (one part, the thesis' layout), so a dict or a row that leaves it out is whole
            if let Some(x) = straight_rope(name) {
                p[parameter_index(name).expect("a parameter")] = x;
                continue;
            }
            return Err(argument(format!("{name}: missing (a {} spring needs it)", t.name())));
        };
        let x = if *name == "material" {
            let m: String = item.extract().map_err(|_| argument("material: must be a name"))?;
            Material::index(&m)? as f64
        } else if *name == "rope_material" {
            let m: String = item.extract().map_err(|_| argument("rope_material: must be a name"))?;
            RopeMaterial::index(&m)? as f64
        } else {
            let x: f64 = item.extract().map_err(|_| argument(format!("{name}: must be a number")))?;
            check_level(name, x)?;
            x
        };
        p[parameter_index(name).expect("a parameter")] = x;
    }
    Ok(Params::from_values(&p))
}

/// A design given as its spring type's name and a dict of that type's parameters.
pub fn design(spring_type: &str, params: &Bound<'_, PyDict>) -> Res<(SpringType, Params)> {
    let t = self::spring_type(spring_type)?;
    Ok((t, design_params(t, params)?))
}

/// A spring type by name.
pub fn spring_type(name: &str) -> Res<SpringType> {
    Ok(name.parse()?)
}

/// A sample dimension from Python: ("range", lo, hi, log), ("integer", lo, hi) or
/// ("choice", [values]); any malformed spec is an ArgumentError naming the dimension.
pub fn sample_range(name: &str, spec: &Bound<'_, PyAny>) -> Res<sample::Range> {
    let bad = |_| {
        argument(format!(
            "{name}: a sample dimension is (\"range\", lo, hi, log), (\"integer\", lo, hi) or (\"choice\", [values])"
        ))
    };
    let item = |i: usize| spec.get_item(i).map_err(bad);
    let kind: String = item(0)?.extract().map_err(bad)?;
    let num = |i: usize| -> Res<f64> { item(i)?.extract().map_err(bad) };
    match kind.as_str() {
        "range" => Ok(sample::Range::Continuous { lo: num(1)?, hi: num(2)?, log: item(3)?.extract().map_err(bad)? }),
        "integer" => Ok(sample::Range::Integer { lo: num(1)?, hi: num(2)? }),
        "choice" => Ok(sample::Range::Choice(item(1)?.extract().map_err(bad)?)),
        _ => Err(argument(format!("{name}: unknown sample dimension kind {kind:?}"))),
    }
}

/// A dict of named values.
pub fn dict<'py, V: IntoPyObject<'py>>(py: Python<'py>, items: impl IntoIterator<Item = (&'static str, V)>) -> Res<Bound<'py, PyDict>> {
    let d = PyDict::new(py);
    for (k, v) in items {
        d.set_item(k, v)?;
    }
    Ok(d)
}
