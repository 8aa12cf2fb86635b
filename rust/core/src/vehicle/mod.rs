//! Vehicles: what the thesis metric and the physical model need of a car (docs/model.md
//! sections 4 and 7), as components; the presets with their sources are in `presets.rs`,
//! a vehicle's file in `file.rs`.

pub mod engine;
pub mod file;
pub mod fuel;
mod presets;
#[cfg(test)]
mod powertrain_tests;

pub use engine::Powertrain;
use engine::{Calibration, Engine, Transmission};
use crate::units::{G_MPS2, KG_PER_LB};
use crate::error::{check_finite, Error, Result};

/// Energy of a US gallon of gasoline for fuel economy, kWh (EPA's MPGe convention).
pub const GASOLINE_KWH_PER_GAL: f64 = 33.7;
/// Lower heating value of a US gallon of diesel, kWh (128,488 Btu, DOE Alternative Fuels
/// Data Center fuel properties).
pub const DIESEL_KWH_PER_GAL: f64 = 37.66;

/// A vehicle as its components, in the style of FASTSim's vehicle file: the chassis, the
/// thesis metric's figures, the road load, the engine (with the accessory load it carries),
/// the transmission and the package an RBLA must fit, and the duty cycles a run uses when
/// it names none. The presets and test cars fill the engine and transmission from a fuel's
/// [`Calibration`]. A vehicle file holds the same components as tables (`file.rs`).
#[derive(Debug, Clone, PartialEq)]
pub struct Vehicle {
    pub name: String,
    pub chassis: Chassis,
    pub thesis: ThesisMetric,
    pub road_load: RoadLoad,
    pub engine: Engine,
    pub transmission: Transmission,
    pub package: Package,
    /// the built-in cycles (or cycle files) a run uses when it names none; empty: the
    /// default cycle
    pub duty_cycles: Vec<String>,
}

/// The chassis: the base vehicle's mass and its wheels.
#[derive(Debug, Clone, PartialEq)]
pub struct Chassis {
    /// m₀, the base vehicle without the RBLA (test mass), kg
    pub mass_kg: f64,
    pub wheel_radius_m: f64,
    /// J_w, one wheel, kg·m²; the RBLA axle carries two of them
    pub wheel_inertia_kgm2: f64,
    pub n_wheels: f64,
}

/// The thesis metric's figures (thesis eqs. 5.5–5.6, docs/model.md section 7).
#[derive(Debug, Clone, PartialEq)]
pub struct ThesisMetric {
    /// η_f0, the base vehicle's fuel economy on UDDS, mpg
    pub base_mpg: f64,
    /// f, the mass penalty of thesis eq. 5.6, mpg per lb of RBLA
    pub mpg_penalty_per_lb: f64,
}

/// The room a vehicle has for an RBLA and the mass it may carry (NaN: not given, the
/// sized space's defaults, rbla_sweep.problem.sizing): the longest spring
/// (`package_length_m`), the heaviest RBLA (`max_rbla_mass_kg`), the smallest axle gear its
/// axle takes (`min_axle_gear_m`) and the length of countershaft along its axle
/// (`axle_room_m`).
#[derive(Debug, Clone, PartialEq)]
pub struct Package {
    pub package_length_m: f64,
    pub max_rbla_mass_kg: f64,
    pub min_axle_gear_m: f64,
    pub axle_room_m: f64,
}

impl Package {
    /// No limits of the vehicle's own.
    pub const NONE: Package = Package { package_length_m: f64::NAN, max_rbla_mass_kg: f64::NAN, min_axle_gear_m: f64::NAN, axle_room_m: f64::NAN };
}

/// The road load F = C_rr m g cos ψ + ½ ρ C_d A v² + m g sin ψ (docs/model.md section 4),
/// or the coast-down line F = A + B v + C v² at the test mass when given (NaN: not given;
/// A scales with the mass), used instead of C_rr and C_d A.
#[derive(Debug, Clone, PartialEq)]
pub struct RoadLoad {
    pub rolling_resistance: f64,
    pub drag_coefficient: f64,
    pub frontal_area_m2: f64,
    pub air_density_kgm3: f64,
    pub coastdown_a_n: f64,
    pub coastdown_b_n_per_mps: f64,
    pub coastdown_c_n_per_mps2: f64,
}

