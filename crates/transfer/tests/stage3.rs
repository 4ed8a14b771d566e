//! Stage 3 in the transfer (issue 17): the task keys `platform2` and `feedback:
//! "identify+tilt"` and their typed refusals, and one run of the example task with the
//! second platform's friction off, open loop against identify + tilt. The stage-3 loop is
//! judged here by the plant it runs on; the independent reference slider with the tilt term
//! (`tests/src/`) judges it in the workspace's tests.

use graspless_cooperative_control::PlantState;
use graspless_core_types::strategies::cases;
use graspless_core_types::{Pose2, Twist2};
use graspless_geometry::{Part, SupportModel};
use graspless_thesis_data::data_path;
use graspless_transfer::sensors::SensorSettings;
use graspless_transfer::{
    execute_with, Feedback, ReleaseOrientation, RunMode, TiltLimits, TiltStatus, TrackedRelease,
    TransferError, TransferPlanner, TransferTask,
};
use graspless_transfer::{TiltController, TiltRequest, TiltSettings};
use proptest::prelude::*;
use std::path::Path;

fn inline_task(extra: &str) -> String {
    format!(
        r#"{{"part": {{"polygon": [[0,0],[0.06,0],[0.06,0.05],[0,0.05]], "areal_density": 36.45}},
            "support": {{"mu": 0.11}},
            "goal": {{"x": 0.5, "y": 0.1, "theta": 0.6}}, "reach": 0.3,
            "pushers": {{"count": 2, "friction": 0.3, "max_force": 2.0}},
            "controller": "backstepping"{extra}}}"#
    )
}

fn resolve(extra: &str) -> Result<graspless_transfer::LoadedTask, TransferError> {
    let task: TransferTask = serde_json::from_str(&inline_task(extra)).unwrap();
    task.resolve(Path::new("."))
}

#[test]
fn the_example_task_with_a_second_platform_reads() {
    let loaded = TransferTask::load(data_path("tasks/rectangle_two_platforms.json")).unwrap();
    let r = &loaded.request;
    let second = r.support.second_platform().unwrap();
    assert_eq!(second.mu(), 0.13);
    assert!(second.contains(r.goal.position()) && !second.contains(r.start.position()));
    assert_eq!(r.feedback.mode, Feedback::IdentifyTilt);
    assert_eq!(
        r.feedback.tilt.limits,
        TiltLimits {
            max_tilt: 0.0873,
            max_tilt_rate: 0.2,
            max_tilt_accel: 10.0
        }
    );
}

