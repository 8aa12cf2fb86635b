//! What does not change across a sweep, prepared once: the vehicle, the model's options
//! and each cycle ready for the kernel, with the base vehicle's figures on it.

use rayon::prelude::*;

use crate::cycle::Cycle;
use crate::error::{Error, Result};
use crate::fuel::FuelTable;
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
        let cycles = cycles.par_iter().map(|c| prepare(&vehicle, c)).collect();
        Ok(SweepContext { vehicle, model, options, cycles, policy })
    }

    /// The names of the cycles, in order.
    pub fn cycle_names(&self) -> Vec<&str> {
        self.cycles.iter().map(|c| c.name.as_str()).collect()
    }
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
            e_r_j: vehicle.mass_kg * cycle.positive_ke_per_kg(),
            fuel: None,
        }
    }

    /// The physical model on `cycle`: the vehicle's road load in the kernel and its fuel
    /// tabulated up to 3 t of RBLA (beyond, linear).
    pub fn physical(vehicle: &Vehicle, cycle: &Cycle) -> CycleContext {
        let steps = cycle.steps();
        let (per_kg, fixed) = vehicle.road_load(&steps.grade_rad, &steps.vbar_mps);
        CycleContext {
            name: cycle.name.clone(),
            kernel: KernelCycle::with_road_forces(&steps, per_kg, fixed, vehicle.mass_kg),
            e_r_j: vehicle.mass_kg * cycle.positive_ke_per_kg(),
            fuel: Some(FuelTable::new(vehicle, &steps, 3000.0, 301)),
        }
    }
}

