//! Spring materials and allowable stress (docs/model.md section 6).
//!
//! Spring wire: minimum tensile strength S_ut = A / d^m (d in mm, S_ut in MPa), valid
//! diameter ranges and relative costs from Shigley's Mechanical Engineering Design, 10th
//! ed., Table 10-4 (stainless 302 in its three diameter pieces); moduli G = 79.3 GPa and
//! E = 203 GPa for spring steels (docs/model.md section 6), G = 69.0 GPa and E = 193 GPa for
//! stainless 302 (Shigley Table 10-5); density 7850 kg/m³ for steel (thesis practice,
//! docs/model.md section 5), 7920 kg/m³ for 302. Static bending limits of torsion springs as a
//! fraction of S_ut (Shigley Table 10-6): 0.78 cold-drawn carbon (A227, A228), 0.87
//! hardened and tempered carbon and low alloy (A229, A232, A401), 0.61 austenitic stainless.
//!
//! Natural rubber (gum, lightly filled): typical handbook values, not a datasheet —
//! density 1100 kg/m³ (docs/model.md section 6), a secant modulus of 1.2 MPa linearising the
//! tension curve up to the working strain, a static working strain of 400% (about 60% of a
//! typical 700% elongation at break), 100% strain for long fatigue life, 15% hysteresis
//! loss per load/unload cycle. At 400% the linearised cord stores ½ E ε² = 9.6 MJ/m³,
//! 8.7 kJ/kg, near the 10 kJ/kg docs/model.md quotes. Users with measured data should edit this
//! table; the sweep takes the rest from it.

use crate::error::{Error, Result};

/// How a material carries load and what limits it.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum Strength {
    /// Spring wire or strip: S_ut = A / d^m in pieces (d_hi_mm, A in MPa·mm^m, m) of the
    /// size range, and the static bending limit as a fraction of S_ut.
    Wire {
        pieces: &'static [(f64, f64, f64)],
        bending_fraction: f64,
    },
    /// An elastomer: linearised in tension, limited by strain, losing a fraction of each
    /// release to hysteresis.
    Elastomer {
        static_strain: f64,
        fatigue_strain: f64,
        hysteresis_loss: f64,
    },
}

#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Material {
    pub name: &'static str,
    pub shear_modulus_pa: f64,
    /// E (secant modulus for elastomers)
    pub youngs_modulus_pa: f64,
    pub density_kgm3: f64,
    /// the wire, strip or cord sizes the material is made in, m
    pub size_range_m: (f64, f64),
    /// Shigley Table 10-4's relative cost of wire (hard-drawn A227 = 1)
    pub relative_cost: f64,
    pub strength: Strength,
}

const STEEL_G_PA: f64 = 79.3e9;
const STEEL_E_PA: f64 = 203e9;
pub const STEEL_DENSITY_KGM3: f64 = 7850.0;

const fn steel(
    name: &'static str,
    pieces: &'static [(f64, f64, f64)],
    size_mm: (f64, f64),
    bending_fraction: f64,
    relative_cost: f64,
) -> Material {
    Material {
        name,
        shear_modulus_pa: STEEL_G_PA,
        youngs_modulus_pa: STEEL_E_PA,
        density_kgm3: STEEL_DENSITY_KGM3,
        size_range_m: (size_mm.0 * 1e-3, size_mm.1 * 1e-3),
        relative_cost,
        strength: Strength::Wire {
            pieces,
            bending_fraction,
        },
    }
}

