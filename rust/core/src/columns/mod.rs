//! Every per-design output in one place: one table per kind of column (name, unit, meaning
//! and how it is computed) gives both the column names and their values, for a sweep's
//! chunk and a single design alike.
//!
//! - [`DESIGN_COLUMNS`]: from the design alone (parameters, mechanism, figures; docs/model.md
//!   sections 2, 5, 6, 9)
//! - [`CYCLE_COLUMNS`]: per cycle, from the kernel's outcome: energies, the thesis metric
//!   (section 7, eqs. 5.3–5.6) and the physical fuel model (sections 4 and 7)
//! - [`RUN_COLUMNS`]: over all the cycles of a run: EPA combined and the worst cycle
//! - [`CODE_COLUMNS`]: the whole-number and name columns, and [`FATIGUE_COLUMNS`], what the
//!   second pass adds (documentation only)
//!
//! A run's table, the order of its columns and where each takes its values from, is
//! [`table`]'s (in `table.rs`).

use crate::design::Evaluated;
use crate::kernel::Outcome;
use crate::params::Params;
use crate::context::CycleContext;
use crate::units::{J_PER_KWH, L_PER_GAL, M_PER_MILE};
use crate::vehicle::Vehicle;

mod table;
pub use table::{cycle_column, table, table_columns, Doc, Source, TableColumn, CODE_COLUMNS, ENGAGEMENT_COLUMNS, FATIGUE_COLUMNS};

/// One output column: its name, unit ("1" for a pure number), meaning, and how a row's
/// value is computed (`F`, a function of what the kind of column is computed from).
pub struct Column<F> {
    pub name: &'static str,
    pub unit: &'static str,
    pub meaning: &'static str,
    pub value: F,
    /// NaN (null in the table) under the thesis model
    pub physical_only: bool,
    /// a saving against the base vehicle: ≤ 0 means the RBLA does worse than none
    pub saving: bool,
    /// NaN (null in the table) for the spring types without it: a type's own parameter
    /// or a figure only some types have
    pub optional: bool,
}

macro_rules! columns {
    ($t:ty; $($name:literal, $unit:literal, $meaning:literal, $value:expr $(, $flag:ident)*;)*) => {
        [$(Column::<$t> {
            name: $name,
            unit: $unit,
            meaning: $meaning,
            value: $value,
            physical_only: columns!(@has physical $($flag)*),
            saving: columns!(@has saving $($flag)*),
            optional: columns!(@has optional $($flag)*),
        }),*]
    };
    (@has $want:ident) => { false };
    (@has physical physical $($rest:ident)*) => { true };
    (@has saving saving $($rest:ident)*) => { true };
    (@has optional optional $($rest:ident)*) => { true };
    (@has $want:ident $other:ident $($rest:ident)*) => { columns!(@has $want $($rest)*) };
}

/// A design column's value from the design's parameters and its evaluation.
pub type DesignValue = fn(&Params, &Evaluated) -> f64;
/// A cycle column's value from a design's row on the cycle.
pub type CycleValue = fn(&CycleRow) -> f64;
/// A run column's value from a design's row over the run.
pub type RunValue = fn(&RunRow) -> f64;

/// The spring's rate on the drum (N/m) or on the countershaft (N·m/rad), NaN for the other.
fn rate(e: &Evaluated, on_drum: bool) -> f64 {
    if e.spring_type.on_drum() == on_drum {
        e.spring_rate
    } else {
        f64::NAN
    }
}

