//! A time-optimal two-mode stable-push plan (thesis §2.4):
//! `cargo run -p graspless-quasistatic-push --example stable_push`.

use graspless_core_types::Pose2;
use graspless_quasistatic_push::stable_push::{plan, Family, PushPrimitives, StablePushError};
use std::f64::consts::PI;

fn main() -> Result<(), StablePushError> {
    // §2.4, first example: from the origin to (5, 0, 3π/2) with r = ω = v = 1.
    let goal = Pose2::new(5.0, 0.0, 1.5 * PI);
    let p = plan(&Pose2::IDENTITY, &goal, &PushPrimitives::UNIT)?;
    println!(
        "to {goal:?}: optimal {} in {:.3} s",
        p.sequence, p.total_time
    );
    for s in p.segments() {
        println!(
            "  {} for {:.4} s (turn {:.4} rad)",
            s.motion, s.duration, s.rotation
        );
    }
    if let Some(rpr) = p.candidate(Family::Rpr) {
        println!("  (the RPR candidate takes {:.3} s)", rpr.total_time);
    }

    // A robot with r = 0.15 m, ω = 2 rad/s, v = 0.1 m/s, from a general start.
    let prims = PushPrimitives::new(0.15, 2.0, 0.1)?;
    let start = Pose2::new(1.0, -0.5, 0.3);
    let goal = Pose2::new(0.2, 0.4, -2.0);
    let q = plan(&start, &goal, &prims)?;
    println!(
        "from {start:?} to {goal:?}: {} in {:.3} s, goal error {:.1e} m",
        q.sequence, q.total_time, q.goal_error.position
    );
    let mid = q.pose_at(q.total_time / 2.0);
    println!("  half way: ({:.3}, {:.3}, {:.3})", mid.x, mid.y, mid.theta);

    // Bad input is a typed error.
    println!(
        "r = −1: {}",
        PushPrimitives::new(-1.0, 1.0, 1.0).unwrap_err()
    );
    Ok(())
}
