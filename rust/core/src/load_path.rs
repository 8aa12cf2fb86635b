//! What carries the spring's load to the wheels, checked in a space sized to the vehicle
//! (docs/heavy-vehicles.md, a space sized to the vehicle): each train's gears, in bending
//! and in contact as AGMA rates them, and the rope that ties a drum spring to its drum.
//!
//! Gears (Shigley's *Mechanical Engineering Design*, 10th ed., 2015, ch. 14, in SI):
//! - bending, the Lewis equation with the dynamic and load-distribution factors (eq. 14-8,
//!   with AGMA's K_H): σ = K_v K_H W_t / (b m Y);
//! - contact (pitting), AGMA's eq. 14-16: σ_c = Z_E √(K_v K_H W_t / (d_p b Z_I)), with the
//!   elastic coefficient Z_E of steel on steel (eq. 14-13) and the geometry factor of
//!   external spur gears Z_I = (cos φ sin φ / 2) m_G / (m_G + 1) (eq. 14-23);
//! - W_t = 2 T / d_c the tangential load of the countershaft gear's torque T, the pinion
//!   (the smaller gear, d_p) with 18 teeth, the face width the larger of the two needs and
//!   at least 3 circular pitches, at most 5 (3p ≤ b ≤ 5p).

use crate::units::PA_PER_PSI;

/// A gear steel with its allowable stresses (AGMA grade 2, at 10⁷ load cycles and 99 %
/// reliability: Shigley Figs. 14-2 and 14-5, Tables 14-3 and 14-6). The same steel density
/// for both, so the stronger is the lighter design.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct GearSteel {
    pub name: &'static str,
    /// allowable bending stress S_t, Pa
    pub bending_pa: f64,
    /// allowable contact stress S_c, Pa
    pub contact_pa: f64,
}

/// Through-hardened at 300 HB: S_t = 102 H_B + 16 400 psi = 47 000 psi, S_c = 349 H_B +
/// 34 300 psi = 139 000 psi (grade 2).
pub const THROUGH_HARDENED_300HB: GearSteel = GearSteel {
    name: "through_hardened_300hb",
    bending_pa: 47_000.0 * PA_PER_PSI,
    contact_pa: 139_000.0 * PA_PER_PSI,
};

/// Carburised and case-hardened, grade 2: S_t = 65 000 psi, S_c = 225 000 psi.
pub const CARBURISED: GearSteel = GearSteel { name: "carburised", bending_pa: 65_000.0 * PA_PER_PSI, contact_pa: 225_000.0 * PA_PER_PSI };

/// The dynamic factor K_v of AGMA quality 7 gears (Shigley eq. 14-27: A = 65.1, B = 0.731)
/// at a pitch-line speed of about 2 m/s, where an axle gear of a tenth of a metre turns at
/// city speeds; assumed, not computed per design.
pub const DYNAMIC_FACTOR: f64 = 1.2;
/// The load-distribution factor K_H of commercial enclosed gearing 25-100 mm wide
/// (Shigley eq. 14-30 gives 1.2-1.4 there); assumed.
pub const LOAD_DISTRIBUTION: f64 = 1.3;
/// The pressure angle φ of full-depth spur teeth, rad (20°).
pub const PRESSURE_ANGLE_RAD: f64 = 20.0 * std::f64::consts::PI / 180.0;
/// Steel's Young's modulus and Poisson's ratio for Z_E (Shigley Table 14-8: 2300 √psi,
/// 191 √MPa).
const STEEL_E_PA: f64 = 207e9;
const STEEL_POISSON: f64 = 0.3;

/// The fewest teeth of a 20° full-depth pinion that runs with a rack without interference,
/// 2/sin²20° = 17.1 → 18 (Shigley eq. 13-11), and its Lewis form factor (Table 14-2).
pub const PINION_TEETH: f64 = 18.0;
pub const LEWIS_FORM_FACTOR: f64 = 0.309;

/// The elastic coefficient Z_E of two steel gears, √Pa: 1 / √(π · 2 (1 − ν²) / E).
pub fn elastic_coefficient() -> f64 {
    1.0 / (std::f64::consts::PI * 2.0 * (1.0 - STEEL_POISSON * STEEL_POISSON) / STEEL_E_PA).sqrt()
}

/// The face widths one train's gears need, m.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct FaceWidth {
    /// for the teeth's bending
    pub bending_m: f64,
    /// for the flanks' contact
    pub contact_m: f64,
    /// the least the pitch asks (3 circular pitches) and the most it allows (5)
    pub least_m: f64,
    pub most_m: f64,
}

impl FaceWidth {
    /// The gears' width: the larger need, at least 3 pitches.
    pub fn width_m(&self) -> f64 {
        self.bending_m.max(self.contact_m).max(self.least_m)
    }
}

/// The load path's parts and their strength.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct LoadPath {
    pub gear_steel: GearSteel,
    /// a rope's minimum breaking force over d², Pa
    pub rope_breaking_pa: f64,
    /// minimum breaking force over the largest pull
    pub rope_design_factor: f64,
    /// the smallest drum diameter over rope diameter
    pub drum_to_rope: f64,
}

impl Default for LoadPath {
    /// Carburised gears: for the same steel's mass they carry more than through-hardened
    /// ones in both bending and contact, so a designer sizing for mass takes them (the
    /// choice moves only cost, which no objective carries). Steel wire rope 6×36 IWRC,
    /// extra improved plow steel: 1 in breaks at 51.7 short tons, 460 kN, i.e. 7.13e8 Pa ×
    /// d² (Wire Rope Users Manual); a design factor of 5 and the 18:1 smallest D/d for
    /// lifting (ASME B30.7 for drum hoists).
    fn default() -> Self {
        LoadPath {
            gear_steel: CARBURISED,
            rope_breaking_pa: 460e3 / (0.0254 * 0.0254),
            rope_design_factor: 5.0,
            drum_to_rope: 18.0,
        }
    }
}

