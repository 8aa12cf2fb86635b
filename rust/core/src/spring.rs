//! Spring types reduced to a torsional spring on the countershaft (MODEL.md sections 2, 6).
//! This type: the helical extension spring pulling a strap wound on the drum.

use crate::material::{Material, StressModel};

/// A helical extension spring (the thesis' choice).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct ExtensionSpring {
    /// d, wire diameter, m
    pub wire_d_m: f64,
    /// D, mean coil diameter, m
    pub coil_d_m: f64,
    /// N_a, active coils
    pub active_coils: f64,
    pub material: &'static Material,
}

/// A spring reduced to what the drum and the checks need.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct LinearSpring {
    /// k, N/m
    pub rate_n_per_m: f64,
    /// x_max, the largest deflection the stress allows, m
    pub max_deflection_m: f64,
    pub mass_kg: f64,
    /// peak shear stress at x_max, Pa
    pub peak_stress_pa: f64,
    pub allowable_stress_pa: f64,
    /// package length at full deflection, m
    pub length_m: f64,
    /// spring index C = D / d
    pub index: f64,
}

impl ExtensionSpring {
    /// C = D / d
    pub fn index(&self) -> f64 {
        self.coil_d_m / self.wire_d_m
    }

    /// k = G d⁴ / (8 D³ N_a) (MODEL.md sections 6 and 10: the thesis' printed 64 belongs
    /// to the coil radius).
    pub fn rate_n_per_m(&self) -> f64 {
        let (d, dm) = (self.wire_d_m, self.coil_d_m);
        self.material.shear_modulus_pa * d.powi(4) / (8.0 * dm.powi(3) * self.active_coils)
    }

    /// Wahl factor K_W = (4C − 1)/(4C − 4) + 0.615/C.
    pub fn wahl_factor(&self) -> f64 {
        let c = self.index();
        (4.0 * c - 1.0) / (4.0 * c - 4.0) + 0.615 / c
    }

    /// Body shear stress at force F: τ = K_W 8 F D / (π d³).
    pub fn shear_stress_pa(&self, force_n: f64) -> f64 {
        self.wahl_factor() * 8.0 * force_n * self.coil_d_m
            / (std::f64::consts::PI * self.wire_d_m.powi(3))
    }

    /// Wire mass: active coils plus one coil's worth of wire for each of the two hooks
    /// (an allowance; hook geometry comes with the spring-types issue).
    pub fn mass_kg(&self) -> f64 {
        let wire_length = std::f64::consts::PI * self.coil_d_m * (self.active_coils + 2.0);
        let area = std::f64::consts::PI * self.wire_d_m * self.wire_d_m / 4.0;
        self.material.density_kgm3 * area * wire_length
    }

    /// The spring at its stress limit: x_max from τ(k x_max) = τ_allow, and the package
    /// length l = (N_a + 1) d + x_max (MODEL.md section 6).
    pub fn linear(&self, stress: StressModel) -> LinearSpring {
        let k = self.rate_n_per_m();
        let allow = stress.allowable_shear_pa(self.material, self.wire_d_m);
        let f_max = allow / self.shear_stress_pa(1.0);
        let x_max = f_max / k;
        LinearSpring {
            rate_n_per_m: k,
            max_deflection_m: x_max,
            mass_kg: self.mass_kg(),
            peak_stress_pa: self.shear_stress_pa(k * x_max),
            allowable_stress_pa: allow,
            length_m: (self.active_coils + 1.0) * self.wire_d_m + x_max,
            index: self.index(),
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::material::Material;

    #[test]
    fn hand_calculation() {
        // d = 6 mm, D = 48 mm (C = 8), N_a = 10, G = 79.3 GPa:
        // k = 79.3e9 · 0.006⁴ / (8 · 0.048³ · 10) = 102.7728 / 8.84736e-3 = 11616.2 N/m
        // K_W = 31/28 + 0.615/8 = 1.184018; F_max = 500e6 π 0.006³ / (8 · 1.184018 · 0.048)
        //     = 339.292 / 0.454663 = 746.250 N; x_max = 746.250 / 11616.2 = 0.064242 m
        let s = ExtensionSpring {
            wire_d_m: 0.006,
            coil_d_m: 0.048,
            active_coils: 10.0,
            material: Material::by_name("music_wire_a228").unwrap(),
        };
        let l = s.linear(StressModel::Thesis);
        assert!((l.rate_n_per_m - 11616.2).abs() < 0.1, "{}", l.rate_n_per_m);
        assert!((s.wahl_factor() - 1.184_018).abs() < 1e-5);
        assert!((l.max_deflection_m - 0.064242).abs() < 1e-5, "{}", l.max_deflection_m);
        assert!((l.peak_stress_pa - 500e6).abs() < 1e-3);
        // 7850 · π 0.006²/4 · π 0.048 · 12 = 0.40164 kg
        assert!((l.mass_kg - 0.40164).abs() < 1e-4, "{}", l.mass_kg);
        assert!((l.length_m - (11.0 * 0.006 + 0.064242)).abs() < 1e-5);
    }

    #[test]
    fn more_coils_soften_the_spring() {
        let mut s = ExtensionSpring {
            wire_d_m: 0.008,
            coil_d_m: 0.06,
            active_coils: 20.0,
            material: Material::by_name("chrome_silicon_a401").unwrap(),
        };
        let k1 = s.rate_n_per_m();
        s.active_coils = 40.0;
        assert!((s.rate_n_per_m() - k1 / 2.0).abs() < 1e-9 * k1);
    }
}