/// The design's float columns in output order: the parameters (NaN where a type has
/// none), the mechanism the kernel runs, the design's figures.
pub static DESIGN_COLUMNS: [Column<DesignValue>; 42] = columns![DesignValue;
    "wire_d_m", "m", "wire diameter d", |p, _| p.wire_d_m, optional;
    "coil_d_m", "m", "mean coil diameter D = C d", |p, _| p.wire_d_m * p.spring_index, optional;
    "spring_index", "1", "spring index C = D / d", |p, _| p.spring_index, optional;
    "active_coils", "1", "active coils N_a", |p, _| p.active_coils, optional;
    "strip_thickness_m", "m", "spiral spring strip thickness", |p, _| p.strip_thickness_m, optional;
    "strip_width_m", "m", "spiral spring strip width", |p, _| p.strip_width_m, optional;
    "strip_length_m", "m", "spiral spring strip length", |p, _| p.strip_length_m, optional;
    "cord_d_m", "m", "elastomer cord diameter", |p, _| p.cord_d_m, optional;
    "cord_length_m", "m", "elastomer cord free length", |p, _| p.cord_length_m, optional;
    "drum_radius_m", "m", "drum radius r_d (springs on the drum)", |p, _| p.drum_radius_m, optional;
    "rope_parts", "1", "parts of line each of the drum's ropes is reeved over (springs on the drum)", |p, e| if e.spring_type.on_drum() { p.rope_parts } else { f64::NAN }, optional;
    "ropes", "1", "ropes side by side on the drum, sharing its pull (springs on the drum)", |p, e| if e.spring_type.on_drum() { p.ropes } else { f64::NAN }, optional;
    "axle_gear_rb_m", "m", "RB train's axle gear pitch diameter", |p, _| p.axle_gear_rb_m;
    "axle_gear_la_m", "m", "LA train's axle gear pitch diameter", |p, _| p.axle_gear_la_m;
    "ratio_rb", "1", "R_RB, countershaft/axle speed ratio while braking", |_, e| e.mechanism.ratio_rb;
    "ratio_la", "1", "R_LA, countershaft/axle speed ratio while launching", |_, e| e.mechanism.ratio_la;
    "kappa", "N·m/rad", "κ, stiffness of all the springs at the countershaft", |_, e| e.mechanism.kappa;
    "theta_max", "rad", "θmax, largest countershaft wind-up", |_, e| e.mechanism.theta_max;
    "preload_nm", "N·m", "τ0, countershaft torque as winding starts (initial tension)", |_, e| e.mechanism.preload_nm;
    "release_efficiency", "1", "η_LA, share of the released spring energy that reaches the wheel", |_, e| e.mechanism.release_efficiency;
    "rb_efficiency", "1", "η_RB, share of the braking work taken that the spring stores", |_, e| e.mechanism.rb_efficiency;
    "inertia_rb", "kg·m²", "J_RB, inertia reflected to the axle while braking", |_, e| e.mechanism.inertia_rb;
    "inertia_la", "kg·m²", "J_LA, inertia reflected to the axle while launching", |_, e| e.mechanism.inertia_la;
    "countershaft_inertia_kgm2", "kg·m²", "J_cs, what a clutch spins up at lock-up", |_, e| e.countershaft_inertia_kgm2;
    "spring_rate_n_per_m", "N/m", "rate of one spring on the drum", |_, e| rate(e, true), optional;
    "spring_rate_nm_per_rad", "N·m/rad", "rate of one spring on the countershaft", |_, e| rate(e, false), optional;
    "travel_m", "m", "strap travel at θmax (springs on the drum)", |_, e| e.travel_m, optional;
    "rope_tension_n", "N", "the drum rope's tension at θmax (load path checked)", |_, e| e.rope.map_or(f64::NAN, |r| r.tension_n), optional;
    "rope_d_m", "m", "the drum rope's diameter: its tension's at the design factor, or a steel rope's bearing pressure's on the drum where larger (load path checked)", |_, e| e.rope.map_or(f64::NAN, |r| r.d_m), optional;
    "sheave_count", "1", "sheaves the reeved rope runs over, parts − 1 (load path checked)", |_, e| e.rope.map_or(f64::NAN, |r| r.sheaves), optional;
    "drum_width_m", "m", "the drum's width for the rope it spools (load path checked)", |_, e| e.rope.map_or(f64::NAN, |r| r.drum_width_m), optional;
    "spring_mass_kg", "kg", "mass of all the springs", |_, e| e.spring_mass_kg;
    "rbla_mass_kg", "kg", "mass the RBLA adds to the vehicle (springs and hardware)", |_, e| e.rbla_mass_kg;
    "peak_stress_pa", "Pa", "the body's stress at θmax (nominal E ε for an elastomer)", |_, e| e.peak_stress_pa;
    "allowable_stress_pa", "Pa", "the body's allowable stress after the design factor", |_, e| e.allowable_stress_pa;
    "safety_factor", "1", "smallest ratio of a stress limit (before the design factor) to its stress at θmax", |_, e| e.safety_factor;
    "spring_length_m", "m", "longest side of the spring package", |_, e| e.spring_length_m;
    "capacity_j", "J", "energy stored at θmax, τ0 θmax + ½ κ θmax²", |_, e| e.capacity_j;
    "energy_density_j_per_kg", "J/kg", "capacity per kg of spring", |_, e| e.energy_density_j_per_kg;
    "spring_cost_index", "kg", "relative material cost (A227 = 1) × spring mass", |_, e| e.spring_cost_index;
    "peak_accel_rb_mps2", "m/s²", "deceleration the spring alone gives at θmax while braking", |_, e| e.peak_accel_rb_mps2;
    "peak_accel_la_mps2", "m/s²", "acceleration the spring alone gives at θmax while launching", |_, e| e.peak_accel_la_mps2;
];

