//! What does not change across a sweep, prepared once: the vehicle, the model's options
//! and each cycle ready for the kernel, with the base vehicle's figures on it.

use rayon::prelude::*;

use crate::cycle::Cycle;
use crate::error::{Error, Result};
use crate::vehicle::fuel::FuelTable;
use crate::kernel::{KernelCycle, Policy};
use crate::material::StressModel;
use crate::options::{DesignOptions, Model};
use crate::vehicle::Vehicle;

/// What does not change across a sweep: vehicle, model options, prepared cycle.
pub struct SweepContext {
    pub vehicle: Vehicle,
    pub model: Model,
    pub options: DesignOptions,
    /// every design runs each cycle
    pub cycles: Vec<CycleContext>,
    pub policy: Policy,
}

impl SweepContext {
    /// The context of `model` on `cycles` (at least one): the thesis model runs the kernel
    /// without road load and judges by the thesis metric; the physical model adds the
    /// vehicle's road load, the mesh and lock-up losses and the fuel model.
    pub fn new(
        vehicle: Vehicle,
        model: Model,
        stress_model: StressModel,
        safety_factor: f64,
        cycles: &[Cycle],
        policy: Policy,
    ) -> Result<SweepContext> {
        vehicle.validate()?;
        if cycles.is_empty() {
            return Err(Error::arg("cycle", "[]", "needs at least one cycle"));
        }
        if let Some(c) = cycles.iter().find(|c| c.positive_ke_per_kg() <= 0.0) {
            // E_r = 0: no launch to assist, and the thesis metric E_LA / E_r undefined
            return Err(Error::InvalidCycle { source_name: c.name.clone(), message: "never speeds up: there is no launch to assist".into() });
        }
        let options = model.options(stress_model, safety_factor)?;
        let prepare = match model {
            Model::Thesis => CycleContext::thesis,
            Model::Physical => CycleContext::physical,
        };
        let cycles: Vec<CycleContext> = cycles.par_iter().map(|c| prepare(&vehicle, c)).collect();
        for c in &cycles {
            if let Some(table) = &c.fuel {
                check_base_fuel(&vehicle, &c.name, table.base.fuel_j)?;
            }
        }
        Ok(SweepContext { vehicle, model, options, cycles, policy })
    }

    /// The names of the cycles, in order.
    pub fn cycle_names(&self) -> Vec<&str> {
        self.cycles.iter().map(|c| c.name.as_str()).collect()
    }
}

/// The base vehicle's fuel on a cycle must come out finite and positive: values each
/// within its range can still combine into an engine that burns nothing or NaN, and every
/// fuel figure of a run would then be NaN.
pub fn check_base_fuel(vehicle: &Vehicle, cycle: &str, fuel_j: f64) -> Result<()> {
    if fuel_j.is_finite() && fuel_j > 0.0 {
        return Ok(());
    }
    let why = format!("its base fuel on {cycle} comes out {fuel_j} J: its engine values make the fuel model undefined");
    Err(Error::arg("vehicle", &vehicle.name, &why))
}

/// One cycle of a sweep, prepared once.
pub struct CycleContext {
    pub name: String,
    pub kernel: KernelCycle,
    /// E_r of the base vehicle on the cycle (thesis eq. 5.3), J
    pub e_r_j: f64,
    /// the physical model: the base vehicle's fuel against mass (None: the thesis model)
    pub fuel: Option<FuelTable>,
}

impl CycleContext {
    /// The thesis model on `cycle`: no road load, the thesis metric.
    pub fn thesis(vehicle: &Vehicle, cycle: &Cycle) -> CycleContext {
        CycleContext {
            name: cycle.name.clone(),
            kernel: KernelCycle::new(&cycle.steps(), None).expect("no road load to check"),
            e_r_j: vehicle.chassis.mass_kg * cycle.positive_ke_per_kg(),
            fuel: None,
        }
    }

    /// The physical model on `cycle`: the vehicle's road load in the kernel and its fuel
    /// tabulated up to 3 t of RBLA (beyond, linear).
    pub fn physical(vehicle: &Vehicle, cycle: &Cycle) -> CycleContext {
        let steps = cycle.steps();
        let (per_kg, fixed) = vehicle.road_load.forces(vehicle.chassis.mass_kg, &steps.grade_rad, &steps.vbar_mps);
        CycleContext {
            name: cycle.name.clone(),
            kernel: KernelCycle::with_road_forces(&steps, per_kg, fixed, vehicle.chassis.mass_kg),
            e_r_j: vehicle.chassis.mass_kg * cycle.positive_ke_per_kg(),
            fuel: Some(FuelTable::new(vehicle, &steps, 3000.0, 301)),
        }
    }
}


#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_base_fuel_that_is_not_finite_and_positive_is_refused() {
        let v = Vehicle::thesis_sedan();
        assert!(check_base_fuel(&v, "udds", 1e7).is_ok());
        for bad in [f64::NAN, 0.0, -1.0, f64::INFINITY] {
            let e = check_base_fuel(&v, "udds", bad).unwrap_err().to_string();
            assert!(e.contains("vehicle") && e.contains("udds"), "{e}");
        }
    }
}
