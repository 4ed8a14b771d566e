//! Task files and requests: both pose forms, the one support form (the task's or the part
//! file's), typed refusals that name the file, and the documented work ceilings.

use graspless_thesis_data::data_path;
use graspless_transfer::{
    ControllerChoice, MonteCarloRequest, StageChoice, TransferError, TransferPlanner,
    TransferSettings, TransferTask, MAX_RUNS,
};
use std::path::Path;

fn write(name: &str, text: &str) -> std::path::PathBuf {
    let dir = std::env::temp_dir().join(format!("graspless-transfer-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let path = dir.join(name);
    std::fs::write(&path, text).unwrap();
    path
}

fn inline_task(extra: &str) -> String {
    format!(
        r#"{{"part": {{"polygon": [[0,0],[0.06,0],[0.06,0.05],[0,0.05]], "areal_density": 36.45}},
            "goal": {{"x": 0.5, "y": 0.1, "theta": 0.6}}, "reach": 0.3,
            "pushers": {{"count": 2, "friction": 0.3, "max_force": 2.0}},
            "controller": "backstepping"{extra}}}"#
    )
}

#[test]
fn the_example_task_reads_with_the_part_files_support() {
    let loaded = TransferTask::load(data_path("tasks/rectangle_transfer.json")).unwrap();
    let r = &loaded.request;
    assert_eq!(r.support.mu(), 0.11);
    assert_eq!(r.support.gravity(), 9.8);
    assert_eq!(r.controller, ControllerChoice::Backstepping);
    assert_eq!(r.stage, StageChoice::Tracking);
    assert_eq!(
        r.monte_carlo,
        Some(MonteCarloRequest {
            friction_error: 0.1,
            runs: 100,
            seed: 7
        })
    );
    assert_eq!(loaded.settings, TransferSettings::default());
}

#[test]
fn poses_as_objects_or_arrays_and_a_default_start() {
    let dir = Path::new(".");
    let a: TransferTask =
        serde_json::from_str(&inline_task(r#", "support": {"mu": 0.2}"#)).unwrap();
    let b: TransferTask = serde_json::from_str(&inline_task(
        r#", "support": {"mu": 0.2}, "start": [0, 0, 0]"#,
    ))
    .unwrap();
    let (a, b) = (a.resolve(dir).unwrap(), b.resolve(dir).unwrap());
    assert_eq!(a.request.start, b.request.start);
    assert_eq!(a.request.goal.theta, 0.6);
    assert_eq!(a.request.support.mu(), 0.2);
}

#[test]
fn refusals_are_typed_and_name_the_file() {
    // No support in the task nor in the inline part.
    let t: TransferTask = serde_json::from_str(&inline_task("")).unwrap();
    assert!(matches!(
        t.resolve(Path::new(".")),
        Err(TransferError::Setting {
            name: "support",
            ..
        })
    ));
    // An unknown key: the message names the task file and the key.
    let path = write(
        "unknown.json",
        &inline_task(r#", "support": {"mu": 0.2}, "fricton": 1"#),
    );
    let e = TransferTask::load(&path).unwrap_err();
    assert!(matches!(e, TransferError::TaskFile { .. }), "{e:?}");
    let msg = e.to_string();
    assert!(
        msg.contains("unknown.json") && msg.contains("fricton"),
        "{msg}"
    );
    // The old `friction` key is not the support form.
    let path = write("old.json", &inline_task(r#", "friction": 0.2"#));
    assert!(matches!(
        TransferTask::load(&path),
        Err(TransferError::TaskFile { .. })
    ));
    // A support the model refuses.
    let path = write("bad_mu.json", &inline_task(r#", "support": {"mu": -1}"#));
    assert!(matches!(
        TransferTask::load(&path),
        Err(TransferError::TaskFile { .. })
    ));
    assert!(matches!(
        TransferTask::load("/nonexistent/task.json"),
        Err(TransferError::Io { .. })
    ));
}

#[test]
fn work_has_ceilings() {
    let dir = Path::new(".");
    let far = inline_task(r#", "support": {"mu": 0.2}"#).replace(
        r#""reach": 0.3"#,
        &format!(r#""reach": {}"#, 1.5 * graspless_transfer::MAX_REACH),
    );
    let t: TransferTask = serde_json::from_str(&far).unwrap();
    let refused = t.resolve(dir).and_then(|l| l.request.validate());
    assert!(
        matches!(
            refused,
            Err(TransferError::TooMuchWork { what: "reach", .. })
        ),
        "{refused:?}"
    );
    let runs = format!(r#", "support": {{"mu": 0.2}}, "runs": {}"#, MAX_RUNS + 1);
    let t: TransferTask = serde_json::from_str(&inline_task(&runs)).unwrap();
    assert!(matches!(
        t.resolve(dir),
        Err(TransferError::TooMuchWork { what: "runs", .. })
    ));
    let t: TransferTask = serde_json::from_str(&inline_task(
        r#", "support": {"mu": 0.2}, "settings": {"check_samples": 100000000}"#,
    ))
    .unwrap();
    assert!(matches!(
        t.resolve(dir),
        Err(TransferError::TooMuchWork {
            what: "check_samples",
            ..
        })
    ));
    let many = TransferSettings {
        release_fractions: vec![0.5; 65],
        ..TransferSettings::default()
    };
    assert!(matches!(
        TransferPlanner::new(many),
        Err(TransferError::TooMuchWork {
            what: "release_fractions",
            ..
        })
    ));
    let mut s = TransferSettings::default();
    s.tracking.contact_candidates = 1000;
    assert!(matches!(
        TransferPlanner::new(s),
        Err(TransferError::TooMuchWork {
            what: "tracking.contact_candidates",
            ..
        })
    ));
}
