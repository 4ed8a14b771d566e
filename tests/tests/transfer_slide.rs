//! The transfer of Fig. 1.2, release choice and slide stage: candidates within reach, the
//! ch. 4 release velocity, the acceleration trajectory's force pre-check, the nominal slide
//! to the goal, and the seeded Monte Carlo under ±10 % support-friction error, thesis's
//! choice against ours.

use graspless_core_types::Pose2;
use graspless_geometry::SupportModel;
use graspless_hw_agents::transfer::{
    plan_transfer, IdealRelease, MonteCarloRequest, Pushers, ReleaseOrientation, TransferPlanner,
    TransferSettings, TransferStatus,
};
use graspless_hw_agents::AgentError;
use graspless_thesis_data::ch4 as thesis;

fn pushers() -> Pushers {
    Pushers {
        count: 2,
        friction: 0.3,
        max_force: 2.0,
    }
}

#[test]
fn nominal_and_monte_carlo() {
    let part = thesis::part("rectangle").unwrap().unwrap();
    let support = SupportModel::new(thesis::MU, thesis::G).unwrap();
    let planner =
        TransferPlanner::new(&part, support, pushers(), 0.3, TransferSettings::default()).unwrap();
    let start = Pose2::new(0.0, 0.0, 0.0);
    let goal = Pose2::new(0.55, 0.12, 1.2);
    let mc = MonteCarloRequest {
        friction_error: 0.1,
        runs: 100,
        seed: 7,
    };
    let out = plan_transfer(&planner, &start, &goal, &IdealRelease, Some(mc)).unwrap();
    assert_eq!(out.status, TransferStatus::Reached);
    assert!(out.nominal.position_error < 1e-3 && out.nominal.orientation_error < 1e-2);
    for c in &out.candidates {
        eprintln!("{c:?}");
    }
    let ours = out.monte_carlo.as_ref().unwrap();
    let th = out.thesis_monte_carlo.as_ref().unwrap();
    eprintln!(
        "ours {:?} {:?} at {:.3} m {:?}",
        ours.position_error, ours.orientation_error, out.chosen.distance, out.chosen.orientation
    );
    eprintln!(
        "thesis {:?} {:?} at {:.3} m",
        th.position_error,
        th.orientation_error,
        out.thesis.as_ref().unwrap().distance
    );
    assert!(ours.position_error.p95 <= th.position_error.p95);
    assert_eq!(
        out.thesis.as_ref().unwrap().orientation,
        ReleaseOrientation::Start
    );
}

#[test]
fn refusals() {
    let part = thesis::part("rectangle").unwrap().unwrap();
    let support = SupportModel::new(thesis::MU, thesis::G).unwrap();
    let weak = Pushers {
        max_force: 0.01,
        ..pushers()
    };
    let planner = TransferPlanner::new(
        &part,
        support.clone(),
        weak,
        0.3,
        TransferSettings::default(),
    )
    .unwrap();
    let r = plan_transfer(
        &planner,
        &Pose2::IDENTITY,
        &Pose2::new(0.6, 0.0, 0.0),
        &IdealRelease,
        None,
    );
    assert!(
        matches!(r, Err(AgentError::TransferInfeasible { .. })),
        "{r:?}"
    );
    assert!(TransferPlanner::new(
        &part,
        support.clone(),
        pushers(),
        0.0,
        TransferSettings::default()
    )
    .is_err());
    assert!(TransferPlanner::new(
        &part,
        support,
        Pushers {
            count: 0,
            ..pushers()
        },
        0.3,
        TransferSettings::default()
    )
    .is_err());
}

/// The example task of `docs/data/tasks/` loads (part path relative to the task file) and
/// transfers; bad task files are refused with a typed error.
#[test]
fn example_task_file() {
    use graspless_hw_agents::transfer::{ControllerChoice, TransferTask};
    let path = concat!(
        env!("CARGO_MANIFEST_DIR"),
        "/../docs/data/tasks/rectangle_transfer.json"
    );
    let loaded = TransferTask::load(path).unwrap();
    assert_eq!(loaded.task.controller, ControllerChoice::Backstepping);
    assert_eq!(loaded.support.mu(), 0.11);
    let planner = TransferPlanner::new(
        &loaded.part,
        loaded.support.clone(),
        loaded.task.pushers,
        loaded.task.reach,
        TransferSettings::default(),
    )
    .unwrap();
    let out = plan_transfer(
        &planner,
        &loaded.task.start_pose().unwrap(),
        &loaded.task.goal_pose().unwrap(),
        &IdealRelease,
        None,
    )
    .unwrap();
    assert_eq!(out.status, TransferStatus::Reached);
    let dir = std::path::Path::new(path).parent().unwrap();
    let bad: TransferTask = serde_json::from_str(
        r#"{"part": {"polygon": [[0,0],[0.1,0],[0,0.1]], "areal_density": 10.0},
            "start": [0,0,0], "goal": [1,0,0], "reach": 0.3,
            "pushers": {"count": 2, "friction": 0.3, "max_force": 2.0}, "controller": "h-infinity"}"#,
    )
    .unwrap();
    // No friction in the task nor in the inline part.
    assert!(matches!(
        bad.resolve(dir),
        Err(AgentError::Setting {
            name: "friction",
            ..
        })
    ));
    let unknown = serde_json::from_str::<TransferTask>(
        r#"{"part": "x.json", "start": [0,0,0], "goal": [1,0,0], "reach": 0.3, "pushers": {"count": 2, "friction": 0.3, "max_force": 2.0}, "controller": "pid"}"#,
    );
    assert!(unknown.is_err());
}
