//! Criterion benchmarks of the cycle kernel, in designs per second.
//!
//! `cargo bench --bench kernel`; groups: "one design, one cycle", "kernel throughput"
//! (100,000 mechanisms over UDDS, thesis model and road load, both policies) and "sweep
//! chunk" (131,072 designs of one spring type from index to objectives: design evaluation,
//! kernel and chunk assembly, the Rust half of `rbla-sweep grid`).

use criterion::{criterion_group, criterion_main, BenchmarkId, Criterion, Throughput};
use rbla_core::kernel::{simulate, simulate_valid, trace, MechanismBatch, Outcomes, Policy};
use rbla_core::RoadLoad;
use rbla_core::spring::SpringType;
use rbla_core::context::SweepContext;
use rbla_core::space::{Grid, Typed};
use rbla_core::sweep::evaluate_range;
use rbla_core::material::StressModel;
use rbla_core::{Cancel, Cycle, KernelCycle, Model, Vehicle};

const RW: f64 = 0.3048;

fn udds() -> Cycle {
    let path = format!(
        "{}/python/rbla_sweep/data/cycles/udds.csv",
        env!("CARGO_MANIFEST_DIR")
    );
    Cycle::from_csv_str("udds", &std::fs::read_to_string(path).unwrap()).unwrap()
}

/// Deterministic spread of mechanisms over the thesis design space (a small LCG, so the
/// bench needs no RNG crate); linear springs without preload or hysteresis.
fn mechanisms(n: usize) -> [Vec<f64>; 10] {
    let mut state = 0x2545_f491_4f6c_dd1du64;
    let mut u = || {
        state = state
            .wrapping_mul(6_364_136_223_846_793_005)
            .wrapping_add(1_442_695_040_888_963_407);
        (state >> 11) as f64 / (1u64 << 53) as f64
    };
    let mut cols: [Vec<f64>; 10] = Default::default();
    for _ in 0..n {
        let row = [
            950.0 + 200.0 * u(),
            (0.5f64.ln() + u() * (200f64 / 0.5).ln()).exp(),
            10.0 + 90.0 * u(),
            (0.1f64.ln() + u() * 100f64.ln()).exp(),
            (0.1f64.ln() + u() * 100f64.ln()).exp(),
            1.7 + 5.0 * u(),
            1.7 + 5.0 * u(),
            0.0, // no preload
            1.0, // no hysteresis
            1.0, // lossless RB train
        ];
        for (c, v) in cols.iter_mut().zip(row) {
            c.push(v);
        }
    }
    cols
}

fn one_design(cr: &mut Criterion) {
    let steps = udds().steps();
    let kc = KernelCycle::new(&steps, None).unwrap();
    let cols = mechanisms(1);
    let b = MechanismBatch::from_columns(&cols);
    let mut g = cr.benchmark_group("one design, one cycle");
    g.throughput(Throughput::Elements(1));
    g.bench_function("batch of 1, lockup, udds", |bn| {
        bn.iter(|| simulate(&kc, &b, RW, Policy::Lockup).unwrap())
    });
    let m = b.get(0);
    g.bench_function("trace, lockup, udds", |bn| {
        bn.iter(|| trace(&kc, &m, RW, Policy::Lockup).unwrap())
    });
    g.finish();
}

fn throughput(cr: &mut Criterion) {
    const N: usize = 100_000;
    let steps = udds().steps();
    let road = RoadLoad::from_drag_area(0.009, 0.65, 1.2).unwrap();
    let cols = mechanisms(N);
    let b = MechanismBatch::from_columns(&cols);
    let mut out = Outcomes::zeros(N);
    let mut g = cr.benchmark_group("kernel throughput");
    g.throughput(Throughput::Elements(N as u64));
    g.sample_size(10);
    // the physical model's cycle: road load, and the base mass (800 kg ≤ every mechanism)
    // as the bound that lets braking steps run the RB half alone
    let plain = KernelCycle::new(&steps, Some(&road)).unwrap();
    let physical = KernelCycle::with_road_forces(&steps, plain.road_n_per_kg.clone(), plain.aero_n.clone(), 800.0);
    for (model, kc) in [("thesis", KernelCycle::new(&steps, None).unwrap()), ("road", physical)] {
        for policy in [Policy::Lockup, Policy::Ideal] {
            let id = BenchmarkId::new(format!("{model}, {policy:?}, udds"), N);
            g.bench_with_input(id, &policy, |bn, &p| {
                bn.iter(|| simulate_valid(&kc, &b.validated().unwrap(), RW, p, out.as_mut(), &Cancel::new()).unwrap())
            });
        }
    }
    g.finish();
}

/// `n` log-spaced levels from lo to hi.
fn geom(lo: f64, hi: f64, n: usize) -> Vec<f64> {
    (0..n)
        .map(|i| lo * (hi / lo).powf(i as f64 / (n - 1).max(1) as f64))
        .collect()
}

/// Levels spanning a type's default ranges (python/rbla_sweep/space.py), about 2^18 designs.
fn levels(t: SpringType) -> Vec<Vec<f64>> {
    t.parameters()
        .iter()
        .map(|p| match *p {
            "material" if t == SpringType::Elastomer => vec![6.0], // the one rubber
            "material" => vec![0.0, 2.0, 4.0],
            "n_springs" if t == SpringType::Elastomer => vec![1.0, 4.0, 8.0, 16.0, 32.0],
            "n_springs" => vec![1.0, 4.0, 8.0],
            "wire_d_m" => geom(0.0008, 0.0127, 4),
            "spring_index" => geom(4.0, 12.0, 4),
            "active_coils" => geom(3.0, 400.0, 4),
            "strip_thickness_m" => geom(0.0002, 0.003, 4),
            "strip_width_m" => geom(0.01, 0.1, 4),
            "strip_length_m" => geom(0.5, 30.0, 4),
            "cord_d_m" => geom(0.003, 0.04, 4),
            "cord_length_m" => geom(0.1, 2.0, 4),
            "drum_radius_m" => geom(0.0254, 0.1524, 4),
            "axle_gear_rb_m" | "axle_gear_la_m" => geom(0.0508, 0.1524, 3),
            "rope_parts" | "ropes" | "rope_material" => vec![if *p == "rope_material" { 0.0 } else { 1.0 }], // the thesis' one straight steel rope
            _ => geom(0.1, 10.0, 6), // ratios
        })
        .collect()
}

fn sweep_chunk(cr: &mut Criterion) {
    const N: u64 = 1 << 17;
    let c = udds();
    let vehicle = Vehicle::preset("thesis-sedan").unwrap();
    let ctx = SweepContext::new(vehicle, Model::Thesis, StressModel::Material, 1.0, &[c], Policy::Lockup).unwrap();
    let mut g = cr.benchmark_group("sweep chunk");
    g.sample_size(10);
    for t in SpringType::ALL {
        let space = Typed::new(vec![(t, Grid::new(t, levels(t)).unwrap())]).unwrap();
        let n = N.min(space.size());
        g.throughput(Throughput::Elements(n));
        g.bench_function(BenchmarkId::new(t.name(), n), |bn| {
            bn.iter(|| evaluate_range(&space, &ctx, 0, n, &Cancel::new()).unwrap())
        });
    }
    g.finish();
}

criterion_group!(benches, one_design, throughput, sweep_chunk);
criterion_main!(benches);
