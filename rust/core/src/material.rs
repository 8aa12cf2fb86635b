//! Spring materials and allowable stress (MODEL.md section 6).
//!
//! Minimum tensile strength S_ut = A / d^m (d in mm, S_ut in MPa): Shigley's Mechanical
//! Engineering Design, 10th ed., Table 10-4. G = 79.3 GPa and E = 203 GPa for spring steels
//! (MODEL.md section 6), density 7850 kg/m³ (thesis practice, MODEL.md section 5).

use crate::error::{Error, Result};

#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Material {
    pub name: &'static str,
    /// Shigley's A, MPa·mm^m
    pub a_mpa_mm: f64,
    /// Shigley's exponent m
    pub m: f64,
    pub shear_modulus_pa: f64,
    pub youngs_modulus_pa: f64,
    pub density_kgm3: f64,
}

const STEEL_G_PA: f64 = 79.3e9;
const STEEL_E_PA: f64 = 203e9;
pub const STEEL_DENSITY_KGM3: f64 = 7850.0;

const fn steel(name: &'static str, a_mpa_mm: f64, m: f64) -> Material {
    Material {
        name,
        a_mpa_mm,
        m,
        shear_modulus_pa: STEEL_G_PA,
        youngs_modulus_pa: STEEL_E_PA,
        density_kgm3: STEEL_DENSITY_KGM3,
    }
}

/// The materials the engine knows, in their sweep order (index = material code).
pub const MATERIALS: [Material; 5] = [
    steel("music_wire_a228", 2211.0, 0.145),
    steel("oil_tempered_a229", 1855.0, 0.187),
    steel("hard_drawn_a227", 1783.0, 0.190),
    steel("chrome_vanadium_a232", 2005.0, 0.168),
    steel("chrome_silicon_a401", 1974.0, 0.108),
];

impl Material {
    pub fn by_name(name: &str) -> Result<&'static Material> {
        MATERIALS.iter().find(|m| m.name == name).ok_or_else(|| {
            let known: Vec<_> = MATERIALS.iter().map(|m| m.name).collect();
            Error::arg("material", name, &format!("unknown; known: {}", known.join(", ")))
        })
    }

    /// S_ut = A / d^m with d in mm (Shigley Table 10-4), returned in Pa.
    pub fn tensile_strength_pa(&self, wire_d_m: f64) -> f64 {
        self.a_mpa_mm / (wire_d_m * 1e3).powf(self.m) * 1e6
    }
}

/// How the allowable stress is set (MODEL.md section 6).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
pub enum StressModel {
    /// The thesis' fixed endurance limit, τ ≤ 500 MPa.
    Thesis,
    /// Static limit of a helical body in torsion, 45% of S_ut (Shigley Table 10-6).
    Static,
}

pub const THESIS_SHEAR_LIMIT_PA: f64 = 500e6;

impl std::str::FromStr for StressModel {
    type Err = Error;
    fn from_str(s: &str) -> Result<Self> {
        match s {
            "thesis" => Ok(StressModel::Thesis),
            "static" => Ok(StressModel::Static),
            _ => Err(Error::arg("stress_model", s, "must be 'thesis' or 'static'")),
        }
    }
}

impl StressModel {
    /// Allowable shear stress of a helical spring body, Pa.
    pub fn allowable_shear_pa(&self, material: &Material, wire_d_m: f64) -> f64 {
        match self {
            StressModel::Thesis => THESIS_SHEAR_LIMIT_PA,
            StressModel::Static => 0.45 * material.tensile_strength_pa(wire_d_m),
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn music_wire_strength_matches_shigley() {
        // 2211 / 2^0.145 = 2211 / 1.10575 = 1999.6 MPa for 2 mm music wire.
        let m = Material::by_name("music_wire_a228").unwrap();
        let sut = m.tensile_strength_pa(2e-3) / 1e6;
        assert!((sut - 2211.0 / 2f64.powf(0.145)).abs() < 1e-9);
        assert!((sut - 1999.6).abs() < 0.1, "{sut}");
        assert!(Material::by_name("unobtainium").is_err());
    }
}
