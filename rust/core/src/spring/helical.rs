//! Helical springs of round wire: extension (the thesis' choice) and compression on the
//! drum, torsion on the countershaft (docs/model.md section 6; Shigley's Mechanical Engineering
//! Design, 10th ed., chapter 10).

use std::f64::consts::PI;

use super::{Elastic, StressLine, ThetaLimit};
use crate::feasibility::{Check, Feasibility, SPRING_INDEX};
use crate::options::DesignOptions;
use crate::material::{Loading, Material, StressModel};

/// Round wire wound into a helix.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Helical {
    /// d, wire diameter, m
    pub wire_d_m: f64,
    /// D, mean coil diameter, m
    pub coil_d_m: f64,
    /// N_a, active coils (a torsion spring's body turns N_b; its legs add to N_a)
    pub active_coils: f64,
    pub material: &'static Material,
}

/// Shigley's fractional overrun to closure ξ: a compression spring's free length leaves
/// 15% more than its working travel before the coils close (Shigley section 10-8).
pub const CLASH_ALLOWANCE: f64 = 0.15;
/// End-condition constant α of a compression spring with squared and ground ends between
/// flat parallel surfaces (Shigley Table 10-2).
pub const END_CONDITION: f64 = 0.5;
/// Diametral clearance of a torsion spring over its arbor at full wind-up, a share of the
/// arbor diameter (Shigley section 10-12 suggests about 10%).
pub const ARBOR_CLEARANCE: f64 = 0.10;

impl Helical {
    /// C = D / d
    pub fn index(&self) -> f64 {
        self.coil_d_m / self.wire_d_m
    }

    /// k = G d⁴ / (8 D³ N_a) (docs/model.md sections 6 and 10: the thesis' printed 64 belongs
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

    /// Bergsträsser factor K_B = (4C + 2)/(4C − 3).
    pub fn bergstrasser_factor(&self) -> f64 {
        let c = self.index();
        (4.0 * c + 2.0) / (4.0 * c - 3.0)
    }

    /// Curvature factor of wire in bending, K = (4C² − C − 1)/(4C(C − 1)): K_i of a torsion
    /// spring's coils, K_A of an extension hook bent at the coil radius (C₁ = C).
    pub fn bending_factor(&self) -> f64 {
        let c = self.index();
        (4.0 * c * c - c - 1.0) / (4.0 * c * (c - 1.0))
    }

    /// Uncorrected shear stress per newton of axial force, 8 D / (π d³), Pa/N.
    fn shear_per_newton(&self) -> f64 {
        8.0 * self.coil_d_m / (PI * self.wire_d_m.powi(3))
    }

    /// Body shear stress at force F: τ = K_W 8 F D / (π d³).
    pub fn shear_stress_pa(&self, force_n: f64) -> f64 {
        self.wahl_factor() * self.shear_per_newton() * force_n
    }

    /// Mass of the wire in `coils` turns of the mean diameter plus `extra_m` of straight wire.
    fn wire_mass_kg(&self, coils: f64, extra_m: f64) -> f64 {
        let area = PI * self.wire_d_m * self.wire_d_m / 4.0;
        self.material.density_kgm3 * area * (PI * self.coil_d_m * coils + extra_m)
    }

    /// Checks every helical type shares: index 4 ≤ C ≤ 12, the thesis bounds of wire and
    /// coil diameter, a wire material made in this diameter (not under the thesis' stress
    /// model: the thesis has no material table), and the thesis' bounds of the rate where
    /// `rate_n_per_m` is given (the springs on the drum).
    fn common_checks(&self, opts: &DesignOptions, rate_n_per_m: Option<f64>) -> Feasibility {
        let m = self.material;
        let mut f = Feasibility::default();
        f.within(Check::SpringIndex, self.index(), SPRING_INDEX);
        f.within(Check::Bounds, self.wire_d_m, opts.bounds.wire_d_m);
        f.within(Check::Bounds, self.coil_d_m, opts.bounds.coil_d_m);
        f.require(Check::Material, !m.is_elastomer());
        if opts.stress_model != StressModel::Thesis {
            f.within(Check::Material, self.wire_d_m, m.size_range_m);
        }
        if let Some(k) = rate_n_per_m {
            f.within(Check::Rate, k, opts.bounds.rate_n_per_m);
        }
        f
    }

    fn strength_pa(&self) -> f64 {
        self.material.tensile_strength_pa(self.wire_d_m)
    }

    /// Initial tension of a close-wound extension spring: the middle of Shigley's preferred
    /// range (eq. 10-40), τ_i = 33 500 / e^(0.105 C) psi = 231 MPa · e^(−0.105 C), as the
    /// uncorrected stress of F_i = π d³ τ_i / (8 D).
    pub fn initial_tension_n(&self) -> f64 {
        let tau_i = 33_500.0 * crate::units::PA_PER_PSI * (-0.105 * self.index()).exp();
        tau_i / self.shear_per_newton()
    }

