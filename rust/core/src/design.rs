//! One design, from geometry to what the kernel and the objectives need, with its
//! feasibility checks (docs/model.md sections 5, 6 and 9).

use crate::fatigue::{rainflow, Counted};
use crate::feasibility::{Bounds, Check, Feasibility, Violations, BOUND_TOLERANCE};
use crate::kernel::Mechanism;
use crate::load_path::{axle_shaft_m, gear_bore_m, FaceWidth, Rope, MAX_FLEET_ANGLE_RAD, PINION_TEETH, ROPE_MATERIALS};
use crate::material::{Material, MATERIALS};
use crate::mechanism::{countershaft_length_m, Drivetrain, Hardware};
use crate::options::DesignOptions;
use crate::params::Params;
use crate::spring::{Elastomer, Helical, Limits, Spiral, Spring, SpringType, ThetaLimit};
use crate::vehicle::Vehicle;

/// A design: the spring(s) and the two gear trains.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Design {
    pub spring: Spring,
    /// springs in parallel: side by side on the drum, stacked along the countershaft
    pub n_springs: u32,
    pub drivetrain: Drivetrain,
}

/// A design evaluated up to the cycle: the kernel's mechanism and the design's figures.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Evaluated {
    pub mechanism: Mechanism,
    pub spring_type: SpringType,
    /// the spring's own rate: N/m on the drum, N·m/rad on the countershaft
    pub spring_rate: f64,
    /// spring deflection at θmax, m (NaN on the countershaft)
    pub travel_m: f64,
    pub theta_limit: ThetaLimit,
    pub spring_mass_kg: f64,
    pub rbla_mass_kg: f64,
    pub peak_stress_pa: f64,
    pub allowable_stress_pa: f64,
    pub safety_factor: f64,
    /// the longest side of the spring package: a drum spring's length at θmax; for springs
    /// on the countershaft the larger of the stack's length and the coil or barrel diameter
    pub spring_length_m: f64,
    pub spring_index: f64,
    /// energy stored at θmax, τ0 θmax + ½ κ θmax², J, and per kg of spring
    pub capacity_j: f64,
    pub energy_density_j_per_kg: f64,
    /// relative material cost (Shigley Table 10-4, A227 = 1) × spring mass, kg
    pub spring_cost_index: f64,
    /// J_cs, the countershaft side a clutch spins up at lock-up, kg·m²
    pub countershaft_inertia_kgm2: f64,
    /// the gear trains' clearance over drum (or spring) and axle, m (≥ 0 passes)
    pub clearance_rb_m: f64,
    pub clearance_la_m: f64,
    /// a_s at θmax in each mode, R (τ0 + κ θmax) / (r_w m_M), m/s²
    pub peak_accel_rb_mps2: f64,
    pub peak_accel_la_mps2: f64,
    /// a drum spring's rope and its reeving where the load path is checked (a sized space)
    pub rope: Option<Rope>,
    /// every check's value, limit and margin
    pub checks: Feasibility,
}

impl Evaluated {
    /// The failing checks.
    pub fn violations(&self) -> Violations {
        self.checks.violations()
    }
}

impl Design {
    /// The design of type `t` at parameters `p` (those the type does not use are ignored;
    /// `p.material` must index [`MATERIALS`]).
    pub fn from_parameters(t: SpringType, p: &Params) -> Design {
        let material: &'static Material = &MATERIALS[p.material as usize];
        let helical = Helical {
            wire_d_m: p.wire_d_m,
            coil_d_m: p.spring_index * p.wire_d_m,
            active_coils: p.active_coils,
            material,
        };
        let spring = match t {
            SpringType::Extension => Spring::Extension(helical),
            SpringType::Compression => Spring::Compression(helical),
            SpringType::Torsion => Spring::Torsion(helical),
            SpringType::Spiral => Spring::Spiral(Spiral {
                thickness_m: p.strip_thickness_m,
                width_m: p.strip_width_m,
                length_m: p.strip_length_m,
                material,
            }),
            SpringType::Elastomer => Spring::Elastomer(Elastomer {
                cord_d_m: p.cord_d_m,
                free_length_m: p.cord_length_m,
                material,
            }),
        };
        Design {
            spring,
            n_springs: p.n_springs as u32,
            drivetrain: Drivetrain {
                ratio_rb: p.ratio_rb,
                ratio_la: p.ratio_la,
                axle_gear_rb_m: p.axle_gear_rb_m,
                axle_gear_la_m: p.axle_gear_la_m,
                drum_radius_m: if t.on_drum() { p.drum_radius_m } else { 0.0 },
                rope_parts: if t.on_drum() { p.rope_parts } else { 1.0 },
                rope_material: if t.on_drum() { p.rope_material as usize } else { 0 },
                ropes: if t.on_drum() { p.ropes } else { 1.0 },
            },
        }
    }

