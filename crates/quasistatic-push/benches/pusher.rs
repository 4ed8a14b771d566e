//! Quasi-static pusher speed: one single-finger push of 50 mm (the measured-push benchmark's
//! kind: a 90 × 112 mm rectangle, a 4.75 mm finger with μ_f = 0.25 hitting it off-centre,
//! 2 mm / 20 mrad steps, as the benchmark) with the exact limit surface, its table (96 cells per cube face) and the
//! ellipsoid, and the table's construction. The measured-push benchmark predicts 10 665 such
//! pushes; its target is < 10 s on 2 cores, i.e. < ~1.9 ms per push.

use criterion::{criterion_group, criterion_main, Criterion};
use graspless_core_types::Pose2;
use graspless_geometry::{Part, SupportModel};
use graspless_quasistatic_push::pusher::{
    EllipsoidLimitSurface, ExactLimitSurface, Finger, LimitSurface, PushSettings, PushSimulator,
    Pusher, TabulatedLimitSurface,
};
use nalgebra::Vector2;
use std::hint::black_box;

fn bench(c: &mut Criterion) {
    let part = Part::polygon(
        &[
            [-0.045, -0.056],
            [0.045, -0.056],
            [0.045, 0.056],
            [-0.045, 0.056],
        ],
        100.0,
    )
    .unwrap();
    let exact = ExactLimitSurface::new(&part, &SupportModel::new(0.3, 9.8).unwrap()).unwrap();
    let settings = PushSettings {
        max_step: 2e-3,
        max_turn_step: 2e-2,
        record_samples: false,
        ..PushSettings::default()
    };
    let pusher = Pusher::single(
        Finger::new(0.00475, 0.25).unwrap(),
        vec![Vector2::new(0.02, -0.0608), Vector2::new(0.03, -0.0108)],
    )
    .unwrap();
    fn one<L: LimitSurface>(c: &mut Criterion, name: &str, sim: &PushSimulator<L>, p: &Pusher) {
        c.bench_function(&format!("pusher/one_push/{name}"), |b| {
            b.iter(|| sim.simulate(black_box(Pose2::IDENTITY), p).unwrap())
        });
    }
    let table = TabulatedLimitSurface::new(&exact, 96).unwrap();
    let ellipsoid = EllipsoidLimitSurface::fit(&exact, 24).unwrap();
    c.bench_function("pusher/table_96", |b| {
        b.iter(|| TabulatedLimitSurface::new(black_box(&exact), 96).unwrap())
    });
    one(
        c,
        "tabulated",
        &PushSimulator::new(part.clone(), table, settings).unwrap(),
        &pusher,
    );
    one(
        c,
        "ellipsoid",
        &PushSimulator::new(part.clone(), ellipsoid, settings).unwrap(),
        &pusher,
    );
    one(
        c,
        "exact",
        &PushSimulator::new(part, exact, settings).unwrap(),
        &pusher,
    );
}

criterion_group! {
    name = benches;
    config = Criterion::default().sample_size(10);
    targets = bench
}
criterion_main!(benches);