    /// Extension spring on the drum: initial tension F_i, body shear τ = K_W 8 F D / (π d³)
    /// and hook bending σ_A = F [K_A 16 D / (π d³) + 4 / (π d²)] at F = F_i + k x, free
    /// length with two full-loop hooks L₀ = (N_a + 1) d + 2 (D − d) (Shigley eq. 10-39),
    /// a coil of wire per hook. Under the thesis' stress model, the thesis' spring exactly:
    /// no initial tension and no hook, the body shear τ = K_W G d x / (π D² N_a) (docs/model.md
    /// section 10's correction of its eq.) against 500 MPa.
    pub(crate) fn extension(&self, opts: &DesignOptions) -> Elastic {
        let sut = self.strength_pa();
        let k = self.rate_n_per_m();
        let thesis = opts.stress_model == StressModel::Thesis;
        let f_i = if thesis { 0.0 } else { self.initial_tension_n() };
        let (d, dm) = (self.wire_d_m, self.coil_d_m);
        let tau_per_n = self.shear_stress_pa(1.0);
        let hook_per_n = self.bending_factor() * 16.0 * dm / (PI * d.powi(3)) + 4.0 / (PI * d * d);
        Elastic {
            on_drum: true,
            rate: k,
            preload: f_i,
            stresses: [
                Some(StressLine::new(
                    opts,
                    self.material,
                    sut,
                    Loading::Shear,
                    (tau_per_n * f_i, tau_per_n * k),
                    ThetaLimit::Stress,
                )),
                (!thesis).then(|| {
                    StressLine::new(opts, self.material, sut, Loading::Bending, (hook_per_n * f_i, hook_per_n * k), ThetaLimit::Hook)
                }),
            ],
            geometric: None,
            body_length_m: (self.active_coils + 1.0) * d + 2.0 * (dm - d),
            growth: 1.0,
            mass_kg: self.wire_mass_kg(self.active_coils + 2.0, 0.0),
            inertia_kgm2: 0.0,
            outer_radius_m: 0.0,
            index: self.index(),
            release_efficiency: 1.0,
            checks: self.common_checks(opts, Some(k)),
        }
    }

    /// Compression spring, squared and ground (N_t = N_a + 2), driven by a cable over a
    /// pulley: τ = K_B 8 F D / (π d³); solid length L_s = N_t d; free length cut to the
    /// travel plus the clash allowance, L₀ = L_s + (1 + ξ) x; stable against buckling while
    /// L₀ < π D / α √(2 (E − G) / (2 G + E)) (Shigley eq. 10-10). Travel is the smallest of
    /// the stress, buckling and package limits; the spring cannot be built stable at all
    /// when L_s alone reaches the critical length.
    pub(crate) fn compression(&self, opts: &DesignOptions) -> Elastic {
        let sut = self.strength_pa();
        let k = self.rate_n_per_m();
        let (d, dm) = (self.wire_d_m, self.coil_d_m);
        let (e, g) = (
            self.material.youngs_modulus_pa,
            self.material.shear_modulus_pa,
        );
        let solid = (self.active_coils + 2.0) * d;
        let critical = PI * dm / END_CONDITION * (2.0 * (e - g) / (2.0 * g + e)).sqrt();
        let tau_per_n = self.bergstrasser_factor() * self.shear_per_newton();
        Elastic {
            on_drum: true,
            rate: k,
            preload: 0.0,
            stresses: [Some(StressLine::body(opts, self.material, sut, Loading::Shear, tau_per_n * k)), None],
            geometric: Some((
                (critical - solid) / (1.0 + CLASH_ALLOWANCE),
                ThetaLimit::Buckling,
            )),
            body_length_m: solid,
            growth: 1.0 + CLASH_ALLOWANCE,
            mass_kg: self.wire_mass_kg(self.active_coils + 2.0, 0.0),
            inertia_kgm2: 0.0,
            outer_radius_m: 0.0,
            index: self.index(),
            release_efficiency: 1.0,
            checks: {
                let mut f = self.common_checks(opts, Some(k));
                f.at_most(Check::Buckling, solid, critical, critical);
                f
            },
        }
    }

