//! The engine and transmission of the fuel model (docs/model.md section 7, the engine by speed
//! and load): which engine speed the transmission picks for a demanded power, and what
//! the engine burns at that speed and load.
//!
//! - **Transmission.** Fixed ratios spaced geometrically from first gear (the vehicle's
//!   `gear_spread` times top gear) to top gear (`top_gear_rpm_per_mps`, the Test Car List's
//!   N/V ratio), or a continuously variable ratio over the same span (`gears` = 0). The
//!   shift rule keeps the engine speed as low as it can: the highest gear (or the lowest
//!   CVT ratio) that keeps the engine at or above `shift_rpm`, raised with the demanded
//!   power (`shift_rpm_per_power` at rated power) and the acceleration
//!   (`shift_rpm_per_mps2`) the way a part-throttle upshift line moves with the pedal, and
//!   fast enough to give the power on a line through rated power at rated speed with a
//!   [`POWER_RESERVE`]. A manual gearbox is shifted by the driver, who follows the
//!   maker's recommended shift speeds on the dynamometer (40 CFR 86.128: the test runs
//!   manuals at the shift points the maker gives the buyer), later than an automatic's
//!   controller upshifts: the same rule from `manual_shift_rpm`.
//! - **Launch.** Below the speed where first gear turns the engine at `launch_rpm`, the
//!   engine runs at `launch_rpm` and the torque converter or the clutch slips, at speed
//!   ratio s = ω_in / ω_engine. A converter's efficiency is then s (2 − s), a torque ratio
//!   falling linearly from 2 at stall to 1 at coupling (the textbook converter
//!   characteristic, e.g. Guzzella and Sciarretta, *Vehicle Propulsion Systems*, 3rd ed.,
//!   2013, chapter 3), and below `converter_lockup_mps` the converter runs open, at
//!   `open_converter_efficiency` at best. A slipping friction clutch (manuals and
//!   automated manuals, `converter` 0) passes its torque unchanged: efficiency s.
//! - **Engine.** A Willans line in mean effective pressure (the Willans approximation of
//!   Guzzella and Sciarretta's chapter 3; Heywood, *Internal Combustion Engine
//!   Fundamentals*, 1988, chapter 13 on friction):
//!   fuel power = (P_e (1 + q p_me) + p_f V_d n / 2) / e, with p_me = P_e / (V_d n / 2) the
//!   brake mean effective pressure, n the engine speed in rev/s, e the marginal
//!   (Willans) efficiency and q the loss of efficiency at high load (mixture enrichment and
//!   spark retard). The friction and pumping mean effective pressure grows with speed as
//!   the Barnes-Moss correlation for spark-ignition engines in Heywood's chapter 13 (its
//!   0.05 bar per (1000 rpm)²; its constant and linear terms are fitted here, with pumping):
//!   p_f = (p_f0 + 5 kPa (N / 1000 rpm)²) (P_rated / V_d / 60 kW/L)^α, where the factor
//!   in specific power stands for what high-output engines add (bigger bearings, lower
//!   compression ratio with a turbocharger). At idle the engine turns at `idle_rpm` and
//!   carries the accessories.
//! - **Cold start.** On a cycle that starts cold ([`crate::cycle::Cycle::cold_start`]) the
//!   friction and pumping are (1 + c e^(−t/τ)) times the warm engine's, t the time since
//!   the start: cold oil is several times as viscous as warm (Heywood 1988, chapter 13,
//!   on friction against oil temperature), and a cold engine runs rich until the catalyst
//!   lights off, both fading as it warms. c (`cold_friction_factor`) is fitted on the Test
//!   Car List's cold first bags of FTP-75, the warm values held; τ (`warm_up_s`) is set.
//!
//! The global values (e, p_f0, α, q, the shift rule, the launch, lock-up and fuel-cut speeds,
//! the open converter's efficiency, the accessory load, η_dt and the engine inertia per
//! litre) are fitted once, on the shipped EPA Test Car List file only, by
//! `examples/fit_fuel.py`; nothing is fitted per vehicle.

