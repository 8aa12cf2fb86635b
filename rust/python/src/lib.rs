//! The thin PyO3 binding of rbla-core: converts arguments, releases the GIL around the
//! work, maps the core's errors to a small exception hierarchy. No physics here.
//!
//! - `errors`: the exceptions, error conversion, the one detach helper (Ctrl-C aware)
//! - `convert`: arguments to core types (cycles, vehicles, design parameters, samples)
//! - `kernel`: the cycle kernel, traces, the launch model, rainflow
//! - `vehicles`: presets and the base vehicle's fuel
//! - `design`: one design's figures, checks and fatigue in detail, materials, spring parameters
//! - `space`: a run's design space (a grid, a sample, given designs) and its chunks
//! - `sweep`: the run's context, the evaluation of a space's designs, the columns
//! - `table`: a chunk as the run's table, handed over as Arrow
//! - `schema`: a file's Arrow schema with its columns' units and meanings, for the writer
//! - `fatigue`: fatigue of chosen designs
//! - `search`: the optimiser's per-generation work (its batches, ranking, breeding)

mod convert;
mod design;
mod errors;
mod fatigue;
mod kernel;
mod schema;
mod search;
mod space;
mod sweep;
mod table;
mod vehicles;

use pyo3::prelude::*;

use rbla_core::feasibility::check_names;
use rbla_core::columns::{COMBINED_WEIGHTS, CYCLE_COLUMNS, DESIGN_COLUMNS};
use rbla_core::spring::{SpringType, ThetaLimit};
use rbla_core::vehicle::file::{component_fields, COMPONENTS, RECORDS};
use rbla_core::vehicle::VEHICLE_FIELDS;
use rbla_core::units::{J_PER_KWH, KG_PER_LB, L_PER_GAL, MPS_PER_MPH, M_PER_MILE, N_PER_LBF, W_PER_HP};
use rbla_core::PARAMETERS;

#[pymodule]
fn _core(m: &Bound<'_, PyModule>) -> PyResult<()> {
    let py = m.py();
    m.add("RblaError", py.get_type::<errors::RblaError>())?;
    m.add("ArgumentError", py.get_type::<errors::ArgumentError>())?;
    m.add("CycleError", py.get_type::<errors::CycleError>())?;
    m.add_class::<sweep::Context>()?;
    m.add_class::<table::Table>()?;
    m.add_class::<space::DesignSpace>()?;
    m.add_class::<design::OneDesign>()?;
    m.add_class::<schema::DocumentedSchema>()?;
    m.add_function(wrap_pyfunction!(schema::documented_schema, m)?)?;
    m.add_function(wrap_pyfunction!(errors::stop_all, m)?)?;
    m.add("__version__", env!("CARGO_PKG_VERSION"))?;
    m.add("CHECKS", check_names())?;
    m.add("PARAMETERS", PARAMETERS.to_vec())?;
    m.add("LIMIT_NAMES", rbla_core::options::LIMIT_NAMES.to_vec())?;
    m.add("DESIGN_COLUMNS", DESIGN_COLUMNS.iter().map(|c| c.name).collect::<Vec<_>>())?;
    m.add("CYCLE_COLUMNS", CYCLE_COLUMNS.iter().map(|c| c.name).collect::<Vec<_>>())?;
    m.add("COMBINED_WEIGHTS", COMBINED_WEIGHTS.to_vec())?;
    m.add("VEHICLE_FIELDS", VEHICLE_FIELDS.to_vec())?;
    // each component with its fields: the tables of a vehicle file
    let components: Vec<(&str, Vec<&str>)> = COMPONENTS.iter().map(|&c| (c, component_fields(c))).collect();
    m.add("VEHICLE_COMPONENTS", components)?;
    m.add("VEHICLE_RECORDS", RECORDS.map(|(r, _)| r).to_vec())?;
    let units = [
        ("KG_PER_LB", KG_PER_LB),
        ("MPS_PER_MPH", MPS_PER_MPH),
        ("N_PER_LBF", N_PER_LBF),
        ("W_PER_HP", W_PER_HP),
        ("J_PER_KWH", J_PER_KWH),
        ("L_PER_GAL", L_PER_GAL),
        ("M_PER_MILE", M_PER_MILE),
    ];
    m.add("GASOLINE_CALIBRATION", vehicles::gasoline_calibration())?;
    m.add("UNITS", units.into_iter().collect::<std::collections::HashMap<_, _>>())?;
    m.add("SPRING_TYPES", SpringType::ALL.iter().map(|t| t.name()).collect::<Vec<_>>())?;
    m.add("THETA_LIMITS", ThetaLimit::ALL.iter().map(|t| t.name()).collect::<Vec<_>>())?;
    m.add_function(wrap_pyfunction!(kernel::parse_cycle_csv, m)?)?;
    m.add_function(wrap_pyfunction!(kernel::validate_cycle, m)?)?;
    m.add_function(wrap_pyfunction!(kernel::simulate, m)?)?;
    m.add_function(wrap_pyfunction!(kernel::trace, m)?)?;
    m.add_function(wrap_pyfunction!(kernel::launch, m)?)?;
    m.add_function(wrap_pyfunction!(kernel::rainflow, m)?)?;
    m.add_function(wrap_pyfunction!(kernel::simd, m)?)?;
    m.add_function(wrap_pyfunction!(vehicles::vehicle_preset, m)?)?;
    m.add_function(wrap_pyfunction!(vehicles::vehicle_presets, m)?)?;
    m.add_function(wrap_pyfunction!(vehicles::vehicle_from_table, m)?)?;
    m.add_function(wrap_pyfunction!(vehicles::vehicle_from_toml, m)?)?;
    m.add_function(wrap_pyfunction!(vehicles::vehicle_to_toml, m)?)?;
    m.add_function(wrap_pyfunction!(vehicles::baseline, m)?)?;
    m.add_function(wrap_pyfunction!(vehicles::test_car, m)?)?;
    m.add_function(wrap_pyfunction!(design::materials, m)?)?;
    m.add_function(wrap_pyfunction!(design::material_table, m)?)?;
    m.add_function(wrap_pyfunction!(design::rope_materials, m)?)?;
    m.add_function(wrap_pyfunction!(design::spring_parameters, m)?)?;
    m.add_function(wrap_pyfunction!(design::thesis_mpg, m)?)?;
    m.add_function(wrap_pyfunction!(search::search_batch, m)?)?;
    m.add_function(wrap_pyfunction!(sweep::empty_table, m)?)?;
    m.add_function(wrap_pyfunction!(sweep::required_columns, m)?)?;
    m.add_function(wrap_pyfunction!(sweep::run_columns, m)?)?;
    m.add_function(wrap_pyfunction!(sweep::table_columns, m)?)?;
    m.add_function(wrap_pyfunction!(sweep::column_table, m)?)?;
    m.add_function(wrap_pyfunction!(search::crowding, m)?)?;
    m.add_function(wrap_pyfunction!(search::fronts, m)?)?;
    m.add_function(wrap_pyfunction!(search::nsga2_survive, m)?)?;
    m.add_function(wrap_pyfunction!(search::nsga2_offspring, m)?)?;
    m.add_function(wrap_pyfunction!(fatigue::fatigue_batch, m)?)?;
    Ok(())
}
