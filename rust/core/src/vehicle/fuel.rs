//! The base vehicle's fuel over a cycle (docs/model.md section 7, the fuel model): wheel work
//! from the road load and the inertia of the vehicle and its wheels, through the
//! drivetrain (η_dt, and the torque converter or clutch while it slips at launch) to an engine whose
//! fuel depends on its speed and load ([`crate::vehicle::engine`]), fuel cut while the wheels need
//! no work, idle fuel at stops, an accessory load while the engine runs.
//!
//! Per step i with wheel work W_i = F_i Δx_i, F_i = (m + n_w J_w / r_w²) a_i + F_road,i and
//! the engine at speed N_i (the transmission's choice for the power W_i / dt_i):
//! - stopped (v_{i−1} = v_i = 0): the engine idles at `idle_rpm` with the accessories on
//! - W_i > 0: brake power P_e = (W_i / (η_dt η_launch) + S_i − R_i) / dt_i + P_acc, with
//!   S_i = max(0, ½ J_e (ω_i² − ω_{i−1}²)) the engine's own inertia spun up and R_i what
//!   its rotation gives back ([`Rotation`]); fuel = fuel power (P_e, N_i) dt_i
//! - else, above `fuel_cut_speed_mps`: fuel cut, fuel = 0; below it: idle fuel
//!
//! The engine's rotation is a store, ½ J_e ω², so the fuel over a trace does not depend on
//! how finely it is sampled: a fine trace sees the engine run up to each shift and fall
//! back, a coarse one steps over both; charging the rises and crediting no fall makes a
//! 10 Hz refuse trace burn up to 1.8 times its own 1 Hz decimation.

use rayon::prelude::*;

use crate::cycle::Steps;
use crate::vehicle::engine::{cold_friction, enrichment_w, friction_w, fuel_power_w, idle_fuel_w, operating_point};
use crate::units::{J_PER_KWH, L_PER_GAL, M_PER_MILE};
use crate::vehicle::Vehicle;

/// Fuel and its bookkeeping over one run of a cycle: fuel_j · e = engine_work_j +
/// enrichment_j + friction_j, and engine_work_j = wheel_work_j / η_dt + launch_loss_j +
/// inertia_j − inertia_returned_j + accessory_j.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct FuelUse {
    pub fuel_j: f64,
    /// Σ W_i over steps that need work at the wheels
    pub wheel_work_j: f64,
    /// brake work of the engine: for the wheels, the launch slip, its own inertia and the
    /// accessories
    pub engine_work_j: f64,
    /// work lost in the torque converter or the clutch while it slips at launch
    pub launch_loss_j: f64,
    /// work spinning up the engine's own inertia under traction
    pub inertia_j: f64,
    /// of the kinetic energy the engine gives up as it slows, what reaches the driveline
    /// under traction and replaces engine work ([`Rotation`])
    pub inertia_returned_j: f64,
    pub accessory_j: f64,
    /// friction and pumping work of the engine while it runs
    pub friction_j: f64,
    /// the Willans line's extra fuel at high load, q p_me P_e dt, in work
    pub enrichment_j: f64,
    /// seconds idling (stopped or rolling below the fuel-cut speed), under traction, under
    /// fuel cut
    pub idle_s: f64,
    pub traction_s: f64,
    pub cut_s: f64,
    pub distance_m: f64,
}

impl FuelUse {
    pub fn gallons(&self, v: &Vehicle) -> f64 {
        self.fuel_j / (v.engine.fuel_kwh_per_gal * J_PER_KWH)
    }
    pub fn mpg(&self, v: &Vehicle) -> f64 {
        self.distance_m / M_PER_MILE / self.gallons(v)
    }
    /// L/100 km of the vehicle's fuel (US gallon = 3.785411784 L)
    pub fn l_per_100km(&self, v: &Vehicle) -> f64 {
        self.gallons(v) * L_PER_GAL / (self.distance_m / 1e5)
    }
}

/// One step of the base vehicle: its fuel, J, and the marginal fuel per joule of wheel
/// work (∂ fuel / ∂ W_i at the same engine speed; 0 where the wheels take no work).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct StepFuel {
    pub fuel_j: f64,
    pub wheel_work_j: f64,
    pub marginal: f64,
}

