//! One time-optimal stable-push plan (RPR and PRP candidates, the plan with its segments,
//! switch poses and candidates) for random goals and primitives.
//!
//! `cargo bench -p graspless-quasistatic-push --bench stable_push`; the target is a median
//! under 1 µs per plan.

use criterion::{criterion_group, criterion_main, Criterion};
use graspless_core_types::Pose2;
use graspless_quasistatic_push::stable_push::{plan, PushPrimitives};
use std::hint::black_box;

/// A small deterministic generator (xorshift64*), so the bench needs no extra crate.
struct Rng(u64);

impl Rng {
    fn uniform(&mut self, lo: f64, hi: f64) -> f64 {
        self.0 ^= self.0 >> 12;
        self.0 ^= self.0 << 25;
        self.0 ^= self.0 >> 27;
        let u = (self.0.wrapping_mul(0x2545_F491_4F6C_DD1D) >> 11) as f64 / (1u64 << 53) as f64;
        lo + (hi - lo) * u
    }
}

fn bench(c: &mut Criterion) {
    let mut rng = Rng(0x9E37_79B9_7F4A_7C15);
    let cases: Vec<(Pose2, Pose2, PushPrimitives)> = (0..1024)
        .map(|_| {
            let pi = std::f64::consts::PI;
            let start = Pose2::new(
                rng.uniform(-5.0, 5.0),
                rng.uniform(-5.0, 5.0),
                rng.uniform(-pi, pi),
            );
            let goal = Pose2::new(
                rng.uniform(-5.0, 5.0),
                rng.uniform(-5.0, 5.0),
                rng.uniform(-pi, pi),
            );
            let prims = PushPrimitives::new(
                rng.uniform(0.2, 2.0),
                rng.uniform(0.5, 3.0),
                rng.uniform(0.2, 3.0),
            )
            .expect("positive");
            (start, goal, prims)
        })
        .collect();
    let mut i = 0;
    c.bench_function("stable_push_plan_random_goal", |b| {
        b.iter(|| {
            let (s, g, p) = &cases[i % cases.len()];
            i += 1;
            black_box(plan(black_box(s), black_box(g), black_box(p)))
        })
    });
}

criterion_group!(benches, bench);
criterion_main!(benches);