impl RoadLoad {
    /// The road load of C_rr and a drag area C_d A (the mechanism-level simulation's form,
    /// docs/python.md): the area as the frontal area of a body of C_d 1, no coast-down
    /// line. Each value finite and ≥ 0, named as given.
    pub fn from_drag_area(crr: f64, cda_m2: f64, air_density_kgm3: f64) -> Result<RoadLoad> {
        check_finite("road_load.crr", crr, false)?;
        check_finite("road_load.cda_m2", cda_m2, false)?;
        check_finite("road_load.air_density_kgm3", air_density_kgm3, false)?;
        Ok(RoadLoad {
            rolling_resistance: crr,
            drag_coefficient: 1.0,
            frontal_area_m2: cda_m2,
            air_density_kgm3,
            coastdown_a_n: f64::NAN,
            coastdown_b_n_per_mps: f64::NAN,
            coastdown_c_n_per_mps2: f64::NAN,
        })
    }

    /// Whether the coast-down coefficients replace C_rr and C_d A.
    pub fn has_coastdown(&self) -> bool {
        !self.coastdown_a_n.is_nan() || !self.coastdown_b_n_per_mps.is_nan() || !self.coastdown_c_n_per_mps2.is_nan()
    }

    /// A coast-down line, when given: all three coefficients, finite, A and C ≥ 0, and
    /// A + B v + C v² ≥ 0 for every v ≥ 0.
    pub fn validate_coastdown(&self) -> Result<()> {
        if !self.has_coastdown() {
            return Ok(());
        }
        let (a, b, c) = (self.coastdown_a_n, self.coastdown_b_n_per_mps, self.coastdown_c_n_per_mps2);
        let given: Vec<&str> = [("coastdown_a_n", a), ("coastdown_b_n_per_mps", b), ("coastdown_c_n_per_mps2", c)]
            .iter()
            .filter(|(_, x)| !x.is_nan())
            .map(|(n, _)| *n)
            .collect();
        if given.len() < 3 {
            // the three coefficients of one coast-down line go together
            let why = "the coast-down coefficients a, b and c go together: give all three or none";
            return Err(Error::arg("vehicle", format!("only {}", given.join(", ")), why));
        }
        check_finite("vehicle.coastdown_a_n", a, false)?;
        check_finite("vehicle.coastdown_c_n_per_mps2", c, false)?;
        if !b.is_finite() {
            return Err(Error::arg("vehicle.coastdown_b_n_per_mps", b, "must be finite"));
        }
        // A + B v + C v² ≥ 0 for every v ≥ 0: with B < 0 the minimum A − B²/4C must hold
        if b < 0.0 && b * b > 4.0 * a * c {
            let what = format!("A + B v + C v² turns negative near {:.1} m/s (B² > 4AC)", -b / (2.0 * c));
            return Err(Error::arg("vehicle.coastdown_b_n_per_mps", b, &what));
        }
        Ok(())
    }

    /// The road load per step at total mass m: F_road = m · per_kg + fixed (docs/model.md
    /// section 4), from C_rr and C_d A or from the coast-down line, whose A holds at
    /// `test_mass_kg` and scales with the mass (unused without a coast-down line).
    pub fn forces(&self, test_mass_kg: f64, grade_rad: &[f64], vbar_mps: &[f64]) -> (Vec<f64>, Vec<f64>) {
        if self.has_coastdown() {
            let a_per_kg = self.coastdown_a_n / test_mass_kg;
            (
                grade_rad.iter().map(|&psi| a_per_kg + G_MPS2 * psi.sin()).collect(),
                vbar_mps.iter().map(|&v| self.coastdown_b_n_per_mps * v + self.coastdown_c_n_per_mps2 * v * v).collect(),
            )
        } else {
            let cda = 0.5 * self.air_density_kgm3 * self.drag_coefficient * self.frontal_area_m2;
            (
                grade_rad.iter().map(|&psi| G_MPS2 * (self.rolling_resistance * psi.cos() + psi.sin())).collect(),
                vbar_mps.iter().map(|&v| cda * v * v).collect(),
            )
        }
    }
}

