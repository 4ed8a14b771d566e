//! Criterion benchmarks: a nominal transfer through the tracking stage (target < 100 ms), 100
//! Monte Carlo runs through it (target < 5 s on two cores), the same with the ideal release
//! for comparison, one simulated throw.

use criterion::{criterion_group, criterion_main, Criterion};
use graspless_core_types::Pose2;
use graspless_geometry::SupportModel;
use graspless_hw_agents::backend::Backend;
use graspless_hw_agents::thrower::{FenceThrower, FenceThrowerAgent, PdLoop, ThrowerSimulator};
use graspless_hw_agents::transfer::{
    execute, monte_carlo, plan_transfer, ControllerChoice, IdealRelease, Pushers,
    ReleaseOrientation, TrackedRelease, TransferPlanner, TransferSettings,
};
use graspless_thesis_data::ch4 as thesis;
use std::hint::black_box;

fn benches(c: &mut Criterion) {
    let part = thesis::part("rectangle").unwrap().unwrap();
    let support = SupportModel::new(thesis::MU, thesis::G).unwrap();
    let pushers = Pushers {
        count: 2,
        friction: 0.3,
        max_force: 2.0,
    };
    let planner = TransferPlanner::new(
        &part,
        support.clone(),
        pushers,
        0.3,
        TransferSettings::default(),
    )
    .unwrap();
    let start = Pose2::IDENTITY;
    let goal = Pose2::new(0.55, 0.12, 1.2);
    let tracking = TrackedRelease::new(
        ControllerChoice::Backstepping,
        pushers,
        support.clone(),
        Default::default(),
    )
    .unwrap();
    let mut group = c.benchmark_group("transfer");
    group.sample_size(10);
    group.bench_function("nominal: one candidate planned, tracked and slid", |b| {
        b.iter(|| {
            let cand = planner
                .candidate(&start, &goal, 0.3, ReleaseOrientation::Goal)
                .unwrap();
            black_box(execute(&part, &cand, &tracking, &support, support.mu()).unwrap())
        })
    });
    group.bench_function(
        "nominal, ideal release: one candidate planned and slid",
        |b| {
            b.iter(|| {
                let cand = planner
                    .candidate(&start, &goal, 0.3, ReleaseOrientation::Goal)
                    .unwrap();
                black_box(execute(&part, &cand, &IdealRelease, &support, support.mu()).unwrap())
            })
        },
    );
    group.bench_function(
        "release choice over all candidates, tracked, no Monte Carlo",
        |b| b.iter(|| black_box(plan_transfer(&planner, &start, &goal, &tracking, None).unwrap())),
    );
    let cand = planner
        .candidate(&start, &goal, 0.3, ReleaseOrientation::Goal)
        .unwrap();
    group.bench_function("100 Monte Carlo runs, tracked", |b| {
        b.iter(|| black_box(monte_carlo(&part, &cand, &tracking, &support, 0.1, 100, 1).unwrap()))
    });
    group.bench_function("100 Monte Carlo runs, ideal release", |b| {
        b.iter(|| {
            black_box(monte_carlo(&part, &cand, &IdealRelease, &support, 0.1, 100, 1).unwrap())
        })
    });
    group.finish();
    let tri = thesis::part("triangle").unwrap().unwrap();
    let agent = FenceThrowerAgent::new(
        FenceThrower::default(),
        PdLoop::default(),
        tri.clone(),
        support.clone(),
    )
    .unwrap();
    let g = Pose2::from(thesis::table_4_1_row("triangle").unwrap().goal);
    let plan = agent
        .plan(&Pose2::IDENTITY, &g, std::f64::consts::FRAC_PI_2)
        .unwrap();
    let mut sim =
        ThrowerSimulator::new(FenceThrower::default(), PdLoop::default(), tri, support).unwrap();
    c.bench_function("thrower: swing, release and slide", |b| {
        b.iter(|| black_box(sim.execute(&plan.stream).unwrap()))
    });
}

criterion_group!(agents, benches);
criterion_main!(agents);
