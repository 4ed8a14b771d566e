//! Criterion benchmarks: one control tick (law + distribution) for three agents, the 10 s
//! three-agent scenario at 1 kHz closed loop, and the 6-state CARE of the H∞ design.

use criterion::{criterion_group, criterion_main, Criterion};
use graspless_cooperative_control::riccati::solve_care_g;
use graspless_cooperative_control::{PlantState, Scenario};
use graspless_core_types::{Pose2, Twist2};
use nalgebra::DMatrix;
use std::hint::black_box;

fn tick(c: &mut Criterion) {
    for name in ["ch5-three-agent", "ch6-three-agent"] {
        let built = Scenario::thesis(name, None).unwrap().build().unwrap();
        let state = PlantState {
            pose: Pose2::new(0.9, 0.6, 0.1),
            twist: Twist2::new(0.2, -0.1, 0.3),
        };
        let mut prev: Option<Vec<f64>> = None;
        c.bench_function(&format!("control tick 3 agents ({name})"), |b| {
            b.iter(|| {
                let t = built
                    .closed_loop
                    .tick(&built.trajectory, black_box(0.5), &state, prev.as_deref())
                    .unwrap();
                prev = Some(t.forces.forces);
            })
        });
    }
}

fn scenario(c: &mut Criterion) {
    let mut s = Scenario::thesis("ch5-three-agent", None).unwrap();
    s.settings.rate = Some(1000.0);
    s.settings.record_every = 1000;
    let built = s.build().unwrap();
    let mut g = c.benchmark_group("closed loop");
    g.sample_size(10);
    g.bench_function("ch5-three-agent 10 s at 1 kHz", |b| {
        b.iter(|| built.run().unwrap())
    });
    g.finish();
}

fn care(c: &mut Criterion) {
    // The 6-state design of §6.3.1 with R_c = γ²/2 I (a true Riccati equation, G ≠ 0).
    let mut a = DMatrix::zeros(6, 6);
    for k in 0..3 {
        a[(k, k + 3)] = 1.0;
        a[(k + 3, k)] = -[3.0, 2.0, 8.0][k];
        a[(k + 3, k + 3)] = -[9.0, 7.0, 5.0][k];
    }
    let gamma2 = 0.01;
    let mut g = DMatrix::zeros(6, 6);
    for k in 3..6 {
        g[(k, k)] = 2.0 / gamma2 - 1.0 / gamma2;
    }
    let q = DMatrix::identity(6, 6) * 100.0;
    c.bench_function("CARE 6 states", |b| {
        b.iter(|| solve_care_g(black_box(&a), &g, &q).unwrap())
    });
}

criterion_group!(benches, tick, scenario, care);
criterion_main!(benches);
