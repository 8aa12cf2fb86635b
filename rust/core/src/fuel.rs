//! The base vehicle's fuel over a cycle (MODEL.md section 7, the fuel model): wheel work
//! from the road load and the inertia of the vehicle and its wheels, through a drivetrain
//! efficiency to a Willans-line engine, fuel cut while the wheels need no work, idle fuel
//! at stops, an accessory load while the engine runs.
//!
//! Per step i with wheel work W_i = F_i Δx_i, F_i = (m + n_w J_w / r_w²) a_i + F_road,i:
//! - stopped (v_{i−1} = v_i = 0): fuel = (P_idle + P_acc / e) dt_i
//! - W_i > 0: fuel = P_idle dt_i + (W_i / η_dt + P_acc dt_i) / e
//! - else (coasting or braking): fuel cut, fuel = 0
//!
//! with P_idle the Willans intercept (the engine's no-load idle fuel power) and e its
//! marginal efficiency.

use crate::units::{J_PER_KWH, L_PER_GAL, M_PER_MILE};
use crate::cycle::Steps;
use crate::vehicle::Vehicle;

/// Fuel and its bookkeeping over one run of a cycle.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct FuelUse {
    pub fuel_j: f64,
    /// Σ W_i over steps that need work at the wheels
    pub wheel_work_j: f64,
    /// engine work for the wheels and the accessories
    pub engine_work_j: f64,
    /// P_idle × time with the engine running, J
    pub intercept_j: f64,
    pub accessory_j: f64,
    /// seconds stopped, seconds under traction
    pub idle_s: f64,
    pub traction_s: f64,
    pub distance_m: f64,
}

impl FuelUse {
    pub fn gallons(&self, v: &Vehicle) -> f64 {
        self.fuel_j / (v.fuel_kwh_per_gal * J_PER_KWH)
    }
    pub fn mpg(&self, v: &Vehicle) -> f64 {
        self.distance_m / M_PER_MILE / self.gallons(v)
    }
    /// L/100 km of the vehicle's fuel (US gallon = 3.785411784 L)
    pub fn l_per_100km(&self, v: &Vehicle) -> f64 {
        self.gallons(v) * L_PER_GAL / (self.distance_m / 1e5)
    }
}

/// The vehicle at total mass `mass_kg` over the cycle's steps.
pub fn cycle_fuel(v: &Vehicle, steps: &Steps, mass_kg: f64) -> FuelUse {
    let (per_kg, fixed) = v.road_load(&steps.grade_rad, &steps.vbar_mps);
    let m_eff = mass_kg + v.n_wheels * v.wheel_inertia_kgm2 / (v.wheel_radius_m * v.wheel_radius_m);
    let e = v.marginal_efficiency;
    let mut u = FuelUse::default();
    for i in 0..steps.len() {
        let dt = steps.dt_s[i];
        u.distance_m += steps.dx_m[i];
        if steps.vbar_mps[i] == 0.0 {
            // stopped: idling with the accessories on (v̄ = 0 only if both ends are at rest)
            u.idle_s += dt;
            u.intercept_j += v.idle_fuel_w * dt;
            u.accessory_j += v.accessory_w * dt;
            u.engine_work_j += v.accessory_w * dt;
            u.fuel_j += (v.idle_fuel_w + v.accessory_w / e) * dt;
            continue;
        }
        let work = (m_eff * steps.accel_mps2[i] + mass_kg * per_kg[i] + fixed[i]) * steps.dx_m[i];
        if work > 0.0 {
            let engine = work / v.drivetrain_efficiency + v.accessory_w * dt;
            u.traction_s += dt;
            u.wheel_work_j += work;
            u.engine_work_j += engine;
            u.intercept_j += v.idle_fuel_w * dt;
            u.accessory_j += v.accessory_w * dt;
            u.fuel_j += v.idle_fuel_w * dt + engine / e;
        }
    }
    u
}