impl LoadPath {
    /// The face widths a train needs to carry `torque_cs_nm` on the countershaft gear `dc`
    /// (pitch diameters `da`, `dc`) with the design factor `safety_factor` on the gear
    /// steel's allowables (module text).
    pub fn face_width(&self, torque_cs_nm: f64, da: f64, dc: f64, safety_factor: f64) -> FaceWidth {
        let load = DYNAMIC_FACTOR * LOAD_DISTRIBUTION * 2.0 * torque_cs_nm / dc;
        let (pinion, gear) = (da.min(dc), da.max(dc));
        let module = pinion / PINION_TEETH;
        let pitch = std::f64::consts::PI * module;
        let bending = load / (module * LEWIS_FORM_FACTOR * self.gear_steel.bending_pa / safety_factor);
        let ratio = gear / pinion;
        let geometry = 0.5 * PRESSURE_ANGLE_RAD.cos() * PRESSURE_ANGLE_RAD.sin() * ratio / (ratio + 1.0);
        let contact_allowed = self.gear_steel.contact_pa / safety_factor;
        let contact = load * (elastic_coefficient() / contact_allowed).powi(2) / (pinion * geometry);
        FaceWidth { bending_m: bending, contact_m: contact, least_m: 3.0 * pitch, most_m: 5.0 * pitch }
    }

    /// The smallest drum radius for a rope that carries `pull_n`: d = √(n F / K), r = (D/d) d / 2.
    pub fn min_drum_radius_m(&self, pull_n: f64) -> f64 {
        0.5 * self.drum_to_rope * (self.rope_design_factor * pull_n / self.rope_breaking_pa).sqrt()
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_elastic_coefficient_of_steel_is_shigleys() {
        // Table 14-8: 2300 √psi = 191 √MPa for steel on steel
        assert!((elastic_coefficient() / 1e3 - 190.3).abs() < 0.5, "{}", elastic_coefficient());
        assert!((elastic_coefficient() / PA_PER_PSI.sqrt() - 2300.0).abs() < 10.0);
    }

    #[test]
    fn face_widths_by_hand() {
        // 1 kN·m on a 0.2 m countershaft gear meshing a 0.09 m axle gear, carburised:
        // W_t K = 1.56 × 10 kN = 15.6 kN; m = 0.09 / 18 = 5 mm;
        // bending b = 15.6e3 / (5e-3 · 0.309 · 448.2e6) = 22.53 mm;
        // Z_I = ½ cos20 sin20 · 2.222/3.222 = 0.11083; contact b = 15.6e3 (190.3e3 /
        // 1551.3e6)² / (0.09 · 0.11083) = 23.6 mm; 3p = 47.1 mm, 5p = 78.5 mm
        let f = LoadPath::default().face_width(1000.0, 0.09, 0.2, 1.0);
        let allowed = 65_000.0 * PA_PER_PSI;
        assert!((f.bending_m - 15.6e3 / (0.005 * 0.309 * allowed)).abs() < 1e-12);
        assert!((f.bending_m - 0.02253).abs() < 1e-4, "{f:?}");
        let zi = 0.5 * (20f64.to_radians().cos() * 20f64.to_radians().sin()) * (0.2 / 0.09) / (0.2 / 0.09 + 1.0);
        assert!((zi - 0.11083).abs() < 1e-4);
        let want = 15.6e3 * (elastic_coefficient() / (225_000.0 * PA_PER_PSI)).powi(2) / (0.09 * zi);
        assert!((f.contact_m - want).abs() < 1e-12 && (f.contact_m - 0.0236).abs() < 5e-4, "{f:?}");
        let p = std::f64::consts::PI * 0.005;
        assert!((f.least_m - 3.0 * p).abs() < 1e-15 && (f.most_m - 5.0 * p).abs() < 1e-15);
        assert_eq!(f.width_m(), f.least_m);
        // through-hardened steel needs 1.38 times the width in bending, 2.62 in contact
        let soft = LoadPath { gear_steel: THROUGH_HARDENED_300HB, ..LoadPath::default() }.face_width(1000.0, 0.09, 0.2, 1.0);
        assert!((soft.bending_m / f.bending_m - 65.0 / 47.0).abs() < 1e-12);
        assert!((soft.contact_m / f.contact_m - (225.0f64 / 139.0).powi(2)).abs() < 1e-12);
    }

    #[test]
    fn a_mesh_can_pass_bending_and_fail_contact() {
        // a small pinion on a large gear: the contact's need grows as 1/d_p, bending's as 1/m
        let f = LoadPath { gear_steel: THROUGH_HARDENED_300HB, ..LoadPath::default() }.face_width(900.0, 0.05, 0.25, 1.0);
        assert!(f.bending_m <= f.most_m && f.contact_m > f.most_m, "{f:?}");
    }

    #[test]
    fn drum_radius_by_hand() {
        // 10 kN, factor 5: d = √(5e4 / 7.13e8) = 8.37 mm; r = 18 d / 2 = 75.4 mm
        let load = LoadPath::default();
        let d = (5.0 * 10e3 / load.rope_breaking_pa).sqrt();
        assert!((load.min_drum_radius_m(10e3) - 9.0 * d).abs() < 1e-15);
        assert!((load.min_drum_radius_m(10e3) - 0.07537).abs() < 1e-4);
    }
}
