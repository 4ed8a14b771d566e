//! The two-mode mobile robot (§1.1, §2.4) end to end: ch. 2 plans in thesis units scaled by
//! 15 cm, scheduled as wheel commands, driven by the robot's own differential-drive
//! kinematics (RK4 on the wheel speeds, not the planner's closed-form flows); random tasks;
//! seeded wheel noise; refusals; record and replay.

use graspless_core_types::{strategies::cases, Pose2};
use graspless_geometry::{Part, SupportModel};
use graspless_hw_agents::backend::{Backend, CommandStream, Recorder, ReplayBackend, Timed};
use graspless_hw_agents::mobile_robot::{
    MobileRobotAgent, Mounting, RobotRun, RobotSimSettings, RobotSimulator, ScheduleStatus,
    TwoModeRobot, WheelCommand, WheelNoise,
};
use graspless_hw_agents::AgentError;
use graspless_quasistatic_push::stable_push::{plan, Motion, PushPrimitives, PusherEdge};
use nalgebra::Vector2;
use proptest::prelude::*;
use std::f64::consts::PI;

/// The ch. 4 aluminium triangle (11.6 cm base), pushed on its base with sandpaper (μ_c = 1)
/// on a floor with μ = 0.3.
fn agent_with(robot: TwoModeRobot, contact_mu: f64) -> Result<MobileRobotAgent, AgentError> {
    let part = Part::from_file(concat!(
        env!("CARGO_MANIFEST_DIR"),
        "/../docs/data/parts/triangle.json"
    ))
    .unwrap();
    let c = part.com();
    let a = Vector2::new(0.0, 0.0) - c;
    let b = Vector2::new(0.116, 0.0) - c;
    let edge = PusherEdge::new(&part, a, b, contact_mu)?;
    MobileRobotAgent::new(
        robot,
        part,
        edge,
        Mounting::default(),
        SupportModel::new(0.3, 9.8)?,
    )
}

fn agent() -> MobileRobotAgent {
    agent_with(TwoModeRobot::default(), 1.0).unwrap()
}

fn run(
    agent: &MobileRobotAgent,
    stream: &CommandStream<WheelCommand>,
    noise: Option<WheelNoise>,
) -> RobotRun {
    let settings = RobotSimSettings {
        noise,
        ..RobotSimSettings::default()
    };
    RobotSimulator::new(*agent.robot(), agent.part_in_robot(), settings)
        .unwrap()
        .execute(stream)
        .unwrap()
}

/// §2.4's three goals in units (r = 15 cm): (5, 0, 3π/2) PRP, (5, 5, π/2) RPR and the
/// experiment's (−2.3, −2.7, 7π/4) RPR, each reached by the simulated robot within 1e-9 m.
#[test]
fn thesis_examples_scaled_by_fifteen_centimetres() {
    let a = agent();
    let cases = [
        ((5.0, 0.0, 1.5 * PI), "PRP"),
        ((5.0, 5.0, 0.5 * PI), "RPR"),
        ((-2.3, -2.7, 1.75 * PI), "RPR"),
    ];
    for ((x, y, th), seq) in cases {
        let units = plan(
            &Pose2::IDENTITY,
            &Pose2::new(x, y, th),
            &PushPrimitives::UNIT,
        )
        .unwrap();
        assert_eq!(units.sequence.to_string(), seq);
        let s = a.schedule(&units, 0.15).unwrap();
        // Half speed gives R Ω = 0.75 v: the thesis's r = ω = v = 1 cannot be this robot's,
        // so the schedule keeps the path and retimes it.
        assert_eq!(s.status, ScheduleStatus::Retimed);
        let r = run(&a, &s.stream, None);
        assert!(
            r.position_error < 1e-9 && r.orientation_error < 1e-9,
            "{seq}: {r:?}"
        );
        // The robot's frame ends where the plan (scaled) ends.
        let end = a.robot_pose(&r.final_pose);
        assert!((end.x - 0.15 * x).abs() < 1e-9 && (end.y - 0.15 * y).abs() < 1e-9);
        // Durations: R turns at Ω = 0.5 rad/s, P pushes at 0.1 m/s.
        let turn: f64 = units
            .segments()
            .iter()
            .filter(|g| g.motion == Motion::R)
            .map(|g| g.rotation)
            .sum();
        let push: f64 = units
            .segments()
            .iter()
            .filter(|g| g.motion == Motion::P)
            .map(|g| g.travel)
            .sum();
        assert!((s.duration - (turn / 0.5 + 0.15 * push / 0.1)).abs() < 1e-9);
        eprintln!(
            "{seq} to ({x}, {y}, {th:.3}): {:.2} s on the robot (plan {:.2} units·s)",
            s.duration, units.total_time
        );
    }
}