// The numeric fields of a vehicle, as its dicts and files name them: flat, whichever
// component holds them (a file may also give them in their component's table: file.rs).
named_fields!(Vehicle, VEHICLE_FIELDS, "vehicle", [
    mass_kg => chassis.mass_kg,
    wheel_radius_m => chassis.wheel_radius_m,
    wheel_inertia_kgm2 => chassis.wheel_inertia_kgm2,
    n_wheels => chassis.n_wheels,
    base_mpg => thesis.base_mpg,
    mpg_penalty_per_lb => thesis.mpg_penalty_per_lb,
    rolling_resistance => road_load.rolling_resistance,
    drag_coefficient => road_load.drag_coefficient,
    frontal_area_m2 => road_load.frontal_area_m2,
    air_density_kgm3 => road_load.air_density_kgm3,
    coastdown_a_n => road_load.coastdown_a_n,
    coastdown_b_n_per_mps => road_load.coastdown_b_n_per_mps,
    coastdown_c_n_per_mps2 => road_load.coastdown_c_n_per_mps2,
    drivetrain_efficiency => transmission.drivetrain_efficiency,
    accessory_w => engine.accessory_w,
    marginal_efficiency => engine.marginal_efficiency,
    fuel_kwh_per_gal => engine.fuel_kwh_per_gal,
    displacement_l => engine.displacement_l,
    rated_power_w => engine.rated_power_w,
    rated_rpm => engine.rated_rpm,
    friction_mep_pa => engine.friction_mep_pa,
    friction_power_exponent => engine.friction_power_exponent,
    enrichment_per_mpa => engine.enrichment_per_mpa,
    engine_inertia_kgm2 => engine.engine_inertia_kgm2,
    idle_rpm => engine.idle_rpm,
    gears => transmission.gears,
    top_gear_rpm_per_mps => transmission.top_gear_rpm_per_mps,
    gear_spread => transmission.gear_spread,
    shift_rpm => transmission.shift_rpm,
    shift_rpm_per_power => transmission.shift_rpm_per_power,
    shift_rpm_per_mps2 => transmission.shift_rpm_per_mps2,
    launch_rpm => transmission.launch_rpm,
    converter => transmission.converter,
    converter_lockup_mps => transmission.converter_lockup_mps,
    open_converter_efficiency => transmission.open_converter_efficiency,
    fuel_cut_speed_mps => engine.fuel_cut_speed_mps,
    cold_friction_factor => engine.cold_friction_factor,
    warm_up_s => engine.warm_up_s,
    package_length_m => package.package_length_m,
    max_rbla_mass_kg => package.max_rbla_mass_kg,
    min_axle_gear_m => package.min_axle_gear_m,
    axle_room_m => package.axle_room_m,
]);


/// The physical range of each vehicle field (checked by [`Vehicle::validate`] after the
/// fields' own rules): (name, lowest, highest). The presets and the measured cars span
/// 907–20,625 kg, r_w 0.30–0.52 m, 58 kW–1.1 MW, α 0–0.52, B −6.8–13.5 N/(m/s).
pub const PHYSICAL_RANGES: [(&str, f64, f64); 36] = [
    ("mass_kg", 50.0, 1e6),
    ("wheel_radius_m", 0.1, 2.0),
    ("wheel_inertia_kgm2", 0.0, 1000.0),
    ("n_wheels", 1.0, 64.0),
    ("base_mpg", 0.1, 1000.0),
    ("mpg_penalty_per_lb", 0.0, 1.0),
    ("rolling_resistance", 0.0, 0.1),
    ("drag_coefficient", 0.0, 3.0),
    ("frontal_area_m2", 0.0, 50.0),
    ("air_density_kgm3", 0.0, 2.0),
    ("coastdown_a_n", 0.0, 1e5),
    ("coastdown_b_n_per_mps", -1e3, 1e4),
    ("coastdown_c_n_per_mps2", 0.0, 100.0),
    ("accessory_w", 0.0, 1e6),
    ("fuel_kwh_per_gal", 1.0, 100.0),
    ("displacement_l", 0.05, 100.0),
    ("rated_power_w", 1e3, 1e7),
    ("rated_rpm", 500.0, 20_000.0),
    ("friction_mep_pa", 0.0, 1e6),
    ("friction_power_exponent", -3.0, 3.0),
    ("enrichment_per_mpa", 0.0, 10.0),
    ("engine_inertia_kgm2", 0.0, 100.0),
    ("idle_rpm", 100.0, 5000.0),
    ("top_gear_rpm_per_mps", 1.0, 1000.0),
    ("shift_rpm", 100.0, 20_000.0),
    ("shift_rpm_per_power", 0.0, 1e5),
    ("shift_rpm_per_mps2", 0.0, 1e5),
    ("launch_rpm", 100.0, 20_000.0),
    ("converter_lockup_mps", 0.0, 100.0),
    ("fuel_cut_speed_mps", 0.0, 100.0),
    ("warm_up_s", 1.0, 1e6),
    ("cold_friction_factor", 0.0, 100.0),
    ("package_length_m", 0.01, 100.0),
    ("max_rbla_mass_kg", 0.1, 1e5),
    ("min_axle_gear_m", 0.001, 2.0),
    ("axle_room_m", 0.01, 10.0),
];