    /// Reduces the design to the countershaft (docs/model.md section 2) and runs the checks.
    pub fn evaluate(&self, vehicle: &Vehicle, opts: &DesignOptions) -> Evaluated {
        self.evaluate_with(&self.limits(opts), vehicle, opts)
    }

    /// The spring at its limits, on this design's drum: what [`Design::evaluate`] starts
    /// from, the same for designs that differ in their gear trains only.
    pub fn limits(&self, opts: &DesignOptions) -> Limits {
        self.spring.limits(self.drivetrain.drum_radius_m, opts).reeved(self.drivetrain.rope_parts)
    }

    /// [`Design::evaluate`] from the spring's [`Design::limits`] (`lim` must be this
    /// design's: a sweep keeps them from a design with the same spring and drum).
    /// Inlined: a sweep builds its row from the result where it is made, not from a copy.
    /// Over 80 lines: its last forty build the [`Evaluated`] it returns, field by field
    /// (the checks are in `bounds_checks`, `gear_checks` and `rope_checks`).
    #[inline(always)]
    pub fn evaluate_with(&self, lim: &Limits, vehicle: &Vehicle, opts: &DesignOptions) -> Evaluated {
        let hw = &opts.hardware;
        let t = &self.drivetrain;
        let n = self.n_springs as f64;
        let spring_type = self.spring.spring_type();
        // n springs in parallel: κ, τ0, mass and inertia add (section 2)
        let kappa = n * lim.kappa;
        let preload = n * lim.preload_nm;
        let theta_max = lim.theta_max;
        let spring_mass = n * lim.mass_kg;
        let peak_torque = preload + kappa * theta_max;
        // a drum spring's rope where the load path is checked: its size, its reeving's
        // sheaves, and the drum as wide as the rope it spools
        let rope = opts
            .load_path
            .filter(|_| spring_type.on_drum())
            .map(|_| ROPE_MATERIALS[t.rope_material].rope(peak_torque, t.drum_radius_m, t.rope_parts, t.ropes, lim.travel_m));
        let hw = &Hardware { drum_width_m: rope.map_or(hw.drum_width_m, |r| r.drum_width_m), ..*hw };
        // axial room on the countershaft: the drum, or the stack of springs
        let (width, spring_length) = if spring_type.on_drum() {
            (hw.drum_width_m, lim.length_m)
        } else {
            let stack = n * lim.length_m;
            (stack, stack.max(2.0 * lim.outer_radius_m))
        };
        // each train's gear face width: the hardware's, or in a sized space the width its
        // teeth need to carry the spring's peak torque (and the most their pitch allows)
        let trains = [
            (t.axle_gear_rb_m, t.countershaft_gear_rb_m()),
            (t.axle_gear_la_m, t.countershaft_gear_la_m()),
        ];
        let faces = opts.load_path.map(|load| trains.map(|(da, dc)| load.face_width(peak_torque, da, dc, opts.safety_factor)));
        let face = |i: usize| faces.map_or(hw.gear_face_width_m, |f| f[i].width_m());
        let (rope_mass, rope_inertia) = rope.map_or((0.0, 0.0), |r| (r.mass_kg, r.inertia_kgm2));
        let mp = t.mass_properties(hw, (face(0), face(1)), vehicle.chassis.wheel_inertia_kgm2, n * lim.inertia_kgm2 + rope_inertia, width);
        let rbla_mass = mp.hardware_mass_kg + spring_mass + rope_mass;
        let mass = vehicle.chassis.mass_kg + rbla_mass;
        let rw = vehicle.chassis.wheel_radius_m;
        let rw2 = rw * rw;
        let accel = |ratio: f64, inertia: f64| ratio * peak_torque / (rw * (mass + inertia / rw2));
        let peak_accel_rb = accel(t.ratio_rb, mp.inertia_rb);
        let peak_accel_la = accel(t.ratio_la, mp.inertia_la);
        let (clear_rb, clear_la) = t.clearance_margins_m(hw, lim.outer_radius_m);
        // docs/model.md section 9: package length, the trains' clearance (beyond the gap, in
        // units of the gap), the comfort acceleration, the trains' thesis bounds
        let mut checks = lim.checks;
        let max_length = opts.max_spring_length_m;
        checks.at_most(Check::SpringLength, spring_length, max_length * (1.0 + BOUND_TOLERANCE), max_length);
        checks.at_least(Check::ClearanceRb, clear_rb, 0.0, hw.clearance_gap_m);
        checks.at_least(Check::ClearanceLa, clear_la, 0.0, hw.clearance_gap_m);
        let comfort = opts.comfort_accel_mps2;
        checks.at_most(Check::AccelRb, peak_accel_rb, comfort, comfort);
        checks.at_most(Check::AccelLa, peak_accel_la, comfort, comfort);
        bounds_checks(&mut checks, t, &opts.bounds);
        // the vehicle's own limits of mass and room; the load path's strength in a sized space
        let max_mass = opts.max_rbla_mass_kg;
        if max_mass.is_finite() {
            checks.at_most(Check::RblaMass, rbla_mass, max_mass, max_mass);
        }
        let room = opts.max_countershaft_length_m;
        if room.is_finite() {
            checks.at_most(Check::CountershaftLength, countershaft_length_m(width, (face(0), face(1))), room, room);
        }
        if let Some(faces) = &faces {
            gear_checks(&mut checks, faces, trains.into_iter().zip([t.ratio_rb, t.ratio_la]), peak_torque, opts.safety_factor);
        }
        rope_checks(&mut checks, t, rope.as_ref(), opts.max_spring_length_m);
        let (hoist, lower) = rope.map_or((1.0, 1.0), |r| (r.hoist_efficiency, r.lower_efficiency));
        let capacity = preload * theta_max + 0.5 * kappa * theta_max * theta_max;
        Evaluated {
            mechanism: Mechanism {
                mass_kg: mass,
                kappa,
                theta_max,
                ratio_rb: t.ratio_rb,
                ratio_la: t.ratio_la,
                inertia_rb: mp.inertia_rb,
                inertia_la: mp.inertia_la,
                preload_nm: preload,
                release_efficiency: lim.release_efficiency * opts.mesh_efficiency * opts.mesh_efficiency * lower,
                rb_efficiency: opts.mesh_efficiency * hoist,
            },
            spring_type,
            spring_rate: lim.rate,
            travel_m: lim.travel_m,
            theta_limit: lim.theta_limit,
            spring_mass_kg: spring_mass,
            rbla_mass_kg: rbla_mass,
            peak_stress_pa: lim.peak_stress_pa,
            allowable_stress_pa: lim.allowable_stress_pa,
            safety_factor: lim.safety_factor,
            spring_length_m: spring_length,
            spring_index: lim.index,
            capacity_j: capacity,
            energy_density_j_per_kg: capacity / spring_mass,
            spring_cost_index: self.spring.material().relative_cost * spring_mass,
            countershaft_inertia_kgm2: mp.countershaft_inertia_kgm2,
            clearance_rb_m: clear_rb,
            clearance_la_m: clear_la,
            peak_accel_rb_mps2: peak_accel_rb,
            peak_accel_la_mps2: peak_accel_la,
            rope,
            checks,
        }
    }
}