/// Fuel over the cycle against total mass, tabulated once per vehicle and cycle: fuel is
/// piecewise linear in the mass (linear while no step changes between traction and fuel
/// cut), so linear interpolation on a fine table is exact between kinks.
#[derive(Debug, Clone, PartialEq)]
pub struct FuelTable {
    pub base: FuelUse,
    masses_kg: Vec<f64>,
    fuel_j: Vec<f64>,
}

impl FuelTable {
    /// Tabulates from the base mass to `extra_kg` above it in `points` steps.
    pub fn new(v: &Vehicle, steps: &Steps, extra_kg: f64, points: usize) -> FuelTable {
        let masses_kg: Vec<f64> = (0..points).map(|i| v.mass_kg + extra_kg * i as f64 / (points - 1) as f64).collect();
        let fuel_j = masses_kg.iter().map(|&m| cycle_fuel(v, steps, m).fuel_j).collect();
        FuelTable { base: cycle_fuel(v, steps, v.mass_kg), masses_kg, fuel_j }
    }

    /// Fuel at total mass m, J (linear beyond the table's end).
    pub fn fuel_at(&self, m: f64) -> f64 {
        let (ms, fs) = (&self.masses_kg, &self.fuel_j);
        let k = ms.partition_point(|&x| x <= m).clamp(1, ms.len() - 1);
        let w = (m - ms[k - 1]) / (ms[k] - ms[k - 1]);
        fs[k - 1] + w * (fs[k] - fs[k - 1])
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
                let u = cycle_fuel(&v, &builtin(c), v.mass_kg);
                println!("{} {c} {:.2} mpg {:.2} L/100km", v.name, u.mpg(&v), u.l_per_100km(&v));
            }
        }
    }

    #[test]
    fn presets_quote_their_own_udds_figure_and_the_fusion_is_within_ten_percent() {
        for v in Vehicle::presets().into_iter().skip(1) {
            let mpg = cycle_fuel(&v, &builtin("udds"), v.mass_kg).mpg(&v);
            assert!((mpg - v.base_mpg).abs() <= 0.05 + 1e-9, "{}: {mpg:.3} vs {}", v.name, v.base_mpg);
        }
        // FASTSim 3.1's 2012 Ford Fusion: 34.4 mpg UDDS, 47.0 mpg HWFET (unadjusted)
        let v = Vehicle::preset("midsize-sedan").unwrap();
        for (c, fastsim) in [("udds", 34.4), ("hwfet", 47.0)] {
            let mpg = cycle_fuel(&v, &builtin(c), v.mass_kg).mpg(&v);
            assert!((mpg / fastsim - 1.0).abs() < 0.10, "{c}: {mpg:.2} vs {fastsim}");
        }
    }

    #[test]
    fn bookkeeping_closes() {
        for name in ["udds", "hwfet", "us06"] {
            let v = Vehicle::preset("midsize-sedan").unwrap();
            let u = cycle_fuel(&v, &builtin(name), v.mass_kg);
            // fuel = (wheel work / η_dt + accessories) / e + intercept
            let want = (u.wheel_work_j / v.drivetrain_efficiency + u.accessory_j) / v.marginal_efficiency + u.intercept_j;
            assert!((u.fuel_j - want).abs() <= 1e-9 * u.fuel_j, "{name}");
            assert!((u.intercept_j - v.idle_fuel_w * (u.idle_s + u.traction_s)).abs() <= 1e-9 * u.intercept_j);
        }
    }

    #[test]
    fn table_interpolates_within_a_tenth_of_a_percent() {
        let v = Vehicle::preset("midsize-sedan").unwrap();
        let s = builtin("udds");
        let t = FuelTable::new(&v, &s, 2000.0, 201);
        for extra in [0.0, 13.7, 151.3, 999.9, 1777.7] {
            let exact = cycle_fuel(&v, &s, v.mass_kg + extra).fuel_j;
            assert!((t.fuel_at(v.mass_kg + extra) / exact - 1.0).abs() < 1e-3, "{extra}");
        }
    }
}
