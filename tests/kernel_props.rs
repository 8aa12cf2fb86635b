//! Property tests of docs/model.md section 4's invariants on the Rust kernel, over random
//! mechanisms and random valid cycles, and its independence of threads and batching.

use proptest::prelude::*;
use proptest::strategy::ValueTree;
use rbla_core::kernel::{simd, simulate, trace, MechanismBatch, Outcomes, Policy, MODE_LA, MODE_RB};
use rbla_core::{Cycle, KernelCycle, RoadLoad};

const RW: f64 = 0.3048;
/// A car's road load: C_rr 0.009, C_d A 0.65 m², ρ 1.2 kg/m³.
fn road_load() -> RoadLoad {
    RoadLoad::from_drag_area(0.009, 0.65, 1.2).unwrap()
}

fn builtin(name: &str) -> Cycle {
    let path = format!(
        "{}/python/rbla_sweep/data/cycles/{name}.csv",
        env!("CARGO_MANIFEST_DIR")
    );
    Cycle::from_csv_str(name, &std::fs::read_to_string(path).unwrap()).unwrap()
}

#[derive(Debug, Clone)]
struct Mechs {
    cols: [Vec<f64>; 10],
}

impl Mechs {
    fn batch(&self) -> MechanismBatch<'_> {
        MechanismBatch::from_columns(&self.cols)
    }
}

fn mechs(n: usize) -> impl Strategy<Value = Mechs> {
    let one = (
        800.0..3000.0f64,
        (0.1f64.ln()..2000f64.ln()).prop_map(f64::exp),
        0.0..150.0f64,
        (0.1f64.ln()..10f64.ln()).prop_map(f64::exp),
        (0.1f64.ln()..10f64.ln()).prop_map(f64::exp),
        0.0..20.0f64,
        0.0..20.0f64,
        // preload τ0: none for a third of the designs, else up to 300 N·m
        prop_oneof![Just(0.0), 0.0..300.0f64, 0.0..30.0f64],
        // release efficiency η_LA: lossless or down to 0.5; RB train efficiency likewise
        prop_oneof![Just(1.0), 0.5..1.0f64],
        prop_oneof![Just(1.0), 0.8..1.0f64],
    );
    prop::collection::vec(one, 1..n).prop_map(|rows| {
        let mut cols: [Vec<f64>; 10] = Default::default();
        for r in rows {
            for (c, v) in cols
                .iter_mut()
                .zip([r.0, r.1, r.2, r.3, r.4, r.5, r.6, r.7, r.8, r.9])
            {
                c.push(v);
            }
        }
        Mechs { cols }
    })
}

fn cycles() -> impl Strategy<Value = Cycle> {
    (2usize..80).prop_flat_map(|n| {
        (
            prop::collection::vec(0.2..3.0f64, n - 1),
            // stops (v = 0, a sixth of UDDS) among the speeds
            prop::collection::vec(prop_oneof![1 => Just(0.0), 4 => 0.0..35.0f64], n),
            prop::collection::vec(-0.08..0.08f64, n),
        )
            .prop_map(|(dts, v, g)| {
                let mut t = vec![0.0];
                for dt in dts {
                    t.push(t.last().unwrap() + dt);
                }
                Cycle::new("random", t, v, Some(g)).unwrap()
            })
    })
}