impl Vehicle {
    /// This vehicle with `engine` calibrated by `cal` (every field of the engine, the
    /// transmission and the shift rule; the accessory load, the fuel and η_dt stay the
    /// vehicle's).
    pub fn with_powertrain(self, cal: &Calibration, engine: Powertrain) -> Self {
        Vehicle {
            engine: Engine::calibrated(cal, &engine, self.engine.accessory_w, self.engine.fuel_kwh_per_gal),
            transmission: Transmission::calibrated(cal, &engine, self.transmission.drivetrain_efficiency),
            ..self
        }
    }

    /// A Test Car List car: this vehicle (its test weight and coast-down road load) with
    /// `engine` under `cal`, and the dynamometer's accessory load and drivetrain efficiency
    /// of `cal` (the test runs with the air conditioning off, and the coast-down already
    /// holds the driveline's spin losses).
    pub fn test_car(self, cal: &Calibration, engine: Powertrain) -> Self {
        let mut v = self.with_powertrain(cal, engine);
        v.engine.accessory_w = cal.accessory_w;
        v.transmission.drivetrain_efficiency = cal.drivetrain_efficiency;
        v
    }

    pub fn validate(&self) -> Result<()> {
        let (c, t) = (&self.chassis, &self.thesis);
        check_finite("vehicle.mass_kg", c.mass_kg, true)?;
        check_finite("vehicle.wheel_radius_m", c.wheel_radius_m, true)?;
        check_finite("vehicle.wheel_inertia_kgm2", c.wheel_inertia_kgm2, false)?;
        check_finite("vehicle.n_wheels", c.n_wheels, true)?;
        if c.n_wheels.fract() != 0.0 {
            return Err(Error::arg("vehicle.n_wheels", c.n_wheels, "must be a whole number >= 1"));
        }
        check_finite("vehicle.base_mpg", t.base_mpg, true)?;
        check_finite("vehicle.mpg_penalty_per_lb", t.mpg_penalty_per_lb, false)?;
        for name in ["package_length_m", "max_rbla_mass_kg", "min_axle_gear_m", "axle_room_m"] {
            let x = self.field(name).expect("a package field");
            if !(x.is_nan() || x > 0.0 && x.is_finite()) {
                return Err(Error::arg(&format!("vehicle.{name}"), x, "must be a number > 0, or not given"));
            }
        }
        check_finite("vehicle.rolling_resistance", self.road_load.rolling_resistance, false)?;
        check_finite("vehicle.drag_coefficient", self.road_load.drag_coefficient, false)?;
        check_finite("vehicle.frontal_area_m2", self.road_load.frontal_area_m2, false)?;
        check_finite("vehicle.air_density_kgm3", self.road_load.air_density_kgm3, false)?;
        check_finite("vehicle.accessory_w", self.engine.accessory_w, false)?;
        // (field, strictly positive): finite and > 0, or finite and >= 0
        for (name, x, positive) in [
            ("displacement_l", self.engine.displacement_l, true),
            ("rated_power_w", self.engine.rated_power_w, true),
            ("rated_rpm", self.engine.rated_rpm, true),
            ("idle_rpm", self.engine.idle_rpm, true),
            ("top_gear_rpm_per_mps", self.transmission.top_gear_rpm_per_mps, true),
            ("shift_rpm", self.transmission.shift_rpm, true),
            ("launch_rpm", self.transmission.launch_rpm, true),
            ("warm_up_s", self.engine.warm_up_s, true),
            ("friction_mep_pa", self.engine.friction_mep_pa, false),
            ("enrichment_per_mpa", self.engine.enrichment_per_mpa, false),
            ("engine_inertia_kgm2", self.engine.engine_inertia_kgm2, false),
            ("shift_rpm_per_power", self.transmission.shift_rpm_per_power, false),
            ("shift_rpm_per_mps2", self.transmission.shift_rpm_per_mps2, false),
            ("converter_lockup_mps", self.transmission.converter_lockup_mps, false),
            ("fuel_cut_speed_mps", self.engine.fuel_cut_speed_mps, false),
            ("cold_friction_factor", self.engine.cold_friction_factor, false),
        ] {
            check_finite(&format!("vehicle.{name}"), x, positive)?;
        }
        if !self.engine.friction_power_exponent.is_finite() {
            return Err(Error::arg("vehicle.friction_power_exponent", self.engine.friction_power_exponent, "must be finite"));
        }
        if !(self.transmission.open_converter_efficiency > 0.0 && self.transmission.open_converter_efficiency <= 1.0) {
            return Err(Error::arg("vehicle.open_converter_efficiency", self.transmission.open_converter_efficiency, "must lie in (0, 1]"));
        }
        if !(self.transmission.gears >= 0.0 && self.transmission.gears <= 20.0 && self.transmission.gears.fract() == 0.0) {
            return Err(Error::arg("vehicle.gears", self.transmission.gears, "must be a whole number from 0 (continuously variable) to 20"));
        }
        if !(self.transmission.gear_spread.is_nan() || (self.transmission.gear_spread >= 1.0 && self.transmission.gear_spread.is_finite())) {
            return Err(Error::arg("vehicle.gear_spread", self.transmission.gear_spread, "must be >= 1 (first over top gear), or not given"));
        }
        check_finite("vehicle.fuel_kwh_per_gal", self.engine.fuel_kwh_per_gal, true)?;
        for (name, x) in [("drivetrain_efficiency", self.transmission.drivetrain_efficiency), ("marginal_efficiency", self.engine.marginal_efficiency)] {
            if !(x > 0.0 && x <= 1.0) {
                return Err(Error::arg(&format!("vehicle.{name}"), x, "must lie in (0, 1]"));
            }
        }
        // the physical range of each field: no road vehicle lies outside (a tenfold margin or
        // more beyond the presets and the 568 measured cars); a value beyond only makes
        // infinite or NaN figures
        for &(name, lo, hi) in PHYSICAL_RANGES.iter() {
            let x = self.field(name).expect("a vehicle field");
            if !x.is_nan() && !(lo <= x && x <= hi) {
                return Err(Error::arg(&format!("vehicle.{name}"), format!("{x:?}"), &format!("must lie in {lo}..{hi}")));
            }
        }
        self.road_load.validate_coastdown()
    }

