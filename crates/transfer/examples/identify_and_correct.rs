//! Issue 17, parts 1–2 measured: the example task's transfer under ±10 % support-friction
//! error, open loop against identify + correct (μ identified while pushing from the seeded
//! force sensors and camera, the release re-planned on it at 75 % of the push), for the
//! stated sensor noise and two quieter force sensors.
//!
//! `cargo run --release -p graspless-transfer --example identify_and_correct -- [RUNS]`
//! (default 10 runs; the report's table used 200).

use graspless_core_types::noise::ReadingNoise;
use graspless_transfer::sensors::SensorSettings;
use graspless_transfer::{
    monte_carlo_with, Feedback, FeedbackRequest, MonteCarlo, RunMode, TrackedRelease,
    TransferPlanner, TransferTask,
};

fn row(name: &str, m: &MonteCarlo) {
    let sigma: Vec<f64> = m
        .samples
        .iter()
        .filter_map(|s| s.identification.as_ref().map(|i| i.sigma))
        .collect();
    let z: Vec<f64> = m
        .samples
        .iter()
        .filter_map(|s| {
            s.identification
                .as_ref()
                .map(|i| (i.mu - s.friction) / i.sigma)
        })
        .collect();
    let id = if z.is_empty() {
        String::new()
    } else {
        let worst = z.iter().fold(0.0f64, |a, b| a.max(b.abs()));
        let within = z.iter().filter(|z| z.abs() <= 3.0).count();
        let mean_sigma = sigma.iter().sum::<f64>() / sigma.len() as f64;
        format!(
            "  μ̂: mean σ {mean_sigma:.5}, within 3σ {within}/{}, worst |μ̂ − μ|/σ {worst:.2}",
            z.len()
        )
    };
    println!(
        "{name:34} position median {:6.2} p95 {:6.2} max {:6.2} mm | orientation median {:.4} p95 {:.4} max {:.4} rad | within {:5.1} %{id}",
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
        "/../../docs/data/tasks/rectangle_transfer.json"
    );
    let mut loaded = TransferTask::load(path)?;
    loaded.request.monte_carlo = None;
    let r = &loaded.request;
    let out = TransferPlanner::new(loaded.settings.clone())?.plan(r)?;
    let stage = TrackedRelease::new(
        r.controller,
        r.pushers,
        r.support.clone(),
        loaded.settings.tracking,
    )?;
    let prepared = stage
        .prepare_tracking(&r.part, &out.chosen)?
        .map_err(|e| format!("the chosen release is refused: {e}"))?;
    println!(
        "release at {:.3} m ({:?} orientation); {runs} runs, μ uniform in ±10 % of {}",
        out.chosen.distance,
        out.chosen.orientation,
        r.support.mu()
    );
    let mut mode = RunMode {
        feedback: FeedbackRequest::default(),
        planner: loaded.settings.planner,
        correct_at: loaded.settings.correct_at,
        mu_prior: loaded.settings.mu_prior,
        nominal: &r.support,
        correct_before_tilt: false,
    };
    let mc =
        |mode: &RunMode<'_>| monte_carlo_with(&r.part, &out.chosen, &prepared, mode, 0.1, runs, 7);
    row("open loop", &mc(&mode)?);
    let stated = SensorSettings::default();
    for (name, absolute) in [
        ("identify+correct (2 % + 0.05 N)", 0.05),
        ("identify+correct (2 % + 0.005 N)", 0.005),
        ("identify+correct (2 % + 0 N)", 0.0),
    ] {
        mode.feedback = FeedbackRequest {
            mode: Feedback::Identify,
            sensors: SensorSettings {
                force_noise: ReadingNoise {
                    relative: stated.force_noise.relative,
                    absolute,
                },
                ..stated
            },
            ..Default::default()
        };
        row(name, &mc(&mode)?);
    }
    mode.feedback.sensors = SensorSettings::ideal();
    row("identify+correct (noise-free)", &mc(&mode)?);
    Ok(())
}
