//! The model options that are not swept: which model (thesis or physical), the stress
//! model and design factor, the hardware and the limits of MODEL.md section 9.

use crate::error::{Error, Result};
use crate::material::StressModel;
use crate::mechanism::Hardware;
use crate::units::G_MPS2;

/// Which model a design is judged by.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
pub enum Model {
    /// The thesis: no road load, lossless gears, the thesis fuel-economy metric (MODEL.md
    /// sections 4 and 7).
    Thesis,
    /// The vehicle's road load in the kernel, mesh and lock-up losses, the fuel model.
    Physical,
}

impl Model {
    pub fn name(self) -> &'static str {
        match self {
            Model::Thesis => "thesis",
            Model::Physical => "physical",
        }
    }

    /// The design options of this model: the physical model's gears lose
    /// [`PHYSICAL_MESH_EFFICIENCY`] per mesh.
    pub fn options(self, stress_model: StressModel, safety_factor: f64) -> Result<DesignOptions> {
        if !(safety_factor.is_finite() && safety_factor >= 1.0) {
            return Err(Error::arg("safety_factor", safety_factor, "must be a number >= 1"));
        }
        Ok(DesignOptions {
            stress_model,
            safety_factor,
            mesh_efficiency: match self {
                Model::Thesis => 1.0,
                Model::Physical => PHYSICAL_MESH_EFFICIENCY,
            },
            ..Default::default()
        })
    }
}

impl std::str::FromStr for Model {
    type Err = Error;
    fn from_str(s: &str) -> Result<Self> {
        match s {
            "thesis" => Ok(Model::Thesis),
            "physical" => Ok(Model::Physical),
            _ => Err(Error::arg("model", s, "must be 'thesis' or 'physical'")),
        }
    }
}

/// Efficiency of one spur gear mesh in the physical model (well-made spur gears lose 1–2%
/// per mesh); the thesis model's gears are lossless.
pub const PHYSICAL_MESH_EFFICIENCY: f64 = 0.98;

/// Model options that are not swept.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct DesignOptions {
    pub stress_model: StressModel,
    /// design factor n ≥ 1: every stress limit is divided by it
    pub safety_factor: f64,
    pub hardware: Hardware,
    /// spring package length limit (thesis upper bound 170 in = 4.318 m)
    pub max_spring_length_m: f64,
    /// spring travel limit of a strap on the drum (thesis upper bound 130 in = 3.302 m)
    pub max_travel_m: f64,
    /// a_comfort, largest acceleration the spring alone may give, m/s² (0.25 g)
    pub comfort_accel_mps2: f64,
    /// η_mesh, efficiency of one gear mesh (MODEL.md section 4, losses): the RB train has
    /// one mesh, the LA train two (through its idler); 1 in the thesis model
    pub mesh_efficiency: f64,
    /// a drum spring's travel as built (a printed design such as the thesis' x_smax), m,
    /// instead of the largest its limits allow; None in sweeps
    pub travel_m: Option<f64>,
}

impl Default for DesignOptions {
    fn default() -> Self {
        DesignOptions {
            stress_model: StressModel::Material,
            safety_factor: 1.0,
            hardware: Hardware::default(),
            max_spring_length_m: 4.318,
            max_travel_m: 3.302,
            comfort_accel_mps2: 0.25 * G_MPS2,
            mesh_efficiency: 1.0,
            travel_m: None,
        }
    }
}