/// What the cycle columns need of a design besides the kernel's outcome.
#[derive(Debug, Clone, Copy)]
pub struct ForCycle {
    /// the total mass (vehicle and RBLA), kg, and J_RB, the inertia reflected to the axle
    /// while braking, kg·m²
    pub mass_kg: f64,
    pub inertia_rb: f64,
    pub rbla_mass_kg: f64,
    pub countershaft_inertia_kgm2: f64,
    pub ratio_rb: f64,
    pub ratio_la: f64,
    pub rb_efficiency: f64,
    pub release_efficiency: f64,
}

impl ForCycle {
    /// m_RB, the mass the RB clutch feels locked: the total mass and J_RB / r_w².
    pub fn m_rb(&self, wheel_radius_m: f64) -> f64 {
        self.mass_kg + self.inertia_rb / (wheel_radius_m * wheel_radius_m)
    }

    pub fn of(e: &Evaluated) -> ForCycle {
        let m = &e.mechanism;
        ForCycle {
            mass_kg: m.mass_kg,
            inertia_rb: m.inertia_rb,
            rbla_mass_kg: e.rbla_mass_kg,
            countershaft_inertia_kgm2: e.countershaft_inertia_kgm2,
            ratio_rb: m.ratio_rb,
            ratio_la: m.ratio_la,
            rb_efficiency: m.rb_efficiency,
            release_efficiency: m.release_efficiency,
        }
    }
}

/// One design's figures on one cycle.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct CycleRow {
    pub e_rb_j: f64,
    pub e_la_j: f64,
    pub e_rb_wheel_j: f64,
    pub e_la_spring_j: f64,
    pub gain: f64,
    pub mpg: f64,
    pub mpg_gain_pct: f64,
    pub clutch_loss_j: f64,
    pub e_la_net_j: f64,
    pub fuel_j: f64,
    pub fuel_l_per_100km: f64,
    pub phys_mpg: f64,
    pub fuel_saved_pct: f64,
    pub braking_offered_j: f64,
    pub recovered_share: f64,
}

/// The figures of a design on a cycle from the kernel's outcome (the engagement counts are
/// whole-number columns beside these) and the braking work the cycle `offered` the vehicle
/// carrying this RBLA at its wheels ([`crate::KernelCycle::braking_work_j`] at
/// [`ForCycle::m_rb`]).
pub fn cycle_row(v: &Vehicle, cyc: &CycleContext, d: &ForCycle, o: &Outcome, offered: f64) -> CycleRow {
    // the thesis metric: E_LA / E_r (eq. 5.3) and mpg (eqs. 5.5-5.6)
    let mpg = v.thesis_mpg(o.e_la_j, cyc.e_r_j, d.rbla_mass_kg);
    let mut row = CycleRow {
        e_rb_j: o.e_rb_j,
        e_la_j: o.e_la_j,
        e_rb_wheel_j: o.e_rb_j / d.rb_efficiency,
        e_la_spring_j: o.e_la_j / d.release_efficiency,
        gain: o.e_la_j / cyc.e_r_j,
        mpg,
        mpg_gain_pct: 100.0 * (mpg / v.thesis.base_mpg - 1.0),
        clutch_loss_j: f64::NAN,
        e_la_net_j: f64::NAN,
        fuel_j: f64::NAN,
        fuel_l_per_100km: f64::NAN,
        phys_mpg: f64::NAN,
        fuel_saved_pct: f64::NAN,
        braking_offered_j: offered,
        recovered_share: share(o.e_la_j, offered),
    };
    if let Some(table) = &cyc.fuel {
        // lock-up loss ½ J_cs (R v̄ / r_w)² per engagement (docs/model.md section 4, losses): the
        // LA one comes out of what the spring delivers, the RB one out of the braking the
        // brakes would otherwise do
        let rw2 = v.chassis.wheel_radius_m * v.chassis.wheel_radius_m;
        let half = |r: f64, v2: f64| 0.5 * d.countershaft_inertia_kgm2 * r * r / rw2 * v2;
        let loss_la = half(d.ratio_la, o.engage_v2_la);
        let net = (o.e_la_j - loss_la).max(0.0);
        // LA work at the wheel replaces engine work at the margin (docs/model.md section 7), the
        // first joules of each run of traction (fuel::LaunchMargin); the RBLA's mass costs
        // what the heavier base vehicle burns
        let per_j = table.launch_margin(net / f64::from(o.n_la_engagements.max(1)));
        let fuel = table.fuel_at(v.chassis.mass_kg + d.rbla_mass_kg) - net * per_j;
        let base = table.base;
        let gallons = fuel / (v.engine.fuel_kwh_per_gal * J_PER_KWH);
        row.clutch_loss_j = loss_la + half(d.ratio_rb, o.engage_v2_rb);
        row.e_la_net_j = net;
        row.fuel_j = fuel;
        row.fuel_l_per_100km = gallons * L_PER_GAL / (base.distance_m / 1e5);
        row.phys_mpg = base.distance_m / M_PER_MILE / gallons;
        row.fuel_saved_pct = 100.0 * (1.0 - fuel / base.fuel_j);
        row.recovered_share = share(net, offered);
    }
    row
}

