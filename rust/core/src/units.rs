//! Physical constants and unit conversions, in one place (SI inside, these at the edges).

/// Standard gravity, m/s² (CGPM 1901).
pub const G_MPS2: f64 = 9.80665;
/// One international mile, m.
pub const M_PER_MILE: f64 = 1609.344;
/// One US liquid gallon, L (NIST Handbook 44).
pub const L_PER_GAL: f64 = 3.785_411_784;
/// One kilowatt-hour, J.
pub const J_PER_KWH: f64 = 3.6e6;
/// One avoirdupois pound, kg.
pub const KG_PER_LB: f64 = 0.453_592_37;
/// One pound per square inch, Pa.
pub const PA_PER_PSI: f64 = 6894.757;
/// One mile per hour, m/s (exactly, NIST SP 811).
pub const MPS_PER_MPH: f64 = 0.44704;
/// One pound-force, N (NIST SP 811).
pub const N_PER_LBF: f64 = 4.448_221_615_260_5;
/// One mechanical horsepower, W (550 ft·lbf/s; NIST SP 811).
pub const W_PER_HP: f64 = 745.699_871_582_270_2;
