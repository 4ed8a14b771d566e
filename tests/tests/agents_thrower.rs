//! The 1-DoF fence thrower (§4.3.2) end to end: the six Table 4.1/4.3 releases planned by
//! ch. 4, set up by (4.67)–(4.69), swung under the simulated PD loop and 2000-count
//! encoder, released and slid to rest on the true support; random releases; refusals.

use graspless_core_types::{angle::wrap_pi, strategies::cases, Pose2, Twist2};
use graspless_geometry::SupportModel;
use graspless_hw_agents::backend::{Backend, CommandStream, Timed};
use graspless_hw_agents::thrower::{
    FenceThrower, FenceThrowerAgent, PdLoop, ThrowRun, ThrowStatus, ThrowerCommand,
    ThrowerSimulator,
};
use graspless_hw_agents::AgentError;
use graspless_thesis_data::ch4 as thesis;
use proptest::prelude::*;
use std::f64::consts::FRAC_PI_2;

fn support() -> SupportModel {
    SupportModel::new(thesis::MU, thesis::G).unwrap()
}

fn agent(name: &str) -> FenceThrowerAgent {
    let part = thesis::part(name).unwrap().unwrap();
    FenceThrowerAgent::new(FenceThrower::default(), PdLoop::default(), part, support()).unwrap()
}

fn simulator(name: &str, pd: PdLoop) -> ThrowerSimulator {
    let part = thesis::part(name).unwrap().unwrap();
    ThrowerSimulator::new(FenceThrower::default(), pd, part, support()).unwrap()
}

/// Table 4.3's goals from (0, 0, 0), thrown with θ₁ = π/2 as in §4.3.3. The thesis's parts
/// landed 2–5 cm and 8–34° off (Table 4.3); the simulated loop with its quantised encoder
/// lands within 5 mm and 0.03 rad (0.7–2.6 mm, 2–18 mrad seen), and a stiff loop with a
/// fine encoder within 1 mm and 5 mrad.
#[test]
fn thesis_throws_land_near_their_goals() {
    for name in thesis::PART_NAMES {
        let row = thesis::table_4_1_row(name).unwrap();
        let goal = Pose2::from(row.goal);
        let a = agent(name);
        let plan = a.plan(&Pose2::IDENTITY, &goal, FRAC_PI_2).unwrap();
        let s = plan.setup;
        // (4.67): v = ω l; (4.68) L = sqrt(l² − oA²) + oB; (4.69) Ẋ = v sin θ₂.
        assert!((s.speed - s.omega.abs() * s.lever).abs() < 1e-12);
        let l = (s.lever.powi(2) - s.offset_fence.powi(2)).sqrt() + s.offset_stopper;
        assert!((s.stopper - l).abs() < 1e-12);
        let v = plan.release.release_velocity;
        assert!((v.vx - s.speed * s.thesis_release_angle.sin()).abs() < 1e-12);
        assert!(s.stopper <= 0.5);
        let run = simulator(name, PdLoop::default())
            .execute(&plan.stream)
            .unwrap();
        assert_eq!(run.status, ThrowStatus::Released);
        eprintln!(
            "{name}: ω {:.3} l {:.4} L {:.4} θ₂ {:.2}° fence {:.2}° | rel err {:.2e} m {:.2e} rad/s | stop {:.4} m {:.4} rad",
            s.omega,
            s.lever,
            s.stopper,
            s.thesis_release_angle.to_degrees(),
            s.fence_angle.to_degrees(),
            (run.release_pose.position() - s.release_pose.position()).norm(),
            (run.release_velocity.omega - v.omega).abs(),
            run.position_error,
            run.orientation_error
        );
        assert!(
            run.position_error < 5e-3 && run.orientation_error < 0.03,
            "{name}: {:?}",
            (run.position_error, run.orientation_error)
        );
        assert_slide_agrees_with_reference(name, &run);
        let fine = PdLoop {
            kp: 2000.0,
            kd: 40.0,
            encoder_counts: 2_000_000,
            velocity_window: 1,
            servo_rate: 10_000.0,
            ..PdLoop::default()
        };
        let a_fine = FenceThrowerAgent::new(
            FenceThrower {
                max_torque: 50.0,
                ..FenceThrower::default()
            },
            fine,
            thesis::part(name).unwrap().unwrap(),
            support(),
        )
        .unwrap();
        let plan = a_fine.plan(&Pose2::IDENTITY, &goal, FRAC_PI_2).unwrap();
        let sim = ThrowerSimulator::new(
            FenceThrower {
                max_torque: 50.0,
                ..FenceThrower::default()
            },
            fine,
            thesis::part(name).unwrap().unwrap(),
            support(),
        );
        let run = sim.unwrap().execute(&plan.stream).unwrap();
        eprintln!(
            "  ideal loop: {:.2e} m {:.2e} rad",
            run.position_error, run.orientation_error
        );
        assert!(
            run.position_error < 1e-3 && run.orientation_error < 5e-3,
            "{name}: {:?}",
            (run.position_error, run.orientation_error)
        );
    }
}

