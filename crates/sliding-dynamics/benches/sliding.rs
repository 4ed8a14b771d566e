//! Criterion benchmarks of the speed targets: one slide of the rectangle at its
//! Table 4.1 velocity (target: median under 1 ms) and one plan to its Table 4.1 goal from
//! the default guess (target: median under 20 ms).

use criterion::{criterion_group, criterion_main, Criterion};
use graspless_core_types::{Pose2, Twist2};
use graspless_sliding_dynamics::{
    thesis, Method, PlanRequest, PlannerSettings, ReleasePlanner, SlideSimulator, SupportModel,
};
use std::hint::black_box;

fn benches(c: &mut Criterion) {
    let part = thesis::part("rectangle").unwrap().unwrap();
    let row = thesis::table_4_1("rectangle").unwrap();
    let support = SupportModel::new(thesis::MU, thesis::G).unwrap();
    let sim = SlideSimulator::new(&part, support.clone()).unwrap();
    let v = Twist2::new(row.planned[0], row.planned[1], row.planned[2]);
    c.bench_function("slide rectangle (Table 4.1 velocity)", |b| {
        b.iter(|| {
            sim.simulate(black_box(&Pose2::IDENTITY), black_box(&v))
                .unwrap()
        })
    });
    let goal = Pose2::from(row.goal);
    for method in [Method::TrustRegion, Method::Broyden] {
        let settings = PlannerSettings {
            record_history: false,
            ..PlannerSettings::with_method(method)
        };
        let planner = ReleasePlanner::new(&part, support.clone(), settings).unwrap();
        c.bench_function(&format!("plan rectangle (Table 4.1 goal, {method})"), |b| {
            b.iter(|| {
                planner
                    .plan(black_box(&PlanRequest::from_origin(goal)))
                    .unwrap()
            })
        });
    }
}

criterion_group! {
    name = sliding;
    config = Criterion::default().sample_size(30);
    targets = benches
}
criterion_main!(sliding);
