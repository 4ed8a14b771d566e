//! The transfer task file (`graspless run TASK.json`, documented in `docs/data-formats.md`):
//! a [`TransferRequest`] and the planner's [`TransferSettings`] in one JSON object.

use crate::error::TransferError;
use crate::request::{
    ControllerChoice, Feedback, FeedbackRequest, MonteCarloRequest, Pushers, StageChoice,
    TransferRequest,
};
use crate::sensors::SensorSettings;
use crate::settings::TransferSettings;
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
    /// `"none"` (default) or `"identify"` (identify μ while pushing and correct the release).
    #[serde(default)]
    pub feedback: Feedback,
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
        let support = match (&self.support, part.support()) {
            (Some(s), _) | (None, Some(s)) => s.clone(),
            (None, None) => {
                return Err(TransferError::setting(
                    "support",
                    "the task needs `support` (the part file has none)",
                ))
            }
        };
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
            },
        };
        request.validate()?;
        Ok(LoadedTask {
            request,
            settings: self.settings.unwrap_or_default().validate()?,
        })
    }
}
