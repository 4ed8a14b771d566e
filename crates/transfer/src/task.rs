//! The transfer task file (`graspless run TASK.json`, documented in `docs/data-formats.md`):
//! a [`TransferRequest`] and the planner's [`TransferSettings`] in one JSON object.

use crate::error::{positive, TransferError};
use crate::request::{
    ControllerChoice, Feedback, FeedbackRequest, MonteCarloRequest, Pushers, StageChoice,
    TransferRequest,
};
use crate::sensors::SensorSettings;
use crate::settings::TransferSettings;
use crate::stage3::{TiltLimits, TiltSettings};
use graspless_core_types::Pose2;
use graspless_geometry::{Part, PartSpec, SupportModel};
use serde::{Deserialize, Serialize};
use std::path::{Path, PathBuf};

/// Where the part comes from: a path (relative to the task file) or an inline part.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(untagged)]
pub enum PartSource {
    /// A part file, relative to the task file's directory.
    Path(PathBuf),
    /// An inline part (the part file's form).
    Inline(Box<PartSpec>),
}

/// A transfer task as written in a task file.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct TransferTask {
    /// The part.
    pub part: PartSource,
    /// The support (the workspace's one support form; optional when the part file has one).
    #[serde(default)]
    pub support: Option<SupportModel>,
    /// Start pose of the part's COM (at rest; default the origin).
    #[serde(default)]
    pub start: Pose2,
    /// Goal pose of the part's COM.
    pub goal: Pose2,
    /// How far from its start the pushers may carry the part (m).
    pub reach: f64,
    /// The pushers.
    pub pushers: Pushers,
    /// `"backstepping"` or `"h-infinity"`.
    pub controller: ControllerChoice,
    /// Largest relative support-friction error of the Monte Carlo (default 0.1 with `runs`).
    #[serde(default)]
    pub friction_error: Option<f64>,
    /// Monte Carlo runs (default none).
    #[serde(default)]
    pub runs: Option<usize>,
    /// Monte Carlo seed (default 0).
    #[serde(default)]
    pub seed: Option<u64>,
    /// Planner settings (default).
    #[serde(default)]
    pub settings: Option<TransferSettings>,
    /// `"tracking"` (default) or `"ideal-release"`.
    #[serde(default)]
    pub acceleration_stage: StageChoice,
    /// The sensors (default [`SensorSettings::default`]).
    #[serde(default)]
    pub sensors: Option<SensorSettings>,
    /// `"none"` (default), `"identify"` (identify μ while pushing and correct the release) or
    /// `"identify+tilt"` (then steer the slide by the second platform's tilt: needs
    /// `platform2`).
    #[serde(default)]
    pub feedback: Feedback,
    /// The second platform beyond a boundary line (default none; the goal must lie on it).
    #[serde(default)]
    pub platform2: Option<Platform2>,
}

/// The task key `platform2`: the second platform (Fig. 1.2), left of the directed boundary
/// line, with its friction coefficient and its actuators' tilt limits.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Platform2 {
    /// Two points of the boundary line (m); the platform lies to the left of the first → second.
    pub boundary: [[f64; 2]; 2],
    /// Its support friction coefficient μ₂ (> 0).
    pub friction: f64,
    /// Largest |α|, |β| (rad; default 0.0873, 5°; at most [`crate::stage3::MAX_TILT`]).
    #[serde(default = "default_max_tilt")]
    pub max_tilt: f64,
    /// Largest rate of each angle (rad/s; default 0.2; at most
    /// [`crate::stage3::MAX_TILT_RATE`]).
    #[serde(default = "default_max_tilt_rate")]
    pub max_tilt_rate: f64,
    /// Largest acceleration of each angle (rad/s²; default 2; at most
    /// [`crate::stage3::MAX_TILT_ACCEL`]).
    #[serde(default = "default_max_tilt_accel")]
    pub max_tilt_accel: f64,
    /// Where the platform's two tilt axes cross (world, m; optional, default the midpoint of
    /// the boundary's two points: `graspless_geometry::SecondPlatform::pivot`): the point
    /// that does not move when it tilts, the lever of its motion's rotating-frame terms.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub pivot: Option<[f64; 2]>,
}