/// The same goals planned for the robot's own primitives (R 15 cm, Ω 0.5 rad/s, v 0.1 m/s):
/// the robot's optimum is never slower than the retimed thesis plan.
#[test]
fn own_primitives_are_at_least_as_fast() {
    let a = agent();
    for (x, y, th) in [
        (5.0, 0.0, 1.5 * PI),
        (5.0, 5.0, 0.5 * PI),
        (-2.3, -2.7, 1.75 * PI),
    ] {
        let goal_units = Pose2::new(x, y, th);
        let units = plan(&Pose2::IDENTITY, &goal_units, &PushPrimitives::UNIT).unwrap();
        let retimed = a.schedule(&units, 0.15).unwrap();
        let start = a.part_pose(&Pose2::IDENTITY);
        let goal = a.part_pose(&Pose2::new(0.15 * x, 0.15 * y, th));
        let own = a.plan(&start, &goal).unwrap();
        assert_eq!(own.status, ScheduleStatus::Exact);
        assert!(own.duration <= retimed.duration + 1e-9);
        let r = run(&a, &own.stream, None);
        assert!(r.position_error < 1e-9 && r.orientation_error < 1e-9);
    }
}

#[test]
fn refuses_what_the_robot_cannot_make() {
    let a = agent();
    let units = plan(
        &Pose2::IDENTITY,
        &Pose2::new(5.0, 0.0, 1.5 * PI),
        &PushPrimitives::UNIT,
    )
    .unwrap();
    // 10 cm units: a 10 cm turn the robot cannot make.
    assert!(matches!(
        a.schedule(&units, 0.1),
        Err(AgentError::RadiusMismatch { .. })
    ));
    assert!(matches!(
        a.schedule(&units, f64::NAN),
        Err(AgentError::Quantity(_))
    ));
    let mut missing = units.clone();
    missing.goal_error.position = 0.01;
    assert!(matches!(
        a.schedule(&missing, 0.15),
        Err(AgentError::PlanMissesGoal { .. })
    ));
    let mut reversed = units.clone();
    reversed.trajectory.segments[0].travel = -1.0;
    assert!(matches!(
        a.schedule(&reversed, 0.15),
        Err(AgentError::Stream { index: 0, .. })
    ));
    // A frictionless plate cannot turn the part: R is no stable push.
    assert!(matches!(
        agent_with(TwoModeRobot::default(), 0.0),
        Err(AgentError::UnstablePrimitive {
            motion: Motion::R,
            ..
        })
    ));
    assert!(matches!(
        agent_with(
            TwoModeRobot {
                slow_ratio: 1.5,
                ..TwoModeRobot::default()
            },
            1.0
        ),
        Err(AgentError::Setting {
            name: "slow_ratio",
            ..
        })
    ));
    // The simulator refuses streams for other agents and non-finite wheel speeds.
    let s = a.schedule(&units, 0.15).unwrap();
    let mut sim =
        RobotSimulator::new(*a.robot(), a.part_in_robot(), RobotSimSettings::default()).unwrap();
    let mut other = s.stream.clone();
    other.agent = "fence-thrower".into();
    assert!(matches!(
        sim.execute(&other),
        Err(AgentError::WrongAgent { .. })
    ));
    let mut nan = s.stream.clone();
    nan.commands[1].command.left = f64::NAN;
    assert!(matches!(
        sim.execute(&nan),
        Err(AgentError::Stream { index: 1, .. })
    ));
    let unordered = CommandStream::new(
        "two-mode-robot",
        Pose2::IDENTITY,
        Pose2::IDENTITY,
        vec![
            Timed::new(1.0, s.stream.commands[0].command),
            Timed::new(0.5, s.stream.commands[0].command),
        ],
    );
    assert!(matches!(
        unordered,
        Err(AgentError::Stream { index: 1, .. })
    ));
}

