//! The two-finger gripper's execution (§3.6) judged by the independent reference
//! quasi-static pusher (`graspless_tests::quasi_static`, no code shared with
//! quasistatic-push): the command stream the agent sends — its finger spacing and every arm
//! waypoint, transits included — is replayed move by move in the reference
//! ([`ReferencePusher::replay_gripper`]: a straight move is a reference push that finds its
//! own contacts, a turning move must provably keep off the part). Not the plan: what the
//! fingers were told to do.
//!
//! - The part's settled pose in the reference agrees with the one the gripper's back end
//!   reports within [`POSITION`] / [`ANGLE`], and with the goal within 1 mm and 0.01 rad
//!   (the fence's bar) plus that agreement.
//! - Only push moves move the part (by more than [`STILL`]); no turning transit may touch it.
//! - Mutations fail: the fingers' spacing 10 % wider, one push dropped from the stream, a
//!   detour's back-off dropped (the transit then cuts through the part), a turning transit
//!   that runs 0.2 mm inside the part's edge, and one that cuts a corner 70 µm deep between
//!   two of the back end's sweep samples (which the back end now flags too).

use graspless_core_types::{angle::wrap_pi, Pose2};
use graspless_geometry::{FingerSpacing, Part, SupportModel};
use graspless_hw_agents::backend::{Backend, CommandStream, Timed};
use graspless_hw_agents::gripper::{
    GripperAgent, GripperArm, GripperCommand, GripperRun, GripperSimulator, Phase,
};
use graspless_hw_agents::AgentError;
use graspless_quasistatic_push::virtual_fence::{
    FencePlanner, FenceRequest, FenceSettings, FenceStatus,
};
use graspless_tests::quasi_static::{
    Fingers, GripperReplay, Pressure, PusherSettings, ReferencePusher, ReplayedMove,
};
use nalgebra::Vector2;
use proptest::prelude::*;

/// Agreement of the reference's settled pose with the back end's (m): about 70 times the worst
/// seen on these polygon plans (1.5e-7 m; the crate referee's integration error, which the
/// pushes of a plan do not add up because each ends at rest against both fingers), ten times
/// below `fence_reference.rs`'s push-by-push bar.
const POSITION: f64 = 1e-5;
/// ... and in orientation (rad): ten times the worst seen (9.4e-6 rad).
const ANGLE: f64 = 1e-4;
/// The goal (the fence's bar).
const GOAL_POSITION: f64 = 1e-3;
/// ... in orientation (rad).
const GOAL_ANGLE: f64 = 1e-2;
/// A move other than a push may move the part by at most this (m; angle as R Δθ): the
/// reference's touch band is 1e-7 of the part's size.
const STILL: f64 = 1e-6;

const MU: f64 = 0.3;
const G: f64 = 9.8;

fn triangle() -> Part {
    Part::polygon(&[[0.0, 0.0], [0.05, 0.0], [0.0, 0.1]], 1.0).unwrap()
}

fn home() -> Pose2 {
    Pose2::new(0.0, -0.2, 0.0)
}

fn planner(part: Part, spacing: Option<FingerSpacing>) -> FencePlanner {
    let settings = FenceSettings {
        spacing,
        ..FenceSettings::default()
    };
    FencePlanner::new(part, SupportModel::new(MU, G).unwrap(), settings).unwrap()
}

/// The stream as data: the spacing, and each move's phase and waypoint (the first places
/// the gripper).
fn waypoints(stream: &CommandStream<GripperCommand>) -> (Vector2<f64>, Vec<(Phase, Pose2)>) {
    let mut spacing = None;
    let mut moves = Vec::new();
    for c in &stream.commands {
        match c.command {
            GripperCommand::Spacing { x_a2, y_a2 } => spacing = Some(Vector2::new(x_a2, y_a2)),
            GripperCommand::Move { phase, pose } => moves.push((phase, pose)),
        }
    }
    (spacing.expect("a spacing command"), moves)
}

/// The reference with the planner's fingers (radius, friction) and the weight's pressure.
fn reference(p: &FencePlanner, arm: &GripperArm) -> ReferencePusher {
    let set = p.settings().referee;
    assert_eq!(set.finger_radius, arm.finger_radius);
    ReferencePusher::new(
        p.part(),
        MU,
        G,
        Fingers {
            radius: set.finger_radius,
            friction: set.finger_friction,
        },
        Pressure::Weight,
        PusherSettings::default(),
    )
    .unwrap()
}

struct Executed {
    stream: CommandStream<GripperCommand>,
    run: GripperRun,
}

