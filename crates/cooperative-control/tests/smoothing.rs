//! The force-change penalty `½ w ‖u − u_prev‖²` (§6.4: tick-by-tick optimisation makes the
//! forces jump) on the thesis scenarios: what it smooths and what it costs.

use graspless_cooperative_control::{ClosedLoopRun, ClosedLoopStatus, Scenario};

fn run(name: &str, smoothing: f64, duration: f64) -> ClosedLoopRun {
    let mut s = Scenario::thesis(name, None).unwrap();
    s.settings.duration = duration;
    s.distribution.smoothing = smoothing;
    s.build().unwrap().run().unwrap()
}

/// ch6-three-agent (H∞, γ = 0.1, min-max LP (6.32), 5 kHz, 10 % disturbance, start at rest
/// 1.1 m off the circle), 3 s, smoothing w = 0 against w = 0.01 N⁻¹. Measured:
///
/// - largest tick-to-tick change |u_k − u_{k−1}|: 727.0 N → 301.7 N (−58 %); both in the first
///   ticks, where the required wrench itself changes by up to 506 (N, N·m) per tick; after 0.5 s
///   it is 0.24 N either way. The mean change rises, 0.334 → 0.389 N per tick: the jump is
///   spread over more ticks;
/// - tracking: unchanged (∫|e|²dt = 0.27863 m²·s, final error 1.318 mm, poses equal to 1e-15 m):
///   the wrench equality (5.7) is hard, so the plant receives the same wrench either way;
/// - the price is internal force: the agents keep squeezing the part while the penalty lets
///   the forces decay, up to 1296 N of normal force where the min-max optimum is 188 N
///   (+1109 N), for 12 ms. (w = 0.001: jump −16 %, excess 69 N for 1.6 ms; w = 0.1: jump −59 %,
///   excess up to 1485 N for 0.12 s.)
#[test]
fn smoothing_the_min_max_lp_cuts_the_jumps_not_the_tracking() {
    let plain = run("ch6-three-agent", 0.0, 3.0);
    let smooth = run("ch6-three-agent", 0.01, 3.0);
    assert!(
        smooth.max_force_change < 0.5 * plain.max_force_change,
        "largest jump {} N smoothed vs {} N plain",
        smooth.max_force_change,
        plain.max_force_change
    );
    // Tracking: the same wrench every tick, so the same run.
    for r in [&plain, &smooth] {
        assert_eq!(r.status, ClosedLoopStatus::Tracked);
        assert!(r.max_wrench_violation < 1e-6, "{}", r.max_wrench_violation);
    }
    assert!(
        (smooth.tracking_cost - plain.tracking_cost).abs() <= 1e-6 * plain.tracking_cost,
        "tracking cost {} smoothed vs {} plain",
        smooth.tracking_cost,
        plain.tracking_cost
    );
    assert!(
        (smooth.final_position_error - plain.final_position_error).abs() <= 1e-6,
        "final error {} smoothed vs {} plain",
        smooth.final_position_error,
        plain.final_position_error
    );
    // The cost: a transient of internal (squeezing) force above the min-max optimum, gone
    // after 0.1 s.
    let excess = |after: f64| {
        plain
            .samples
            .iter()
            .zip(&smooth.samples)
            .filter(|(p, _)| p.t >= after)
            .map(|(p, s)| s.forces.max_normal - p.forces.max_normal)
            .fold(f64::NEG_INFINITY, f64::max)
    };
    assert!(excess(0.0) > 100.0, "excess normal force {} N", excess(0.0));
    assert!(excess(0.1) < 1.0, "excess after 0.1 s {} N", excess(0.1));
}

/// ch5-three-agent (backstepping, QP (5.20) with Q = I), 3 s, w = 0 against w = 1: no effect
/// (largest jump 6.393 N, mean 0.0086 N per tick, either way). With the cones inactive the
/// smoothed optimum is `W⁺ w + w/(1+w) (I − W⁺W) u_prev`, and the previous optimum lies in the
/// range of Wᵀ, so the second term vanishes; the largest jump is the friction compensation
/// switching on as the part breaks away from rest, which no distribution can spread.
#[test]
fn smoothing_the_identity_qp_changes_nothing() {
    let plain = run("ch5-three-agent", 0.0, 3.0);
    let smooth = run("ch5-three-agent", 1.0, 3.0);
    assert!(plain.max_force_change > 1.0, "{}", plain.max_force_change);
    assert!(
        (smooth.max_force_change - plain.max_force_change).abs() <= 1e-6 * plain.max_force_change,
        "{} vs {}",
        smooth.max_force_change,
        plain.max_force_change
    );
    assert!(
        (smooth.mean_force_change - plain.mean_force_change).abs()
            <= 1e-6 * plain.mean_force_change,
        "{} vs {}",
        smooth.mean_force_change,
        plain.mean_force_change
    );
}
