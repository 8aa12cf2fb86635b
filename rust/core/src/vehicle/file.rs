//! A vehicle file (TOML, docs/physical-model.md "Your own vehicle"), read and written here
//! by the `toml` crate (serde's TOML format): `preset`, the vehicle it starts from (default
//! the thesis sedan), `name`, `duty_cycles`, any of the vehicle's fields, each in its
//! component's table (`[chassis]`, `[thesis]`, `[road_load]`, `[engine]`,
//! `[transmission]`, `[package]`) or flat at the top (the older form, still read), and the
//! records the model keeps and does not use: `[calibration]` (written by `rbla-sweep
//! calibrate`) and `[source]` (by `rbla-sweep import-vehicle`). A vehicle given as a dict
//! is the same table.

use toml::{Table, Value};

use super::{Vehicle, VEHICLE_FIELDS};
use crate::error::{Error, Result};

/// The vehicle's components, in a file's order: the tables its fields may be given in.
pub const COMPONENTS: [&str; 6] = ["chassis", "thesis", "road_load", "engine", "transmission", "package"];
/// The tables a file keeps for the record, and who writes each.
pub const RECORDS: [(&str, &str); 2] = [("calibration", "rbla-sweep calibrate"), ("source", "rbla-sweep import-vehicle")];
/// The preset a file or dict starts from when it names none.
pub const BASE_PRESET: &str = "thesis-sedan";
/// The largest magnitude a vehicle's number may have as given: beyond, no figure of a road
/// vehicle (the physical ranges of [`super::PHYSICAL_RANGES`] end well below).
const LARGEST: f64 = 1e9;

/// A vehicle with the records its file keeps.
#[derive(Debug, Clone, PartialEq)]
pub struct VehicleFile {
    pub vehicle: Vehicle,
    /// `calibration` and `source`, as given (tables)
    pub records: Table,
}

/// The fields one component holds, in order.
pub fn component_fields(component: &str) -> Vec<&'static str> {
    VEHICLE_FIELDS.iter().copied().filter(|&k| Vehicle::component_of(k) == Some(component)).collect()
}

/// Whether a field may be left not given (NaN): the coast-down line, the gear spread and the
/// package's limits.
fn optional(field: &str) -> bool {
    Vehicle::component_of(field).is_some() && (field.starts_with("coastdown_") || field == "gear_spread" || Vehicle::component_of(field) == Some("package"))
}

/// A value as the error shows it: TOML's own form, cut short.
fn shown(x: &Value) -> String {
    let s = x.to_string();
    if s.chars().count() > 40 {
        format!("{}...", s.chars().take(40).collect::<String>())
    } else {
        s
    }
}

impl VehicleFile {
    /// A vehicle file's text; `name` when the file names none (its stem).
    pub fn from_toml(text: &str, name: &str) -> Result<VehicleFile> {
        let table: Table = toml::from_str(text).map_err(|e| {
            let line = e.span().map_or(1, |s| text[..s.start.min(text.len())].matches('\n').count() + 1);
            Error::arg("vehicle", format!("line {line}"), &format!("not valid TOML, {}", e.message()))
        })?;
        Self::from_table(table, &[], name)
    }

    /// A vehicle from a file's table (or a dict of the same keys): the preset's vehicle with
    /// every given field set and the fields of `not_given` (a dict's None) left not given,
    /// then validated; `name` when the table names none. An error names the key: unknown,
    /// in the wrong table, given twice, or a value it cannot take.
    pub fn from_table(mut table: Table, not_given: &[String], name: &str) -> Result<VehicleFile> {
        let preset = match table.remove("preset") {
            None => BASE_PRESET.to_string(),
            Some(Value::String(p)) => p,
            Some(x) => return Err(Error::arg("vehicle.preset", shown(&x), "must be a preset name")),
        };
        let mut v = Vehicle::preset(&preset)?;
        v.name = match table.remove("name") {
            None => name.to_string(),
            Some(Value::String(n)) => n,
            Some(x) => return Err(Error::arg("vehicle.name", shown(&x), "must be a string")),
        };
        if let Some(x) = table.remove("duty_cycles") {
            v.duty_cycles = duty_cycles(&x).ok_or_else(|| Error::arg("vehicle.duty_cycles", shown(&x), "must be a list of cycle names or paths"))?;
        }
        let mut records = Table::new();
        for (record, writer) in RECORDS {
            match table.remove(record) {
                None => {}
                Some(Value::Table(t)) => drop(records.insert(record.to_string(), Value::Table(t))),
                Some(x) => return Err(Error::arg(&format!("vehicle.{record}"), shown(&x), &format!("must be a table, the record {writer} writes"))),
            }
        }
        let given = flat_fields(table)?;
        for key in not_given {
            if given.iter().any(|(k, _)| k == key) {
                return Err(Error::arg(&format!("vehicle.{key}"), "a value and None", "given twice"));
            }
            if !optional(key) {
                let why = if Vehicle::component_of(key).is_some() { "must be a number" } else { "not a field that may be left not given" };
                return Err(Error::arg(&format!("vehicle.{key}"), "None", why));
            }
            v.set_field(key, f64::NAN)?;
        }
        for (key, x) in given {
            set(&mut v, &key, &x)?;
        }
        v.validate()?;
        Ok(VehicleFile { vehicle: v, records })
    }

