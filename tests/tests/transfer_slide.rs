//! The transfer of Fig. 1.2, release choice and slide stage: candidates within reach, the
//! ch. 4 release velocity, the acceleration trajectory's force pre-check, the nominal slide
//! to the goal, and the seeded Monte Carlo under ±10 % support-friction error, thesis's
//! choice against ours. The nominal slide's stop is checked by the independent reference
//! slider.

use graspless_core_types::Pose2;
use graspless_geometry::SupportModel;
use graspless_thesis_data::ch4 as thesis;
use graspless_transfer::{
    ControllerChoice, MonteCarloRequest, Pushers, Refusal, ReleaseOrientation, StageChoice,
    TransferError, TransferPlanner, TransferRequest, TransferSettings, TransferStatus,
    TransferTask,
};

fn pushers() -> Pushers {
    Pushers {
        count: 2,
        friction: 0.3,
        max_force: 2.0,
    }
}

/// The rectangle from rest at the origin to `goal`, slide stage alone (ideal release).
fn request(goal: Pose2, pushers: Pushers, reach: f64) -> TransferRequest {
    TransferRequest {
        part: thesis::part("rectangle").unwrap().unwrap(),
        support: SupportModel::new(thesis::MU, thesis::G).unwrap(),
        start: Pose2::IDENTITY,
        goal,
        reach,
        pushers,
        controller: ControllerChoice::Backstepping,
        stage: StageChoice::IdealRelease,
        monte_carlo: None,
        feedback: Default::default(),
    }
}

fn planner() -> TransferPlanner {
    TransferPlanner::new(TransferSettings::default()).unwrap()
}

#[test]
fn nominal_and_monte_carlo() {
    let mut req = request(Pose2::new(0.55, 0.12, 1.2), pushers(), 0.3);
    req.monte_carlo = Some(MonteCarloRequest {
        friction_error: 0.1,
        runs: 100,
        seed: 7,
    });
    let out = planner().plan(&req).unwrap();
    assert_eq!(out.status, TransferStatus::Reached);
    // The transfer's acceptance (issue 11): within 1 mm and 0.01 rad of the goal.
    assert!(out.nominal.position_error < 1e-3 && out.nominal.orientation_error < 1e-2);
    // The independent reference slider stops where we say, from the ideal release.
    super::transfer_tracked::assert_agrees_with_reference(&req.part, &req.support, &out.nominal);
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
    let weak = Pushers {
        max_force: 0.01,
        ..pushers()
    };
    let r = planner().plan(&request(Pose2::new(0.6, 0.0, 0.0), weak, 0.3));
    match r {
        Err(TransferError::NoFeasibleRelease { refusals }) => {
            assert!(!refusals.is_empty());
            assert!(refusals.iter().all(|r| matches!(
                r,
                Refusal::NetForce { .. } | Refusal::NoReleaseVelocity { .. }
            )));
        }
        other => panic!("expected NoFeasibleRelease, got {other:?}"),
    }
    assert!(matches!(
        planner().plan(&request(Pose2::new(0.6, 0.0, 0.0), pushers(), 0.0)),
        Err(TransferError::Setting { name: "reach", .. })
    ));
    let none = Pushers {
        count: 0,
        ..pushers()
    };
    assert!(matches!(
        planner().plan(&request(Pose2::new(0.6, 0.0, 0.0), none, 0.3)),
        Err(TransferError::Setting {
            name: "pushers.count",
            ..
        })
    ));
}

/// The example task of `docs/data/tasks/` loads (part path relative to the task file) and
/// transfers; bad task files are refused with a typed error.
#[test]
fn example_task_file() {
    let path = concat!(
        env!("CARGO_MANIFEST_DIR"),
        "/../docs/data/tasks/rectangle_transfer.json"
    );
    let mut loaded = TransferTask::load(path).unwrap();
    assert_eq!(loaded.request.controller, ControllerChoice::Backstepping);
    assert_eq!(loaded.request.support.mu(), 0.11);
    loaded.request.stage = StageChoice::IdealRelease;
    loaded.request.monte_carlo = None;
    let out = planner().plan(&loaded.request).unwrap();
    assert_eq!(out.status, TransferStatus::Reached);
    let dir = std::path::Path::new(path).parent().unwrap();
    let bad: TransferTask = serde_json::from_str(
        r#"{"part": {"polygon": [[0,0],[0.1,0],[0,0.1]], "areal_density": 10.0},
            "start": [0,0,0], "goal": [1,0,0], "reach": 0.3,
            "pushers": {"count": 2, "friction": 0.3, "max_force": 2.0}, "controller": "h-infinity"}"#,
    )
    .unwrap();
    // No support in the task nor in the inline part.
    assert!(matches!(
        bad.resolve(dir),
        Err(TransferError::Setting {
            name: "support",
            ..
        })
    ));
    let unknown = serde_json::from_str::<TransferTask>(
        r#"{"part": "x.json", "start": [0,0,0], "goal": [1,0,0], "reach": 0.3, "pushers": {"count": 2, "friction": 0.3, "max_force": 2.0}, "controller": "pid"}"#,
    );
    assert!(unknown.is_err());
}