/// The slide after the release, judged by the independent reference slider
/// (`graspless_tests::reference`, sharing no code with sliding-dynamics): from the release
/// state the simulated thrower produced, the reference must stop where the thrower's run
/// says the part stopped, within the reference's own accuracy (`reference_tolerance` of
/// `transfer_tracked.rs`: 0.1 mm per metre plus 3e-4 R per radian, 1 mrad per radian).
fn assert_slide_agrees_with_reference(name: &str, run: &ThrowRun) {
    let part = thesis::part(name).unwrap().unwrap();
    let reference = graspless_tests::reference::ReferenceSlider::new(&part, thesis::MU, thesis::G);
    assert!(reference.cloud().converged, "{name}");
    let end = reference
        .simulate(&run.release_pose, &run.release_velocity)
        .final_pose;
    let (tp, ta) =
        super::transfer_tracked::reference_tolerance(part.radius(), &run.release_pose, &end);
    let dp = (end.position() - run.final_pose.position()).norm();
    let da = wrap_pi(end.theta - run.final_pose.theta).abs();
    eprintln!(
        "  reference slide vs the thrower's: {dp:.2e} m (≤ {tp:.1e}), {da:.2e} rad (≤ {ta:.1e})"
    );
    assert!(dp <= tp && da <= ta, "{name}: {dp} m, {da} rad");
}

#[test]
fn refuses_what_the_fence_or_actuator_cannot_do() {
    let a = agent("triangle");
    let p = Pose2::IDENTITY;
    // No spin: v = ω l needs ω ≠ 0.
    assert!(matches!(
        a.setup(&p, &Twist2::new(0.5, 0.3, 0.0), FRAC_PI_2),
        Err(AgentError::NoSpin { .. })
    ));
    // Fast and little spin: the lever exceeds the 0.5 m fence.
    assert!(matches!(
        a.setup(&p, &Twist2::new(1.5, 0.5, 1.0), FRAC_PI_2),
        Err(AgentError::StopperBeyondFence { .. })
    ));
    // Slow with much spin: the centre of mass would sit inside the fence's offset.
    assert!(matches!(
        a.setup(&p, &Twist2::new(0.01, 0.0, 10.0), FRAC_PI_2),
        Err(AgentError::LeverTooShort { .. } | AgentError::PartBehindAxis { .. })
    ));
    assert!(matches!(
        a.setup(&p, &Twist2::new(5.0, 0.0, 30.0), FRAC_PI_2),
        Err(AgentError::SpeedLimit { .. })
    ));
    assert!(matches!(
        a.setup(&p, &Twist2::new(0.54, 0.31, 3.45), 0.1),
        Err(AgentError::SwingTooShort { .. })
    ));
    assert!(matches!(
        a.setup(&p, &Twist2::new(f64::NAN, 0.31, 3.45), 1.0),
        Err(AgentError::Quantity(_))
    ));
    let weak = FenceThrowerAgent::new(
        FenceThrower {
            max_torque: 0.1,
            ..FenceThrower::default()
        },
        PdLoop::default(),
        thesis::part("triangle").unwrap().unwrap(),
        support(),
    )
    .unwrap();
    assert!(matches!(
        weak.setup(&p, &Twist2::new(0.54, 0.31, 3.45), FRAC_PI_2),
        Err(AgentError::TorqueLimit { .. })
    ));
    assert!(FenceThrower {
        fence_length: 0.0,
        ..FenceThrower::default()
    }
    .validate()
    .is_err());
    assert!(PdLoop {
        encoder_counts: 0,
        ..PdLoop::default()
    }
    .validate()
    .is_err());
}