    /// Helical torsion spring on the countershaft, one leg on the shaft and one on the
    /// housing, straight tangent legs of one coil diameter each: N_a = N_b + (l₁ + l₂)/(3π D)
    /// (Shigley eq. 10-47), κ = E d⁴ / (64 D N_a) per rad (docs/model.md section 6), bending
    /// σ = K_i 32 M / (π d³). Winding N_b turns by θ shrinks the coils to
    /// D' = D N_b / (N_b + θ/2π) (Shigley eq. 10-46), which must clear the countershaft
    /// with [`ARBOR_CLEARANCE`]; the close-wound body grows a wire diameter per turn wound.
    /// Rotating inertia ⅓ m (D/2)²: the coils turn from 0 at the fixed leg to θ at the shaft.
    pub(crate) fn torsion(&self, opts: &DesignOptions) -> Elastic {
        let sut = self.strength_pa();
        let (d, dm, nb) = (self.wire_d_m, self.coil_d_m, self.active_coils);
        let legs = 2.0 * dm;
        let na = nb + legs / (3.0 * PI * dm);
        let kappa = self.material.youngs_modulus_pa * d.powi(4) / (64.0 * dm * na);
        let sigma_per_rad = self.bending_factor() * 32.0 * kappa / (PI * d.powi(3));
        let arbor = opts.hardware.countershaft_diameter_m * (1.0 + ARBOR_CLEARANCE);
        // D N_b / (N_b + θ/2π) − d = arbor → θ = 2π N_b (D / (arbor + d) − 1)
        let theta_arbor = 2.0 * PI * nb * (dm / (arbor + d) - 1.0);
        let mass = self.wire_mass_kg(nb, legs);
        Elastic {
            on_drum: false,
            rate: kappa,
            preload: 0.0,
            stresses: [Some(StressLine::body(opts, self.material, sut, Loading::Bending, sigma_per_rad)), None],
            geometric: Some((theta_arbor, ThetaLimit::Arbor)),
            body_length_m: (nb + 1.0) * d,
            growth: d / (2.0 * PI),
            mass_kg: mass,
            inertia_kgm2: mass * dm * dm / 12.0,
            outer_radius_m: (dm + d) / 2.0,
            index: self.index(),
            release_efficiency: 1.0,
            checks: self.common_checks(opts, None),
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::material::StressModel;
    use crate::spring::Spring;

    fn music(d: f64, dm: f64, n: f64) -> Helical {
        Helical {
            wire_d_m: d,
            coil_d_m: dm,
            active_coils: n,
            material: Material::by_name("music_wire_a228").unwrap(),
        }
    }

    fn thesis() -> DesignOptions {
        DesignOptions {
            stress_model: StressModel::Thesis,
            ..Default::default()
        }
    }

    #[test]
    fn extension_hand_calculation() {
        // d = 6 mm, D = 48 mm (C = 8), N_a = 10, G = 79.3 GPa:
        // k = 79.3e9 · 0.006⁴ / (8 · 0.048³ · 10) = 102.7728 / 8.84736e-3 = 11616.2 N/m
        // K_W = 31/28 + 0.615/8 = 1.184018
        // the thesis' spring: no initial tension, no hook; τ = 500 MPa at
        // F_max = 500e6 / (K_W · 8 D / (π d³)) = 500e6 / (1.184018 · 565 884.0) = 746.25 N,
        // x_max = 746.25 / 11616.2 = 0.064242 m
        let h = music(0.006, 0.048, 10.0);
        let e = h.extension(&thesis());
        assert!((e.rate - 11616.2).abs() < 0.1, "{}", e.rate);
        assert!((h.wahl_factor() - 1.184_018).abs() < 1e-5);
        assert_eq!(e.preload, 0.0);
        assert!(e.stresses[1].is_none());
        let l = e.limits(0.05, &thesis());
        assert_eq!(l.theta_limit, ThetaLimit::Stress);
        assert!((l.travel_m - 0.064242).abs() < 2e-6, "{}", l.travel_m);
        assert!((l.theta_max - 0.064242 / 0.05).abs() < 4e-5);
        assert!((l.kappa - 11616.2 * 0.0025).abs() < 1e-3);
        // 7850 · π 0.006²/4 · π 0.048 · 12 = 0.40164 kg
        assert!((l.mass_kg - 0.40164).abs() < 1e-4, "{}", l.mass_kg);
        // L = 11 · 0.006 + 2 · 0.042 + x = 0.150 + 0.064242
        assert!((l.length_m - (0.150 + 0.064242)).abs() < 2e-6, "{}", l.length_m);
        assert!((l.safety_factor - 1.0).abs() < 1e-9);
        // 64 mm of travel is below the thesis' 3 in minimum
        assert_eq!(l.checks.violations().names(), "travel");
        // the real spring (Shigley): initial tension τ_i = 33500 psi · e^(−0.84) = 99.714 MPa,
        // F_i = τ_i π d³ / (8 D) = 99.714e6 · 6.78584e-7 / 0.384 = 176.21 N; hook bending
        // K_A = (256 − 9)/224 = 1.102679, σ_A per N = 1.102679 · 16 · 0.048 / 6.78584e-7
        // = 1.247977e6 + 4 / 1.130973e-4 = 1.283345e6 Pa/N
        let real = h.extension(&DesignOptions::default());
        assert!((real.preload - 176.21).abs() < 0.02, "{}", real.preload);
        let hook = real.stresses[1].expect("a hook");
        assert!((hook.per_unit / real.rate - 1.283345e6).abs() < 10.0, "{}", hook.per_unit / real.rate);
        assert!((hook.at_zero / real.preload - 1.283345e6).abs() < 10.0);
    }

    #[test]
    fn compression_hand_calculation() {
        // d = 4 mm, D = 32 mm (C = 8), N_a = 12: k = 79.3e9 · 2.56e-10 / (8 · 3.2768e-5 · 12)
        // = 20.3008 / 3.145728e-3 = 6453.5 N/m; K_B = 34/29 = 1.172414;
        // τ per N = 8 · 0.032 / (π 6.4e-8) = 1.273240e6; F_max = 500e6 / (1.172414 · 1.273240e6)
        // = 334.95 N; x_stress = 0.051902 m. L_s = 14 · 0.004 = 0.056 m.
        // Critical length: π 0.032 / 0.5 · √(2 · 123.7 / 361.6) = 0.201062 · 0.827152 = 0.166309 m;
        // x_buckling = (0.166309 − 0.056) / 1.15 = 0.095921 m > x_stress: stress binds.
        let h = music(0.004, 0.032, 12.0);
        let l = Spring::Compression(h).limits(0.04, &thesis());
        assert!((l.rate - 6453.5).abs() < 0.1, "{}", l.rate);
        assert_eq!(l.theta_limit, ThetaLimit::Stress);
        assert!((l.travel_m - 0.051902).abs() < 2e-6, "{}", l.travel_m);
        assert!((l.length_m - (0.056 + 1.15 * 0.051902)).abs() < 3e-6);
        // 7850 · π 0.004²/4 · π 0.032 · 14 = 0.139 kg
        assert!((l.mass_kg - 7850.0 * PI * 4e-6 * PI * 0.032 * 14.0).abs() < 1e-9);
        // more coils: softer, longer solid, and buckling binds (N_a = 40: L_s = 0.168 > L_cr)
        let long = Spring::Compression(music(0.004, 0.032, 40.0)).limits(0.04, &thesis());
        assert!(long.checks.violations().contains(Check::Buckling));
        let mid = Spring::Compression(music(0.004, 0.032, 25.0)).limits(0.04, &thesis());
        assert_eq!(mid.theta_limit, ThetaLimit::Buckling);
    }

    #[test]
    fn torsion_hand_calculation() {
        // d = 5 mm, D = 50 mm (C = 10), N_b = 10: N_a = 10 + 0.1 / (3π 0.05) = 10.212207;
        // κ = 203e9 · 6.25e-10 / (64 · 0.05 · 10.212207) = 126.875 / 32.67906 = 3.88245 N·m/rad
        // K_i = (400 − 11) / 360 = 1.080556; σ per rad = 1.080556 · 32 · 3.88245 / (π 1.25e-7)
        // = 134.2446 / 3.926991e-7 = 3.418503e8 Pa/rad; at 866.55 MPa (500 / 0.577)
        // θ_stress = 2.53484 rad.
        // arbor: 2π 10 (0.05 / (0.0275 + 0.005) − 1) = 33.83 rad: stress binds.
        let h = music(0.005, 0.05, 10.0);
        let l = Spring::Torsion(h).limits(f64::NAN, &thesis());
        assert!((l.kappa - 3.88245).abs() < 1e-4, "{}", l.kappa);
        assert_eq!(l.theta_limit, ThetaLimit::Stress);
        assert!((l.theta_max - 2.53484).abs() < 1e-5, "{}", l.theta_max);
        assert!(l.travel_m.is_nan());
        assert!((l.outer_radius_m - 0.0275).abs() < 1e-12);
        // length (11 + θ/2π) d; mass ρ π d²/4 (π D N_b + 2 D)
        assert!((l.length_m - (11.0 + 2.53484 / (2.0 * PI)) * 0.005).abs() < 1e-8);
        let mass = 7850.0 * PI * 0.005f64.powi(2) / 4.0 * (PI * 0.05 * 10.0 + 0.1);
        assert!((l.mass_kg - mass).abs() < 1e-12);
        // a coil barely larger than the shaft: the arbor limit binds
        let tight = Spring::Torsion(music(0.003, 0.031, 10.0)).limits(f64::NAN, &thesis());
        assert_eq!(tight.theta_limit, ThetaLimit::Arbor);
    }

    #[test]
    fn more_coils_soften_every_helical_type() {
        for n in [10.0, 20.0, 40.0] {
            let (a, b) = (music(0.006, 0.05, n), music(0.006, 0.05, 2.0 * n));
            for f in [Helical::extension, Helical::compression, Helical::torsion] {
                assert!(f(&b, &thesis()).rate < f(&a, &thesis()).rate);
            }
        }
    }
}
