//! Flat spiral (power) spring in a barrel on the countershaft (docs/model.md section 6): the
//! inner end on the shaft as arbor, the outer end on the fixed barrel.

use std::f64::consts::PI;

use super::{Elastic, StressLine, ThetaLimit};
use crate::feasibility::{Check, Feasibility};
use crate::options::DesignOptions;
use crate::material::{Loading, Material};

/// A strip of rectangular section.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Spiral {
    /// t, strip thickness, m
    pub thickness_m: f64,
    /// b, strip width, m
    pub width_m: f64,
    /// L, active strip length, m
    pub length_m: f64,
    pub material: &'static Material,
}

impl Spiral {
    /// κ = E b t³ / (12 L) per rad (the strip as a beam in pure bending, docs/model.md section 6).
    pub fn rate_nm_per_rad(&self) -> f64 {
        self.material.youngs_modulus_pa * self.width_m * self.thickness_m.powi(3)
            / (12.0 * self.length_m)
    }

    /// Inner diameter of the barrel: the strip fills half the annulus between arbor and
    /// barrel, L t = π (D_b² − d_a²) / 8, the usual proportion of a power spring's barrel.
    pub fn barrel_diameter_m(&self, arbor_m: f64) -> f64 {
        (8.0 * self.length_m * self.thickness_m / PI + arbor_m * arbor_m).sqrt()
    }

    /// Turns the strip can wind between lying against the barrel and lying on the arbor:
    /// wound tight on the arbor its outer diameter is D_w = √(4 L t / π + d_a²), against
    /// the barrel its inner diameter is √(D_b² − 4 L t / π); each layer is one thickness, so
    /// N = (D_w − d_a) / (2t) − (D_b − √(D_b² − 4 L t / π)) / (2t).
    pub fn usable_turns(&self, arbor_m: f64) -> f64 {
        let (l, t) = (self.length_m, self.thickness_m);
        let area = 4.0 * l * t / PI;
        let db = self.barrel_diameter_m(arbor_m);
        let wound = (area + arbor_m * arbor_m).sqrt();
        let relaxed_inner = (db * db - area).max(0.0).sqrt();
        ((wound - arbor_m) - (db - relaxed_inner)) / (2.0 * t)
    }

    /// The strip on the countershaft: bending σ = 6 M / (b t²) at M = κ θ, strength of the
    /// material at the strip thickness (Shigley's wire formula, an approximation for strip),
    /// θ within the usable turns; mass ρ b t L; rotating inertia ⅓ m r², r² the mean square
    /// radius of the annulus (the strip turns from 0 at the barrel to θ at the arbor).
    pub(crate) fn elastic(&self, opts: &DesignOptions) -> Elastic {
        let (b, t, l) = (self.width_m, self.thickness_m, self.length_m);
        let kappa = self.rate_nm_per_rad();
        let arbor = opts.hardware.countershaft_diameter_m;
        let db = self.barrel_diameter_m(arbor);
        let mass = self.material.density_kgm3 * b * t * l;
        Elastic {
            on_drum: false,
            rate: kappa,
            preload: 0.0,
            stresses: [Some(StressLine::body(opts, self.material, self.material.tensile_strength_pa(t), Loading::Bending,
                                             6.0 * kappa / (b * t * t))), None],
            geometric: Some((2.0 * PI * self.usable_turns(arbor), ThetaLimit::Turns)),
            body_length_m: b,
            growth: 0.0,
            mass_kg: mass,
            inertia_kgm2: mass * (db * db + arbor * arbor) / 8.0 / 3.0,
            outer_radius_m: db / 2.0,
            index: f64::NAN,
            release_efficiency: 1.0,
            checks: {
                let mut f = Feasibility::default();
                f.require(Check::Material, !self.material.is_elastomer());
                f.within(Check::Material, t, self.material.size_range_m);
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
        // t = 1 mm, b = 50 mm, L = 5 m, E = 203 GPa: κ = 203e9 · 0.05 · 1e-9 / 60 = 0.169167
        // N·m/rad; σ per rad = 6 κ / (b t²) = 1.015 / 5e-8 = 2.03e7 Pa; at 866.55 MPa
        // (500 / 0.577) θ_stress = 42.687 rad (6.79 turns).
        // Arbor 25 mm: D_b = √(8 · 5e-3 / π + 6.25e-4) = √0.0133574 = 0.115574 m;
        // D_w = √(4 · 5e-3 / π + 6.25e-4) = √6.9912e-3 = 0.083613, and with the half-annulus
        // barrel the relaxed inner diameter is the same √(0.0133574 − 6.3662e-3) = 0.083613;
        // N = (0.058613 − 0.031961) / 0.002 = 13.33 turns (83.7 rad): stress binds.
        let s = Spiral {
            thickness_m: 0.001,
            width_m: 0.05,
            length_m: 5.0,
            material: Material::by_name("music_wire_a228").unwrap(),
        };
        let opts = DesignOptions {
            stress_model: StressModel::Thesis,
            ..Default::default()
        };
        assert!((s.rate_nm_per_rad() - 0.169_167).abs() < 1e-6);
        assert!((s.barrel_diameter_m(0.025) - 0.115_574).abs() < 1e-6);
        assert!(
            (s.usable_turns(0.025) - 13.326).abs() < 0.001,
            "{}",
            s.usable_turns(0.025)
        );
        let l = Spring::Spiral(s).limits(f64::NAN, &opts);
        assert_eq!(l.theta_limit, ThetaLimit::Stress);
        assert!(
            (l.theta_max - 866.551e6 / 2.03e7).abs() < 1e-3,
            "{}",
            l.theta_max
        );
        assert!((l.mass_kg - 7850.0 * 0.05 * 0.001 * 5.0).abs() < 1e-12);
        // θ_stress = 2 σ L / (E t) does not depend on the width
        let wide = Spiral { width_m: 0.1, ..s };
        assert!(
            (Spring::Spiral(wide).limits(f64::NAN, &opts).theta_max - l.theta_max).abs() < 1e-9
        );
    }
}
