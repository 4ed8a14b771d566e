//! Issue 17, stage 3 measured: the example task with a second platform
//! (`docs/data/tasks/rectangle_two_platforms.json`) under ±10 % friction error on each
//! platform independently, sensor noise on: open loop, identify + correct, identify + tilt,
//! each on the release its own screening chooses; then identify + tilt on the best release
//! at the start's orientation (the slide does the turn), whose orientation the tilt cannot
//! fix (see `graspless_transfer::stage3`).
//!
//! `cargo run --release -p graspless-transfer --example stage3 -- [RUNS] [--max-tilt-accel A]
//! [--only-tilt]` (default 10 runs, the table used 1000; `--max-tilt-accel` the
//! actuators' acceleration limit in rad/s² instead of the task's; `--only-tilt`, or the
//! environment variable `STAGE3_ONLY_TILT`, only the identify + tilt rows). The tilt rows
//! also say what happened after the stop: the runs whose part restarted while the platform
//! levelled, and how far it moved.

use graspless_transfer::{
    monte_carlo_with, Feedback, MonteCarlo, MonteCarloRequest, ReleaseOrientation, RunMode,
    TrackedRelease, TransferCandidate, TransferPlanner, TransferTask,
};
use std::time::Instant;

/// The release corrections' slides (the re-plan on the identified μ), if any were made.
fn correction_slides(m: &MonteCarlo) {
    let mut slides: Vec<usize> = m
        .samples
        .iter()
        .filter_map(|s| s.correction.map(|c| c.simulations))
        .collect();
    if slides.is_empty() {
        return;
    }
    slides.sort_unstable();
    let mean = slides.iter().sum::<usize>() as f64 / slides.len() as f64;
    println!(
        "{:16} corrections: {} re-plans, slides mean {mean:.2}, median {}, max {}",
        "",
        slides.len(),
        slides[slides.len() / 2],
        slides[slides.len() - 1],
    );
}

/// After the stop (stage 3): how many runs restarted, how often, and how far the part moved.
fn after_stop(m: &MonteCarlo) {
    let runs: Vec<_> = m.samples.iter().filter_map(|s| s.stage3.as_ref()).collect();
    if runs.is_empty() {
        return;
    }
    let restarted = runs.iter().filter(|r| r.restarts > 0).count();
    let restarts: usize = runs.iter().map(|r| r.restarts).sum();
    let creep = runs.iter().map(|r| r.creep).fold(0.0f64, f64::max);
    let mut accel: Vec<f64> = runs.iter().map(|r| r.level_accel).collect();
    accel.sort_by(f64::total_cmp);
    println!(
        "{:16} after the stop: {restarted} of {} runs restarted ({restarts} restarts), largest move {:.4} mm; leveling acceleration median {:.2} rad/s² (min {:.2})",
        "",
        runs.len(),
        1e3 * creep,
        accel[accel.len() / 2],
        accel[0],
    );
}

fn row(name: &str, c: &TransferCandidate, m: &MonteCarlo, seconds: f64) {
    println!(
        "{name:16} release {:.3} m {:5} | position median {:6.3} p95 {:6.3} max {:6.3} mm | orientation median {:.4} p95 {:.4} max {:.4} rad | within 1 mm and 0.01 rad {:5.1} % | {seconds:.1} s wall",
        c.distance,
        format!("{:?}", c.orientation),
        1e3 * m.position_error.median,
        1e3 * m.position_error.p95,
        1e3 * m.position_error.max,
        m.orientation_error.median,
        m.orientation_error.p95,
        m.orientation_error.max,
        100.0 * m.share_within,
    );
}

fn main() -> Result<(), Box<dyn std::error::Error>> {
    let mut runs = 10usize;
    let mut accel: Option<f64> = None;
    let mut only_tilt = std::env::var_os("STAGE3_ONLY_TILT").is_some();
    let mut args = std::env::args().skip(1);
    while let Some(a) = args.next() {
        match a.as_str() {
            "--max-tilt-accel" => {
                accel = Some(
                    args.next()
                        .ok_or("--max-tilt-accel needs a value")?
                        .parse()?,
                )
            }
            "--only-tilt" => only_tilt = true,
            n => runs = n.parse()?,
        }
    }
    let path = concat!(
        env!("CARGO_MANIFEST_DIR"),
        "/../../docs/data/tasks/rectangle_two_platforms.json"
    );
    let loaded = TransferTask::load(path)?;
    let planner = TransferPlanner::new(loaded.settings.clone())?;
    let mut base = loaded.request.clone();
    if let Some(a) = accel {
        base.feedback.tilt.limits.max_tilt_accel = a;
        base.feedback.tilt.limits.validate()?;
    }
    let base = &base;
    let stage = TrackedRelease::new(
        base.controller,
        base.pushers,
        base.support.clone(),
        loaded.settings.tracking,
    )?;
    println!(
        "{runs} runs, seed 7, μ₁ = {} and μ₂ = {} each uniform in ±10 %, actuators {:.1} rad/s²",
        base.support.mu(),
        base.support.second_platform().map_or(f64::NAN, |s| s.mu()),
        base.feedback.tilt.limits.max_tilt_accel,
    );
    for feedback in [Feedback::None, Feedback::Identify, Feedback::IdentifyTilt] {
        if only_tilt && feedback != Feedback::IdentifyTilt {
            continue;
        }
        let mut r = base.clone();
        r.feedback.mode = feedback;
        // The screening (corners of the friction box) chooses the release; one run of
        // Monte Carlo in the plan, the table's below.
        r.monte_carlo = Some(MonteCarloRequest {
            friction_error: 0.1,
            runs: 1,
            seed: 7,
        });
        let out = planner.plan(&r)?;
        let mode = RunMode {
            feedback: r.feedback,
            planner: loaded.settings.planner,
            correct_at: loaded.settings.correct_at,
            mu_prior: loaded.settings.mu_prior,
            nominal: &r.support,
            correct_before_tilt: false,
        };
        let show = |name: &str,
                    c: &TransferCandidate,
                    mode: &RunMode<'_>|
         -> Result<(), Box<dyn std::error::Error>> {
            let prepared = stage
                .prepare_tracking(&r.part, c)?
                .map_err(|e| format!("refused: {e}"))?;
            let t = Instant::now();
            let m = monte_carlo_with(&r.part, c, &prepared, mode, 0.1, runs, 7)?;
            row(name, c, &m, t.elapsed().as_secs_f64());
            after_stop(&m);
            correction_slides(&m);
            Ok(())
        };
        show(feedback.name(), &out.chosen, &mode)?;
        if feedback == Feedback::IdentifyTilt {
            // The release corrected too before stage 3.
            let corrected = RunMode {
                correct_before_tilt: true,
                ..mode
            };
            show("+correct+tilt", &out.chosen, &corrected)?;
        }
        if feedback == Feedback::IdentifyTilt && !only_tilt {
            // The best release at the start's orientation by the same screening.
            let best_start = out
                .candidates
                .iter()
                .filter(|c| c.orientation == ReleaseOrientation::Start)
                .filter_map(|c| c.worst_case.map(|w| (c.distance, w)))
                .min_by(|a, b| {
                    let s = |w: &graspless_transfer::planner::WorstCase| {
                        (w.position_error / 1e-3).max(w.orientation_error / 1e-2)
                    };
                    s(&a.1).total_cmp(&s(&b.1))
                });
            if let Some((d, _)) = best_start {
                if let Ok(c) = planner.candidate(&r, d, ReleaseOrientation::Start)? {
                    show("tilt, start ori.", &c, &mode)?;
                }
            }
        }
    }
    Ok(())
}