/// Energy returned at the wheel over the braking work offered there (0 when the cycle
/// offers none: nothing to return).
fn share(returned_j: f64, offered_j: f64) -> f64 {
    if offered_j > 0.0 { returned_j / offered_j } else { 0.0 }
}

/// The columns of each cycle, in output order.
pub static CYCLE_COLUMNS: [Column<CycleValue>; 15] = columns![CycleValue;
    "e_rb_j", "J", "E_RB, energy stored in the spring while braking", |r| r.e_rb_j;
    "e_la_j", "J", "E_LA, energy the spring returned to the wheel while launching", |r| r.e_la_j;
    "e_rb_wheel_j", "J", "braking work taken at the wheel, E_RB / η_RB", |r| r.e_rb_wheel_j;
    "e_la_spring_j", "J", "energy released by the spring, E_LA / η_LA", |r| r.e_la_spring_j;
    "gain", "1", "E_LA / E_r, the share of the cycle's traction energy returned (thesis eq. 5.3)", |r| r.gain, saving;
    "mpg", "mpg", "the thesis fuel-economy metric with the RBLA (eqs. 5.5-5.6)", |r| r.mpg;
    "mpg_gain_pct", "%", "the thesis metric's gain over the base vehicle", |r| r.mpg_gain_pct, saving;
    "clutch_loss_j", "J", "clutch lock-up losses, ½ J_cs (R v̄ / r_w)² per engagement", |r| r.clutch_loss_j, physical;
    "e_la_net_j", "J", "E_LA at the wheel after the LA lock-up losses", |r| r.e_la_net_j, physical;
    "fuel_j", "J", "fuel energy over the cycle with the RBLA", |r| r.fuel_j, physical;
    "fuel_l_per_100km", "L/100 km", "fuel consumption with the RBLA", |r| r.fuel_l_per_100km, physical;
    "phys_mpg", "mpg", "fuel economy with the RBLA (physical model)", |r| r.phys_mpg, physical;
    "fuel_saved_pct", "%", "fuel saved against the base vehicle", |r| r.fuel_saved_pct, physical, saving;
    "braking_offered_j", "J", "braking work the cycle offers at the wheels of the vehicle with the RBLA, Σ max(0, −F_RB) Δx", |r| r.braking_offered_j;
    "recovered_share", "1", "energy returned at the wheel (after the lock-up losses under the physical model) over the braking work offered", |r| r.recovered_share, saving;
];

/// EPA combined fuel economy: 55% city (UDDS), 45% highway (HWFET), weighted by fuel per
/// distance (a harmonic mean of mpg; the label rule of 40 CFR part 600).
pub const COMBINED_WEIGHTS: [(&str, f64); 2] = [("udds", 0.55), ("hwfet", 0.45)];

/// One design's figures over all the cycles of a run.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct RunRow {
    pub phys_mpg_combined: f64,
    pub fuel_saved_pct_combined: f64,
    pub gain_worst: f64,
    pub fuel_saved_pct_worst: f64,
}

/// The least of the values, NaN if any is NaN.
fn worst(values: impl Iterator<Item = f64>) -> f64 {
    values.fold(f64::INFINITY, |a, b| if a.is_nan() || b.is_nan() { f64::NAN } else { a.min(b) })
}

/// What the run columns need of a cycle, found once per run: its EPA weight (0 if not one
/// of [`COMBINED_WEIGHTS`]) and the base vehicle's fuel per metre (None: the thesis model).
#[derive(Debug, Clone, Copy)]
pub struct RunCycle {
    pub weight: f64,
    pub base_fuel_per_m: Option<f64>,
}

