//! The vehicle presets, each with its sources: the thesis' sedan, a measured mid-size sedan,
//! representative light vehicles of their classes, and heavy vehicles from public data.

use super::{Chassis, Package, Powertrain, RoadLoad, ThesisMetric, Vehicle, DIESEL_KWH_PER_GAL, GASOLINE_KWH_PER_GAL};
use crate::vehicle::engine::{Calibration, Engine, Transmission, DIESEL, GASOLINE};
use crate::error::{Error, Result};

impl Vehicle {
    /// The thesis' 2000 lb sedan (Nieman 2014, ch. 5): 907.2 kg, 12 in rolling radius
    /// (0.3048 m, docs/model.md section 10), 27.4 mpg on UDDS, 0.0029 mpg/lb (middle of the
    /// thesis' 0.0018–0.0040 range). Wheel inertia 0.8 kg·m² (docs/model.md section 5). The
    /// thesis has no road load or engine; for the physical model: a small sedan of C_d 0.33,
    /// 1.9 m², C_rr 0.009, 500 W accessories, η_dt 0.85, a 1.6 L 80 kW engine with a 5-speed
    /// manual gearbox at 30 rpm/mph in top gear (assumed).
    pub fn thesis_sedan() -> Self {
        let engine = Powertrain { displacement_l: 1.6, rated_power_w: 80e3, rated_rpm: 6000.0, gears: 5.0, top_gear_rpm_per_mps: 67.0, converter: false, manual: true };
        Vehicle {
            name: "thesis-sedan".into(),
            chassis: Chassis { mass_kg: 907.2, wheel_radius_m: 0.3048, wheel_inertia_kgm2: 0.8, n_wheels: 4.0 },
            thesis: ThesisMetric { base_mpg: 27.4, mpg_penalty_per_lb: 0.0029 },
            road_load: RoadLoad {
                rolling_resistance: 0.009,
                drag_coefficient: 0.33,
                frontal_area_m2: 1.9,
                air_density_kgm3: 1.2,
                coastdown_a_n: f64::NAN,
                coastdown_b_n_per_mps: f64::NAN,
                coastdown_c_n_per_mps2: f64::NAN,
            },
            engine: Engine::calibrated(&GASOLINE, &engine, 500.0, GASOLINE_KWH_PER_GAL),
            transmission: Transmission::calibrated(&GASOLINE, &engine, 0.85),
            package: Package::NONE,
            duty_cycles: Vec::new(),
        }
    }

    /// A road vehicle from its road load and powertrain; thesis-metric fields are those of
    /// the thesis sedan except `base_mpg` (its own physical-model UDDS figure, rounded).
    #[allow(clippy::too_many_arguments)]
    fn road(
        name: &str,
        mass_kg: f64,
        (rolling_resistance, drag_coefficient, frontal_area_m2): (f64, f64, f64),
        (wheel_radius_m, wheel_inertia_kgm2, n_wheels): (f64, f64, f64),
        (drivetrain_efficiency, accessory_w): (f64, f64),
        (cal, engine, fuel_kwh_per_gal): (&Calibration, Powertrain, f64),
        base_mpg: f64,
    ) -> Self {
        let base = Vehicle::thesis_sedan();
        Vehicle {
            name: name.into(),
            chassis: Chassis { mass_kg, wheel_radius_m, wheel_inertia_kgm2, n_wheels },
            thesis: ThesisMetric { base_mpg, ..base.thesis },
            road_load: RoadLoad { rolling_resistance, drag_coefficient, frontal_area_m2, ..base.road_load },
            engine: Engine::calibrated(cal, &engine, accessory_w, fuel_kwh_per_gal),
            transmission: Transmission::calibrated(cal, &engine, drivetrain_efficiency),
            ..base
        }
    }

    /// A heavy vehicle: the built-in cycles it works on (cycles/heavy_duty/PROVENANCE.md),
    /// which a run with no cycle given uses, and its package (the longest spring and the
    /// length of countershaft along its axle; the rest the sized space's defaults). The
    /// packages are assumed: about the wheelbase less the room the axles' own hardware
    /// takes (a 40-ft bus's 7.3 m, a refuse truck's 5.3 m, a Class 4 box truck's 4.3 m),
    /// and the non-driven axle's track less the tyres, hubs and brakes (a bus's and a
    /// refuse truck's front axle, about 2.1 m: 1.5 m; a Class 4 box truck's, about 1.7 m:
    /// 1.2 m).
    fn heavy(self, duty_cycles: &[&str], package_length_m: f64, axle_room_m: f64) -> Self {
        Vehicle {
            duty_cycles: duty_cycles.iter().map(|c| c.to_string()).collect(),
            package: Package { package_length_m, axle_room_m, ..Package::NONE },
            ..self
        }
    }