use crate::vehicle::Vehicle;

/// The engine delivers at most this share of the power on the line through rated power
/// at rated speed; the shift rule keeps that margin (assumed, not fitted).
pub const POWER_RESERVE: f64 = 0.9;
/// The speed term of friction mean effective pressure, Pa per (1000 rpm)² (the Barnes-Moss
/// correlation, Heywood 1988, chapter 13).
pub const FRICTION_SPEED_PA: f64 = 5e3;
/// Specific power at which the friction factor is 1, W per m³ (60 kW/L).
pub const REFERENCE_SPECIFIC_POWER: f64 = 60e6;
/// Gear spread (first over top gear) of a transmission with `gears` fixed ratios, or of a
/// CVT (`gears` = 0), when the vehicle does not give it: typical spreads of production
/// gearboxes of each count (4-speed about 4.0, 6-speed Aisin TF-80 4.15 / 0.69 = 6.0,
/// 8-speed Toyota UA80 5.25 / 0.69 = 7.6, 9-speed ZF 9HP 4.70 / 0.48 = 9.8, 10-speed
/// Ford/GM 10R80 4.70 / 0.64 = 7.4, CVTs about 6.5).
pub fn default_gear_spread(gears: f64) -> f64 {
    match gears as u32 {
        0 | 1 => 6.5,
        2..=4 => 4.0,
        5 => 4.6,
        6 => 6.0,
        7 => 6.8,
        8 => 7.4,
        9 => 9.0,
        _ => 7.4,
    }
}