fn check_invariants(c: &Cycle, m: &Mechs, out: &Outcomes, road: bool) {
    let b = m.batch();
    for i in 0..b.len() {
        let (e_rb, e_la, th) = (out.e_rb_j[i], out.e_la_j[i], out.theta_end_rad[i]);
        let tol = 1e-9 * e_rb.max(1.0);
        let eta = b.release_efficiency[i];
        // θ is computed as φ − θ0, so its bounds hold to the rounding of θ0
        let slack = 1e-12 * (b.theta_max[i] + b.preload_nm[i] / b.kappa[i]);
        assert!(
            th >= -slack && th <= b.theta_max[i] + slack,
            "θ out of bounds: {th}"
        );
        assert!(
            e_la >= -tol && e_la <= eta * e_rb + tol,
            "E_LA {e_la} vs η E_RB {}",
            eta * e_rb
        );
        // lock-up speeds are summed once per engagement (road load only)
        for (v2, n) in [(out.engage_v2_rb[i], out.n_rb_engagements[i]), (out.engage_v2_la[i], out.n_la_engagements[i])] {
            assert!(v2 >= 0.0 && (n > 0 || v2 == 0.0) && (road || v2 == 0.0), "{v2} over {n} engagements");
        }
        // what was stored and not released is still in the spring: τ0 θ + ½ κ θ²
        let stored = b.preload_nm[i] * th + 0.5 * b.kappa[i] * th * th;
        let released = e_la / eta;
        assert!(
            (e_rb - released - stored).abs() <= tol + 1e-6,
            "{e_rb} − {released} ≠ {stored}"
        );
        if !road {
            let m_rb = b.mass_kg[i] + b.inertia_rb[i] / (RW * RW);
            assert!(e_rb <= m_rb * c.braking_ke_per_kg() * (1.0 + 1e-9) + 1e-9);
        }
    }
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(64))]

    #[test]
    fn invariants_hold(c in cycles(), m in mechs(40), ideal in any::<bool>(), road in any::<bool>()) {
        let policy = if ideal { Policy::Ideal } else { Policy::Lockup };
        let kc = KernelCycle::new(&c.steps(), road.then(road_load).as_ref()).unwrap();
        let out = simulate(&kc, &m.batch(), RW, policy).unwrap();
        check_invariants(&c, &m, &out, road);
        // each design's trace runs every step through the general update: the same end, and
        // its runs of engaged steps are the engagements counted
        let b = m.batch();
        for i in 0..b.len() {
            let tr = trace(&kc, &b.get(i), RW, policy).unwrap();
            prop_assert_eq!(tr.theta_rad.last().unwrap().to_bits(), out.theta_end_rad[i].to_bits());
            let starts = |mode: u8| (0..tr.mode.len()).filter(|&j| tr.mode[j] == mode && (j == 0 || tr.mode[j - 1] != mode)).count();
            prop_assert_eq!((starts(MODE_RB), starts(MODE_LA)), (out.n_rb_engagements[i] as usize, out.n_la_engagements[i] as usize));
            let slack = 1e-12 * (b.theta_max[i] + b.preload_nm[i] / b.kappa[i]);
            prop_assert!(tr.theta_rad.iter().all(|&t| t >= -slack && t <= b.theta_max[i] + slack));
        }
    }

    #[test]
    fn specialised_road_steps_equal_the_general_update(c in cycles(), m in mechs(40), ideal in any::<bool>()) {
        // the same road load, once with a mass bound (steps where no design can launch run
        // the RB half alone) and once without; every design's trace runs the general step
        let policy = if ideal { Policy::Ideal } else { Policy::Lockup };
        let steps = c.steps();
        let plain = KernelCycle::new(&steps, Some(&road_load())).unwrap();
        let min_mass = m.cols[0].iter().cloned().fold(f64::INFINITY, f64::min);
        let bound = KernelCycle::with_road_forces(&steps, plain.road_n_per_kg.clone(), plain.aero_n.clone(), min_mass);
        let a = simulate(&plain, &m.batch(), RW, policy).unwrap();
        let b = simulate(&bound, &m.batch(), RW, policy).unwrap();
        prop_assert_eq!(&a, &b);
        for i in 0..m.batch().len() {
            let tr = trace(&plain, &m.batch().get(i), RW, policy).unwrap();
            prop_assert_eq!(tr.theta_rad.last().copied().unwrap_or(0.0).to_bits(), a.theta_end_rad[i].to_bits());
        }
        // a mechanism lighter than the bound is refused, not silently mis-stepped
        let mut light = m.clone();
        light.cols[0][0] = min_mass * 0.5;
        let kc = KernelCycle::with_road_forces(&steps, plain.road_n_per_kg.clone(), plain.aero_n.clone(), min_mass);
        prop_assert!(simulate(&kc, &light.batch(), RW, policy).is_err());
    }

    #[test]
    fn zero_travel_recovers_nothing(c in cycles(), m in mechs(20)) {
        let mut m = m;
        m.cols[2].iter_mut().for_each(|t| *t = 0.0);
        let kc = KernelCycle::new(&c.steps(), Some(&road_load())).unwrap();
        let out = simulate(&kc, &m.batch(), RW, Policy::Ideal).unwrap();
        prop_assert!(out.e_rb_j.iter().chain(&out.e_la_j).all(|&e| e == 0.0));
    }
}

