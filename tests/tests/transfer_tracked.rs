//! The whole transfer of Fig. 1.2 through the tracking stage (issue 11): pushers track the
//! acceleration trajectory on the pushed-body plant, release, the part slides on the true
//! support. Nominally it stops within 1 mm and 0.01 rad of the goal — checked again by the
//! independent reference slider of `graspless_tests::reference` from the state the tracking
//! delivered, whose stop must agree with our final pose to the reference's accuracy — and
//! under ±10 % support-friction error the Monte Carlo runs through the same stage. The
//! tracked stage itself is judged tick by tick by the pushed-motion reference of
//! `graspless_tests::pushed_reference`.
//!
//! Pass/fail tolerances are literals stated here, not the crate's constants.

use graspless_core_types::Pose2;
use graspless_geometry::{Part, SupportModel};
use graspless_tests::pushed_reference::{recorded_ticks, PushedReferee};
use graspless_tests::reference::ReferenceSlider;
use graspless_transfer::{
    execute, monte_carlo, CandidateStatus, ControllerChoice, LoadedTask, MonteCarloRequest,
    PreparedTracking, Pushers, Refusal, ReleaseOrientation, TrackedRelease, TransferCandidate,
    TransferError, TransferPlanner, TransferRun, TransferStatus, TransferTask,
};

/// The transfer's acceptance (issue 11, Fig. 1.2): the part stops within 1 mm of the goal.
const POSITION_TOLERANCE: f64 = 1e-3;
/// ... and within 0.01 rad of its orientation.
const ORIENTATION_TOLERANCE: f64 = 1e-2;

/// The example task, nominal (its Monte Carlo dropped; the tests that want one set it).
fn example() -> LoadedTask {
    let mut l = TransferTask::load(concat!(
        env!("CARGO_MANIFEST_DIR"),
        "/../docs/data/tasks/rectangle_transfer.json"
    ))
    .unwrap();
    l.request.monte_carlo = None;
    l
}

fn planner(l: &LoadedTask) -> TransferPlanner {
    TransferPlanner::new(l.settings.clone()).unwrap()
}

fn stage(l: &LoadedTask) -> TrackedRelease {
    TrackedRelease::new(
        l.request.controller,
        l.request.pushers,
        l.request.support.clone(),
        Default::default(),
    )
    .unwrap()
}

/// The release at 0.3 of the reach, goal orientation, prepared for tracking.
fn prepared_release(l: &LoadedTask) -> (TransferCandidate, PreparedTracking) {
    let c = planner(l)
        .candidate(&l.request, 0.3, ReleaseOrientation::Goal)
        .unwrap()
        .unwrap();
    let prepared = stage(l)
        .prepare_tracking(&l.request.part, &c)
        .unwrap()
        .unwrap();
    (c, prepared)
}

/// The reference slider's tolerance against ours (see `sliding_reference.rs`): 0.1 mm per
/// metre travelled (at least 0.1 mm) plus 3e-4 R per radian turned; 1 mrad per radian.
pub(crate) fn reference_tolerance(radius: f64, start: &Pose2, end: &Pose2) -> (f64, f64) {
    let travel = (end.position() - start.position()).norm();
    let turn = (end.theta - start.theta).abs();
    (
        1e-4 * travel.max(1.0) + 3e-4 * radius * turn,
        1e-3 * turn.max(1.0),
    )
}

#[test]
fn nominal_transfer_reaches_the_goal_checked_by_the_reference_slider() {
    let l = example();
    let p = planner(&l);
    let (start, goal) = (l.request.start, l.request.goal);
    let out = p.plan(&l.request).unwrap();
    assert_eq!(out.status, TransferStatus::Reached, "{:?}", out.nominal);
    // Without Monte Carlo: the shortest slide no option before it refused, every option
    // (four fractions of the reach, two orientations) listed once, the thesis's choice
    // (earliest release, start orientation) named.
    assert_eq!(out.candidates.len(), 2 * l.settings.release_fractions.len());
    let distances: Vec<f64> = out.candidates.iter().map(|c| c.distance).collect();
    let farthest = distances.iter().copied().fold(0.0, f64::max);
    let refused_farther = out
        .candidates
        .iter()
        .filter(|c| c.status == CandidateStatus::Refused && c.distance > out.chosen.distance)
        .count();
    assert!(out.chosen.distance == farthest || refused_farther > 0);
    assert!(out
        .candidates
        .iter()
        .all(|c| (c.status == CandidateStatus::Refused) == c.refused.is_some()));
    let thesis = out.thesis.as_ref().expect("the thesis's choice is planned");
    assert_eq!(thesis.orientation, ReleaseOrientation::Start);
    assert_eq!(
        thesis.distance,
        distances.iter().copied().fold(f64::INFINITY, f64::min)
    );
    let _ = start;
    assert!(out.nominal.position_error <= POSITION_TOLERANCE);
    assert!(out.nominal.orientation_error <= ORIENTATION_TOLERANCE);
    let d = &out.nominal.delivered;
    // The pushers really pushed, within their limit, and did not hand over the plan exactly.
    let peak = d.peak_force.unwrap();
    assert!(peak > 0.0 && peak <= l.request.pushers.max_force * (1.0 + 1e-9));
    assert!(d.pose != out.chosen.release_pose);
    // Independent slide from the delivered state: the reference slider shares no code with
    // the ch. 4 simulator.
    let reference = ReferenceSlider::new(
        &l.request.part,
        l.request.support.mu(),
        l.request.support.gravity(),
    );
    assert!(reference.cloud().converged);
    let r = reference.simulate(&d.pose, &d.velocity).final_pose;
    let (tp, ta) = reference_tolerance(l.request.part.radius(), &d.pose, &r);
    let pe = (r.position() - goal.position()).norm();
    let oe = (r.theta - goal.theta).abs();
    eprintln!(
        "nominal: ours {:.3e} m {:.3e} rad; reference {pe:.3e} m {oe:.3e} rad; peak {peak:.3} N",
        out.nominal.position_error, out.nominal.orientation_error
    );
    assert!(pe <= POSITION_TOLERANCE + tp, "reference: {pe} m");
    assert!(oe <= ORIENTATION_TOLERANCE + ta, "reference: {oe} rad");
    // The reference's stop is our final pose, to the reference's accuracy.
    assert_agrees_with_reference(&l.request.part, &l.request.support, &out.nominal);
}

