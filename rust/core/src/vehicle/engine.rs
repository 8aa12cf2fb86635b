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

/// The engine of a vehicle (a component of [`crate::vehicle::Vehicle`]): its size and
/// rating, its fuel model (the Willans line, friction and pumping, the cold start), its
/// fuel and the accessory load it carries.
#[derive(Debug, Clone, PartialEq)]
pub struct Engine {
    /// displacement V_d, L; rated power, W, at rated speed, rpm
    pub displacement_l: f64,
    pub rated_power_w: f64,
    pub rated_rpm: f64,
    /// e, the Willans line's marginal efficiency
    pub marginal_efficiency: f64,
    /// p_f0, friction and pumping mean effective pressure at zero speed, Pa, and α, its
    /// growth with specific power
    pub friction_mep_pa: f64,
    pub friction_power_exponent: f64,
    /// q, the Willans line's loss of efficiency with load, per MPa of p_me
    pub enrichment_per_mpa: f64,
    /// J_e, engine and converter inertia, kg·m²
    pub engine_inertia_kgm2: f64,
    pub idle_rpm: f64,
    /// accessory load on the engine while it runs, W
    pub accessory_w: f64,
    pub fuel_kwh_per_gal: f64,
    /// below this speed a decelerating car idles instead of cutting fuel, m/s
    pub fuel_cut_speed_mps: f64,
    /// a cold start's extra friction and pumping at the start, over the warm engine's, and
    /// the warm-up's time constant, s ([`cold_friction`])
    pub cold_friction_factor: f64,
    pub warm_up_s: f64,
}

/// The transmission of a vehicle (a component of [`crate::vehicle::Vehicle`]): the
/// drivetrain's efficiency, the ratios, the shift rule and the launch device.
#[derive(Debug, Clone, PartialEq)]
pub struct Transmission {
    /// η_dt, wheel work per unit of engine work
    pub drivetrain_efficiency: f64,
    /// fixed ratios (0: continuously variable), engine rpm per m/s in top gear, first over
    /// top gear (NaN: typical for the gear count)
    pub gears: f64,
    pub top_gear_rpm_per_mps: f64,
    pub gear_spread: f64,
    /// the shift rule: lowest engine speed, rpm, raised by `shift_rpm_per_power` at rated
    /// power and by `shift_rpm_per_mps2` per m/s² of acceleration
    pub shift_rpm: f64,
    pub shift_rpm_per_power: f64,
    pub shift_rpm_per_mps2: f64,
    /// engine speed while the torque converter or the clutch slips at launch, rpm
    pub launch_rpm: f64,
    /// a torque converter (true), or a friction clutch (manuals and automated manuals)
    pub converter: bool,
    /// below this speed a torque converter runs open, at this efficiency
    pub converter_lockup_mps: f64,
    pub open_converter_efficiency: f64,
}

impl Transmission {
    /// First over top gear: the transmission's own, or typical for its gear count.
    pub fn spread(&self) -> f64 {
        if self.gear_spread.is_nan() { default_gear_spread(self.gears) } else { self.gear_spread }
    }
}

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

        named_fields!(Calibration, CALIBRATION_FIELDS, "calibration", [$($name),*]);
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
/// states, rounded to four figures; the idle speed (750 rpm) is set, not fitted. The engine
/// inertia and η_dt end at their upper bounds (0.12 kg·m²/L, 0.98), the open converter's
/// efficiency inside its range; the engine's rotation is the store of fuel.rs. The cold
/// start's c is fitted last, on FTP-75's cold first bags with the warm values held, at a
/// warm-up time constant set to 150 s (a bag's total fixes only the integral of c e^(−t/τ)).
pub const GASOLINE: Calibration = Calibration {
    marginal_efficiency: 0.4489,
    friction_mep_pa: 125.1e3,
    friction_power_exponent: 0.4655,
    enrichment_per_mpa: 0.1698,
    engine_inertia_kgm2_per_l: 0.12,
    idle_rpm: 750.0,
    shift_rpm: 1166.0,
    manual_shift_rpm: 1431.0,
    shift_rpm_per_power: 962.6,
    shift_rpm_per_mps2: 1080.0,
    launch_rpm: 1310.0,
    converter_lockup_mps: 10.0,
    open_converter_efficiency: 0.8096,
    fuel_cut_speed_mps: 10.0,
    cold_friction_factor: 1.81,
    warm_up_s: 150.0,
    accessory_w: 770.6,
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

/// An engine and its transmission, as the presets and the Test Car List give them.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Powertrain {
    pub displacement_l: f64,
    pub rated_power_w: f64,
    pub rated_rpm: f64,
    /// fixed ratios; 0 for a CVT
    pub gears: f64,
    pub top_gear_rpm_per_mps: f64,
    /// a torque converter (automatics and most CVTs; not manuals or automated manuals)
    pub converter: bool,
    /// shifted by the driver (a manual gearbox), not by a controller
    pub manual: bool,
}