/// The vehicle at total mass `mass_kg` over the cycle's steps: the totals, and each
/// step's fuel and marginal cost if `per_step` is given.
pub fn cycle_fuel_steps(v: &Vehicle, steps: &Steps, mass_kg: f64, mut per_step: Option<&mut Vec<StepFuel>>) -> FuelUse {
    let (per_kg, fixed) = v.road_load.forces(v.chassis.mass_kg, &steps.grade_rad, &steps.vbar_mps);
    let m_eff = mass_kg + v.chassis.n_wheels * v.chassis.wheel_inertia_kgm2 / (v.chassis.wheel_radius_m * v.chassis.wheel_radius_m);
    let rad = std::f64::consts::PI / 30.0;
    // idling, the engine carries the accessories alone
    let idle_friction_w = friction_w(&v.engine, v.engine.idle_rpm);
    let idle_enrichment_w = enrichment_w(&v.engine, v.engine.accessory_w, v.engine.idle_rpm);
    let mut u = FuelUse::default();
    let idle_w = v.engine.idle_rpm * rad;
    let mut rotation = Rotation::new(v.engine.engine_inertia_kgm2, idle_w);
    let mut t_s = 0.0; // since the engine started, at the step's start
    for i in 0..steps.len() {
        let (dt, vbar, a) = (steps.dt_s[i], steps.vbar_mps[i], steps.accel_mps2[i]);
        let cold = cold_friction(&v.engine, steps.cold_start, t_s);
        t_s += dt;
        u.distance_m += steps.dx_m[i];
        let work = (m_eff * a + mass_kg * per_kg[i] + fixed[i]) * steps.dx_m[i];
        let op = operating_point(&v.engine, &v.transmission, vbar, a, work / dt);
        let mut step = StepFuel { fuel_j: 0.0, wheel_work_j: 0.0, marginal: 0.0 };
        if vbar > 0.0 && work > 0.0 {
            let spin_up = rotation.turn(op.rpm * rad, op.gear);
            let drive = work / (v.transmission.drivetrain_efficiency * op.launch_efficiency);
            let returned = rotation.give(drive + spin_up);
            let p_e = (drive + spin_up - returned) / dt + v.engine.accessory_w;
            let (fuel_w, slope) = fuel_power_w(&v.engine, p_e, op.rpm, cold);
            let friction = cold * friction_w(&v.engine, op.rpm) * dt;
            step = StepFuel { fuel_j: fuel_w * dt, wheel_work_j: work, marginal: slope / (v.transmission.drivetrain_efficiency * op.launch_efficiency) };
            u.traction_s += dt;
            u.wheel_work_j += work;
            u.engine_work_j += p_e * dt;
            u.launch_loss_j += drive - work / v.transmission.drivetrain_efficiency;
            u.inertia_j += spin_up;
            u.inertia_returned_j += returned;
            u.accessory_j += v.engine.accessory_w * dt;
            u.friction_j += friction;
            u.enrichment_j += enrichment_w(&v.engine, p_e, op.rpm) * dt;
        } else if vbar > v.engine.fuel_cut_speed_mps {
            // the wheels turn the engine in gear
            rotation.turn(op.rpm * rad, op.gear);
            rotation.spill();
            u.cut_s += dt;
        } else {
            rotation.idle(idle_w);
            // stopped, or rolling too slowly to cut fuel: idling with the accessories on
            step.fuel_j = idle_fuel_w(&v.engine, cold) * dt;
            u.idle_s += dt;
            u.engine_work_j += v.engine.accessory_w * dt;
            u.accessory_j += v.engine.accessory_w * dt;
            u.friction_j += cold * idle_friction_w * dt;
            u.enrichment_j += idle_enrichment_w * dt;
        }
        u.fuel_j += step.fuel_j;
        if let Some(out) = per_step.as_deref_mut() {
            out.push(step);
        }
    }
    u
}

/// The engine's rotation as a store of kinetic energy, ½ J_e ω². A rise of its speed is
/// work the engine gives (charged under traction; with the wheels driving it, as in a
/// downshift while braking, the vehicle's own energy pays). A fall gives the energy back:
/// - in one gear, or on a CVT (its ratio moves without a shift), all of it reaches the
///   driveline, as the engine slows with the wheels;
/// - at a shift from ω₁ to ω₂ the on-coming clutch slips until the engine is synchronised
///   with the new gear, the driveline held at ω₂: the clutch delivers J_e ω₂ (ω₁ − ω₂) and
///   dissipates ½ J_e (ω₁ − ω₂)², the friction work of synchronising an inertia through a
///   slipping clutch (Naunheimer et al., *Automotive Transmissions*, 2nd ed., 2011, on a
///   clutch's friction work; the same holds through a locked torque converter, and while
///   the converter slips what passes it is counted by its efficiency with the rest).
/// What reaches the driveline replaces engine work in that step and, where it is more than
/// the step needs, in the next steps of the same run of traction (a shift's inertia phase
/// lasts longer than a 0.1 s step); what is left when traction ends goes with the
/// vehicle's own energy into the brakes, or into the engine's friction under fuel cut.
/// Idling, the engine turns at its idle speed out of gear and launches from there.
#[derive(Debug, Clone, Copy)]
struct Rotation {
    inertia_kgm2: f64,
    w_rad_s: f64,
    gear: Option<u32>,
    /// given up by the engine and not yet taken by the driveline, J
    held_j: f64,
}

