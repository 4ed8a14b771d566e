//! Criterion benchmarks of stage 3 (issue 17) on the example task with a second platform
//! (`docs/data/tasks/rectangle_two_platforms.json`): one prepared transfer with
//! identify + tilt (target < 200 ms), 100 Monte Carlo runs with it (the runs are
//! independent, so 1000 take about ten times 100), and the whole `graspless run` of the task
//! (load, plan with its screening and its Monte Carlo of `runs` = 20 for ours and the
//! thesis's choice; target < 3 s). The target itself, 1000 runs < 10 s on two cores,
//! is the group `stage3-1000` (ten samples of the full 1000 runs, minutes: run it alone,
//! `cargo bench -p graspless-transfer --bench stage3 -- stage3-1000`); rayon uses every core
//! unless `RAYON_NUM_THREADS` says otherwise.

use criterion::{criterion_group, criterion_main, Criterion};
use graspless_transfer::{
    execute_with, monte_carlo_with, support_of_run, Feedback, LoadedTask, ReleaseOrientation,
    RunMode, TrackedRelease, TransferPlanner, TransferTask,
};
use std::hint::black_box;

fn task() -> LoadedTask {
    let path = concat!(
        env!("CARGO_MANIFEST_DIR"),
        "/../../docs/data/tasks/rectangle_two_platforms.json"
    );
    TransferTask::load(path).unwrap()
}

fn benches(c: &mut Criterion) {
    let loaded = task();
    let request = &loaded.request;
    let planner = TransferPlanner::new(loaded.settings.clone()).unwrap();
    let tracking = TrackedRelease::new(
        request.controller,
        request.pushers,
        request.support.clone(),
        loaded.settings.tracking,
    )
    .unwrap();
    let cand = planner
        .candidate(request, 0.3, ReleaseOrientation::Goal)
        .unwrap()
        .unwrap();
    let prepared = tracking
        .prepare_tracking(&request.part, &cand)
        .unwrap()
        .unwrap();
    let mut mode = RunMode::open_loop(&request.support);
    mode.feedback = request.feedback;
    mode.planner = loaded.settings.planner;
    mode.correct_at = loaded.settings.correct_at;
    mode.mu_prior = loaded.settings.mu_prior;
    assert_eq!(mode.feedback.mode, Feedback::IdentifyTilt);
    let truth = support_of_run(&request.support, 0.1, 3, 0).unwrap();
    let mut group = c.benchmark_group("stage3");
    group.sample_size(10);
    group.bench_function("one prepared run, identify + tilt", |b| {
        b.iter(|| {
            black_box(
                execute_with(&request.part, &cand, &prepared, &mode, &truth, 1, false).unwrap(),
            )
        })
    });
    let mut open = mode;
    open.feedback.mode = Feedback::Identify;
    group.bench_function("one prepared run, identify + correct", |b| {
        b.iter(|| {
            black_box(
                execute_with(&request.part, &cand, &prepared, &open, &truth, 1, false).unwrap(),
            )
        })
    });
    group.bench_function("100 Monte Carlo runs, identify + tilt", |b| {
        b.iter(|| {
            black_box(
                monte_carlo_with(&request.part, &cand, &prepared, &mode, 0.1, 100, 1).unwrap(),
            )
        })
    });
    group.bench_function("graspless run of the example task", |b| {
        b.iter(|| {
            let loaded = task();
            black_box(
                TransferPlanner::new(loaded.settings)
                    .unwrap()
                    .plan(&loaded.request)
                    .unwrap(),
            )
        })
    });
    group.finish();
    let mut full = c.benchmark_group("stage3-1000");
    full.sample_size(10);
    full.measurement_time(std::time::Duration::from_secs(90));
    full.bench_function("1000 Monte Carlo runs, identify + tilt", |b| {
        b.iter(|| {
            black_box(
                monte_carlo_with(&request.part, &cand, &prepared, &mode, 0.1, 1000, 7).unwrap(),
            )
        })
    });
    full.finish();
}

criterion_group!(stage3, benches);
criterion_main!(stage3);
