//! The transfer task file (`graspless run TASK.json`, documented in `docs/data-formats.md`).

use super::{AccelerationStage, IdealRelease, Pushers, TrackedRelease, TransferSettings};
use crate::AgentError;
use graspless_core_types::Pose2;
use graspless_geometry::{Part, PartSpec};
use graspless_geometry::{SupportModel, DEFAULT_GRAVITY};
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

/// The controller that tracks the acceleration trajectory.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "kebab-case")]
pub enum ControllerChoice {
    /// Backstepping with QP force distribution (ch. 5).
    Backstepping,
    /// H-infinity with min-max LP force distribution (ch. 6).
    HInfinity,
}

/// What delivers the part to the release.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default, Serialize, Deserialize)]
#[serde(rename_all = "kebab-case")]
pub enum StageChoice {
    /// Cooperative pushers track the trajectory on the plant (default).
    #[default]
    Tracking,
    /// The planned release state is handed over exactly (the slide stage alone).
    IdealRelease,
}

/// A transfer task.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct TransferTask {
    /// The part.
    pub part: PartSource,
    /// Start pose `[x, y, θ]` (at rest).
    pub start: [f64; 3],
    /// Goal pose `[x, y, θ]`.
    pub goal: [f64; 3],
    /// How far from its start the pushers may carry the part (m).
    pub reach: f64,
    /// SupportModel friction μ (optional when the part file has `friction`).
    #[serde(default)]
    pub friction: Option<f64>,
    /// Gravity (m/s², default 9.8).
    #[serde(default)]
    pub gravity: Option<f64>,
    /// The pushers.
    pub pushers: Pushers,
    /// `"backstepping"` or `"h-infinity"`.
    pub controller: ControllerChoice,
    /// Largest relative support-friction error of the Monte Carlo (e.g. 0.1).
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
}

/// A task with its part loaded and its support resolved.
#[derive(Debug, Clone)]
pub struct LoadedTask {
    /// The task as read.
    pub task: TransferTask,
    /// The part.
    pub part: Part,
    /// The nominal support.
    pub support: SupportModel,
}

impl LoadedTask {
    /// The task's acceleration stage ([`StageChoice::Tracking`] designed on the nominal
    /// support with the task's pushers, controller and tracking settings, or
    /// [`IdealRelease`]).
    pub fn acceleration_stage(&self) -> Result<Box<dyn AccelerationStage>, AgentError> {
        Ok(match self.task.acceleration_stage {
            StageChoice::Tracking => Box::new(TrackedRelease::new(
                self.task.controller,
                self.task.pushers,
                self.support.clone(),
                self.task.settings.clone().unwrap_or_default().tracking,
            )?),
            StageChoice::IdealRelease => Box::new(IdealRelease),
        })
    }
}

impl TransferTask {
    /// Reads a task file; a relative part path is taken from the file's directory.
    pub fn load(path: impl AsRef<Path>) -> Result<LoadedTask, AgentError> {
        let path = path.as_ref();
        let text = std::fs::read_to_string(path).map_err(|source| AgentError::Io {
            path: path.display().to_string(),
            source,
        })?;
        let task: TransferTask = serde_json::from_str(&text)?;
        task.resolve(path.parent().unwrap_or(Path::new(".")))
    }

    /// Loads the part (relative paths from `dir`) and resolves the support.
    pub fn resolve(self, dir: &Path) -> Result<LoadedTask, AgentError> {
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
        let mu = match (self.friction, part.friction()) {
            (Some(mu), _) | (None, Some(mu)) => mu,
            (None, None) => {
                return Err(AgentError::setting(
                    "friction",
                    "the task needs `friction` (the part file has none)",
                ))
            }
        };
        let support = SupportModel::new(mu, self.gravity.unwrap_or(DEFAULT_GRAVITY))?;
        self.start_pose()?;
        self.goal_pose()?;
        Ok(LoadedTask {
            task: self,
            part,
            support,
        })
    }

    /// The start pose.
    pub fn start_pose(&self) -> Result<Pose2, AgentError> {
        Ok(Pose2::try_new(self.start[0], self.start[1], self.start[2])?)
    }

    /// The goal pose.
    pub fn goal_pose(&self) -> Result<Pose2, AgentError> {
        Ok(Pose2::try_new(self.goal[0], self.goal[1], self.goal[2])?)
    }
}