fn execute(p: &FencePlanner, goal: Pose2, arm: GripperArm) -> Executed {
    try_execute(p, goal, arm).unwrap()
}

/// The plan for `goal` from the identity, its stream and the back end's run (the planner's
/// and the agent's refusals as errors).
fn try_execute(p: &FencePlanner, goal: Pose2, arm: GripperArm) -> Result<Executed, AgentError> {
    let plan = p.plan(&FenceRequest::new(Pose2::IDENTITY, goal))?;
    assert_eq!(plan.status, FenceStatus::Planned);
    let stream = GripperAgent::new(arm, p.part().clone())?.commands(&plan, &home())?;
    let run = GripperSimulator::new(arm, p.referee().clone())?.execute(&stream)?;
    Ok(Executed { stream, run })
}

/// How the reference's replay compares with the run and the goal.
#[derive(Debug, Clone)]
struct Judged {
    /// Reference vs the back end's final pose (m, rad).
    run: (f64, f64),
    /// Reference vs the goal (m, rad).
    goal: (f64, f64),
    /// Moves other than pushes that moved the part.
    stray: Vec<(usize, Phase)>,
    /// Turning moves that may touch the part.
    touching: Vec<(usize, Phase)>,
    /// The smallest proven clearance of a turning move (m).
    min_turn_clearance: f64,
    pushes: usize,
}

impl Judged {
    fn passes(&self) -> bool {
        self.run.0 <= POSITION
            && self.run.1 <= ANGLE
            && self.goal.0 <= GOAL_POSITION + POSITION
            && self.goal.1 <= GOAL_ANGLE + ANGLE
            && self.stray.is_empty()
            && self.touching.is_empty()
    }
}

/// A stream of the gripper at the fingers' 6 cm spacing making only transit moves, each
/// `(time, pose)`.
fn transits(moves: &[(f64, Pose2)]) -> CommandStream<GripperCommand> {
    let spacing = Timed::new(
        0.0,
        GripperCommand::Spacing {
            x_a2: 0.06,
            y_a2: 0.0,
        },
    );
    let moves = moves.iter().map(|&(t, pose)| {
        Timed::new(
            t,
            GripperCommand::Move {
                phase: Phase::Transit,
                pose,
            },
        )
    });
    CommandStream::new(
        "two-finger-gripper",
        Pose2::IDENTITY,
        Pose2::IDENTITY,
        std::iter::once(spacing).chain(moves).collect(),
    )
    .unwrap()
}

/// Replays `stream` in `reference` and compares it with `run` (the back end's account of the
/// unmutated stream) and the stream's goal.
fn judge(
    reference: &ReferencePusher,
    part: &Part,
    stream: &CommandStream<GripperCommand>,
    run: &GripperRun,
) -> Judged {
    let (spacing, moves) = waypoints(stream);
    let poses: Vec<Pose2> = moves.iter().map(|m| m.1).collect();
    let replay: GripperReplay = reference
        .replay_gripper(stream.start, spacing, &poses)
        .unwrap();
    let phase = |k: usize| moves[k + 1].0;
    let stray = replay
        .moved_part(&stream.start, part.radius(), STILL)
        .into_iter()
        .filter(|k| phase(*k) != Phase::Push)
        .map(|k| (k, phase(k)))
        .collect();
    let touching = replay.touching.iter().map(|k| (*k, phase(*k))).collect();
    let min_turn_clearance = replay
        .moves
        .iter()
        .filter_map(|m| match m {
            ReplayedMove::Turn { clearance } => Some(*clearance),
            ReplayedMove::Push(_) => None,
        })
        .fold(f64::INFINITY, f64::min);
    let f = replay.final_pose;
    let cmp = |q: &Pose2| {
        (
            (f.position() - q.position()).norm(),
            wrap_pi(f.theta - q.theta).abs(),
        )
    };
    Judged {
        run: cmp(&run.final_pose),
        goal: cmp(&stream.goal),
        stray,
        touching,
        min_turn_clearance,
        pushes: moves.iter().filter(|m| m.0 == Phase::Push).count(),
    }
}

