//! Rubber cords pulling a strap on the drum (docs/model.md section 6).

use std::f64::consts::PI;

use super::{Elastic, StressLine};
use crate::feasibility::{Check, Feasibility};
use crate::options::DesignOptions;
use crate::material::{Loading, Material};

/// One cord of round section.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Elastomer {
    /// cord diameter, m
    pub cord_d_m: f64,
    /// L₀, free length, m
    pub free_length_m: f64,
    pub material: &'static Material,
}

impl Elastomer {
    fn area_m2(&self) -> f64 {
        PI * self.cord_d_m * self.cord_d_m / 4.0
    }

    /// k = E A / L₀ with E the secant modulus up to the working strain (linearised).
    pub fn rate_n_per_m(&self) -> f64 {
        self.material.youngs_modulus_pa * self.area_m2() / self.free_length_m
    }

    /// Strain-limited cord: the nominal stress E ε stands for the stress so the common
    /// checks read the same (allowable E ε_allow); stretched length L₀ + x; mass ρ A L₀;
    /// the material's hysteresis loss is taken from every release.
    pub(crate) fn elastic(&self, opts: &DesignOptions) -> Elastic {
        let m = self.material;
        let e = m.youngs_modulus_pa;
        Elastic {
            on_drum: true,
            rate: self.rate_n_per_m(),
            preload: 0.0,
            // counted in strain: the loading does not enter an elastomer's line
            stresses: [Some(StressLine::body(opts, m, f64::NAN, Loading::Shear, e / self.free_length_m)), None],
            geometric: None,
            body_length_m: self.free_length_m,
            growth: 1.0,
            mass_kg: m.density_kgm3 * self.area_m2() * self.free_length_m,
            inertia_kgm2: 0.0,
            outer_radius_m: 0.0,
            index: f64::NAN,
            release_efficiency: 1.0 - m.hysteresis_loss(),
            checks: {
                let mut f = Feasibility::default();
                f.require(Check::Material, m.is_elastomer());
                f.within(Check::Bounds, self.cord_d_m, m.size_range_m);
                f
            },
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::material::StressModel;
    use crate::spring::Spring;

    #[test]
    fn hand_calculation() {
        // d = 10 mm, L₀ = 0.5 m, E = 1.2 MPa: A = 7.853982e-5 m², k = 1.2e6 · 7.853982e-5 / 0.5
        // = 188.496 N/m; static strain 4: x = 2.0 m, energy ½ k x² = 376.99 J,
        // mass 1100 · 7.853982e-5 · 0.5 = 0.0431969 kg → 8727 J/kg.
        let c = Elastomer {
            cord_d_m: 0.01,
            free_length_m: 0.5,
            material: Material::by_name("natural_rubber").unwrap(),
        };
        let opts = DesignOptions {
            stress_model: StressModel::Static,
            ..Default::default()
        };
        let l = Spring::Elastomer(c).limits(0.05, &opts);
        assert!((l.rate - 188.496).abs() < 1e-3);
        assert!((l.travel_m - 2.0).abs() < 1e-12);
        let energy = 0.5 * l.kappa * l.theta_max * l.theta_max;
        assert!((energy - 376.99).abs() < 0.01, "{energy}");
        assert!((energy / l.mass_kg - 8727.0).abs() < 1.0);
        assert!((l.release_efficiency - 0.85).abs() < 1e-15);
        assert!((l.length_m - 2.5).abs() < 1e-12);
        assert!(l.checks.violations().is_empty());
        // fatigue strain in the material model: 100%
        let fat = DesignOptions {
            stress_model: StressModel::Material,
            ..Default::default()
        };
        assert!((Spring::Elastomer(c).limits(0.05, &fat).travel_m - 0.5).abs() < 1e-12);
    }
}