/// The simulator checks the stream itself: a part not touching the stopper, a stopper beyond
/// the fence, a swing against its speed.
#[test]
fn simulator_refuses_bad_streams() {
    let a = agent("rectangle");
    let row = thesis::table_4_1_row("rectangle").unwrap();
    let plan = a
        .plan(&Pose2::IDENTITY, &Pose2::from(row.goal), FRAC_PI_2)
        .unwrap();
    let mut sim = simulator("rectangle", PdLoop::default());
    let mut moved = plan.stream.clone();
    moved.start.x += 0.01;
    assert!(matches!(
        sim.execute(&moved),
        Err(AgentError::Stream { .. })
    ));
    let mut far = plan.stream.clone();
    far.commands[0].command = ThrowerCommand::Setup {
        base: [0.0, 0.0],
        stopper: 0.6,
    };
    assert!(matches!(
        sim.execute(&far),
        Err(AgentError::StopperBeyondFence { .. })
    ));
    let backwards = CommandStream::new(
        "fence-thrower",
        plan.stream.start,
        plan.stream.goal,
        vec![
            plan.stream.commands[0],
            Timed::new(
                0.0,
                ThrowerCommand::Swing {
                    start_angle: 0.0,
                    stop_angle: 1.0,
                    speed: -2.0,
                    acceleration: 50.0,
                },
            ),
        ],
    )
    .unwrap();
    assert!(matches!(
        sim.execute(&backwards),
        Err(AgentError::Stream { .. })
    ));
    let json = plan.stream.to_json().unwrap();
    let back: CommandStream<ThrowerCommand> = CommandStream::from_json(&json).unwrap();
    assert_eq!(back, plan.stream);
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(cases(24)))]

    /// Random throws of every thesis part that the thrower accepts land where an ideal
    /// throw would: the release the simulator produced is close to the planned one.
    #[test]
    fn random_releases_match_the_setup(
        name in proptest::sample::select(thesis::PART_NAMES.to_vec()),
        vx in 0.2f64..0.8, vy in -0.4f64..0.4, w in prop_oneof![2.0f64..6.0, -6.0f64..-2.0],
        theta in -3.0f64..3.0,
    ) {
        let a = agent(name);
        let release = Pose2::new(0.1, -0.2, theta);
        let v = Twist2::new(vx, vy, w);
        match a.setup(&release, &v, FRAC_PI_2) {
            Ok(setup) => {
                let stream = a.commands(&setup, &release).unwrap();
                let run = simulator(name, PdLoop::default()).execute(&stream).unwrap();
                prop_assert_eq!(run.status, ThrowStatus::Released);
                let dp = (run.release_pose.position() - release.position()).norm();
                let dv = (run.release_velocity.linear() - v.linear()).norm() / v.linear().norm();
                prop_assert!(dp < 5e-3 && dv < 0.05 && (run.release_velocity.omega - w).abs() < 0.2,
                    "{}: dp {} dv {} w {} vs {}", name, dp, dv, run.release_velocity.omega, w);
            }
            Err(e) => prop_assert!(matches!(e,
                AgentError::StopperBeyondFence { .. } | AgentError::LeverTooShort { .. }
                | AgentError::PartBehindAxis { .. }), "{e}"),
        }
    }
}

/// A throw whose lever is barely longer than the part's offset (proptest found it): the
/// damped seat iteration oscillates there; the bracketed seat is found, and the set-up is
/// then refused for what it is (the seated part reaches behind the axis), not for a seat
/// that "did not converge".
#[test]
fn a_steep_seat_is_bracketed() {
    let a = agent("pentagon");
    let release = Pose2::new(0.1, -0.2, 1.5965011157183562);
    let v = Twist2::new(0.27109726094194997, 0.04158241164164019, 5.961022118006399);
    let e = a.setup(&release, &v, FRAC_PI_2).unwrap_err();
    assert!(matches!(e, AgentError::PartBehindAxis { .. }), "{e}");
}

/// Erratum: (4.69)'s θ₂ = arcsin(Ẋ/v) is the angle of the line from the axis to the centre of
/// mass, not the fence's, which is turned a further asin(oA/l) (here 10–20°). A fence stopped
/// at −θ₂ throws the part in a direction turned by that angle and misses by centimetres.
#[test]
fn erratum_4_69_is_the_lever_angle_not_the_fence_angle() {
    use graspless_sliding_dynamics::SlideSimulator;
    for name in thesis::PART_NAMES {
        let row = thesis::table_4_1_row(name).unwrap();
        let goal = Pose2::from(row.goal);
        let plan = agent(name)
            .plan(&Pose2::IDENTITY, &goal, FRAC_PI_2)
            .unwrap();
        let s = plan.setup;
        // CCW throw with Ẏ > 0: the lever line is at −θ₂.
        assert!(
            (s.lever_angle + s.thesis_release_angle).abs() < 1e-12,
            "{name}"
        );
        let turn = s.fence_angle - s.lever_angle;
        assert!((turn.abs() - (s.offset_fence / s.lever).asin()).abs() < 1e-12);
        assert!(turn.abs() > 0.15, "{name}: {turn}");
        // Stopping the fence at −θ₂ turns the whole throw by −turn about the axis.
        let v = plan.release.release_velocity;
        let (sn, cs) = (-turn).sin_cos();
        let turned = Twist2::new(cs * v.vx - sn * v.vy, sn * v.vx + cs * v.vy, v.omega);
        let part = thesis::part(name).unwrap().unwrap();
        let slide = SlideSimulator::new(&part, support()).unwrap();
        let miss = slide
            .simulate(&Pose2::IDENTITY, &turned)
            .unwrap()
            .final_pose;
        let d = (miss.position() - goal.position()).norm();
        eprintln!(
            "{name}: fence − lever {:.2}°, literal (4.69) misses by {d:.4} m",
            turn.to_degrees()
        );
        assert!(d > 0.03, "{name}: {d}");
    }
}