    /// The file's table: the name, the duty cycles, each component's given fields in its
    /// table (NaN, not given, left out) and the records.
    pub fn to_table(&self) -> Table {
        let v = &self.vehicle;
        let mut t = Table::new();
        t.insert("name".into(), Value::String(v.name.clone()));
        if !v.duty_cycles.is_empty() {
            t.insert("duty_cycles".into(), Value::Array(v.duty_cycles.iter().cloned().map(Value::String).collect()));
        }
        for component in COMPONENTS {
            let fields: Table = component_fields(component)
                .into_iter()
                .filter_map(|k| v.field(k).filter(|x| !x.is_nan()).map(|x| (k.to_string(), Value::Float(x))))
                .collect();
            if !fields.is_empty() {
                t.insert(component.into(), Value::Table(fields));
            }
        }
        t.extend(self.records.clone());
        t
    }

    /// The file's text (see [`VehicleFile::to_table`]).
    pub fn to_toml(&self) -> String {
        toml::to_string(&self.to_table()).expect("a table of strings, numbers and tables")
    }
}

/// " (did you mean K?)" for the known key K nearest a mistyped one (Jaro–Winkler similarity
/// 0.9 or more: a letter or two off, or swapped), else "".
fn meant<'a>(key: &str, known: impl Iterator<Item = &'a str>) -> String {
    let near = known.map(|k| (strsim::jaro_winkler(key, k), k)).filter(|(x, _)| *x >= 0.9).max_by(|a, b| a.0.total_cmp(&b.0));
    near.map_or(String::new(), |(_, k)| format!(" (did you mean {k}?)"))
}

/// A list of non-empty strings.
fn duty_cycles(x: &Value) -> Option<Vec<String>> {
    let Value::Array(items) = x else { return None };
    items.iter().map(|c| c.as_str().filter(|s| !s.is_empty()).map(str::to_string)).collect()
}

/// The table's fields, flat: the top's own keys and each component table's, every key a
/// field of the vehicle in its own component's table and given once.
fn flat_fields(table: Table) -> Result<Vec<(String, Value)>> {
    let mut out: Vec<(String, Value)> = Vec::new();
    for (key, x) in table {
        if COMPONENTS.contains(&key.as_str()) {
            let keys = component_fields(&key);
            let Value::Table(fields) = x else {
                return Err(Error::arg(&format!("vehicle.{key}"), shown(&x), &format!("must be a table of {}", keys.join(", "))));
            };
            for (k, y) in fields {
                if !keys.contains(&k.as_str()) {
                    let home = match Vehicle::component_of(&k) {
                        Some(c) => format!("; it belongs in {c}"),
                        None => meant(&k, keys.iter().copied()),
                    };
                    let why = format!("not a key of the {key}{home}; its keys: {}", keys.join(", "));
                    return Err(Error::arg(&format!("vehicle.{key}.{k}"), shown(&y), &why));
                }
                out.push((k, y));
            }
        } else if Vehicle::component_of(&key).is_some() {
            out.push((key, x));
        } else {
            let top = ["name", "preset", "duty_cycles"].into_iter().chain(COMPONENTS).chain(RECORDS.map(|r| r.0));
            let why = format!(
                "unknown key{}; a vehicle's keys: name, preset, duty_cycles, the tables {} and {} and their fields (rbla-sweep vehicles --keys)",
                meant(&key, top.chain(VEHICLE_FIELDS)),
                COMPONENTS.join(", "),
                RECORDS.map(|r| r.0).join(", ")
            );
            return Err(Error::arg(&format!("vehicle.{key}"), shown(&x), &why));
        }
    }
    for (i, (k, _)) in out.iter().enumerate() {
        if out[..i].iter().any(|(j, _)| j == k) {
            let home = Vehicle::component_of(k).expect("a field");
            return Err(Error::arg(&format!("vehicle.{k}"), "two values", &format!("given twice (flat and in {home})")));
        }
    }
    Ok(out)
}

/// Sets one field from its given value: a number (not a bool) of a sane size.
fn set(v: &mut Vehicle, key: &str, x: &Value) -> Result<()> {
    let name = format!("vehicle.{key}");
    let number = match x {
        Value::Integer(i) => *i as f64,
        Value::Float(f) => *f,
        _ => return Err(Error::arg(&name, shown(x), "must be a number")),
    };
    if !(number.abs() <= LARGEST) {
        return Err(Error::arg(&name, shown(x), &format!("must be a finite number of at most {LARGEST:e} in size")));
    }
    v.set_field(key, number).map(drop)
}