impl Rotation {
    fn new(inertia_kgm2: f64, w_rad_s: f64) -> Self {
        Rotation { inertia_kgm2, w_rad_s, gear: None, held_j: 0.0 }
    }

    /// Turns to `w` in `gear` (0: a CVT): the spin-up work asked of the engine, J (0 on a
    /// fall, whose energy for the driveline is held).
    fn turn(&mut self, w: f64, gear: u32) -> f64 {
        let (j, w0) = (self.inertia_kgm2, self.w_rad_s);
        let shifted = gear != 0 && self.gear.is_some_and(|g| g != gear);
        self.w_rad_s = w;
        self.gear = Some(gear);
        if w >= w0 {
            return 0.5 * j * (w * w - w0 * w0);
        }
        self.held_j += if shifted { j * w * (w0 - w) } else { 0.5 * j * (w0 * w0 - w * w) };
        0.0
    }

    /// Of the held energy, what replaces `demand_j` of engine work (J, at most the demand).
    fn give(&mut self, demand_j: f64) -> f64 {
        let given = self.held_j.min(demand_j);
        self.held_j -= given;
        given
    }

    /// Traction ends: what is held is lost.
    fn spill(&mut self) {
        self.held_j = 0.0;
    }

    /// The engine idles at `w`, out of gear (the converter or the clutch open): what it
    /// held or gives up falling to idle is lost, and it launches from there.
    fn idle(&mut self, w: f64) {
        *self = Rotation::new(self.inertia_kgm2, w);
    }
}

/// The vehicle at total mass `mass_kg` over the cycle's steps.
pub fn cycle_fuel(v: &Vehicle, steps: &Steps, mass_kg: f64) -> FuelUse {
    cycle_fuel_steps(v, steps, mass_kg, None)
}

/// Fuel over the cycle against total mass, tabulated once per vehicle and cycle (fuel is
/// smooth in the mass between the steps where a gear or the fuel cut changes, so linear
/// interpolation on a fine table is close), and the marginal fuel of launch-assist work.
#[derive(Debug, Clone, PartialEq)]
pub struct FuelTable {
    pub base: FuelUse,
    masses_kg: Vec<f64>,
    fuel_j: Vec<f64>,
    launch: LaunchMargin,
}

impl FuelTable {
    /// Tabulates from the base mass to `extra_kg` above it in `points` steps.
    pub fn new(v: &Vehicle, steps: &Steps, extra_kg: f64, points: usize) -> FuelTable {
        let masses_kg: Vec<f64> = (0..points).map(|i| v.chassis.mass_kg + extra_kg * i as f64 / (points - 1) as f64).collect();
        let mut per_step = Vec::with_capacity(steps.len());
        let base = cycle_fuel_steps(v, steps, v.chassis.mass_kg, Some(&mut per_step));
        // the first point is the base mass itself; the others, independent, side by side
        let rest: Vec<f64> = masses_kg[1..].par_iter().map(|&m| cycle_fuel(v, steps, m).fuel_j).collect();
        let fuel_j = std::iter::once(base.fuel_j).chain(rest).collect();
        FuelTable { base, masses_kg, fuel_j, launch: LaunchMargin::new(&per_step) }
    }

    /// Fuel at total mass m, J (linear beyond the table's end).
    pub fn fuel_at(&self, m: f64) -> f64 {
        let (ms, fs) = (&self.masses_kg, &self.fuel_j);
        let k = ms.partition_point(|&x| x <= m).clamp(1, ms.len() - 1);
        let w = (m - ms[k - 1]) / (ms[k] - ms[k - 1]);
        fs[k - 1] + w * (fs[k] - fs[k - 1])
    }

    /// Fuel saved per joule of launch-assist work at the wheel when each engagement gives
    /// `per_engagement_j` (see [`LaunchMargin`]).
    pub fn launch_margin(&self, per_engagement_j: f64) -> f64 {
        self.launch.at(per_engagement_j)
    }
}

