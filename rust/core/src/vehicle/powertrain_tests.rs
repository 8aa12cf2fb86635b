//! The engine model ([`crate::vehicle::engine`]) on the presets' powertrains: gears, launch, cold
//! start and fuel.

use crate::vehicle::engine::*;
use crate::vehicle::Vehicle;

#[test]
fn the_highest_gear_that_keeps_the_engine_above_the_shift_line() {
    let v = Vehicle::preset("midsize-sedan").unwrap();
    // cruising fast: top gear
    let op = operating_point(&v.engine, &v.transmission, 30.0, 0.0, 15e3);
    assert!((op.rpm - 30.0 * v.transmission.top_gear_rpm_per_mps).abs() < 1e-9 && op.launch_efficiency == 1.0);
    // creeping: the converter slips at launch_rpm, efficiency below 1
    let op = operating_point(&v.engine, &v.transmission, 0.5, 1.0, 2e3);
    assert_eq!(op.rpm, v.transmission.launch_rpm);
    assert!(op.launch_efficiency > 0.0 && op.launch_efficiency < 1.0);
    // more power never lowers the engine speed
    let mut last = 0.0;
    for p in [0.0, 5e3, 20e3, 50e3, 100e3] {
        let rpm = operating_point(&v.engine, &v.transmission, 15.0, 0.5, p).rpm;
        assert!(rpm >= last);
        last = rpm;
    }
}

#[test]
fn a_slipping_clutch_passes_its_torque_and_a_driver_shifts_later() {
    let automatic = Vehicle::preset("midsize-sedan").unwrap();
    let mut clutch = automatic.clone();
    clutch.transmission.converter = false;
    // creeping at a speed ratio s: the converter multiplies torque, the clutch does not
    let (a, c) = (operating_point(&automatic.engine, &automatic.transmission, 0.5, 1.0, 2e3), operating_point(&clutch.engine, &clutch.transmission, 0.5, 1.0, 2e3));
    let s = 0.5 * automatic.transmission.top_gear_rpm_per_mps * automatic.transmission.spread() / automatic.transmission.launch_rpm;
    assert!((c.launch_efficiency - s).abs() < 1e-12 && c.launch_efficiency < a.launch_efficiency, "{c:?} {a:?}");
    let powertrain = |manual| Powertrain {
        displacement_l: 2.0, rated_power_w: 100e3, rated_rpm: 6000.0, gears: 6.0, top_gear_rpm_per_mps: 60.0,
        converter: false, manual,
    };
    let manual = automatic.clone().test_car(&GASOLINE, powertrain(true));
    let automated = automatic.test_car(&GASOLINE, powertrain(false));
    assert_eq!((manual.transmission.shift_rpm, automated.transmission.shift_rpm), (GASOLINE.manual_shift_rpm, GASOLINE.shift_rpm));
    // the driver's later upshift: never a higher gear than the controller's, at some speeds a lower one
    let rpm = |v: &Vehicle, speed: f64| operating_point(&v.engine, &v.transmission, speed, 0.0, 5e3).rpm;
    let speeds: Vec<f64> = (1..=40).map(f64::from).collect();
    assert!(speeds.iter().all(|&s| rpm(&manual, s) >= rpm(&automated, s)));
    assert!(speeds.iter().any(|&s| rpm(&manual, s) > rpm(&automated, s)));
}

#[test]
fn a_cold_engine_starts_with_more_friction_and_warms_up() {
    let v = Vehicle::preset("midsize-sedan").unwrap();
    assert_eq!(cold_friction(&v.engine, false, 0.0), 1.0);
    assert_eq!(cold_friction(&v.engine, true, 0.0), 1.0 + v.engine.cold_friction_factor);
    let late = cold_friction(&v.engine, true, 10.0 * v.engine.warm_up_s);
    assert!(late > 1.0 && late - 1.0 < 1e-4 * v.engine.cold_friction_factor);
    let (warm, slope) = fuel_power_w(&v.engine, 10e3, 1500.0, 1.0);
    let (cold, cold_slope) = fuel_power_w(&v.engine, 10e3, 1500.0, 2.0);
    assert!((cold - warm - friction_w(&v.engine, 1500.0) / v.engine.marginal_efficiency).abs() < 1e-9 * cold);
    assert_eq!(slope, cold_slope); // friction does not change the marginal fuel
}

#[test]
fn a_cvt_holds_the_shift_line_inside_its_ratio_span() {
    let mut v = Vehicle::preset("midsize-sedan").unwrap();
    v.transmission.gears = 0.0;
    let op = operating_point(&v.engine, &v.transmission, 15.0, 0.0, 8e3);
    let top = 15.0 * v.transmission.top_gear_rpm_per_mps;
    assert!(op.rpm >= top && op.rpm <= top * v.transmission.spread());
}

#[test]
fn fuel_grows_with_load_and_speed_and_its_slope_is_its_derivative() {
    let v = Vehicle::preset("midsize-sedan").unwrap();
    let (f1, d1) = fuel_power_w(&v.engine, 10e3, 1500.0, 1.0);
    let central = (fuel_power_w(&v.engine, 10e3 + 1.0, 1500.0, 1.0).0 - fuel_power_w(&v.engine, 10e3 - 1.0, 1500.0, 1.0).0) / 2.0;
    assert!((central - d1).abs() < 1e-9 * d1, "{central} {d1}");
    assert!(fuel_power_w(&v.engine, 10e3, 2500.0, 1.0).0 > f1 && fuel_power_w(&v.engine, 20e3, 1500.0, 1.0).0 > f1);
    // brake efficiency below the marginal one, and below 45% anywhere
    for (p, n) in [(5e3, 1200.0), (30e3, 2000.0), (100e3, 5000.0)] {
        let eff = p / fuel_power_w(&v.engine, p, n, 1.0).0;
        assert!(eff < v.engine.marginal_efficiency && eff < 0.45, "{eff}");
    }
}