#[cfg(test)]
mod tests {
    use super::*;

    fn read(text: &str) -> Result<Vehicle> {
        VehicleFile::from_toml(text, "mine").map(|f| f.vehicle)
    }

    /// The same vehicle (NaN, not given, equal to NaN).
    fn same<T: std::fmt::Debug>(a: &T, b: &T) -> bool {
        format!("{a:?}") == format!("{b:?}")
    }

    #[test]
    fn grouped_and_flat_forms_read_alike() {
        let grouped = read("preset = \"midsize-sedan\"\n[chassis]\nmass_kg = 1500\n[engine]\nidle_rpm = 650.0\n").unwrap();
        let flat = read("preset = \"midsize-sedan\"\nmass_kg = 1500\nidle_rpm = 650.0\n").unwrap();
        assert!(same(&grouped, &flat));
        assert_eq!((flat.name.as_str(), flat.chassis.mass_kg, flat.engine.idle_rpm), ("mine", 1500.0, 650.0));
        let base = Vehicle::preset("midsize-sedan").unwrap();
        assert!(same(&flat.transmission, &base.transmission));
    }

    #[test]
    fn every_preset_round_trips_through_its_file() {
        for v in Vehicle::presets() {
            let file = VehicleFile { vehicle: v.clone(), records: Table::new() };
            let back = VehicleFile::from_toml(&file.to_toml(), "unused").unwrap();
            assert!(same(&back.vehicle, &v), "{}", v.name);
        }
        let bus = Vehicle::preset("city-bus").unwrap();
        let text = VehicleFile { vehicle: bus, records: Table::new() }.to_toml();
        assert!(text.contains("duty_cycles = [\"manhattan\", \"orange_county_bus\"]") && text.contains("[package]"), "{text}");
    }

    #[test]
    fn records_are_kept_whole() {
        let f = VehicleFile::from_toml("[calibration]\nrmse = 0.5\ncycles = [\"udds\"]\n[source]\nfile = \"a.yaml\"\n", "x").unwrap();
        assert_eq!(f.records["calibration"]["rmse"].as_float(), Some(0.5));
        let back = VehicleFile::from_toml(&f.to_toml(), "x").unwrap();
        assert!(same(&back, &f));
    }

    #[test]
    fn mistakes_are_named() {
        for (text, words) in [
            ("[engine]\ngears = 6\n", &["vehicle.engine.gears", "belongs in transmission"][..]),
            ("[engine]\nmass_kg = 6\n", &["vehicle.engine.mass_kg", "belongs in chassis"]),
            ("idle_rpm = 700.0\n[engine]\nidle_rpm = 600.0\n", &["vehicle.idle_rpm", "given twice"]),
            ("engine = 3\n", &["vehicle.engine", "must be a table"]),
            ("colour = 3\n", &["vehicle", "colour", "unknown key"]),
            ("mass_kgs = 3\n", &["vehicle.mass_kgs", "unknown key (did you mean mass_kg?)"]),
            ("[engine]\nidle_rmp = 600\n", &["vehicle.engine.idle_rmp", "did you mean idle_rpm?"]),
            ("mass_kg = \"heavy\"\n", &["vehicle.mass_kg", "must be a number"]),
            ("mass_kg = true\n", &["vehicle.mass_kg", "must be a number"]),
            ("mass_kg = nan\n", &["vehicle.mass_kg", "finite"]),
            ("coastdown_a_n = nan\n", &["vehicle.coastdown_a_n", "finite"]),
            ("mass_kg = 1e12\n", &["vehicle.mass_kg", "finite"]),
            ("n_wheels = 3.5\n", &["vehicle.n_wheels", "whole number"]),
            ("package_length_m = -1\n", &["vehicle.package_length_m", "> 0"]),
            ("preset = 3\n", &["vehicle.preset"]),
            ("preset = \"tank\"\n", &["tank", "unknown"]),
            ("duty_cycles = [\"\"]\n", &["vehicle.duty_cycles"]),
            ("calibration = 1\n", &["vehicle.calibration", "must be a table"]),
            ("mass_kg = \n", &["not valid TOML"]),
        ] {
            let e = read(text).unwrap_err().to_string();
            assert!(words.iter().all(|w| e.contains(w)), "{text:?}: {e}");
        }
        // a field that may be left not given is left so (a dict's None); another is refused
        let table: Table = toml::from_str("preset = \"city-bus\"\n").unwrap();
        let f = VehicleFile::from_table(table.clone(), &["package_length_m".into()], "x").unwrap();
        assert!(f.vehicle.package.package_length_m.is_nan() && f.vehicle.package.axle_room_m == 1.5);
        let e = VehicleFile::from_table(table, &["mass_kg".into()], "x").unwrap_err().to_string();
        assert!(e.contains("vehicle.mass_kg") && e.contains("must be a number") && e.contains("None"), "{e}");
    }
}