impl Engine {
    /// The engine of `pt` under the fuel's calibration `cal`, carrying `accessory_w` and
    /// burning a fuel of `fuel_kwh_per_gal`.
    pub fn calibrated(cal: &Calibration, pt: &Powertrain, accessory_w: f64, fuel_kwh_per_gal: f64) -> Self {
        Engine {
            displacement_l: pt.displacement_l,
            rated_power_w: pt.rated_power_w,
            rated_rpm: pt.rated_rpm,
            marginal_efficiency: cal.marginal_efficiency,
            friction_mep_pa: cal.friction_mep_pa,
            friction_power_exponent: cal.friction_power_exponent,
            enrichment_per_mpa: cal.enrichment_per_mpa,
            engine_inertia_kgm2: cal.engine_inertia_kgm2_per_l * pt.displacement_l,
            idle_rpm: cal.idle_rpm,
            accessory_w,
            fuel_kwh_per_gal,
            fuel_cut_speed_mps: cal.fuel_cut_speed_mps,
            cold_friction_factor: cal.cold_friction_factor,
            warm_up_s: cal.warm_up_s,
        }
    }
}

impl Transmission {
    /// The transmission of `pt` under the fuel's calibration `cal` (its shift rule: a
    /// driver's for a manual gearbox), with the drivetrain's `drivetrain_efficiency`.
    pub fn calibrated(cal: &Calibration, pt: &Powertrain, drivetrain_efficiency: f64) -> Self {
        Transmission {
            drivetrain_efficiency,
            gears: pt.gears,
            top_gear_rpm_per_mps: pt.top_gear_rpm_per_mps,
            gear_spread: f64::NAN,
            shift_rpm: if pt.manual { cal.manual_shift_rpm } else { cal.shift_rpm },
            shift_rpm_per_power: cal.shift_rpm_per_power,
            shift_rpm_per_mps2: cal.shift_rpm_per_mps2,
            launch_rpm: cal.launch_rpm,
            converter: pt.converter,
            converter_lockup_mps: cal.converter_lockup_mps,
            open_converter_efficiency: cal.open_converter_efficiency,
        }
    }
}

/// The engine's operating point for one step.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct OperatingPoint {
    /// engine speed, rpm
    pub rpm: f64,
    /// efficiency of the launch device (1 when the converter is coupled)
    pub launch_efficiency: f64,
    /// the gear engaged, 1 (first) to `gears` (top); 0 for a CVT, whose ratio moves without
    /// a shift
    pub gear: u32,
}

