//! Criterion benchmarks: a nominal transfer through the tracking stage (target < 100 ms), 100
//! Monte Carlo runs through it (target < 5 s on two cores), the same with the ideal release
//! for comparison; one prepared run with identify + correct (issue 17: the sensors on, μ
//! identified while pushing, the release re-planned at 75 %) beside the same run open loop.

use criterion::{criterion_group, criterion_main, Criterion};
use graspless_core_types::Pose2;
use graspless_geometry::SupportModel;
use graspless_thesis_data::ch4 as thesis;
use graspless_transfer::{
    execute, execute_with, monte_carlo, ControllerChoice, Feedback, FeedbackRequest, IdealRelease,
    Pushers, ReleaseOrientation, RunMode, StageChoice, TrackedRelease, TransferPlanner,
    TransferRequest, TransferSettings,
};
use std::hint::black_box;

fn benches(c: &mut Criterion) {
    let part = thesis::part("rectangle").unwrap().unwrap();
    let support = SupportModel::new(thesis::MU, thesis::G).unwrap();
    let pushers = Pushers {
        count: 2,
        friction: 0.3,
        max_force: 2.0,
    };
    let request = TransferRequest {
        part: part.clone(),
        support: support.clone(),
        start: Pose2::IDENTITY,
        goal: Pose2::new(0.55, 0.12, 1.2),
        reach: 0.3,
        pushers,
        controller: ControllerChoice::Backstepping,
        stage: StageChoice::Tracking,
        monte_carlo: None,
        feedback: Default::default(),
    };
    let planner = TransferPlanner::new(TransferSettings::default()).unwrap();
    let tracking = TrackedRelease::new(
        ControllerChoice::Backstepping,
        pushers,
        support.clone(),
        Default::default(),
    )
    .unwrap();
    let candidate = || {
        planner
            .candidate(&request, 0.3, ReleaseOrientation::Goal)
            .unwrap()
            .unwrap()
    };
    let mut group = c.benchmark_group("transfer");
    group.sample_size(10);
    group.bench_function("nominal: one candidate planned, tracked and slid", |b| {
        b.iter(|| {
            let cand = candidate();
            black_box(execute(&part, &cand, &tracking, &support, support.mu()).unwrap())
        })
    });
    group.bench_function(
        "nominal, ideal release: one candidate planned and slid",
        |b| {
            b.iter(|| {
                let cand = candidate();
                black_box(execute(&part, &cand, &IdealRelease, &support, support.mu()).unwrap())
            })
        },
    );
    group.bench_function(
        "release choice over all candidates, tracked, no Monte Carlo",
        |b| b.iter(|| black_box(planner.plan(&request).unwrap())),
    );
    let cand = candidate();
    group.bench_function("100 Monte Carlo runs, tracked", |b| {
        b.iter(|| black_box(monte_carlo(&part, &cand, &tracking, &support, 0.1, 100, 1).unwrap()))
    });
    group.bench_function("100 Monte Carlo runs, ideal release", |b| {
        b.iter(|| {
            black_box(monte_carlo(&part, &cand, &IdealRelease, &support, 0.1, 100, 1).unwrap())
        })
    });
    let prepared = tracking.prepare_tracking(&part, &cand).unwrap().unwrap();
    let truth = support.with_mu(1.07 * support.mu()).unwrap();
    let open = RunMode::open_loop(&support);
    let mut identify = open;
    identify.feedback = FeedbackRequest {
        mode: Feedback::Identify,
        ..Default::default()
    };
    group.bench_function("one prepared run, mu + 7 %, open loop", |b| {
        b.iter(|| {
            black_box(execute_with(&part, &cand, &prepared, &open, &truth, 1, false).unwrap())
        })
    });
    group.bench_function("one prepared run, mu + 7 %, identify + correct", |b| {
        b.iter(|| {
            black_box(execute_with(&part, &cand, &prepared, &identify, &truth, 1, false).unwrap())
        })
    });
    group.finish();
}

criterion_group!(transfer, benches);
criterion_main!(transfer);