/// Wheel-speed noise: reproducible by seed, and the error grows with σ. With noise redrawn
/// every 0.1 s the experiment's RPR (15 s on the robot) ends a median 2 mm (σ = 0.5 %) and
/// 9 mm (σ = 2 %) off.
#[test]
fn seeded_wheel_noise() {
    let a = agent();
    let units = plan(
        &Pose2::IDENTITY,
        &Pose2::new(-2.3, -2.7, 1.75 * PI),
        &PushPrimitives::UNIT,
    )
    .unwrap();
    let s = a.schedule(&units, 0.15).unwrap();
    let noise = |sigma: f64, seed: u64| {
        Some(WheelNoise {
            relative_std: sigma,
            interval: 0.1,
            seed,
        })
    };
    let r1 = run(&a, &s.stream, noise(0.02, 1));
    let r1b = run(&a, &s.stream, noise(0.02, 1));
    assert_eq!(r1.final_pose, r1b.final_pose);
    let median = |sigma: f64| {
        let mut e: Vec<f64> = (0..15)
            .map(|k| run(&a, &s.stream, noise(sigma, k)).position_error)
            .collect();
        e.sort_by(f64::total_cmp);
        e[7]
    };
    let (m1, m2) = (median(0.005), median(0.02));
    eprintln!("median final error: σ 0.5 %: {m1:.4} m, σ 2 %: {m2:.4} m");
    assert!(m1 > 1e-4 && m2 > 2.0 * m1 && m2 < 0.2, "{m1} {m2}");
}

/// A session recorded on the simulator replays exactly; a changed stream is refused.
#[test]
fn record_and_replay() {
    let a = agent();
    let units = plan(
        &Pose2::IDENTITY,
        &Pose2::new(5.0, 5.0, 0.5 * PI),
        &PushPrimitives::UNIT,
    )
    .unwrap();
    let s = a.schedule(&units, 0.15).unwrap();
    let sim =
        RobotSimulator::new(*a.robot(), a.part_in_robot(), RobotSimSettings::default()).unwrap();
    let mut rec = Recorder::new(sim);
    let live = rec.execute(&s.stream).unwrap();
    let json = rec.to_json().unwrap();
    let mut replay: ReplayBackend<WheelCommand, RobotRun> =
        ReplayBackend::from_json(&json).unwrap();
    let stream_back = replay.streams().next().unwrap().clone();
    assert_eq!(stream_back, s.stream);
    let mut changed = s.stream.clone();
    changed.commands[1].t += 1e-3;
    assert!(matches!(
        replay.execute(&changed),
        Err(AgentError::Replay(_))
    ));
    assert_eq!(replay.execute(&s.stream).unwrap(), live);
    assert_eq!(replay.remaining(), 0);
    // The stream alone round-trips through JSON for a hardware driver.
    let text = s.stream.to_json().unwrap();
    assert_eq!(
        CommandStream::<WheelCommand>::from_json(&text).unwrap(),
        s.stream
    );
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(cases(24)))]

    /// Random tasks in metres: planned for the robot, driven by its kinematics, reached.
    #[test]
    fn random_tasks_are_reached(
        x0 in -1.0f64..1.0, y0 in -1.0f64..1.0, t0 in -PI..PI,
        x1 in -1.0f64..1.0, y1 in -1.0f64..1.0, t1 in -PI..PI,
        base in 0.05f64..0.3,
    ) {
        let robot = TwoModeRobot { wheel_base: base, ..TwoModeRobot::default() };
        let a = match agent_with(robot, 1.0) {
            Ok(a) => a,
            Err(e) => {
                prop_assert!(matches!(e, AgentError::UnstablePrimitive { .. }), "{e}");
                return Ok(());
            }
        };
        let start = Pose2::new(x0, y0, t0);
        let goal = Pose2::new(x1, y1, t1);
        let s = a.plan(&start, &goal).unwrap();
        let r = run(&a, &s.stream, None);
        prop_assert!(r.position_error < 1e-8 && r.orientation_error < 1e-8, "{:?}", r);
    }

    /// Arbitrary robot settings are refused with a typed error or accepted consistently.
    #[test]
    fn arbitrary_settings(b in proptest::num::f64::ANY, rho in proptest::num::f64::ANY, k in proptest::num::f64::ANY) {
        let robot = TwoModeRobot { wheel_base: b, wheel_radius: rho, motor_speed: 5.0, slow_ratio: k };
        match robot.validate() {
            Ok(r) => prop_assert!(r.r_radius() > 0.0 && r.angular_speed() > 0.0),
            Err(e) => prop_assert!(
                matches!(e, AgentError::Quantity(_) | AgentError::Setting { .. }),
                "{}",
                e
            ),
        }
    }
}
