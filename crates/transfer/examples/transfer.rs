//! The example task of `docs/data/tasks/` planned and run: the release choice, the tracked
//! acceleration stage and the slide, nominally and under ±10 % support-friction error.
//!
//! `cargo run -p graspless-transfer --example transfer`

use graspless_transfer::{MonteCarloRequest, TransferPlanner, TransferStatus, TransferTask};

fn main() -> Result<(), Box<dyn std::error::Error>> {
    let path = concat!(
        env!("CARGO_MANIFEST_DIR"),
        "/../../docs/data/tasks/rectangle_transfer.json"
    );
    let mut loaded = TransferTask::load(path)?;
    loaded.request.monte_carlo = Some(MonteCarloRequest {
        friction_error: 0.1,
        runs: 20,
        seed: 7,
    });
    let out = TransferPlanner::new(loaded.settings.clone())?.plan(&loaded.request)?;
    let c = &out.chosen;
    println!(
        "release at {:.3} m ({:?} orientation), velocity ({:.3}, {:.3}) m/s, {:.3} rad/s",
        c.distance,
        c.orientation,
        c.release_velocity().vx,
        c.release_velocity().vy,
        c.release_velocity().omega
    );
    println!(
        "nominal: stops {:.3e} m and {:.3e} rad from the goal; largest pusher force {:.3} N",
        out.nominal.position_error,
        out.nominal.orientation_error,
        out.nominal.delivered.peak_force.unwrap_or(0.0)
    );
    assert_eq!(out.status, TransferStatus::Reached);
    if let Some(m) = &out.monte_carlo {
        println!(
            "±10 % friction, {} runs: position error median {:.1} mm, p95 {:.1} mm",
            m.runs,
            1e3 * m.position_error.median,
            1e3 * m.position_error.p95
        );
    }
    Ok(())
}