fn default_max_tilt() -> f64 {
    TiltLimits::default().max_tilt
}

fn default_max_tilt_rate() -> f64 {
    TiltLimits::default().max_tilt_rate
}

fn default_max_tilt_accel() -> f64 {
    TiltLimits::default().max_tilt_accel
}

impl Platform2 {
    /// The actuators' limits, checked.
    pub fn limits(&self) -> Result<TiltLimits, TransferError> {
        TiltLimits {
            max_tilt: self.max_tilt,
            max_tilt_rate: self.max_tilt_rate,
            max_tilt_accel: self.max_tilt_accel,
        }
        .validate()
    }
}

/// A task file read: the request and the planner's settings.
#[derive(Debug, Clone)]
pub struct LoadedTask {
    /// What to transfer.
    pub request: TransferRequest,
    /// The planner's settings.
    pub settings: TransferSettings,
}

impl TransferTask {
    /// Reads a task file; a relative part path is taken from the file's directory.
    pub fn load(path: impl AsRef<Path>) -> Result<LoadedTask, TransferError> {
        let path = path.as_ref();
        let text = std::fs::read_to_string(path).map_err(|source| TransferError::Io {
            path: path.display().to_string(),
            source,
        })?;
        let task: TransferTask =
            serde_json::from_str(&text).map_err(|source| TransferError::TaskFile {
                path: path.display().to_string(),
                source,
            })?;
        task.resolve(path.parent().unwrap_or(Path::new(".")))
    }