    /// The presets. `midsize-sedan` is the public FASTSim 2012 Ford Fusion (1644 kg test
    /// mass, C_d 0.393, 2.12 m², C_rr 0.007, r_w 0.326 m, 4 × 0.82 kg·m², 700 W, η 0.875,
    /// 130.5 kW 2.5 L engine; its 6F35 six-speed at 0.746 × 3.39 in top gear, 74 rpm per m/s);
    /// the light ones after it are representative vehicles of their class (assumed values,
    /// not a particular model): a compact car with a CVT, an SUV with an 8-speed, a delivery
    /// van with a 10-speed; the heavy ones (a transit bus, a refuse truck, a box truck) are
    /// built from public parameters, named at each. Gasoline engines carry the fitted [`GASOLINE`] calibration,
    /// diesels the assumed [`DIESEL`] one. `base_mpg` is each preset's own physical-model
    /// UDDS figure. Over 80 lines: the list of presets, each with its sources beside it.
    pub fn presets() -> Vec<Vehicle> {
        let (gas, diesel) = (GASOLINE_KWH_PER_GAL, DIESEL_KWH_PER_GAL);
        // automatics and CVTs, all with torque converters
        let engine = |displacement_l, rated_power_w, rated_rpm, gears, top_gear_rpm_per_mps| Powertrain {
            displacement_l,
            rated_power_w,
            rated_rpm,
            gears,
            top_gear_rpm_per_mps,
            converter: true,
            manual: false,
        };
        vec![
            Vehicle::thesis_sedan(),
            Vehicle::road(
                "midsize-sedan",
                1644.0,
                (0.007, 0.393, 2.12),
                (0.326, 0.82, 4.0),
                (0.875, 700.0),
                (&GASOLINE, engine(2.5, 130.5e3, 6000.0, 6.0, 74.0), gas),
                31.6,
            ),
            Vehicle::road(
                "compact-car",
                1300.0,
                (0.008, 0.30, 2.0),
                (0.31, 0.7, 4.0),
                (0.88, 500.0),
                (&GASOLINE, engine(1.8, 103e3, 6400.0, 0.0, 51.0), gas),
                43.4,
            ),
            Vehicle::road(
                "suv",
                2100.0,
                (0.009, 0.40, 2.9),
                (0.37, 1.2, 4.0),
                (0.85, 900.0),
                (&GASOLINE, engine(3.5, 210e3, 6300.0, 8.0, 56.0), gas),
                22.7,
            ),
            Vehicle::road(
                "delivery-van",
                3500.0,
                (0.009, 0.45, 4.5),
                (0.36, 1.5, 4.0),
                (0.85, 1200.0),
                (&GASOLINE, engine(3.5, 205e3, 6000.0, 10.0, 63.0), gas),
                15.9,
            ),
            // The heavy vehicles from the public parameters of cycles/heavy_duty/PROVENANCE.md
            // (the sources named there), diesel engines under the assumed [`DIESEL`]
            // calibration and converter automatics. A 40-ft transit bus, the Nova RTS-06 of
            // ADVISOR's VEH_RTS06.m and WH_HEAVY.m: 12,156 kg curb + 1,837 kg (27
            // passengers), C_d 0.79, 7.90 m², C_rr 0.00938, r_w 0.5 m; 250 kW (NREL T3CO's
            // diesel transit bus) from 8.9 L; an Allison B400R-type six-speed at 0.65 in top
            // over a 4.88 axle (60.6 rpm per m/s); 5 kW of auxiliaries besides traction
            // (alternator, air compressor, fan; assumed, no air conditioning).
            Vehicle::road(
                "city-bus",
                13_993.0,
                (0.00938, 0.79, 7.90),
                (0.5, 10.0, 6.0),
                (0.85, 5_000.0),
                (&DIESEL, engine(8.9, 250e3, 2200.0, 6.0, 60.6), diesel),
                6.05,
            )
            .heavy(&["manhattan", "orange_county_bus"], 6.0, 1.5),
            // A refuse collection truck (Schmid et al., IEEE Trans. Transp. Electrification,
            // 2020): 15,250 kg empty, 26,000 kg full, run half full over a route (20,625 kg);
            // C_d 0.63, 8.58 m², C_rr 0.007; 235 kW diesel (11.9 L assumed); the body's
            // hydraulics 10 kW on average and 2 kW of auxiliaries: 12 kW besides traction;
            // an Allison 4500 RDS-type six-speed at 0.75 over a 6.14 axle on r_w 0.52 m
            // (84.6 rpm per m/s).
            Vehicle::road(
                "refuse-truck",
                20_625.0,
                (0.007, 0.63, 8.58),
                (0.52, 15.0, 10.0),
                (0.85, 12_000.0),
                (&DIESEL, engine(11.9, 235e3, 2100.0, 6.0, 84.6), diesel),
                4.3,
            )
            .heavy(&["ny_garbage_truck", "orange_county_refuse"], 4.5, 1.5),
            // A Class 4 box truck, the Isuzu NPR HD of NREL FASTSim's vehicle database
            // (Class_4_Box_Truck.csv): 6,590 kg, C_d 0.608, 8.686 m², C_rr 0.0127, 212 kW;
            // a diesel of 6.7 L assumed, a six-speed automatic at 0.61 over a 5.38 axle on
            // 19.5 in wheels, r_w 0.39 m (80.4 rpm per m/s); 2 kW of auxiliaries (assumed).
            Vehicle::road(
                "box-truck",
                6_590.0,
                (0.0127, 0.608, 8.686),
                (0.39, 5.0, 6.0),
                (0.85, 2_000.0),
                (&DIESEL, engine(6.7, 212e3, 2600.0, 6.0, 80.4), diesel),
                10.2,
            )
            .heavy(&["cshvr", "nyc_composite"], 3.5, 1.2),
        ]
    }

    pub fn preset(name: &str) -> Result<Vehicle> {
        Vehicle::presets().into_iter().find(|v| v.name == name).ok_or_else(|| {
            let known: Vec<_> = Vehicle::presets().into_iter().map(|v| v.name).collect();
            Error::arg("vehicle", name, &format!("unknown; known: {}", known.join(", ")))
        })
    }
}