/// Fatigue of one design over one run of a cycle (see [`crate::fatigue`]).
#[derive(Debug, Clone, PartialEq)]
pub struct Fatigue {
    /// Miner's damage per run of each stress: the body, then an extension spring's hook
    pub damage: Vec<f64>,
    /// the cycles rainflow counted in the body's stress history
    pub cycles: Vec<Counted>,
    /// the body's stress after each step (the history starts at θ = 0), Pa
    pub stress_pa: Vec<f64>,
}

impl Fatigue {
    /// Damage per run of the weakest stress.
    pub fn damage_per_run(&self) -> f64 {
        damage_per_run(&self.damage)
    }
}

/// Damage per run of the weakest of the stresses whose damages per run are given.
pub fn damage_per_run(damage: &[f64]) -> f64 {
    damage.iter().copied().fold(0.0, f64::max)
}

impl Design {
    /// Rainflow-counts each stress of the spring over the countershaft angles `theta_rad`
    /// (one per step; the run starts empty at θ = 0) and sums Miner's damage.
    pub fn fatigue(&self, opts: &DesignOptions, theta_rad: &[f64]) -> Fatigue {
        let lines = self
            .spring
            .stress_lines(self.drivetrain.drum_radius_m / self.drivetrain.rope_parts, opts);
        let mut out = Fatigue {
            damage: Vec::new(),
            cycles: Vec::new(),
            stress_pa: Vec::new(),
        };
        for (i, (at_zero, per_rad, sn)) in lines.iter().enumerate() {
            let history: Vec<f64> = std::iter::once(0.0)
                .chain(theta_rad.iter().copied())
                .map(|t| at_zero + per_rad * t)
                .collect();
            let counted = rainflow(&history);
            out.damage.push(sn.damage(&counted));
            if i == 0 {
                out.cycles = counted;
                out.stress_pa = history[1..].to_vec();
            }
        }
        out
    }
}