proptest! {
    /// A block whose lanes all stand where the step's side takes them (full on a braking
    /// step, empty on a launching one) skips the lockup update: each design run in a block
    /// of its own copies (skipped whenever it is idle) gives the bits it gives among others.
    #[test]
    fn idle_blocks_skipped_give_the_same_bits(c in cycles(), m in mechs(12), road in any::<bool>(), ideal in any::<bool>()) {
        let kc = KernelCycle::new(&c.steps(), road.then(road_load).as_ref()).unwrap();
        let policy = if ideal { Policy::Ideal } else { Policy::Lockup };
        let mixed = simulate(&kc, &m.batch(), RW, policy).unwrap();
        let lanes = simd().lanes(); // designs a block holds on the lanes in use
        let cols = m.cols.clone().map(|c| c.iter().flat_map(|&x| std::iter::repeat_n(x, lanes)).collect::<Vec<_>>());
        let alone = simulate(&kc, &Mechs { cols }.batch(), RW, policy).unwrap();
        let bits = |o: &Outcomes, i: usize| {
            [o.e_rb_j[i], o.e_la_j[i], o.theta_end_rad[i], o.engage_v2_rb[i], o.engage_v2_la[i]].map(f64::to_bits)
        };
        for i in 0..m.batch().len() {
            let j = i * lanes;
            prop_assert_eq!(bits(&alone, j), bits(&mixed, i));
            prop_assert_eq!((alone.n_rb_engagements[j], alone.n_la_engagements[j]), (mixed.n_rb_engagements[i], mixed.n_la_engagements[i]));
        }
    }
}

#[test]
fn identical_for_any_thread_count_and_batch_split() {
    let c = builtin("udds");
    let kc = KernelCycle::new(&c.steps(), Some(&road_load())).unwrap();
    let mut runner = proptest::test_runner::TestRunner::deterministic();
    let m = mechs(5000).new_tree(&mut runner).unwrap().current();
    let run = |threads: usize| {
        rayon::ThreadPoolBuilder::new()
            .num_threads(threads)
            .build()
            .unwrap()
            .install(|| simulate(&kc, &m.batch(), RW, Policy::Lockup).unwrap())
    };
    let one = run(1);
    assert_eq!(one, run(2));
    assert_eq!(one, run(3));
    // a split batch gives the same rows
    let n = m.batch().len();
    let cut = n / 3 + 5;
    let part = |lo: usize, hi: usize| {
        let cols = m.cols.clone().map(|c| c[lo..hi].to_vec());
        simulate(&kc, &Mechs { cols }.batch(), RW, Policy::Lockup).unwrap()
    };
    let (a, b) = (part(0, cut), part(cut, n));
    assert_eq!([a.e_la_j, b.e_la_j].concat(), one.e_la_j);
    assert_eq!(
        [a.n_rb_engagements, b.n_rb_engagements].concat(),
        one.n_rb_engagements
    );
}

#[test]
fn bad_batches_are_errors_not_panics() {
    let c = builtin("udds");
    let kc = KernelCycle::new(&c.steps(), None).unwrap();
    let good = vec![1.0; 3];
    let short = vec![1.0; 2];
    let neg = vec![1.0, -1.0, 1.0];
    fn b<'a>(good: &'a [f64], k: &'a [f64], t: &'a [f64]) -> MechanismBatch<'a> {
        MechanismBatch {
            mass_kg: good,
            kappa: k,
            theta_max: t,
            ratio_rb: good,
            ratio_la: good,
            inertia_rb: good,
            inertia_la: good,
            preload_nm: good,
            release_efficiency: good,
            rb_efficiency: good,
        }
    }
    let e = simulate(&kc, &b(&good, &neg, &good), RW, Policy::Lockup).unwrap_err();
    assert!(e.to_string().contains("kappa[1]"), "{e}");
    let e = simulate(&kc, &b(&good, &good, &short), RW, Policy::Lockup).unwrap_err();
    assert!(e.to_string().contains("theta_max"), "{e}");
    let over = vec![1.0, 1.0, 1.5];
    let mut bad = b(&good, &good, &good);
    bad.release_efficiency = &over;
    let e = simulate(&kc, &bad, RW, Policy::Lockup).unwrap_err();
    assert!(e.to_string().contains("release_efficiency[2]"), "{e}");
}

#[test]
fn udds_runs_most_road_steps_on_one_half() {
    let c = builtin("udds");
    let steps = c.steps();
    let plain = KernelCycle::new(&steps, Some(&road_load())).unwrap();
    let bound = KernelCycle::with_road_forces(&steps, plain.road_n_per_kg.clone(), plain.aero_n.clone(), 800.0);
    let (la, rb) = (bound.la_only.iter().filter(|&&x| x).count(), bound.rb_only.iter().filter(|&&x| x).count());
    // 1369 steps: 894 accelerate or hold speed (LA half), most of the 475 braking ones can only brake
    assert!(la >= 850 && rb >= 300, "la-only {la}, rb-only {rb} of {}", bound.active.len());
    let mut runner = proptest::test_runner::TestRunner::deterministic();
    let m = mechs(3000).new_tree(&mut runner).unwrap().current();
    for policy in [Policy::Lockup, Policy::Ideal] {
        assert_eq!(simulate(&plain, &m.batch(), RW, policy).unwrap(), simulate(&bound, &m.batch(), RW, policy).unwrap());
    }
}