/// The fuel that launch-assist work saves, per joule at the wheel. The spring gives its
/// energy at the start of each run of traction (its clutch engages as soon as the wheels
/// need work and the spring holds a charge), so the joules it replaces are the first ones
/// of each run, where the converter slips and the engine works at light load. For a spring
/// giving E per engagement: M(E) = Σ_runs Σ_i m_i w_i / Σ_runs Σ_i w_i with w_i the part of
/// step i's wheel work W_i within the run's first E joules and m_i its marginal fuel
/// (docs/model.md section 7: LA work replaces engine work at the margin). Tabulated at
/// geometric E.
#[derive(Debug, Clone, PartialEq)]
pub struct LaunchMargin {
    energies_j: Vec<f64>,
    margin: Vec<f64>,
}

impl LaunchMargin {
    /// Energies from 10 J to 10 MJ, 8 per decade.
    const POINTS: usize = 49;

    pub fn new(steps: &[StepFuel]) -> LaunchMargin {
        // runs of consecutive traction steps: (wheel work, marginal) per step
        let mut runs: Vec<Vec<(f64, f64)>> = vec![];
        let mut open = false;
        for s in steps {
            if s.wheel_work_j > 0.0 {
                if !open {
                    runs.push(vec![]);
                }
                runs.last_mut().expect("a run is open").push((s.wheel_work_j, s.marginal));
            }
            open = s.wheel_work_j > 0.0;
        }
        let energies_j: Vec<f64> = (0..Self::POINTS).map(|k| 10f64.powf(1.0 + k as f64 / 8.0)).collect();
        let margin = energies_j
            .iter()
            .map(|&e| {
                let (mut fuel, mut work) = (0.0, 0.0);
                for run in &runs {
                    let mut left = e;
                    for &(w, m) in run {
                        let part = w.min(left);
                        fuel += m * part;
                        work += part;
                        left -= part;
                        if left <= 0.0 {
                            break;
                        }
                    }
                }
                if work > 0.0 { fuel / work } else { 0.0 }
            })
            .collect();
        LaunchMargin { energies_j, margin }
    }

