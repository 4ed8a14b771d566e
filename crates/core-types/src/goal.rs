//! How far a reached pose is from a goal: the one goal-error type every planner reports.

use crate::angle::wrap_pi;
use crate::Pose2;
use serde::{Deserialize, Serialize};

/// The distance of a reached pose from a goal pose.
///
/// Position and orientation are kept apart (metres and radians do not add); a tolerance is
/// stated in both units ([`GoalError::within`]). Orientation is compared either exactly (turns
/// count: a slide that must end after one full turn has not arrived at θ + 0) or modulo 2π.
///
/// ```
/// use graspless_core_types::{GoalError, Pose2};
/// use std::f64::consts::TAU;
/// let goal = Pose2::new(1.0, 0.0, 0.5);
/// let reached = Pose2::new(1.0, 0.003, 0.5 + TAU);
/// let modulo = GoalError::modulo_turn(&reached, &goal);
/// assert!((modulo.position - 0.003).abs() < 1e-15 && modulo.orientation < 1e-12);
/// assert!(modulo.within(0.005, 1e-9));
/// let exact = GoalError::exact(&reached, &goal);
/// assert!((exact.orientation - TAU).abs() < 1e-12 && !exact.within(0.005, 1e-9));
/// ```
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct GoalError {
    /// Distance between the reached and goal positions (m).
    pub position: f64,
    /// Orientation difference (rad, ≥ 0): `|θ − θ_goal|`, or wrapped to [0, π] when
    /// `modulo_turn`.
    pub orientation: f64,
    /// Whether orientations were compared modulo 2π.
    pub modulo_turn: bool,
}

impl GoalError {
    /// No error at all.
    pub const ZERO: GoalError = GoalError {
        position: 0.0,
        orientation: 0.0,
        modulo_turn: false,
    };

    /// The error of `reached` against `goal`, orientation compared modulo 2π when
    /// `modulo_turn`, exactly otherwise.
    pub fn between(reached: &Pose2, goal: &Pose2, modulo_turn: bool) -> Self {
        let d = reached.theta - goal.theta;
        Self {
            position: reached.distance(goal),
            orientation: if modulo_turn {
                wrap_pi(d).abs()
            } else {
                d.abs()
            },
            modulo_turn,
        }
    }

    /// Orientation compared exactly (turns count).
    pub fn exact(reached: &Pose2, goal: &Pose2) -> Self {
        Self::between(reached, goal, false)
    }

    /// Orientation compared modulo 2π.
    pub fn modulo_turn(reached: &Pose2, goal: &Pose2) -> Self {
        Self::between(reached, goal, true)
    }

    /// Whether both parts are within their tolerances (m, rad). NaN is never within.
    pub fn within(&self, position: f64, orientation: f64) -> bool {
        self.position <= position && self.orientation <= orientation
    }

    /// Whether both parts are finite.
    pub fn is_finite(&self) -> bool {
        self.position.is_finite() && self.orientation.is_finite()
    }

    /// The larger of the two parts (m and rad mixed: only for ranking errors, never for a
    /// tolerance).
    pub fn max_component(&self) -> f64 {
        self.position.max(self.orientation)
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use std::f64::consts::PI;

    #[test]
    fn wraps_only_modulo() {
        let g = Pose2::new(0.0, 0.0, PI - 0.1);
        let r = Pose2::new(3.0, 4.0, -PI + 0.1);
        let m = GoalError::modulo_turn(&r, &g);
        assert!((m.position - 5.0).abs() < 1e-12);
        assert!((m.orientation - 0.2).abs() < 1e-12);
        let e = GoalError::exact(&r, &g);
        assert!((e.orientation - (2.0 * PI - 0.2)).abs() < 1e-12);
    }

    #[test]
    fn nan_is_never_within() {
        let e = GoalError::exact(&Pose2::new(f64::NAN, 0.0, 0.0), &Pose2::IDENTITY);
        assert!(!e.within(1.0, 1.0) && !e.is_finite());
    }
}