/// The materials the engine knows, in their sweep order (index = material code).
pub const MATERIALS: [Material; 8] = [
    steel(
        "music_wire_a228",
        &[(6.5, 2211.0, 0.145)],
        (0.10, 6.5),
        0.78,
        2.6,
    ),
    steel(
        "oil_tempered_a229",
        &[(12.7, 1855.0, 0.187)],
        (0.5, 12.7),
        0.87,
        1.3,
    ),
    steel(
        "hard_drawn_a227",
        &[(12.7, 1783.0, 0.190)],
        (0.7, 12.7),
        0.78,
        1.0,
    ),
    steel(
        "chrome_vanadium_a232",
        &[(11.1, 2005.0, 0.168)],
        (0.8, 11.1),
        0.87,
        3.1,
    ),
    steel(
        "chrome_silicon_a401",
        &[(9.5, 1974.0, 0.108)],
        (1.6, 9.5),
        0.87,
        4.0,
    ),
    Material {
        name: "stainless_302",
        shear_modulus_pa: 69.0e9,
        youngs_modulus_pa: 193e9,
        density_kgm3: 7920.0,
        size_range_m: (0.3e-3, 10e-3),
        relative_cost: 7.6,
        strength: Strength::Wire {
            pieces: &[
                (2.5, 1867.0, 0.146),
                (5.0, 2065.0, 0.263),
                (10.0, 2911.0, 0.478),
            ],
            bending_fraction: 0.61,
        },
    },
    Material {
        name: "natural_rubber",
        shear_modulus_pa: 0.4e6, // G = E/3, incompressible
        youngs_modulus_pa: 1.2e6,
        density_kgm3: 1100.0,
        size_range_m: (2e-3, 50e-3),
        relative_cost: 0.5,
        strength: Strength::Elastomer {
            static_strain: 4.0,
            fatigue_strain: 1.0,
            hysteresis_loss: 0.15,
        },
    },
    // Hot-rolled 51CrV4 bar, quenched and tempered: what hot-coiled suspension springs of
    // trucks and rail vehicles are made of. PN-EN 10089, as a steel supplier's table gives
    // it (moris.eu, "Spring steel"), R_m >= 1280 MPa and R_p >= 1080 MPa for 51CrV4 (50HF),
    // taken as a size-independent minimum (m = 0) over 8-60 mm, the bar sizes hot coiling
    // works in (assumed); the bending fraction of hardened and tempered low-alloy steel
    // (Shigley Table 10-6); its relative cost (2) is assumed. Last in the table, so the
    // codes of the others stay; only a space sized to the vehicle offers it.
    steel("hot_coiled_51crv4", &[(60.0, 1280.0, 0.0)], (8.0, 60.0), 0.87, 2.0),
];

impl Material {
    pub fn by_name(name: &str) -> Result<&'static Material> {
        Self::index(name).map(|i| &MATERIALS[i])
    }

    /// The material's code: its index in [`MATERIALS`].
    pub fn index(name: &str) -> Result<usize> {
        MATERIALS
            .iter()
            .position(|m| m.name == name)
            .ok_or_else(|| {
                let known: Vec<_> = MATERIALS.iter().map(|m| m.name).collect();
                Error::arg(
                    "material",
                    name,
                    &format!("unknown; known: {}", known.join(", ")),
                )
            })
    }

    pub fn is_elastomer(&self) -> bool {
        matches!(self.strength, Strength::Elastomer { .. })
    }

    /// S_ut = A / d^m with d in mm (Shigley Table 10-4), in Pa; the piece whose range
    /// holds d (the last one beyond the range). NaN for elastomers.
    pub fn tensile_strength_pa(&self, size_m: f64) -> f64 {
        match self.strength {
            Strength::Wire { pieces, .. } => {
                let d_mm = size_m * 1e3;
                let &(_, a, m) = pieces
                    .iter()
                    .find(|p| d_mm <= p.0)
                    .unwrap_or(&pieces[pieces.len() - 1]);
                a / d_mm.powf(m) * 1e6
            }
            Strength::Elastomer { .. } => f64::NAN,
        }
    }

    /// The fraction of each release an elastomer loses to hysteresis (0 for steels).
    pub fn hysteresis_loss(&self) -> f64 {
        match self.strength {
            Strength::Elastomer {
                hysteresis_loss, ..
            } => hysteresis_loss,
            Strength::Wire { .. } => 0.0,
        }
    }
}

/// How the allowable stress is set (docs/model.md section 6).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
pub enum StressModel {
    /// The thesis' fixed endurance limit, τ ≤ 500 MPa (carried to bending by distortion
    /// energy, σ ≤ τ / 0.577; elastomers at their static strain).
    Thesis,
    /// Static limits only: 45% S_ut in torsion (Shigley Table 10-6), the bending fraction
    /// of S_ut in bending, the static strain of an elastomer.
    Static,
    /// The lower of the static limit and infinite-life fatigue from zero to peak: Zimmerli
    /// unpeened S_sa = 241 MPa, S_sm = 379 MPa on a Goodman line against S_su = 0.67 S_ut
    /// (Shigley section 10-9), converted to bending by 1/0.577; the fatigue strain of an
    /// elastomer.
    Material,
}

/// What a stress acts as.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Loading {
    /// torsional shear of a helical body
    Shear,
    /// bending of a torsion spring's wire, a spiral strip or an extension hook
    Bending,
}

pub const THESIS_SHEAR_LIMIT_PA: f64 = 500e6;
/// von Mises: a shear strength is 0.577 of the normal strength
const SHEAR_PER_NORMAL: f64 = 0.577;
/// Zimmerli's infinite-life data for unpeened spring wire, amplitude and mean (Shigley 10-9)
const ZIMMERLI_SA_PA: f64 = 241e6;
const ZIMMERLI_SM_PA: f64 = 379e6;

