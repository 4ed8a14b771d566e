//! Settings of the referee and the planner, with documented defaults (`Default` +
//! `validate`).

use super::FenceError;
use graspless_geometry::FingerSpacing;
use serde::{Deserialize, Serialize};

/// Settings of the quasi-static referee ([`super::FenceReferee`]).
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(default)]
pub struct RefereeSettings {
    /// Coulomb friction between fingers and part, μ_f ≥ 0 (default 0: the thesis's
    /// frictionless fingers, assumption 4 of §3.1.1).
    pub finger_friction: f64,
    /// Finger radius (m, ≥ 0; default 0, the thesis's point fingers). A point finger is
    /// modelled as a disk of radius [`RefereeSettings::POINT_RADIUS`] so that its contact
    /// normal is defined at the part's corners.
    pub finger_radius: f64,
    /// The pusher simulator's steps, tolerances and budgets
    /// ([`crate::pusher::PushSettings`], its defaults; serialised flat beside the fields
    /// above).
    #[serde(flatten)]
    pub simulation: crate::pusher::PushSettings,
}

impl RefereeSettings {
    /// The radius (m) a point finger is given internally.
    pub const POINT_RADIUS: f64 = crate::pusher::Finger::POINT_RADIUS;

    /// Checks every field against its documented range.
    pub fn validate(&self) -> Result<Self, FenceError> {
        self.finger().validate()?;
        self.simulation.validate()?;
        Ok(*self)
    }

    /// The radius used for contact geometry (m).
    pub fn effective_radius(&self) -> f64 {
        self.finger().effective_radius()
    }

    /// Each finger of the fence.
    pub fn finger(&self) -> crate::pusher::Finger {
        crate::pusher::Finger {
            radius: self.finger_radius,
            friction: self.finger_friction,
        }
    }

    /// The pusher simulator's settings.
    pub fn push_settings(&self) -> crate::pusher::PushSettings {
        self.simulation
    }
}

impl Default for RefereeSettings {
    fn default() -> Self {
        Self {
            finger_friction: 0.0,
            finger_radius: 0.0,
            simulation: crate::pusher::PushSettings::default(),
        }
    }
}

/// Settings of the planner ([`super::FencePlanner`]).
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(default)]
pub struct FenceSettings {
    /// Finger spacing `(x_a2, y_a2)`; `None` (default) lets the library choose it
    /// ([`super::choose_spacing`]).
    pub spacing: Option<FingerSpacing>,
    /// The referee used to compute the minimum push distances M_n (ERRATA 8).
    pub referee: RefereeSettings,
    /// Gap (m, ≥ 0) between the fingers and the part when the fingers are set up for a
    /// push; it is part of every push distance (default 1e-3).
    pub approach_clearance: f64,
    /// Reorientations of non-equilibrium pushes are kept this far (rad, ≥ 0) inside the
    /// basin (θ₋, θ₊) (default 0.02 ≈ 1.1°).
    pub basin_margin: f64,
    /// A non-equilibrium push has arrived when the part is within this of its equilibrium
    /// orientation (rad, > 0; default 1e-4); M_n is the travel to get there.
    pub settle_tolerance: f64,
    /// Factor (≥ 1) applied to the referee's M_n for a push distance (default 1.1).
    pub min_push_factor: f64,
    /// Smallest usable reorientation of one non-equilibrium push (rad, > 0; default 0.05):
    /// a spacing whose usable basin is narrower on both sides would need hundreds of pushes
    /// for a large turn, so the planner refuses it (and, choosing the spacing itself, tries
    /// the next candidate).
    pub min_usable_turn: f64,
    /// Cost of setting up one push, in metres of push distance (≥ 0; default 0.05). The
    /// plan cost is the total push distance plus this per push.
    pub setup_cost: f64,
    /// Bounds of the sequence search ([`SearchSettings`]).
    pub search: SearchSettings,
    /// Single-finger-first pushes and their capture scan ([`SingleFingerSettings`]).
    pub single_finger: SingleFingerSettings,
}

impl FenceSettings {
    /// Checks every field against its documented range.
    pub fn validate(&self) -> Result<Self, FenceError> {
        let check = |name, v: f64, lo: f64, strict: bool| {
            let ok = v.is_finite() && if strict { v > lo } else { v >= lo };
            if ok {
                Ok(())
            } else {
                Err(FenceError::setting(
                    name,
                    format!(
                        "must be finite and {} {lo}, got {v}",
                        if strict { ">" } else { "≥" }
                    ),
                ))
            }
        };
        self.referee.validate()?;
        check("approach_clearance", self.approach_clearance, 0.0, false)?;
        check("basin_margin", self.basin_margin, 0.0, false)?;
        check("settle_tolerance", self.settle_tolerance, 0.0, true)?;
        check("min_push_factor", self.min_push_factor, 1.0, false)?;
        check("min_usable_turn", self.min_usable_turn, 0.0, true)?;
        check("setup_cost", self.setup_cost, 0.0, false)?;
        if let Some(s) = self.spacing {
            FingerSpacing::new(s.x_a2, s.y_a2)?;
        }
        self.search.validate()?;
        self.single_finger.validate()?;
        Ok(*self)
    }
}

