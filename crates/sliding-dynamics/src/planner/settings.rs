//! The planner's settings: the method, how the goal orientation is read, the budgets and
//! tolerances.

use crate::simulator::SimulationSettings;
use crate::SlidingError;
use serde::{Deserialize, Serialize};
use std::str::FromStr;

/// A release-velocity planning method.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, Default, Serialize, Deserialize)]
#[serde(rename_all = "kebab-case")]
pub enum Method {
    /// Ours: three unknowns, stop-event travel time, frozen-step Jacobians, dogleg trust
    /// region in the `w = q|q|` variables.
    #[default]
    TrustRegion,
    /// Algorithm 1: basic shooting with finite-difference Jacobians (4.36)–(4.42).
    BasicShooting,
    /// Algorithm 2: shooting with the Broyden update (4.43)–(4.48).
    Broyden,
    /// Algorithm 3: Broyden shooting with a line search (4.49)–(4.62).
    LineSearch,
}

impl Method {
    /// All methods, ours first.
    pub const ALL: [Method; 4] = [
        Method::TrustRegion,
        Method::BasicShooting,
        Method::Broyden,
        Method::LineSearch,
    ];

    /// The method's command-line name.
    pub fn name(&self) -> &'static str {
        match self {
            Method::TrustRegion => "trust-region",
            Method::BasicShooting => "basic-shooting",
            Method::Broyden => "broyden",
            Method::LineSearch => "line-search",
        }
    }

    /// The thesis's algorithm number, if it is one of the thesis's methods.
    pub fn thesis_algorithm(&self) -> Option<u8> {
        match self {
            Method::TrustRegion => None,
            Method::BasicShooting => Some(1),
            Method::Broyden => Some(2),
            Method::LineSearch => Some(3),
        }
    }
}

impl std::fmt::Display for Method {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.write_str(self.name())
    }
}

impl FromStr for Method {
    type Err = SlidingError;
    fn from_str(s: &str) -> Result<Self, Self::Err> {
        match s.trim().to_ascii_lowercase().replace('_', "-").as_str() {
            "trust-region" | "default" | "ours" => Ok(Method::TrustRegion),
            "basic-shooting" | "basic" | "alg1" | "algorithm-1" | "newton" => {
                Ok(Method::BasicShooting)
            }
            "broyden" | "alg2" | "algorithm-2" => Ok(Method::Broyden),
            "line-search" | "linesearch" | "alg3" | "algorithm-3" => Ok(Method::LineSearch),
            _ => Err(SlidingError::UnknownMethod(s.to_string())),
        }
    }
}

/// How the goal orientation is read.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default, Serialize, Deserialize)]
#[serde(rename_all = "kebab-case")]
pub enum GoalOrientation {
    /// θ_f exactly as given (turns count): the boundary condition (4.30).
    #[default]
    Exact,
    /// θ_f modulo 2π: the two branches nearest to the start orientation (one turning each
    /// way) are planned and the one with the least release kinetic energy is returned
    /// (the non-uniqueness noted at the end of §4.2).
    Modulo2Pi,
}

/// The largest iteration budget [`PlannerSettings::validate`] accepts: an iteration costs one
/// to a few slides (milliseconds each), so the ceiling is seconds to a minute of work.
pub const MAX_ITERATIONS: usize = 10_000;

/// Planner settings. Every field has a documented default.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(default)]
pub struct PlannerSettings {
    /// The method. Default [`Method::TrustRegion`].
    pub method: Method,
    /// Iteration budget (an iteration is one update of the unknowns; the thesis needs up to
    /// 184). Default `300`, at most [`MAX_ITERATIONS`].
    pub max_iterations: usize,
    /// Position tolerance on the pose at rest (m). Default `1e-9`.
    pub position_tolerance: f64,
    /// Orientation tolerance on the pose at rest (rad). Default `1e-9`.
    pub angle_tolerance: f64,
    /// The thesis's stop threshold ε on v_f (4.21), mixed units (m/s and rad/s). Used by the
    /// thesis's methods only. Default `1e-5`.
    pub epsilon: f64,
    /// Relative finite-difference step (Δσ_j of (4.37) relative to the unknown's scale, and
    /// the frozen-step perturbation of ours). Default `1e-7`.
    pub difference_step: f64,
    /// Exact or modulo-2π goal orientation. Default [`GoalOrientation::Exact`].
    pub orientation: GoalOrientation,
    /// The simulator's settings for every shot. Default [`SimulationSettings::default`].
    pub simulation: SimulationSettings,
    /// Record every iterate in [`ReleasePlan::history`](super::ReleasePlan::history). Default `true`.
    pub record_history: bool,
}

impl Default for PlannerSettings {
    fn default() -> Self {
        Self {
            method: Method::default(),
            max_iterations: 300,
            position_tolerance: 1e-9,
            angle_tolerance: 1e-9,
            epsilon: 1e-5,
            difference_step: 1e-7,
            orientation: GoalOrientation::default(),
            simulation: SimulationSettings::default(),
            record_history: true,
        }
    }
}

impl PlannerSettings {
    /// The default settings with another method.
    pub fn with_method(method: Method) -> Self {
        Self {
            method,
            ..Self::default()
        }
    }

    /// Checks every field against its documented range.
    pub fn validate(&self) -> Result<Self, SlidingError> {
        let pos = |name: &str, v: f64, hi: f64| {
            if v.is_finite() && v > 0.0 && v <= hi {
                Ok(())
            } else {
                Err(SlidingError::setting(
                    name,
                    format!("must be in (0, {hi}], got {v}"),
                ))
            }
        };
        SlidingError::count("max_iterations", self.max_iterations, 1, MAX_ITERATIONS)?;
        pos("position_tolerance", self.position_tolerance, 1.0)?;
        pos("angle_tolerance", self.angle_tolerance, 1.0)?;
        pos("epsilon", self.epsilon, 1.0)?;
        pos("difference_step", self.difference_step, 1e-2)?;
        self.simulation.validate()?;
        Ok(*self)
    }
}