/// The parts and goals judged: §3.6's two triangle goals at x_a2 = 0.06 m, and one goal each
/// for the rectangle, the pentagon and the slope-density quadrilateral at the library's
/// spacing.
fn cases() -> Vec<(Part, Option<FingerSpacing>, Pose2)> {
    let th = 171f64.to_radians();
    let slope = Part::new(
        graspless_geometry::Shape::Polygon {
            vertices: vec![[0.0, 0.0], [0.06, 0.0], [0.05, 0.04], [0.0, 0.03]],
            arcs: vec![],
        },
        graspless_geometry::ScalarField::Linear {
            at_origin: 1.0,
            gradient: [20.0, 5.0],
        },
    )
    .unwrap();
    vec![
        (
            triangle(),
            Some(FingerSpacing::new(0.06, 0.0).unwrap()),
            Pose2::new(-0.2, 0.25, th),
        ),
        (
            triangle(),
            Some(FingerSpacing::new(0.06, 0.0).unwrap()),
            Pose2::new(-0.15, 0.0, th),
        ),
        (
            Part::polygon(&[[0.0, 0.0], [0.06, 0.0], [0.06, 0.035], [0.0, 0.035]], 1.0).unwrap(),
            None,
            Pose2::new(0.12, 0.2, -2.0),
        ),
        (
            Part::polygon(
                &[
                    [0.0, 0.0],
                    [0.04, 0.0],
                    [0.055, 0.03],
                    [0.02, 0.05],
                    [-0.015, 0.03],
                ],
                1.0,
            )
            .unwrap(),
            None,
            Pose2::new(-0.1, 0.15, 1.2),
        ),
        (slope, None, Pose2::new(0.2, -0.05, 2.5)),
    ]
}

/// §3.6's goals (−0.2, 0.25, 171°) and (−0.15, 0, 171°) with x_a2 = 0.06 m, and further
/// goals for the rectangle, the pentagon and the slope-density quadrilateral at the library's
/// spacing: the stream's finger paths, replayed in the reference, settle the part where the
/// back end says it settled and at the goal; no transit touches it.
#[test]
fn executed_finger_paths_settle_the_part_in_the_reference() {
    let arm = GripperArm {
        reach: 2.0,
        ..GripperArm::default()
    };
    for (part, spacing, goal) in cases() {
        let p = planner(part.clone(), spacing);
        let e = execute(&p, goal, arm);
        let r = reference(&p, &arm);
        let j = judge(&r, &part, &e.stream, &e.run);
        eprintln!("goal {goal:?}: {j:?}");
        assert!(j.pushes > 0);
        assert!(j.passes(), "{j:?}");
    }
}