impl Default for FenceSettings {
    fn default() -> Self {
        Self {
            spacing: None,
            referee: RefereeSettings::default(),
            approach_clearance: 1e-3,
            basin_margin: 0.02,
            settle_tolerance: 1e-4,
            min_push_factor: 1.1,
            min_usable_turn: 0.05,
            setup_cost: 0.05,
            search: SearchSettings::default(),
            single_finger: SingleFingerSettings::default(),
        }
    }
}

/// Bounds of the planner's search over push sequences (the plan is optimal for the cost
/// within them; see [`super::planner`]).
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(default)]
pub struct SearchSettings {
    /// Non-equilibrium pushes beyond the fewest a direction needs (0 ..=
    /// [`SearchSettings::MAX_EXTRA_PUSHES`]; default 2).
    pub extra_pushes: usize,
    /// Most opposite-direction (reversal) pushes before the main sequence (0 ..=
    /// [`SearchSettings::MAX_REVERSALS`]; default 2).
    pub max_reversals: usize,
    /// Reorientation grid per push over the usable basin (2 ..=
    /// [`SearchSettings::MAX_ANGLE_GRID`]; default 6 values per side).
    pub angle_grid: usize,
    /// Coordinate-descent sweeps refining the angles of the best sequence (0 ..=
    /// [`SearchSettings::MAX_REFINE_SWEEPS`]; default 2).
    pub refine_sweeps: usize,
}

impl SearchSettings {
    /// Ceiling of [`SearchSettings::extra_pushes`]: the search's work ceilings keep it bounded.
    pub const MAX_EXTRA_PUSHES: usize = 6;
    /// Ceiling of [`SearchSettings::max_reversals`].
    pub const MAX_REVERSALS: usize = 4;
    /// Ceiling of [`SearchSettings::angle_grid`].
    pub const MAX_ANGLE_GRID: usize = 64;
    /// Ceiling of [`SearchSettings::refine_sweeps`].
    pub const MAX_REFINE_SWEEPS: usize = 16;

    /// Checks the bounds (each field within its ceiling); returns the checked copy.
    pub fn validate(&self) -> Result<Self, FenceError> {
        for (name, v, lo, hi) in [
            (
                "search.extra_pushes",
                self.extra_pushes,
                0,
                Self::MAX_EXTRA_PUSHES,
            ),
            (
                "search.max_reversals",
                self.max_reversals,
                0,
                Self::MAX_REVERSALS,
            ),
            (
                "search.angle_grid",
                self.angle_grid,
                2,
                Self::MAX_ANGLE_GRID,
            ),
            (
                "search.refine_sweeps",
                self.refine_sweeps,
                0,
                Self::MAX_REFINE_SWEEPS,
            ),
        ] {
            FenceError::count(name, v, lo, hi)?;
        }
        Ok(*self)
    }
}

impl Default for SearchSettings {
    fn default() -> Self {
        Self {
            extra_pushes: 2,
            max_reversals: 2,
            angle_grid: 6,
            refine_sweeps: 2,
        }
    }
}

/// Single-finger-first non-equilibrium pushes (§3.3.2, Fig. 3.15a): pushes begun by one
/// finger that turn the part into two-point contact, found by the capture scan of
/// [`super::planner::capture`] and confirmed in the referee.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(default)]
pub struct SingleFingerSettings {
    /// Plan single-finger-first pushes (default `true`); `false` keeps only pushes that
    /// start in two-point contact on the branch (the planner before them).
    pub enabled: bool,
    /// Step in θ_n between the scanned reorientations beyond the branch (rad, > 0;
    /// default 0.15 ≈ 8.6°).
    pub scan_step: f64,
    /// Lateral first-contact positions per scanned reorientation, across the part's width
    /// (3 … 64; default 16).
    pub lateral_cells: usize,
    /// Largest reorientation scanned (rad, in (0, π]; default 2.5 ≈ 143°).
    pub max_turn: f64,
}

impl SingleFingerSettings {
    /// Checks every field against its documented range; returns the checked copy.
    pub fn validate(&self) -> Result<Self, FenceError> {
        if !(self.scan_step.is_finite() && self.scan_step > 0.0) {
            return Err(FenceError::setting(
                "single_finger.scan_step",
                format!("must be finite and > 0, got {}", self.scan_step),
            ));
        }
        FenceError::count("single_finger.lateral_cells", self.lateral_cells, 3, 64)?;
        if !(self.max_turn > 0.0 && self.max_turn <= std::f64::consts::PI) {
            return Err(FenceError::setting(
                "single_finger.max_turn",
                format!("must be in (0, π], got {}", self.max_turn),
            ));
        }
        if self.max_turn / self.scan_step > 1000.0 {
            return Err(FenceError::TooMuchWork {
                what: "single_finger scanned reorientations (max_turn / scan_step)",
                value: self.max_turn / self.scan_step,
                ceiling: 1000.0,
            });
        }
        Ok(*self)
    }
}

impl Default for SingleFingerSettings {
    fn default() -> Self {
        Self {
            enabled: true,
            scan_step: 0.15,
            lateral_cells: 16,
            max_turn: 2.5,
        }
    }
}
