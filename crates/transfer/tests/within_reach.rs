//! Goals within the pushers' reach (issue 15): the nearest releases leave a slide of a
//! fraction of a millimetre, whose start-orientation candidate is a near-pure spin release;
//! the planner refuses it by the acceleration stage's ceiling and releases at the goal's
//! orientation instead, reaching the goal with a bounded acceleration stage.

use graspless_core_types::Pose2;
use graspless_thesis_data::data_path;
use graspless_transfer::{
    CandidateStatus, MonteCarloRequest, Refusal, ReleaseOrientation, TransferPlanner,
    TransferStatus, TransferTask, MAX_ACCELERATION_TIME,
};

/// The example task (rectangle, reach 0.3 m) with a goal `goal` and no Monte Carlo.
fn task(goal: Pose2) -> graspless_transfer::LoadedTask {
    let mut l = TransferTask::load(data_path("tasks/rectangle_transfer.json")).unwrap();
    l.request.goal = goal;
    l.request.monte_carlo = None;
    l
}

#[test]
fn a_goal_within_the_reach_is_reached_by_a_bounded_acceleration() {
    // 0.237 m from the start, inside the 0.3 m reach, a turn of −1.84 rad (issue 15: once
    // 387 s of simulated tracking).
    let goal = Pose2::new(0.21, 0.11, -1.84);
    let l = task(goal);
    let planner = TransferPlanner::new(l.settings.clone()).unwrap();
    let out = planner.plan(&l.request).unwrap();
    assert_eq!(out.status, TransferStatus::Reached, "{:?}", out.nominal);
    // Judged by the nominal run's forward-simulated slide: 1 mm and 0.01 rad (the transfer's
    // stated tolerances, as literals).
    assert!(out.nominal.final_pose.distance(&goal) < 1e-3);
    assert!((out.nominal.final_pose.theta - goal.theta).abs() < 1e-2);
    // The pushers do the turn: the release is at the goal's orientation.
    assert_eq!(out.chosen.orientation, ReleaseOrientation::Goal);
    assert_eq!(out.chosen.release_pose.theta, goal.theta);
    // Bounded work: the acceleration stage lasts at most the ceiling (at 200 Hz, 2 000
    // ticks); the spin release lasted 387 s.
    let t = out.chosen.trajectory.duration;
    assert!(t > 0.0 && t <= MAX_ACCELERATION_TIME, "{t}");
    // The start-orientation release at the same distance is the near-pure spin, refused by
    // the ceiling (its shortest grid duration, 20 s, is twice the ceiling: no borderline).
    let d = out.chosen.distance;
    match planner
        .candidate(&l.request, d, ReleaseOrientation::Start)
        .unwrap()
    {
        Err(Refusal::AccelerationTooLong { shortest, ceiling }) => {
            assert_eq!(ceiling, MAX_ACCELERATION_TIME);
            assert!(shortest > 2.0 * ceiling, "{shortest}");
        }
        other => panic!("expected the acceleration ceiling's refusal, got {other:?}"),
    }
    // The goal's orientation was planned first at that distance: the spin release was not
    // even planned (without a Monte Carlo the first feasible option is the choice).
    let spin = out
        .candidates
        .iter()
        .find(|c| c.distance == d && c.orientation == ReleaseOrientation::Start)
        .expect("the start-orientation option at the chosen distance");
    assert_eq!(spin.status, CandidateStatus::Unplanned, "{spin:?}");
    // Each release option once: the fractions beyond the goal all release at 0.999 of the way.
    let mut seen = Vec::new();
    for c in &out.candidates {
        assert!(!seen.contains(&(c.distance, c.orientation)), "{c:?}");
        seen.push((c.distance, c.orientation));
    }
}

#[test]
fn with_a_monte_carlo_every_candidate_within_the_reach_is_bounded() {
    let goal = Pose2::new(0.21, 0.11, -1.84);
    let mut l = task(goal);
    l.request.monte_carlo = Some(MonteCarloRequest {
        friction_error: 0.1,
        runs: 2,
        seed: 7,
    });
    let out = TransferPlanner::new(l.settings.clone())
        .unwrap()
        .plan(&l.request)
        .unwrap();
    assert_eq!(out.status, TransferStatus::Reached);
    assert!(out.chosen.trajectory.duration <= MAX_ACCELERATION_TIME);
    // Every candidate was planned; the spin releases are refused by the ceiling.
    assert!(out
        .candidates
        .iter()
        .all(|c| c.status != CandidateStatus::Unplanned));
    assert!(out
        .candidates
        .iter()
        .any(|c| matches!(c.refused, Some(Refusal::AccelerationTooLong { .. }))));
}