    /// M(E), linear in log E between the table's points, held beyond its ends.
    pub fn at(&self, e_j: f64) -> f64 {
        let (es, ms) = (&self.energies_j, &self.margin);
        if e_j.is_nan() || e_j <= es[0] {
            return ms[0];
        }
        let k = es.partition_point(|&x| x <= e_j).clamp(1, es.len() - 1);
        let w = ((e_j.ln() - es[k - 1].ln()) / (es[k].ln() - es[k - 1].ln())).clamp(0.0, 1.0);
        ms[k - 1] + w * (ms[k] - ms[k - 1])
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::Cycle;

    fn builtin(name: &str) -> Steps {
        let path = format!("{}/python/rbla_sweep/data/cycles/{name}.csv", env!("CARGO_MANIFEST_DIR"));
        Cycle::from_csv_str(name, &std::fs::read_to_string(path).unwrap()).unwrap().steps()
    }

    #[test]
    #[ignore = "prints the presets' baselines: cargo test --release --lib fuel -- --ignored --nocapture"]
    fn print_baselines() {
        for v in Vehicle::presets() {
            for c in ["udds", "hwfet"] {
                let u = cycle_fuel(&v, &builtin(c), v.chassis.mass_kg);
                println!("{} {c} {:.2} mpg {:.2} L/100km", v.name, u.mpg(&v), u.l_per_100km(&v));
            }
        }
    }

    #[test]
    fn presets_quote_their_own_udds_figure_and_the_fusion_is_within_ten_percent() {
        for v in Vehicle::presets().into_iter().skip(1) {
            let mpg = cycle_fuel(&v, &builtin("udds"), v.chassis.mass_kg).mpg(&v);
            assert!((mpg - v.thesis.base_mpg).abs() <= 0.05 + 1e-9, "{}: {mpg:.3} vs {}", v.name, v.thesis.base_mpg);
        }
        // FASTSim 3.1's 2012 Ford Fusion: 34.4 mpg UDDS, 47.0 mpg HWFET (unadjusted)
        let v = Vehicle::preset("midsize-sedan").unwrap();
        for (c, fastsim) in [("udds", 34.4), ("hwfet", 47.0)] {
            let mpg = cycle_fuel(&v, &builtin(c), v.chassis.mass_kg).mpg(&v);
            assert!((mpg / fastsim - 1.0).abs() < 0.10, "{c}: {mpg:.2} vs {fastsim}");
        }
    }

    #[test]
    fn bookkeeping_closes() {
        for name in ["udds", "hwfet", "us06"] {
            let v = Vehicle::preset("midsize-sedan").unwrap();
            let u = cycle_fuel(&v, &builtin(name), v.chassis.mass_kg);
            // fuel · e = engine work + enrichment + friction; engine work = what it drove
            let e = v.engine.marginal_efficiency;
            let want = (u.engine_work_j + u.enrichment_j + u.friction_j) / e;
            assert!((u.fuel_j - want).abs() <= 1e-9 * u.fuel_j, "{name}");
            let drove = u.wheel_work_j / v.transmission.drivetrain_efficiency + u.launch_loss_j + u.inertia_j
                - u.inertia_returned_j
                + u.accessory_j;
            assert!((u.engine_work_j - drove).abs() <= 1e-9 * u.engine_work_j, "{name}");
            assert!(u.launch_loss_j > 0.0 && u.inertia_j > 0.0 && u.enrichment_j > 0.0 && u.cut_s > 0.0);
            let time: f64 = builtin(name).dt_s.iter().sum();
            assert!((u.idle_s + u.traction_s + u.cut_s - time).abs() < 1e-9);
        }
    }

    proptest::proptest! {
        /// Energy never created: the engine's rotation gives the driveline at most what it
        /// was given and had, less what it still has, and at most what a step asks.
        #[test]
        fn the_rotation_gives_back_no_more_than_it_took(
            steps in proptest::collection::vec((0.0f64..700.0, 0u32..4, proptest::bool::ANY, 0.0f64..5e4), 1..200),
            j in 0.0f64..3.0,
        ) {
            let mut r = Rotation::new(j, 80.0);
            let (mut taken, mut given) = (0.5 * j * 80.0 * 80.0, 0.0);
            for &(w, gear, traction, demand) in &steps {
                taken += r.turn(w, gear);
                if traction {
                    let g = r.give(demand);
                    proptest::prop_assert!((0.0..=demand).contains(&g));
                    given += g;
                } else {
                    r.spill();
                }
            }
            let left = 0.5 * j * r.w_rad_s * r.w_rad_s + r.held_j;
            proptest::prop_assert!(given + left <= taken * (1.0 + 1e-12) + 1e-9, "{given} + {left} > {taken}");
        }
    }

    #[test]
    fn a_shift_loses_the_clutchs_friction_work_and_a_fall_in_gear_none() {
        // J 2 kg·m², 200 → 150 rad/s: ½ J (ω₁² − ω₂²) = 17.5 kJ in gear; at a shift the
        // clutch delivers J ω₂ Δω = 15 kJ and dissipates ½ J Δω² = 2.5 kJ
        let (mut in_gear, mut shift) = (Rotation::new(2.0, 200.0), Rotation::new(2.0, 200.0));
        in_gear.turn(200.0, 3);
        shift.turn(200.0, 3);
        assert_eq!(in_gear.turn(150.0, 3), 0.0);
        assert_eq!(shift.turn(150.0, 4), 0.0);
        assert!((in_gear.give(1e9) - 17.5e3).abs() < 1e-9);
        assert!((shift.give(1e9) - 15e3).abs() < 1e-9);
        // a CVT (gear 0) moves its ratio without a shift; a rise is charged in full
        let mut cvt = Rotation::new(2.0, 200.0);
        cvt.turn(200.0, 0);
        cvt.turn(150.0, 0);
        assert!((cvt.give(1e4) - 1e4).abs() < 1e-9, "at most the step's demand");
        cvt.spill();
        assert_eq!(cvt.give(1e9), 0.0, "what traction did not take is lost when it ends");
        assert!((cvt.turn(200.0, 0) - 17.5e3).abs() < 1e-9);
    }

    #[test]
    fn table_interpolates_within_a_tenth_of_a_percent() {
        let v = Vehicle::preset("midsize-sedan").unwrap();
        let s = builtin("udds");
        let t = FuelTable::new(&v, &s, 2000.0, 201);
        for extra in [0.0, 13.7, 151.3, 999.9, 1777.7] {
            let exact = cycle_fuel(&v, &s, v.chassis.mass_kg + extra).fuel_j;
            assert!((t.fuel_at(v.chassis.mass_kg + extra) / exact - 1.0).abs() < 1e-3, "{extra}");
        }
    }
}