/// The reference slider's stop from the state `run` delivered agrees with `run`'s final
/// pose within the reference's stated accuracy ([`reference_tolerance`]); returns the
/// mismatches `(m, rad)`.
pub(crate) fn assert_agrees_with_reference(
    part: &Part,
    support: &SupportModel,
    run: &TransferRun,
) -> (f64, f64) {
    let reference = ReferenceSlider::new(part, run.friction, support.gravity());
    assert!(reference.cloud().converged);
    let d = &run.delivered;
    let r = reference.simulate(&d.pose, &d.velocity).final_pose;
    let (tp, ta) = reference_tolerance(part.radius(), &d.pose, &r);
    let dp = (r.position() - run.final_pose.position()).norm();
    let da = (r.theta - run.final_pose.theta).abs();
    eprintln!(
        "reference vs ours (μ {:.4}): {dp:.3e} m (tolerance {tp:.1e}), {da:.3e} rad ({ta:.1e})",
        run.friction
    );
    assert!(dp <= tp && da <= ta, "{dp} m, {da} rad");
    (dp, da)
}

#[test]
fn h_infinity_tracks_the_thesis_release_too() {
    let mut l = example();
    l.request.controller = ControllerChoice::HInfinity;
    let p = planner(&l);
    let st = stage(&l);
    let c = p
        .candidate(&l.request, 0.3, ReleaseOrientation::Goal)
        .unwrap()
        .unwrap();
    let r = &l.request;
    let run = execute(&r.part, &c, &st, &r.support, r.support.mu()).unwrap();
    eprintln!(
        "h-infinity: {:.3e} m {:.3e} rad",
        run.position_error, run.orientation_error
    );
    assert!(run.position_error <= POSITION_TOLERANCE);
    assert!(run.orientation_error <= ORIENTATION_TOLERANCE);
    assert_agrees_with_reference(&r.part, &r.support, &run);
}

#[test]
fn monte_carlo_under_friction_error_runs_through_the_tracking_stage() {
    let mut l = example();
    l.request.monte_carlo = Some(MonteCarloRequest {
        friction_error: 0.1,
        runs: 40,
        seed: 3,
    });
    let p = planner(&l);
    let st = stage(&l);
    let out = p.plan(&l.request).unwrap();
    let ours = out.monte_carlo.as_ref().unwrap();
    let th = out.thesis_monte_carlo.as_ref().unwrap();
    eprintln!(
        "ours ({:.3} m, {:?}): {:?} | thesis ({:.3} m): {:?}",
        out.chosen.distance,
        out.chosen.orientation,
        ours.position_error,
        out.thesis.as_ref().unwrap().distance,
        th.position_error
    );
    // Every run was tracked (a peak force recorded) on its own friction.
    assert!(ours
        .samples
        .iter()
        .all(|s| s.delivered.peak_force.is_some()));
    let mus: Vec<f64> = ours.samples.iter().map(|s| s.friction).collect();
    assert!(mus
        .iter()
        .all(|m| (m / l.request.support.mu() - 1.0).abs() <= 0.1 + 1e-12));
    assert!(mus.windows(2).any(|w| w[0] != w[1]));
    // The runs on the lowest and the highest friction drawn stop where the reference slider
    // stops from what their tracking delivered.
    let by_mu = |a: &&TransferRun, b: &&TransferRun| a.friction.total_cmp(&b.friction);
    for run in [
        ours.samples.iter().min_by(by_mu).unwrap(),
        ours.samples.iter().max_by(by_mu).unwrap(),
    ] {
        assert_agrees_with_reference(&l.request.part, &l.request.support, run);
    }
    // Friction error spreads the final poses; the spread is ordered and ours is not worse.
    let s = ours.position_error;
    assert!(s.median <= s.p95 && s.p95 <= s.max && s.max > POSITION_TOLERANCE);
    assert!(ours.position_error.p95 <= th.position_error.p95);
    // Reproducible: the same seed gives the same runs.
    let r = &l.request;
    let again = monte_carlo(&r.part, &out.chosen, &st, &r.support, 0.1, 40, 3).unwrap();
    assert_eq!(again.samples, ours.samples);
}