#[test]
fn platform2_keys_and_their_refusals() {
    let ok = resolve(
        r#", "platform2": {"boundary": [[0.4, 1], [0.4, -1]], "friction": 0.12},
            "feedback": "identify+tilt""#,
    )
    .unwrap();
    // The limits default.
    assert_eq!(ok.request.feedback.tilt.limits, TiltLimits::default());
    // The goal on the first platform: the line directed the other way.
    let e = resolve(r#", "platform2": {"boundary": [[0.4, -1], [0.4, 1]], "friction": 0.12}"#);
    assert!(
        matches!(
            e,
            Err(TransferError::Setting {
                name: "platform2",
                ..
            })
        ),
        "{e:?}"
    );
    // identify+tilt without a second platform.
    let e = resolve(r#", "feedback": "identify+tilt""#);
    assert!(
        matches!(
            e,
            Err(TransferError::Setting {
                name: "feedback",
                ..
            })
        ),
        "{e:?}"
    );
    // Limits beyond the model's ceilings, a non-positive friction.
    for (extra, name) in [
        (r#""max_tilt": 0.5"#, "platform2.max_tilt"),
        (r#""max_tilt_rate": 0"#, "platform2.max_tilt_rate"),
        (r#""max_tilt": -0.01"#, "platform2.max_tilt"),
        (r#""max_tilt_accel": 11"#, "platform2.max_tilt_accel"),
        (r#""max_tilt_accel": 0"#, "platform2.max_tilt_accel"),
    ] {
        let e = resolve(&format!(
            r#", "platform2": {{"boundary": [[0.4, 1], [0.4, -1]], "friction": 0.12, {extra}}}"#
        ));
        assert!(
            matches!(&e, Err(TransferError::Setting { name: n, .. }) if *n == name),
            "{extra}: {e:?}"
        );
    }
    let e = resolve(r#", "platform2": {"boundary": [[0.4, 1], [0.4, -1]], "friction": 0}"#);
    assert!(e.is_err(), "{e:?}");
    // Given twice (in the support too).
    let twice = inline_task(
        r#", "platform2": {"boundary": [[0.4, 1], [0.4, -1]], "friction": 0.12}"#,
    )
    .replace(
        r#""support": {"mu": 0.11}"#,
        r#""support": {"mu": 0.11, "platform2": {"boundary": [[0.4, 1], [0.4, -1]], "mu": 0.1}}"#,
    );
    let task: TransferTask = serde_json::from_str(&twice).unwrap();
    let e = task.resolve(Path::new("."));
    assert!(
        matches!(
            e,
            Err(TransferError::Setting {
                name: "platform2",
                ..
            })
        ),
        "{e:?}"
    );
    // An unknown key of platform2 and an unknown feedback are refused by the parser.
    for extra in [
        r#", "platform2": {"boundary": [[0.4, 1], [0.4, -1]], "friction": 0.12, "tilt": 1}"#,
        r#", "feedback": "tilt""#,
    ] {
        assert!(serde_json::from_str::<TransferTask>(&inline_task(extra)).is_err());
    }
}

#[test]
fn identify_and_tilt_lands_where_open_loop_misses() {
    let loaded = TransferTask::load(data_path("tasks/rectangle_two_platforms.json")).unwrap();
    let r = &loaded.request;
    let planner = TransferPlanner::new(loaded.settings.clone()).unwrap();
    let cand = planner
        .candidate(r, 0.3, ReleaseOrientation::Goal)
        .unwrap()
        .unwrap();
    let stage = TrackedRelease::new(
        r.controller,
        r.pushers,
        r.support.clone(),
        loaded.settings.tracking,
    )
    .unwrap();
    let prepared = stage.prepare_tracking(&r.part, &cand).unwrap().unwrap();
    // Both platforms 8 % more slippery than the nominal.
    let truth = r
        .support
        .with_mu(0.92 * 0.11)
        .unwrap()
        .with_second_mu(0.92 * 0.13)
        .unwrap();
    let mut mode = RunMode::open_loop(&r.support);
    mode.feedback = r.feedback;
    mode.feedback.mode = Feedback::None;
    let open = execute_with(&r.part, &cand, &prepared, &mode, &truth, 3, false).unwrap();
    // Open loop slides on by about 8 % of the slide (~2 cm).
    assert!(open.position_error > 5e-3, "{}", open.position_error);
    mode.feedback.mode = Feedback::IdentifyTilt;
    let tilt = execute_with(&r.part, &cand, &prepared, &mode, &truth, 3, true).unwrap();
    let s3 = tilt.stage3.as_ref().unwrap();
    assert_eq!(s3.status, TiltStatus::Reached);
    // The transfer's tolerances (1 mm, 0.01 rad).
    assert!(
        tilt.position_error < 1e-3 && tilt.orientation_error < 1e-2,
        "{tilt:?}"
    );
    // μ₂ identified within three of its standard deviations.
    let id = &s3.identification;
    assert!(
        (id.mu - 0.92 * 0.13).abs() < 3.0 * id.sigma,
        "{} ± {}",
        id.mu,
        id.sigma
    );
    // The actuators stayed in their limits at every tick.
    let lim = r.feedback.tilt.limits;
    assert!(s3.peak_tilt <= lim.max_tilt && s3.peak_rate <= lim.max_tilt_rate);
    assert!(s3
        .samples
        .iter()
        .all(|s| s.tilt.magnitude() <= lim.max_tilt));
}

/// Any float, the awkward ones included.
fn any_float() -> impl Strategy<Value = f64> {
    prop_oneof![
        Just(f64::NAN),
        Just(f64::INFINITY),
        Just(-1.0),
        Just(0.0),
        Just(1e300),
        -1.0..1.0f64,
        1e-12..100.0f64,
    ]
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(cases(16)))]

    /// Arbitrary settings: the controller is built or refused with a typed setting error,
    /// never a panic.
    #[test]
    fn arbitrary_settings_are_accepted_or_refused_by_name(
        max_tilt in any_float(), rate in any_float(), duration in any_float(),
        share in any_float(), noise in any_float(),
    ) {
        let s = TiltSettings {
            limits: TiltLimits { max_tilt, max_tilt_rate: rate, ..TiltLimits::default() },
            duration,
            pull_share: share,
            model_noise: noise,
            ..TiltSettings::default()
        };
        match TiltController::new(s) {
            Ok(c) => prop_assert_eq!(*c.settings(), s),
            Err(e) => prop_assert!(matches!(e, TransferError::Setting { .. }), "{e:?}"),
        }
    }

    /// Arbitrary releases towards a goal on the second platform: a run ends with a status
    /// (at most its duration) inside the limits at every tick, or a typed error.
    #[test]
    fn arbitrary_releases_end_with_a_status_inside_the_limits(
        speed in 0.0..2.0f64, heading in -0.5..0.5f64, spin in -3.0..3.0f64,
        gy in -0.05..0.05f64, f1 in 0.9..1.1f64, f2 in 0.9..1.1f64, seed in any::<u64>(),
    ) {
        let part = Part::polygon(
            &[[-0.03, -0.02], [0.03, -0.02], [0.03, 0.02], [-0.03, 0.02]],
            36.45,
        ).unwrap();
        let model = SupportModel::with_friction(0.1).unwrap()
            .with_second_platform([[0.2, 1.0], [0.2, -1.0]], 0.12).unwrap();
        let truth = model.with_mu(0.1 * f1).unwrap().with_second_mu(0.12 * f2).unwrap();
        let release = PlantState {
            pose: Pose2::IDENTITY,
            twist: Twist2::new(speed * heading.cos(), speed * heading.sin(), spin),
        };
        let settings = TiltSettings { duration: 5.0, ..TiltSettings::default() };
        let run = TiltController::new(settings).unwrap().run(
            &TiltRequest {
                part: &part,
                model: &model,
                truth: &truth,
                goal: Pose2::new(0.4, gy, 0.0),
                release,
                believed_velocity: release.twist,
                sensors: SensorSettings::default(),
                seed,
                first_mu_sigma: None,
            },
            true,
        ).unwrap();
        let lim = settings.limits;
        prop_assert!(run.duration <= 5.0 + 1e-9);
        prop_assert!(run.peak_tilt <= lim.max_tilt && run.peak_rate <= lim.max_tilt_rate);
        prop_assert!(run.samples.iter().all(|s| s.tilt.magnitude() <= lim.max_tilt));
        prop_assert!(run.final_pose.x.is_finite() && run.identification.mu.is_finite());
        if run.status == TiltStatus::Reached {
            prop_assert!(run.position_error <= 1e-3 && run.orientation_error <= 1e-2);
        }
    }
}