/// Generates [`Calibration`], [`CALIBRATION_FIELDS`] and the by-name accessors from one
/// list of fields, so they cannot fall out of step.
macro_rules! calibration {
    ($($(#[$doc:meta])* $name:ident),* $(,)?) => {
        /// The global values of the fuel model, the same for every vehicle of a fuel.
        #[derive(Debug, Clone, Copy, PartialEq)]
        pub struct Calibration {
            $($(#[$doc])* pub $name: f64,)*
        }

        named_fields!(Calibration, CALIBRATION_FIELDS, [$($name),*]);
    };
}

calibration!(
    marginal_efficiency,
    friction_mep_pa,
    friction_power_exponent,
    enrichment_per_mpa,
    /// J_e per litre of displacement, kg·m²/L
    engine_inertia_kgm2_per_l,
    idle_rpm,
    shift_rpm,
    /// `shift_rpm` of a manual gearbox, shifted by the driver
    manual_shift_rpm,
    shift_rpm_per_power,
    shift_rpm_per_mps2,
    launch_rpm,
    /// below this speed a torque converter runs open, at `open_converter_efficiency`
    converter_lockup_mps,
    open_converter_efficiency,
    fuel_cut_speed_mps,
    /// c: the cold engine's friction and pumping over the warm one's, less 1, at the start
    cold_friction_factor,
    /// τ: the time constant of the warm-up, s
    warm_up_s,
    /// for the Test Car List's cars (dynamometer tests run with the air conditioning off;
    /// their coast-down road load already holds the driveline's spin losses)
    accessory_w,
    drivetrain_efficiency,
);

/// Gasoline engines: fitted by `examples/fit_fuel.py` on the shipped EPA Test Car List file
/// (hot UDDS, HWFET and US06 of every row it can build), within the physical bounds it
/// states, rounded; the idle speed (750 rpm) is set, not fitted. The Willans slope and η_dt
/// end at their upper bounds (0.45, 0.98), the accessory load near its (800 W). The cold
/// start's c is fitted last, on FTP-75's cold first bags with the warm values held, at a
/// warm-up time constant set to 150 s (a bag's total fixes only the integral of c e^(−t/τ)).
pub const GASOLINE: Calibration = Calibration {
    marginal_efficiency: 0.45,
    friction_mep_pa: 132.0e3,
    friction_power_exponent: 0.5167,
    enrichment_per_mpa: 0.1412,
    engine_inertia_kgm2_per_l: 0.1195,
    idle_rpm: 750.0,
    shift_rpm: 1114.0,
    manual_shift_rpm: 1429.0,
    shift_rpm_per_power: 1031.0,
    shift_rpm_per_mps2: 1059.0,
    launch_rpm: 1332.0,
    converter_lockup_mps: 10.0,
    open_converter_efficiency: 0.8013,
    fuel_cut_speed_mps: 6.0,
    cold_friction_factor: 1.659,
    warm_up_s: 150.0,
    accessory_w: 795.0,
    drivetrain_efficiency: 0.98,
};

/// Diesel engines (the bus and the refuse truck), assumed, not fitted: no throttle, so
/// less pumping (p_f0 110 kPa, Heywood's diesel friction of about 1 bar), a steeper Willans
/// line (e 0.46), heavy flywheels (0.25 kg·m²/L), and the low speeds of an engine rated
/// near 2,100 rpm (idle 650, shift from 1,000, launch at 900 rpm); cold, the friction of
/// cold oil alone (no warm-up enrichment) on a heavier engine that warms more slowly.
pub const DIESEL: Calibration = Calibration {
    marginal_efficiency: 0.46,
    friction_mep_pa: 110e3,
    friction_power_exponent: 0.0,
    enrichment_per_mpa: 0.05,
    engine_inertia_kgm2_per_l: 0.25,
    idle_rpm: 650.0,
    shift_rpm: 1000.0,
    manual_shift_rpm: 1000.0,
    shift_rpm_per_power: 600.0,
    shift_rpm_per_mps2: 200.0,
    launch_rpm: 900.0,
    converter_lockup_mps: 6.0,
    open_converter_efficiency: 0.92,
    fuel_cut_speed_mps: 4.0,
    cold_friction_factor: 1.0,
    warm_up_s: 300.0,
    accessory_w: 2000.0,
    drivetrain_efficiency: 0.9,
};

/// The engine's operating point for one step.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct OperatingPoint {
    /// engine speed, rpm
    pub rpm: f64,
    /// efficiency of the launch device (1 when the converter is coupled)
    pub launch_efficiency: f64,
}

/// Engine speed and launch efficiency at vehicle speed `v_mps`, acceleration `a_mps2`,
/// wheel power `p_wheel_w` (≥ 0).
pub fn operating_point(veh: &Vehicle, v_mps: f64, a_mps2: f64, p_wheel_w: f64) -> OperatingPoint {
    let p = p_wheel_w.max(0.0);
    let load = (p / veh.rated_power_w).min(1.0);
    let need = (veh.shift_rpm + veh.shift_rpm_per_power * load + veh.shift_rpm_per_mps2 * a_mps2.max(0.0))
        .max(veh.rated_rpm * p / (POWER_RESERVE * veh.rated_power_w));
    let top = v_mps * veh.top_gear_rpm_per_mps;
    let spread = veh.spread();
    let gear_rpm = if veh.gears < 1.0 {
        need.clamp(top, top * spread)
    } else {
        // the highest gear whose engine speed reaches `need`; first gear if none does
        let n = veh.gears.round() as i32;
        let step = spread.powf(1.0 / (n - 1).max(1) as f64);
        let mut rpm = top;
        let mut g = n;
        while rpm < need && g > 1 {
            rpm *= step;
            g -= 1;
        }
        rpm
    };
    let rpm = gear_rpm.max(veh.launch_rpm);
    let s = (gear_rpm / rpm).max(1e-6);
    let launch_efficiency = if veh.converter == 0.0 {
        s
    } else {
        let open = if v_mps < veh.converter_lockup_mps { veh.open_converter_efficiency } else { 1.0 };
        (s * (2.0 - s)).min(open)
    };
    OperatingPoint { rpm, launch_efficiency }
}

/// Friction and pumping power of the engine turning at `rpm`, W.
pub fn friction_w(veh: &Vehicle, rpm: f64) -> f64 {
    let vd = veh.displacement_l * 1e-3;
    let k = rpm / 1000.0;
    let factor = (veh.rated_power_w / vd / REFERENCE_SPECIFIC_POWER).powf(veh.friction_power_exponent);
    (veh.friction_mep_pa + FRICTION_SPEED_PA * k * k) * factor * vd * rpm / 120.0
}

/// Brake mean effective pressure of a four-stroke engine giving `p_engine_w` at `rpm`,
/// p_me = P_e / (V_d n / 2) with n in rev/s, MPa.
fn bmep_mpa(veh: &Vehicle, p_engine_w: f64, rpm: f64) -> f64 {
    let swept_m3_per_s = veh.displacement_l * 1e-3 * rpm / 120.0;
    p_engine_w / swept_m3_per_s * 1e-6
}

/// How many times the warm engine's friction and pumping a cold-started engine has `t_s`
/// after its start, 1 + c e^(−t/τ) (1 on a warm start).
pub fn cold_friction(veh: &Vehicle, cold_start: bool, t_s: f64) -> f64 {
    if cold_start { 1.0 + veh.cold_friction_factor * (-t_s / veh.warm_up_s).exp() } else { 1.0 }
}

/// Fuel power of the engine giving brake power `p_engine_w` (≥ 0) at `rpm` with `cold`
/// times its warm friction ([`cold_friction`]), W, and its derivative in the brake power.
pub fn fuel_power_w(veh: &Vehicle, p_engine_w: f64, rpm: f64, cold: f64) -> (f64, f64) {
    let bmep_mpa = bmep_mpa(veh, p_engine_w, rpm);
    let q = veh.enrichment_per_mpa;
    let fuel = (p_engine_w * (1.0 + q * bmep_mpa) + cold * friction_w(veh, rpm)) / veh.marginal_efficiency;
    (fuel, (1.0 + 2.0 * q * bmep_mpa) / veh.marginal_efficiency)
}

/// The Willans line's loss at high load, q p_me P_e, W of work (a part of
/// [`fuel_power_w`]'s numerator, for the bookkeeping).
pub fn enrichment_w(veh: &Vehicle, p_engine_w: f64, rpm: f64) -> f64 {
    veh.enrichment_per_mpa * bmep_mpa(veh, p_engine_w, rpm) * p_engine_w
}

/// Fuel power at idle with the accessories on and `cold` times the warm friction, W.
pub fn idle_fuel_w(veh: &Vehicle, cold: f64) -> f64 {
    fuel_power_w(veh, veh.accessory_w, veh.idle_rpm, cold).0
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::vehicle::Powertrain;

    #[test]
    fn the_highest_gear_that_keeps_the_engine_above_the_shift_line() {
        let v = Vehicle::preset("midsize-sedan").unwrap();
        // cruising fast: top gear
        let op = operating_point(&v, 30.0, 0.0, 15e3);
        assert!((op.rpm - 30.0 * v.top_gear_rpm_per_mps).abs() < 1e-9 && op.launch_efficiency == 1.0);
        // creeping: the converter slips at launch_rpm, efficiency below 1
        let op = operating_point(&v, 0.5, 1.0, 2e3);
        assert_eq!(op.rpm, v.launch_rpm);
        assert!(op.launch_efficiency > 0.0 && op.launch_efficiency < 1.0);
        // more power never lowers the engine speed
        let mut last = 0.0;
        for p in [0.0, 5e3, 20e3, 50e3, 100e3] {
            let rpm = operating_point(&v, 15.0, 0.5, p).rpm;
            assert!(rpm >= last);
            last = rpm;
        }
    }

    #[test]
    fn a_slipping_clutch_passes_its_torque_and_a_driver_shifts_later() {
        let automatic = Vehicle::preset("midsize-sedan").unwrap();
        let mut clutch = automatic.clone();
        clutch.converter = 0.0;
        // creeping at a speed ratio s: the converter multiplies torque, the clutch does not
        let (a, c) = (operating_point(&automatic, 0.5, 1.0, 2e3), operating_point(&clutch, 0.5, 1.0, 2e3));
        let s = 0.5 * automatic.top_gear_rpm_per_mps * automatic.spread() / automatic.launch_rpm;
        assert!((c.launch_efficiency - s).abs() < 1e-12 && c.launch_efficiency < a.launch_efficiency, "{c:?} {a:?}");
        let powertrain = |manual| Powertrain {
            displacement_l: 2.0, rated_power_w: 100e3, rated_rpm: 6000.0, gears: 6.0, top_gear_rpm_per_mps: 60.0,
            converter: false, manual,
        };
        let manual = automatic.clone().test_car(&GASOLINE, powertrain(true));
        let automated = automatic.test_car(&GASOLINE, powertrain(false));
        assert_eq!((manual.shift_rpm, automated.shift_rpm), (GASOLINE.manual_shift_rpm, GASOLINE.shift_rpm));
        assert!(operating_point(&manual, 12.0, 0.0, 5e3).rpm > operating_point(&automated, 12.0, 0.0, 5e3).rpm);
    }

    #[test]
    fn a_cold_engine_starts_with_more_friction_and_warms_up() {
        let v = Vehicle::preset("midsize-sedan").unwrap();
        assert_eq!(cold_friction(&v, false, 0.0), 1.0);
        assert_eq!(cold_friction(&v, true, 0.0), 1.0 + v.cold_friction_factor);
        let late = cold_friction(&v, true, 10.0 * v.warm_up_s);
        assert!(late > 1.0 && late - 1.0 < 1e-4 * v.cold_friction_factor);
        let (warm, slope) = fuel_power_w(&v, 10e3, 1500.0, 1.0);
        let (cold, cold_slope) = fuel_power_w(&v, 10e3, 1500.0, 2.0);
        assert!((cold - warm - friction_w(&v, 1500.0) / v.marginal_efficiency).abs() < 1e-9 * cold);
        assert_eq!(slope, cold_slope); // friction does not change the marginal fuel
    }

    #[test]
    fn a_cvt_holds_the_shift_line_inside_its_ratio_span() {
        let mut v = Vehicle::preset("midsize-sedan").unwrap();
        v.gears = 0.0;
        let op = operating_point(&v, 15.0, 0.0, 8e3);
        let top = 15.0 * v.top_gear_rpm_per_mps;
        assert!(op.rpm >= top && op.rpm <= top * v.spread());
    }

    #[test]
    fn fuel_grows_with_load_and_speed_and_its_slope_is_its_derivative() {
        let v = Vehicle::preset("midsize-sedan").unwrap();
        let (f1, d1) = fuel_power_w(&v, 10e3, 1500.0, 1.0);
        let central = (fuel_power_w(&v, 10e3 + 1.0, 1500.0, 1.0).0 - fuel_power_w(&v, 10e3 - 1.0, 1500.0, 1.0).0) / 2.0;
        assert!((central - d1).abs() < 1e-9 * d1, "{central} {d1}");
        assert!(fuel_power_w(&v, 10e3, 2500.0, 1.0).0 > f1 && fuel_power_w(&v, 20e3, 1500.0, 1.0).0 > f1);
        // brake efficiency below the marginal one, and below 45% anywhere
        for (p, n) in [(5e3, 1200.0), (30e3, 2000.0), (100e3, 5000.0)] {
            let eff = p / fuel_power_w(&v, p, n, 1.0).0;
            assert!(eff < v.marginal_efficiency && eff < 0.45, "{eff}");
        }
    }
}