impl RunCycle {
    pub fn of(cycles: &[CycleContext]) -> Vec<RunCycle> {
        cycles
            .iter()
            .map(|c| RunCycle {
                weight: COMBINED_WEIGHTS.iter().find(|(n, _)| *n == c.name).map_or(0.0, |w| w.1),
                base_fuel_per_m: c.fuel.as_ref().map(|t| t.base.fuel_j / t.base.distance_m),
            })
            .collect()
    }
}

/// A design's run figures from its rows on the `cycles` (one each, in order).
pub fn run_row(cycles: &[RunCycle], rows: &[CycleRow]) -> RunRow {
    let (mut per_m, mut base, mut per_mpg) = (0.0, 0.0, 0.0);
    let mut physical = true;
    for (c, r) in cycles.iter().zip(rows) {
        let Some(base_per_m) = c.base_fuel_per_m else {
            physical = false;
            continue;
        };
        let w = c.weight;
        // fuel per metre, weighted; saved against the weighted base
        per_m += w * (1.0 - r.fuel_saved_pct / 100.0) * base_per_m;
        base += w * base_per_m;
        per_mpg += w / r.phys_mpg;
    }
    let (mpg, saved) = if physical { (1.0 / per_mpg, 100.0 * (1.0 - per_m / base)) } else { (f64::NAN, f64::NAN) };
    RunRow {
        phys_mpg_combined: mpg,
        fuel_saved_pct_combined: saved,
        gain_worst: worst(rows.iter().map(|r| r.gain)),
        fuel_saved_pct_worst: worst(rows.iter().map(|r| r.fuel_saved_pct)),
    }
}

/// The run columns, in output order.
pub static RUN_COLUMNS: [Column<RunValue>; 4] = columns![RunValue;
    "phys_mpg_combined", "mpg", "EPA combined fuel economy (55% UDDS, 45% HWFET by fuel per distance)", |r| r.phys_mpg_combined, physical;
    "fuel_saved_pct_combined", "%", "fuel saved, EPA combined", |r| r.fuel_saved_pct_combined, physical, saving;
    "gain_worst", "1", "the least gain over the cycles", |r| r.gain_worst, saving;
    "fuel_saved_pct_worst", "%", "the least fuel saved over the cycles", |r| r.fuel_saved_pct_worst, physical, saving;
];

/// The run columns of a run over cycles named `names`: none for one cycle; the combined
/// figures when both UDDS and HWFET run, and the worst cycle's.
pub fn run_columns(names: &[&str]) -> Vec<&'static Column<RunValue>> {
    if names.len() < 2 {
        return Vec::new();
    }
    let combined = COMBINED_WEIGHTS.iter().all(|(c, _)| names.contains(c));
    RUN_COLUMNS.iter().filter(|c| combined || !c.name.ends_with("_combined")).collect()
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn names_are_unique_and_documented() {
        let mut names: Vec<&str> = DESIGN_COLUMNS.iter().map(|c| c.name).collect();
        names.extend(CYCLE_COLUMNS.iter().map(|c| c.name));
        names.extend(RUN_COLUMNS.iter().map(|c| c.name));
        names.extend(CODE_COLUMNS.iter().map(|c| c.name));
        names.extend(FATIGUE_COLUMNS.iter().map(|c| c.name));
        let n = names.len();
        names.sort();
        names.dedup();
        assert_eq!(names.len(), n, "a column name twice");
        assert!(DESIGN_COLUMNS.iter().all(|c| !c.meaning.is_empty() && !c.unit.is_empty()));
    }

    #[test]
    fn run_columns_follow_the_cycles() {
        let names = |cs: &[&str]| run_columns(cs).iter().map(|c| c.name).collect::<Vec<_>>();
        assert!(names(&["udds"]).is_empty());
        assert_eq!(names(&["udds", "us06"]), ["gain_worst", "fuel_saved_pct_worst"]);
        assert_eq!(names(&["hwfet", "udds"]).len(), 4);
    }

    #[test]
    fn flags_are_read() {
        let flags = |name: &str| {
            let c = CYCLE_COLUMNS.iter().find(|c| c.name == name).unwrap();
            (c.physical_only, c.saving)
        };
        assert_eq!(flags("fuel_saved_pct"), (true, true));
        assert_eq!(flags("mpg_gain_pct"), (false, true));
        assert_eq!(flags("fuel_j"), (true, false));
        assert_eq!(flags("e_la_j"), (false, false));
    }

    #[test]
    fn worst_propagates_nan() {
        assert_eq!(worst([3.0, 1.0, 2.0].into_iter()), 1.0);
        assert!(worst([1.0, f64::NAN].into_iter()).is_nan());
    }
}