/// The mutations that must fail: 10 % wider fingers, a push dropped, a detour's back-off
/// dropped, a turning transit 0.2 mm inside the part.
#[test]
fn mutated_executions_fail_the_reference() {
    let part = triangle();
    let p = planner(part.clone(), Some(FingerSpacing::new(0.06, 0.0).unwrap()));
    let arm = GripperArm::default();
    let e = execute(&p, Pose2::new(-0.2, 0.25, 171f64.to_radians()), arm);
    let r = reference(&p, &arm);
    assert!(judge(&r, &part, &e.stream, &e.run).passes());
    // The spacing 10 % wider than the agent sent (the back end's report is of the true one).
    let mut wide = e.stream.clone();
    for c in &mut wide.commands {
        if let GripperCommand::Spacing { x_a2, y_a2 } = &mut c.command {
            *x_a2 *= 1.1;
            *y_a2 *= 1.1;
        }
    }
    let j = judge(&r, &part, &wide, &e.run);
    eprintln!("spacing × 1.1: {j:?}");
    assert!(
        !j.passes() && (j.run.0 > POSITION || j.run.1 > ANGLE),
        "{j:?}"
    );
    // One push dropped: its contact, push and retreat moves (the fingers go from the
    // contact's stand-off straight to the next transit).
    let pushes: Vec<usize> = e
        .stream
        .commands
        .iter()
        .enumerate()
        .filter(|(_, c)| {
            matches!(
                c.command,
                GripperCommand::Move {
                    phase: Phase::Push,
                    ..
                }
            )
        })
        .map(|(i, _)| i)
        .collect();
    assert!(pushes.len() >= 2, "{pushes:?}");
    let mut failing = 0;
    for &k in &pushes {
        let mut dropped = e.stream.clone();
        dropped.commands.drain(k - 1..=k + 1);
        let j = judge(&r, &part, &dropped, &e.run);
        eprintln!(
            "push at command {k} dropped: run {:?} goal {:?}",
            j.run, j.goal
        );
        failing += usize::from(!j.passes());
        // The last push always matters (a fence's earlier push may be taken over by the
        // next one, which then carries the part from wherever it lies to the same rest).
        if k == *pushes.last().unwrap() {
            assert!(!j.passes(), "{j:?}");
        }
    }
    eprintln!("{failing} of {} dropped pushes fail", pushes.len());
    // A detour's back-off dropped, wherever the agent detoured (in the judged executions of
    // the pentagon and the slope-density part; the others go straight): the transit then
    // goes straight.
    let mut detours = 0;
    for (part, spacing, goal) in cases().into_iter().skip(3) {
        let p = planner(part.clone(), spacing);
        let arm = GripperArm {
            reach: 2.0,
            ..GripperArm::default()
        };
        let e = execute(&p, goal, arm);
        let r = reference(&p, &arm);
        let (_, moves) = waypoints(&e.stream);
        for k in 2..moves.len().saturating_sub(1) {
            if [moves[k - 1].0, moves[k].0, moves[k + 1].0] == [Phase::Transit; 3] {
                detours += 1;
                // Commands are the spacing then the moves: move k is command k + 1; the
                // two back-off waypoints are moves k − 1 and k.
                let mut straight = e.stream.clone();
                straight.commands.drain(k..=k + 1);
                let j = judge(&r, &part, &straight, &e.run);
                eprintln!("detour at move {k} dropped: {j:?}");
                assert!(!j.passes(), "{j:?}");
            }
        }
    }
    eprintln!("{detours} detours dropped");
    assert!(detours > 0);
    // A turning transit whose finger A₁ runs 0.2 mm inside the triangle's leg x = 0: the
    // reference finds the touch from its own outline (the back end's sweep check too).
    let mut sim = GripperSimulator::new(arm, p.referee().clone()).unwrap();
    // The right-angle corner in the body frame (the part at the identity: also the world).
    let corner = -part.com();
    let clip = transits(&[
        (0.0, Pose2::new(corner.x + 2e-4, corner.y - 0.1, -0.02)),
        (1.0, Pose2::new(corner.x + 2e-4, corner.y + 0.1, 0.02)),
    ]);
    let crate_run = sim.execute(&clip).unwrap();
    let j = judge(&r, &part, &clip, &crate_run);
    eprintln!(
        "corner clip: reference {j:?}; back end {} sweeps",
        crate_run.sweeps.len()
    );
    assert_eq!(j.touching.len(), 1, "{j:?}");
    assert_eq!(crate_run.sweeps.len(), 1);
    assert!(j.min_turn_clearance < 0.0);
    // A turning transit whose finger A₁ cuts the right-angle corner 70 µm deep along a
    // 0.2 mm chord, midway between two of the back end's sweep samples (0.2 m in 401 of
    // them): the reference's proof finds the touch whatever the sampling, and the back end
    // too (its sweep check halves a piece wherever the finger's travel could hide a cut).
    let u = Vector2::new(1.0, -1.0) / 2f64.sqrt();
    let mid = corner + Vector2::new(0.5, 0.5) * (2e-4 / 2f64.sqrt());
    let (a, b) = (mid - u * 0.1, mid + u * 0.1);
    let th = -0.75 * std::f64::consts::PI; // A₂ trails away from the part
    let graze = transits(&[
        (0.0, Pose2::new(a.x, a.y, th)),
        (1.0, Pose2::new(b.x, b.y, th + 1e-7)),
    ]);
    let crate_run = sim.execute(&graze).unwrap();
    let j = judge(&r, &part, &graze, &crate_run);
    eprintln!(
        "corner graze: reference {j:?}; back end {} sweeps, min clearance {:.2e} m",
        crate_run.sweeps.len(),
        crate_run.min_clearance
    );
    assert_eq!(j.touching.len(), 1, "{j:?}");
    assert_eq!(crate_run.sweeps.len(), 1);
    assert!(
        crate_run.min_clearance < -7e-5,
        "{}",
        crate_run.min_clearance
    );
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(graspless_core_types::strategies::cases(4)))]

    /// Random goals for the judged parts (as `agents_gripper.rs`'s property): every
    /// execution the planner and the agent accept settles in the reference where the back
    /// end says, at the goal. (Refusals are asserted by kind in `agents_gripper.rs`.)
    #[test]
    fn random_goals_settle_in_the_reference(
        which in 0usize..5,
        x in -0.3f64..0.3, y in -0.3f64..0.3, th in -3.0f64..3.0,
    ) {
        let (part, spacing, _) = cases().swap_remove(which);
        let spacing = if which == 0 { spacing } else { None };
        let p = planner(part.clone(), spacing);
        let arm = GripperArm { reach: 2.0, ..GripperArm::default() };
        match try_execute(&p, Pose2::new(x, y, th), arm) {
            Ok(e) => {
                let j = judge(&reference(&p, &arm), &part, &e.stream, &e.run);
                prop_assert!(j.passes(), "{:?}", j);
            }
            Err(e) => prop_assert!(
                matches!(e, AgentError::ApproachBlocked { .. } | AgentError::Fence(_)),
                "{}", e
            ),
        }
    }
}
