//! The two-finger gripper on an arm (§3.6) end to end: virtual-fence plans for the thesis's
//! triangle turned into finger set-points and arm waypoints, executed push by push in the
//! ch. 3 referee with every transit checked against the part where the referee left it;
//! random goals; refusals.

use graspless_core_types::{strategies::cases, Pose2};
use graspless_geometry::{FingerSpacing, Part, SupportModel};
use graspless_hw_agents::backend::{Backend, CommandStream, Timed};
use graspless_hw_agents::gripper::{
    GripperAgent, GripperArm, GripperCommand, GripperSimulator, Phase,
};
use graspless_hw_agents::AgentError;
use graspless_quasistatic_push::virtual_fence::{
    FencePlanner, FenceRequest, FenceSettings, FenceStatus,
};
use proptest::prelude::*;

fn triangle() -> Part {
    Part::polygon(&[[0.0, 0.0], [0.05, 0.0], [0.0, 0.1]], 1.0).unwrap()
}

fn planner() -> FencePlanner {
    let settings = FenceSettings {
        spacing: Some(FingerSpacing::new(0.06, 0.0).unwrap()),
        ..FenceSettings::default()
    };
    FencePlanner::new(triangle(), SupportModel::new(0.3, 9.8).unwrap(), settings).unwrap()
}

/// The parts of the random-goal property: the §3.6 triangle, a rectangle, a pentagon and a
/// slope-density quadrilateral, each with the library's finger spacing.
fn parts() -> Vec<Part> {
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
        triangle(),
        Part::polygon(&[[0.0, 0.0], [0.06, 0.0], [0.06, 0.035], [0.0, 0.035]], 1.0).unwrap(),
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
        slope,
    ]
}

fn home() -> Pose2 {
    Pose2::new(0.0, -0.2, 0.0)
}

fn run(
    p: &FencePlanner,
    goal: Pose2,
    arm: GripperArm,
) -> Result<graspless_hw_agents::gripper::GripperRun, AgentError> {
    let plan = p.plan(&FenceRequest::new(Pose2::IDENTITY, goal))?;
    assert_eq!(plan.status, FenceStatus::Planned);
    let agent = GripperAgent::new(arm, p.part().clone())?;
    let stream = agent.commands(&plan, &home())?;
    // Every push is a contact then a push along +Y; phases come in order.
    let phases: Vec<Phase> = stream
        .commands
        .iter()
        .filter_map(|c| match c.command {
            GripperCommand::Move { phase, .. } => Some(phase),
            _ => None,
        })
        .collect();
    assert_eq!(
        phases.iter().filter(|p| **p == Phase::Push).count(),
        plan.pushes.len()
    );
    let mut sim = GripperSimulator::new(arm, p.referee().clone())?;
    sim.execute(&stream)
}

/// §3.6's goals (−0.2, 0.25, 171°) and (−0.15, 0, 171°) with x_a2 = 0.06 m: reached in the
/// referee within 1 mm and 0.01 rad, no finger swept through the part.
#[test]
fn thesis_triangle_goals() {
    let p = planner();
    let th = 171f64.to_radians();
    for goal in [Pose2::new(-0.2, 0.25, th), Pose2::new(-0.15, 0.0, th)] {
        let r = run(&p, goal, GripperArm::default()).unwrap();
        eprintln!(
            "goal {goal:?}: {} pushes, error {:.2e} m {:.2e} rad, min transit clearance {:.4} m",
            r.pushes.len(),
            r.position_error,
            r.orientation_error,
            r.min_clearance
        );
        assert!(r.sweeps.is_empty(), "{:?}", r.sweeps);
        assert!(r.pushes.iter().all(|p| p.complete));
        assert!(r.position_error < 1e-3 && r.orientation_error < 1e-2);
    }
}

#[test]
fn refusals() {
    let p = planner();
    let goal = Pose2::new(-0.15, 0.0, 171f64.to_radians());
    let narrow = GripperArm {
        max_spacing: 0.05,
        ..GripperArm::default()
    };
    assert!(matches!(
        run(&p, goal, narrow),
        Err(AgentError::FingerTravel { .. })
    ));
    let short = GripperArm {
        reach: 0.2,
        ..GripperArm::default()
    };
    assert!(matches!(
        run(&p, goal, short),
        Err(AgentError::OutOfReach { .. })
    ));
    assert!(GripperArm {
        standoff: 0.0,
        ..GripperArm::default()
    }
    .validate()
    .is_err());
    // The back end refuses a push that is not along the gripper's +Y.
    let plan = p.plan(&FenceRequest::new(Pose2::IDENTITY, goal)).unwrap();
    let agent = GripperAgent::new(GripperArm::default(), triangle()).unwrap();
    let mut stream = agent.commands(&plan, &home()).unwrap();
    for c in &mut stream.commands {
        if let GripperCommand::Move {
            phase: Phase::Push,
            pose,
        } = &mut c.command
        {
            pose.x += 0.01;
        }
    }
    let mut sim = GripperSimulator::new(GripperArm::default(), p.referee().clone()).unwrap();
    assert!(matches!(
        sim.execute(&stream),
        Err(AgentError::Stream { .. })
    ));
    // A move straight through the part is reported as a sweep.
    let through = CommandStream::new(
        "two-finger-gripper",
        Pose2::IDENTITY,
        Pose2::IDENTITY,
        vec![
            Timed::new(
                0.0,
                GripperCommand::Spacing {
                    x_a2: 0.06,
                    y_a2: 0.0,
                },
            ),
            Timed::new(
                0.0,
                GripperCommand::Move {
                    phase: Phase::Transit,
                    pose: Pose2::new(-0.01, -0.1, 0.0),
                },
            ),
            Timed::new(
                1.0,
                GripperCommand::Move {
                    phase: Phase::Transit,
                    pose: Pose2::new(-0.01, 0.1, 0.0),
                },
            ),
        ],
    )
    .unwrap();
    let r = sim.execute(&through).unwrap();
    assert_eq!(r.sweeps.len(), 1);
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(cases(16)))]

    /// Random goals for several parts (the library's spacing; the §3.6 triangle also at its
    /// x_a2 = 0.06 m): planned, turned into waypoints, reached in the referee without sweeps.
    #[test]
    fn random_goals(
        which in 0usize..5,
        x in -0.3f64..0.3, y in -0.3f64..0.3, th in -3.0f64..3.0,
    ) {
        let p = match which {
            0 => planner(),
            k => FencePlanner::new(
                parts()[k - 1].clone(),
                SupportModel::new(0.3, 9.8).unwrap(),
                FenceSettings::default(),
            )
            .unwrap(),
        };
        let goal = Pose2::new(x, y, th);
        match run(&p, goal, GripperArm { reach: 2.0, ..GripperArm::default() }) {
            Ok(r) => {
                prop_assert!(r.sweeps.is_empty(), "{:?}", r.sweeps);
                prop_assert!(r.position_error < 1e-3 && r.orientation_error < 1e-2,
                    "{} {}", r.position_error, r.orientation_error);
            }
            Err(e) => prop_assert!(matches!(e, AgentError::ApproachBlocked { .. } | AgentError::Fence(_)), "{}", e),
        }
    }
}