#[test]
fn refusals_are_typed() {
    let mut l = example();
    l.request.pushers.max_force = 0.05;
    match planner(&l).plan(&l.request) {
        Err(TransferError::NoFeasibleRelease { refusals }) => {
            assert_eq!(refusals.len(), 2 * l.settings.release_fractions.len());
            assert!(refusals.iter().all(|r| matches!(
                r,
                Refusal::NetForce { .. } | Refusal::NetTorque { .. } | Refusal::PusherForce { .. }
            )));
        }
        other => panic!("expected NoFeasibleRelease, got {other:?}"),
    }
    let one = Pushers {
        count: 1,
        ..l.request.pushers
    };
    assert!(matches!(
        TrackedRelease::new(
            l.request.controller,
            one,
            l.request.support.clone(),
            Default::default()
        ),
        Err(TransferError::Setting { .. })
    ));
}

/// hw-agents turns the tracked stage into the pushers' command stream like any other plan:
/// every recorded tick's normal forces (within the limits), then the release at the end.
#[test]
fn the_tracked_stage_becomes_the_pushers_command_stream() {
    use graspless_hw_agents::pushers::{transfer_stream, ForceLimits, AGENT};
    let l = example();
    let (c, prepared) = prepared_release(&l);
    let r = &l.request;
    let run = prepared.track(&r.support, true).unwrap();
    assert_eq!(run.run.samples.len(), run.run.ticks);
    let limits = ForceLimits {
        max_force: r.pushers.max_force,
        // Fast enough not to bind: the stream then repeats the closed loop's forces.
        max_rate: 1e6,
        tick: 1.0 / run.run.rate,
    };
    let stream = transfer_stream(&run, limits, r.goal).unwrap();
    assert_eq!(stream.agent, AGENT);
    assert_eq!(stream.commands.len(), run.run.ticks + 1);
    for (cmd, s) in stream.commands.iter().zip(&run.run.samples) {
        assert_eq!(cmd.t, s.t);
        for (i, f) in cmd.command.forces.iter().enumerate() {
            let (f_n, _) = s.forces.agent(i);
            // Tracking pushes only, within the limit: the shaping leaves the forces as they were.
            assert!((f - f_n.clamp(0.0, limits.max_force)).abs() < 1e-12);
        }
    }
    let last = stream.commands.last().unwrap();
    assert!((last.t - c.trajectory.duration).abs() < 1e-9);
    assert!(last.command.forces.iter().all(|f| *f == 0.0));
    // A run recorded without its ticks is refused.
    let bare = prepared.track(&r.support, false).unwrap();
    assert!(transfer_stream(&bare, limits, r.goal).is_err());
}

/// The tracked acceleration stage judged tick by tick by the pushed-motion reference (its
/// own cell cloud, friction sum, contact wrenches, stick rule and RK4; see
/// `closed_loop_reference.rs`): on the nominal support and on a truth with 10 % more
/// friction than the law's model, every recorded tick lands within 1 % of what the support
/// friction does in one tick (`μ g h`, `½ μ g h²`); a referee with half the friction fails.
#[test]
fn the_tracked_stage_agrees_with_the_pushed_reference_tick_by_tick() {
    let l = example();
    let (_, prepared) = prepared_release(&l);
    let r = &l.request;
    for factor in [1.0, 1.1] {
        let truth = r.support.with_mu(factor * r.support.mu()).unwrap();
        assert!(truth.pressure().is_none());
        let run = prepared.track(&truth, true).unwrap();
        let referee = PushedReferee::new(&r.part, truth.mu(), truth.gravity(), &run.contacts);
        let mu_g = truth.mu() * truth.gravity();
        let h = 1.0 / run.run.rate;
        // 1 % of the friction's effect on one tick (the tolerance of closed_loop_reference.rs).
        let (tp, tv) = (0.01 * 0.5 * mu_g * h * h, 0.01 * mu_g * h);
        let a = referee.agreement(recorded_ticks(&run.run), r.part.radius());
        eprintln!("tracked stage, μ × {factor}: {a:?}; tolerance {tp:e} m, {tv:e} m/s");
        assert_eq!(a.ticks, run.run.ticks);
        assert!(a.position <= tp && a.velocity <= tv, "{a:?}");
        let bad = referee.with_friction_scaled(0.5);
        let m = bad.agreement(recorded_ticks(&run.run), r.part.radius());
        assert!(m.position > tp && m.velocity > tv, "{m:?}");
    }
}