/// The trains' thesis bounds (docs/model.md section 9): each ratio and axle gear within its
/// range, and each countershaft gear where the space bounds it.
#[inline(always)]
fn bounds_checks(checks: &mut Feasibility, t: &Drivetrain, b: &Bounds) {
    for (x, range) in [(t.ratio_rb, b.ratio), (t.ratio_la, b.ratio), (t.axle_gear_rb_m, b.axle_gear_m), (t.axle_gear_la_m, b.axle_gear_m)] {
        checks.within(Check::Bounds, x, range);
    }
    if b.countershaft_gear_m.1.is_finite() {
        for dc in [t.countershaft_gear_rb_m(), t.countershaft_gear_la_m()] {
            checks.within(Check::Bounds, dc, b.countershaft_gear_m);
        }
    }
}

/// The load path's gears in a sized space: each train's teeth wide enough for bending and
/// contact within what their pitch allows (`faces`), and each axle gear on the shaft its
/// train's torque R τ needs (module: the mesh's, its pinion's over 18 teeth); `trains`:
/// each train's (axle gear, countershaft gear) and ratio.
#[inline(always)]
fn gear_checks(checks: &mut Feasibility, faces: &[FaceWidth; 2], trains: impl Iterator<Item = ((f64, f64), f64)>, peak_torque: f64, safety_factor: f64) {
    for f in faces {
        checks.at_most(Check::GearTeeth, f.bending_m.max(f.least_m), f.most_m, f.most_m);
        checks.at_most(Check::GearContact, f.contact_m.max(f.least_m), f.most_m, f.most_m);
    }
    for ((da, dc), ratio) in trains {
        let bore = gear_bore_m(da, da.min(dc) / PINION_TEETH);
        let shaft = axle_shaft_m(ratio * peak_torque, safety_factor);
        checks.at_least(Check::AxleShaft, bore, shaft, shaft);
    }
}

/// The drum's rope: with a load path, the drum (and each sheave, sized to it) at least D/d
/// rope diameters and of the radius the rope's bearing pressure needs (load_path: Shigley
/// §17-6), and each rope's lead sheave at most the package's length from the drum (the least
/// fleet angle the vehicle's room allows); without one (the thesis space) one rope runs
/// straight, of steel: no tackle, no other rope modelled.
#[inline(always)]
fn rope_checks(checks: &mut Feasibility, t: &Drivetrain, rope: Option<&Rope>, package_length_m: f64) {
    if let Some(r) = rope {
        checks.at_least(Check::DrumRope, t.drum_radius_m, r.min_drum_radius_m, r.min_drum_radius_m);
        if r.fatigue_drum_radius_m > 0.0 {
            checks.at_least(Check::RopeFatigue, t.drum_radius_m, r.fatigue_drum_radius_m, r.fatigue_drum_radius_m);
        }
        let fleet = r.fleet_angle_rad(package_length_m);
        checks.at_most(Check::FleetAngle, fleet, MAX_FLEET_ANGLE_RAD, MAX_FLEET_ANGLE_RAD);
    } else {
        for x in [t.rope_parts, t.ropes] {
            if x != 1.0 {
                checks.within(Check::Bounds, x, (1.0, 1.0));
            }
        }
        if t.rope_material != 0 {
            checks.within(Check::Bounds, t.rope_material as f64, (0.0, 0.0));
        }
    }
}
