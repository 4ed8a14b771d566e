//! Issue 17, stage 3 measured: the example task with a second platform
//! (`docs/data/tasks/rectangle_two_platforms.json`) under ±10 % friction error on each
//! platform independently, sensor noise on: open loop, identify + correct, identify + tilt,
//! each on the release its own screening chooses; then identify + tilt on the best release
//! at the start's orientation (the slide does the turn), whose orientation the tilt cannot
//! fix (see `graspless_transfer::stage3`).
//!
//! `cargo run --release -p graspless-transfer --example stage3 -- [RUNS]` (default 10 runs;
//! the table used 1000).

use graspless_transfer::{
    monte_carlo_with, Feedback, MonteCarlo, MonteCarloRequest, ReleaseOrientation, RunMode,
    TrackedRelease, TransferCandidate, TransferPlanner, TransferTask,
};
use std::time::Instant;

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
    let runs: usize = std::env::args().nth(1).map_or(Ok(10), |a| a.parse())?;
    let path = concat!(
        env!("CARGO_MANIFEST_DIR"),
        "/../../docs/data/tasks/rectangle_two_platforms.json"
    );
    let loaded = TransferTask::load(path)?;
    let planner = TransferPlanner::new(loaded.settings.clone())?;
    let base = &loaded.request;
    let stage = TrackedRelease::new(
        base.controller,
        base.pushers,
        base.support.clone(),
        loaded.settings.tracking,
    )?;
    println!(
        "{runs} runs, seed 7, μ₁ = {} and μ₂ = {} each uniform in ±10 %",
        base.support.mu(),
        base.support.second_platform().map_or(f64::NAN, |s| s.mu())
    );
    let only_tilt = std::env::var_os("STAGE3_ONLY_TILT").is_some();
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
