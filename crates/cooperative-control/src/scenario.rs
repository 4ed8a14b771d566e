//! Scenarios: a part, its contacts, a trajectory, a controller and the run's settings, named
//! after the thesis sections or read from a JSON file (`docs/data/scenarios/*.json`).

use crate::closed_loop::{ClosedLoop, ClosedLoopRun, ClosedLoopSettings};
use crate::distribution::DistributionSettings;
use crate::error::ControlError;
use crate::law::Controller;
use crate::thesis::{self, Edge};
use crate::trajectory::TrajectorySpec;
use crate::{PlantState, PointContact, PushedPlant, SupportModel};
use graspless_core_types::{Pose2, Twist2};
use graspless_geometry::{Part, PartSpec};
use graspless_sliding_dynamics::SimulationSettings;
use nalgebra::Vector2;
use serde::{Deserialize, Serialize};

/// The named thesis scenarios.
pub const SCENARIOS: [&str; 4] = [
    "ch5-two-agent",
    "ch5-three-agent",
    "ch6-three-agent",
    "ch6-two-agent",
];

/// A contact in a scenario file: a body-frame boundary point and the contact friction.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct ContactSpec {
    /// Body-frame point on the boundary (m), COM at the origin.
    pub point: Vector2<f64>,
    /// Contact friction μᵢ ≥ 0.
    pub mu: f64,
}

/// The initial plant state (world frame) in a scenario file.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct InitialState {
    /// The pose.
    pub pose: Pose2,
    /// The velocity (ẋ, ẏ, θ̇), default at rest.
    #[serde(default)]
    pub velocity: Twist2,
}

/// A complete scenario.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Scenario {
    /// Name.
    pub name: String,
    /// The part (the part-file form).
    pub part: PartSpec,
    /// The support (the workspace's one support form).
    pub support: SupportModel,
    /// The contacts.
    pub contacts: Vec<ContactSpec>,
    /// The desired trajectory.
    pub trajectory: TrajectorySpec,
    /// The controller and gains.
    pub controller: Controller,
    /// The force distribution.
    #[serde(default)]
    pub distribution: DistributionSettings,
    /// The closed loop's settings.
    #[serde(default)]
    pub settings: ClosedLoopSettings,
    /// The plant's integrator settings (default).
    #[serde(default)]
    pub plant: SimulationSettings,
    /// The initial state.
    pub initial: InitialState,
}

/// A built scenario, ready to run.
#[derive(Debug, Clone)]
pub struct BuiltScenario {
    /// The closed loop.
    pub closed_loop: ClosedLoop,
    /// The trajectory.
    pub trajectory: TrajectorySpec,
    /// The initial state.
    pub initial: PlantState,
}

impl BuiltScenario {
    /// Runs the closed loop.
    pub fn run(&self) -> Result<ClosedLoopRun, ControlError> {
        self.closed_loop.run(&self.trajectory, self.initial)
    }
}

impl Scenario {
    /// A named thesis scenario (see [`SCENARIOS`]); `gamma` replaces γ of an H∞ scenario.
    pub fn thesis(name: &str, gamma: Option<f64>) -> Result<Self, ControlError> {
        let part = thesis::triangle()?;
        let (edges, trajectory, controller, distribution, initial): (&[Edge], _, _, _, _) =
            match name {
                "ch5-two-agent" => (
                    &[Edge::Ac, Edge::Bc],
                    thesis::trajectory_translation(),
                    thesis::backstepping(),
                    thesis::quadratic_distribution(),
                    [0.0; 3],
                ),
                "ch5-three-agent" => (
                    &[Edge::Ac, Edge::Bc, Edge::Ab],
                    thesis::trajectory_translation_rotation(),
                    thesis::backstepping(),
                    thesis::quadratic_distribution(),
                    [0.0; 3],
                ),
                "ch6-three-agent" => (
                    &[Edge::Ac, Edge::Bc, Edge::Ab],
                    thesis::trajectory_circle(),
                    Controller::thesis_h_infinity(gamma.unwrap_or(0.1)),
                    thesis::minmax_distribution(),
                    [1.0, 0.5, 0.2],
                ),
                "ch6-two-agent" => (
                    &[Edge::Ac, Edge::Bc],
                    thesis::trajectory_translation(),
                    Controller::thesis_h_infinity(gamma.unwrap_or(0.05)),
                    thesis::minmax_distribution(),
                    [0.0; 3],
                ),
                other => {
                    return Err(ControlError::Scenario(format!(
                        "unknown scenario {other:?} (expected one of: {})",
                        SCENARIOS.join(", ")
                    )))
                }
            };
        if gamma.is_some() && name.starts_with("ch5") {
            return Err(ControlError::setting(
                "gamma",
                "chapter 5 scenarios use backstepping, not H-infinity",
            ));
        }
        let contacts = thesis::edge_contacts(&part, edges)?
            .iter()
            .map(|c| ContactSpec {
                point: c.point,
                mu: c.mu,
            })
            .collect();
        let settings = ClosedLoopSettings {
            disturbance: if name.starts_with("ch6") { 0.1 } else { 0.0 },
            ..ClosedLoopSettings::default()
        };
        Ok(Scenario {
            name: name.to_string(),
            part: part.spec().clone(),
            support: thesis::support()?,
            contacts,
            trajectory,
            controller,
            distribution,
            settings,
            plant: SimulationSettings::default(),
            initial: InitialState {
                pose: Pose2::from(initial),
                velocity: Twist2::ZERO,
            },
        })
    }

    /// Parses a scenario file (JSON).
    pub fn from_json_str(text: &str) -> Result<Self, ControlError> {
        serde_json::from_str(text).map_err(|e| ControlError::Scenario(e.to_string()))
    }

    /// Reads a scenario file.
    pub fn from_file(path: impl AsRef<std::path::Path>) -> Result<Self, ControlError> {
        let path = path.as_ref();
        let text = std::fs::read_to_string(path).map_err(|e| {
            ControlError::Scenario(format!("cannot read scenario file {}: {e}", path.display()))
        })?;
        serde_json::from_str(&text)
            .map_err(|e| ControlError::Scenario(format!("scenario file {}: {e}", path.display())))
    }

    /// Validates and builds the closed loop (the support's deserialiser has checked it).
    pub fn build(&self) -> Result<BuiltScenario, ControlError> {
        let part = Part::from_spec(&self.part)?;
        if !self.trajectory.is_finite() {
            return Err(ControlError::setting(
                "trajectory",
                "coefficients must be finite",
            ));
        }
        let contacts = self
            .contacts
            .iter()
            .map(|c| PointContact::at_point(&part, c.point, c.mu))
            .collect::<Result<Vec<_>, _>>()?;
        let pose = self.initial.pose.validate()?;
        let v = self.initial.velocity;
        let twist = Twist2::try_new(v.vx, v.vy, v.omega)?;
        let model = PushedPlant::new(part, self.support.clone(), self.plant)?;
        let closed_loop = ClosedLoop::new(
            model,
            contacts,
            &self.controller,
            self.distribution.clone(),
            self.settings.clone(),
        )?;
        Ok(BuiltScenario {
            closed_loop,
            trajectory: self.trajectory,
            initial: PlantState { pose, twist },
        })
    }
}