impl std::str::FromStr for StressModel {
    type Err = Error;
    fn from_str(s: &str) -> Result<Self> {
        match s {
            "thesis" => Ok(StressModel::Thesis),
            "static" => Ok(StressModel::Static),
            "material" => Ok(StressModel::Material),
            _ => Err(Error::arg(
                "stress_model",
                s,
                "must be 'thesis', 'static' or 'material'",
            )),
        }
    }
}

impl StressModel {
    pub fn name(&self) -> &'static str {
        match self {
            StressModel::Thesis => "thesis",
            StressModel::Static => "static",
            StressModel::Material => "material",
        }
    }

    /// The limit of the peak stress of a spring cycled from zero to that peak, Pa, before
    /// any safety factor; for an elastomer the nominal stress E ε at its allowable strain.
    pub fn limit_pa(&self, material: &Material, size_m: f64, loading: Loading) -> f64 {
        self.limit_at(material, material.tensile_strength_pa(size_m), loading)
    }

    /// [`StressModel::limit_pa`] from the strength S_ut already computed for the size.
    pub fn limit_at(&self, material: &Material, sut: f64, loading: Loading) -> f64 {
        let Strength::Wire {
            bending_fraction, ..
        } = material.strength
        else {
            return material.youngs_modulus_pa * self.allowable_strain(material);
        };
        let (static_limit, to_normal) = match loading {
            Loading::Shear => (0.45 * sut, 1.0),
            Loading::Bending => (bending_fraction * sut, 1.0 / SHEAR_PER_NORMAL),
        };
        match self {
            StressModel::Thesis => THESIS_SHEAR_LIMIT_PA * to_normal,
            StressModel::Static => static_limit,
            StressModel::Material => {
                // Goodman through Zimmerli's point: S_e = S_a / (1 − S_m / S_u); on the
                // zero-to-peak load line (amplitude = mean) S_a' = S_e S_u / (S_e + S_u),
                // peak = 2 S_a'. In shear S_u = S_su = 0.67 S_ut; in bending S_ut.
                let su = match loading {
                    Loading::Shear => 0.67 * sut,
                    Loading::Bending => sut,
                };
                let (sa, sm) = (ZIMMERLI_SA_PA * to_normal, ZIMMERLI_SM_PA * to_normal);
                let se = sa / (1.0 - sm / su);
                let fatigue = 2.0 * se * su / (se + su);
                static_limit.min(fatigue)
            }
        }
    }

    /// Allowable strain of an elastomer: static in the thesis and static models, the
    /// fatigue strain in the material model.
    pub fn allowable_strain(&self, material: &Material) -> f64 {
        match material.strength {
            Strength::Elastomer {
                static_strain,
                fatigue_strain,
                ..
            } => match self {
                StressModel::Material => fatigue_strain,
                _ => static_strain,
            },
            Strength::Wire { .. } => f64::NAN,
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

    #[test]
    fn stainless_takes_the_piece_of_its_diameter() {
        let m = Material::by_name("stainless_302").unwrap();
        // 4 mm: 2065 / 4^0.263 = 2065 / 1.4400 = 1434.0 MPa
        assert!((m.tensile_strength_pa(4e-3) / 1e6 - 2065.0 / 4f64.powf(0.263)).abs() < 1e-9);
        assert!((m.tensile_strength_pa(2e-3) / 1e6 - 1867.0 / 2f64.powf(0.146)).abs() < 1e-9);
    }

    #[test]
    fn goodman_hand_calculation() {
        // 2 mm music wire: S_ut = 1999.6, S_su = 1339.7 MPa; S_se = 241 / (1 − 379/1339.7)
        // = 336.1; S_a' = 336.1 · 1339.7 / 1675.8 = 268.7; peak 537.4 MPa < 0.45 S_ut = 899.8
        let m = Material::by_name("music_wire_a228").unwrap();
        let lim = StressModel::Material.limit_pa(m, 2e-3, Loading::Shear) / 1e6;
        assert!((lim - 537.4).abs() < 0.2, "{lim}");
        let stat = StressModel::Static.limit_pa(m, 2e-3, Loading::Shear) / 1e6;
        assert!((stat - 899.8).abs() < 0.1, "{stat}");
        assert_eq!(StressModel::Thesis.limit_pa(m, 2e-3, Loading::Shear), 500e6);
        let rubber = Material::by_name("natural_rubber").unwrap();
        assert_eq!(
            StressModel::Material.limit_pa(rubber, 0.01, Loading::Shear),
            1.2e6
        );
        assert_eq!(StressModel::Material.allowable_strain(rubber), 1.0);
    }
}