/// Engine speed and launch efficiency at vehicle speed `v_mps`, acceleration `a_mps2`,
/// wheel power `p_wheel_w` (≥ 0).
pub fn operating_point(engine: &Engine, tr: &Transmission, v_mps: f64, a_mps2: f64, p_wheel_w: f64) -> OperatingPoint {
    let p = p_wheel_w.max(0.0);
    let load = (p / engine.rated_power_w).min(1.0);
    let need = (tr.shift_rpm + tr.shift_rpm_per_power * load + tr.shift_rpm_per_mps2 * a_mps2.max(0.0))
        .max(engine.rated_rpm * p / (POWER_RESERVE * engine.rated_power_w));
    let top = v_mps * tr.top_gear_rpm_per_mps;
    let spread = tr.spread();
    let (gear_rpm, gear) = if tr.gears < 1.0 {
        (need.clamp(top, top * spread), 0)
    } else {
        // the highest gear whose engine speed reaches `need`; first gear if none does
        let n = tr.gears.round() as i32;
        let step = spread.powf(1.0 / (n - 1).max(1) as f64);
        let mut rpm = top;
        let mut g = n;
        while rpm < need && g > 1 {
            rpm *= step;
            g -= 1;
        }
        (rpm, g as u32)
    };
    let rpm = gear_rpm.max(tr.launch_rpm);
    let s = (gear_rpm / rpm).max(1e-6);
    let launch_efficiency = if !tr.converter {
        s
    } else {
        let open = if v_mps < tr.converter_lockup_mps { tr.open_converter_efficiency } else { 1.0 };
        (s * (2.0 - s)).min(open)
    };
    OperatingPoint { rpm, launch_efficiency, gear }
}

/// Friction and pumping power of the engine turning at `rpm`, W.
pub fn friction_w(veh: &Engine, rpm: f64) -> f64 {
    let vd = veh.displacement_l * 1e-3;
    let k = rpm / 1000.0;
    let factor = (veh.rated_power_w / vd / REFERENCE_SPECIFIC_POWER).powf(veh.friction_power_exponent);
    (veh.friction_mep_pa + FRICTION_SPEED_PA * k * k) * factor * vd * rpm / 120.0
}

/// Brake mean effective pressure of a four-stroke engine giving `p_engine_w` at `rpm`,
/// p_me = P_e / (V_d n / 2) with n in rev/s, MPa.
fn bmep_mpa(veh: &Engine, p_engine_w: f64, rpm: f64) -> f64 {
    let swept_m3_per_s = veh.displacement_l * 1e-3 * rpm / 120.0;
    p_engine_w / swept_m3_per_s * 1e-6
}

/// How many times the warm engine's friction and pumping a cold-started engine has `t_s`
/// after its start, 1 + c e^(−t/τ) (1 on a warm start).
pub fn cold_friction(veh: &Engine, cold_start: bool, t_s: f64) -> f64 {
    if cold_start { 1.0 + veh.cold_friction_factor * (-t_s / veh.warm_up_s).exp() } else { 1.0 }
}

/// Fuel power of the engine giving brake power `p_engine_w` (≥ 0) at `rpm` with `cold`
/// times its warm friction ([`cold_friction`]), W, and its derivative in the brake power.
pub fn fuel_power_w(veh: &Engine, p_engine_w: f64, rpm: f64, cold: f64) -> (f64, f64) {
    let bmep_mpa = bmep_mpa(veh, p_engine_w, rpm);
    let q = veh.enrichment_per_mpa;
    let fuel = (p_engine_w * (1.0 + q * bmep_mpa) + cold * friction_w(veh, rpm)) / veh.marginal_efficiency;
    (fuel, (1.0 + 2.0 * q * bmep_mpa) / veh.marginal_efficiency)
}

/// The Willans line's loss at high load, q p_me P_e, W of work (a part of
/// [`fuel_power_w`]'s numerator, for the bookkeeping).
pub fn enrichment_w(veh: &Engine, p_engine_w: f64, rpm: f64) -> f64 {
    veh.enrichment_per_mpa * bmep_mpa(veh, p_engine_w, rpm) * p_engine_w
}

/// Fuel power at idle with the accessories on and `cold` times the warm friction, W.
pub fn idle_fuel_w(veh: &Engine, cold: f64) -> f64 {
    fuel_power_w(veh, veh.accessory_w, veh.idle_rpm, cold).0
}