    /// The thesis fuel-economy metric (eqs. 5.5–5.6, docs/model.md section 7):
    /// η_f = η_f0 (1 + E_LA / E_r) − f W_RBLA, W_RBLA in lb. Returns mpg.
    pub fn thesis_mpg(&self, e_la_j: f64, e_r_j: f64, rbla_mass_kg: f64) -> f64 {
        self.thesis.base_mpg * (1.0 + e_la_j / e_r_j) - self.thesis.mpg_penalty_per_lb * rbla_mass_kg / KG_PER_LB
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn thesis_metric() {
        let v = Vehicle::thesis_sedan();
        // 10% of E_r back, 100 lb of RBLA: 27.4 · 1.1 − 0.29 = 29.85 mpg
        let mpg = v.thesis_mpg(0.1, 1.0, 100.0 * KG_PER_LB);
        assert!((mpg - 29.85).abs() < 1e-12, "{mpg}");
        assert!(Vehicle::preset("tank").is_err());
    }

    #[test]
    fn coastdown_that_turns_negative_is_refused() {
        let mut v = Vehicle::preset("midsize-sedan").unwrap();
        v.road_load.coastdown_a_n = 100.0;
        v.road_load.coastdown_b_n_per_mps = 1.0;
        v.road_load.coastdown_c_n_per_mps2 = 0.4;
        assert!(v.validate().is_ok());
        v.road_load.coastdown_b_n_per_mps = -20.0; // 400 > 4 · 100 · 0.4 = 160
        let e = v.validate().unwrap_err().to_string();
        assert!(e.contains("coastdown_b_n_per_mps") && e.contains("negative"), "{e}");
        v.road_load.coastdown_b_n_per_mps = 1.0;
        v.road_load.coastdown_a_n = -5.0;
        assert!(v.validate().is_err());
    }

    #[test]
    fn every_field_round_trips() {
        let mut v = Vehicle::thesis_sedan();
        for (i, f) in VEHICLE_FIELDS.iter().enumerate() {
            let x = if *f == "converter" { (i % 2) as f64 } else { i as f64 + 0.5 };
            assert!(v.set_field(f, x).unwrap());
            assert_eq!(v.field(f), Some(x));
        }
        assert!(!v.set_field("colour", 1.0).unwrap() && v.field("colour").is_none());
        assert_eq!(Vehicle::component_of("idle_rpm"), Some("engine"));
        assert_eq!(Vehicle::component_of("coastdown_a_n"), Some("road_load"));
        assert_eq!(Vehicle::component_of("mass_kg"), Some("chassis"));
        assert_eq!(Vehicle::component_of("package_length_m"), Some("package"));
        assert_eq!(Vehicle::component_of("colour"), None);
        // a bool takes 1 or 0 only, and says so
        let e = v.set_field("converter", 0.5).unwrap_err().to_string();
        assert!(e.contains("vehicle.converter") && e.contains("1 (yes) or 0 (no)"), "{e}");
    }
}
