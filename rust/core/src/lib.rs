//! rbla-core: the physics and the kernels of rbla-sweep, with no Python in them.
//!
//! The model is J. E. Nieman's spring regenerative brake / launch assist (MS thesis,
//! University of Dayton, 2014) as restated in docs/model.md; each module names
//! the section it implements.

#[macro_use]
mod fields;

pub mod columns;
pub mod context;
pub mod cycle;
pub mod design;
pub mod error;
pub mod fatigue;
pub mod feasibility;
pub mod kernel;
pub mod launch;
pub mod load_path;
pub mod material;
pub mod mechanism;
pub mod nsga2;
pub mod options;
pub mod pareto;
pub mod params;
pub mod sample;
pub mod space;
pub mod spring;
pub mod sweep;
pub mod units;
pub mod vehicle;

pub use cycle::{Cycle, Steps};
pub use design::{Design, Evaluated};
pub use feasibility::{Check, Feasibility, Violations};
pub use options::{DesignOptions, Model};
pub use error::{Cancel, Error, Result};
pub use params::{Params, PARAMETERS};
pub use kernel::{KernelCycle, Mechanism, MechanismBatch, Outcome, Outcomes, Policy};
pub use vehicle::{RoadLoad, Vehicle};