    /// Loads the part (relative paths from `dir`) and resolves the support (the task's, else
    /// the part file's).
    pub fn resolve(self, dir: &Path) -> Result<LoadedTask, TransferError> {
        let part = match &self.part {
            PartSource::Path(p) => {
                let full = if p.is_absolute() {
                    p.clone()
                } else {
                    dir.join(p)
                };
                Part::from_file(&full)?
            }
            PartSource::Inline(spec) => Part::from_spec(spec)?,
        };
        let mut support = match (&self.support, part.support()) {
            (Some(s), _) | (None, Some(s)) => s.clone(),
            (None, None) => {
                return Err(TransferError::setting(
                    "support",
                    "the task needs `support` (the part file has none)",
                ))
            }
        };
        let mut tilt = TiltSettings::default();
        if let Some(p2) = &self.platform2 {
            if support.second_platform().is_some() {
                return Err(TransferError::setting(
                    "platform2",
                    "given twice: in the task and in the support",
                ));
            }
            tilt.limits = p2.limits()?;
            positive("platform2.friction", p2.friction)?;
            support = support.with_second_platform(p2.boundary, p2.friction)?;
            if let Some(pivot) = p2.pivot {
                support = support.with_platform_pivot(pivot)?;
            }
        }
        let monte_carlo = match self.runs {
            Some(runs) if runs > 0 => Some(MonteCarloRequest {
                friction_error: self.friction_error.unwrap_or(0.1),
                runs,
                seed: self.seed.unwrap_or(0),
            }),
            _ => None,
        };
        let request = TransferRequest {
            part,
            support,
            start: self.start.validate()?,
            goal: self.goal.validate()?,
            reach: self.reach,
            pushers: self.pushers,
            controller: self.controller,
            stage: self.acceleration_stage,
            monte_carlo,
            feedback: FeedbackRequest {
                mode: self.feedback,
                sensors: self.sensors.unwrap_or_default(),
                tilt,
            },
        };
        request.validate()?;
        Ok(LoadedTask {
            request,
            settings: self.settings.unwrap_or_default().validate()?,
        })
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::stage3::{TiltController, TiltRequest};
    use graspless_cooperative_control::PlantState;
    use graspless_core_types::Twist2;

    /// An inline task with a second platform whose keys end in `extra`.
    fn task(extra: &str) -> TransferTask {
        serde_json::from_str(&format!(
            r#"{{"part": {{"polygon": [[-0.03,-0.02],[0.03,-0.02],[0.03,0.02],[-0.03,0.02]],
                 "areal_density": 36.45}},
                "support": {{"mu": 0.1}},
                "goal": {{"x": 0.4, "y": 0.02, "theta": 0.0}}, "reach": 0.1,
                "pushers": {{"count": 2, "friction": 0.3, "max_force": 2.0}},
                "controller": "backstepping", "feedback": "identify+tilt",
                "platform2": {{"boundary": [[0.2, 1], [0.2, -1]], "friction": 0.12{extra}}}}}"#
        ))
        .unwrap()
    }

    /// `platform2.pivot`: optional (absent, the boundary's midpoint, as before the key), read
    /// into the support, written back only when given, and the support's own serde form
    /// carries it (`platform2.pivot` of the support form) through a round trip.
    #[test]
    fn the_pivot_key_reads_defaults_and_round_trips() {
        let plain = task("");
        assert_eq!(plain.platform2.unwrap().pivot, None);
        let written = serde_json::to_string(&plain).unwrap();
        assert!(!written.contains("pivot"), "{written}");
        let loaded = plain.clone().resolve(Path::new(".")).unwrap();
        let second = loaded.request.support.second_platform().unwrap();
        assert_eq!(second.pivot(), nalgebra::Vector2::new(0.2, 0.0));

        let given = task(r#", "pivot": [0.4, 0.02]"#);
        assert_eq!(given.platform2.unwrap().pivot, Some([0.4, 0.02]));
        let back: TransferTask =
            serde_json::from_str(&serde_json::to_string(&given).unwrap()).unwrap();
        assert_eq!(back, given);
        let support = given.resolve(Path::new(".")).unwrap().request.support;
        assert_eq!(
            support.second_platform().unwrap().pivot(),
            nalgebra::Vector2::new(0.4, 0.02)
        );
        let text = serde_json::to_string(&support).unwrap();
        assert!(text.contains(r#""pivot":[0.4,0.02]"#), "{text}");
        let again: SupportModel = serde_json::from_str(&text).unwrap();
        assert_eq!(again, support);
        // A non-finite pivot is refused (the parser refuses NaN; a huge one by its check).
        let e = task(r#", "pivot": [1e300, 0]"#).resolve(Path::new("."));
        assert!(e.is_err(), "{e:?}");
    }

    /// A given pivot changes the run: the platform's motion takes its lever from it, so the
    /// same stage-3 run with the pivot at the goal instead of on the line (20 cm away) ends
    /// elsewhere (by more than the noise-free run's rounding; both still land).
    #[test]
    fn a_given_pivot_changes_the_stage3_run() {
        let runs: Vec<_> = ["", r#", "pivot": [0.4, 0.02]"#]
            .into_iter()
            .map(|extra| {
                let loaded = task(extra).resolve(Path::new(".")).unwrap();
                let r = &loaded.request;
                let release = PlantState {
                    pose: Pose2::IDENTITY,
                    twist: Twist2::new(0.93, 0.0, 0.0),
                };
                TiltController::new(r.feedback.tilt)
                    .unwrap()
                    .run(
                        &TiltRequest {
                            part: &r.part,
                            model: &r.support,
                            truth: &r.support.with_second_mu(0.11).unwrap(),
                            goal: r.goal,
                            release,
                            believed_velocity: release.twist,
                            sensors: r.feedback.sensors,
                            seed: 5,
                            first_mu_sigma: None,
                        },
                        false,
                    )
                    .unwrap()
            })
            .collect();
        let moved = (runs[0].final_pose.position() - runs[1].final_pose.position()).norm();
        eprintln!("the pivot at the goal moves the end by {moved:.3e} m");
        assert!(moved > 1e-7, "{moved}");
        for r in &runs {
            assert!(r.position_error < 1e-3, "{:?}", r.final_pose);
        }
    }
}
