//! Push families: where a non-equilibrium push of a given reorientation starts, and its
//! minimum push distance M_n (§3.3.2, ERRATA 8).
//!
//! The quasi-static motion of a part between two fingers that translate together is
//! autonomous in the part's pose relative to the fingers: a push that starts from any state
//! of a referee trajectory (moved back by the approach clearance) follows the rest of that
//! trajectory. So one referee push from the edge of the basin gives, for every smaller
//! reorientation θ_n it passes through, a first-contact placement (the part's pose relative
//! to the fingers at that state) and M_n (the travel left to the settle). A *family* is such
//! a trajectory, read while its orientation moves monotonically towards θ_o:
//!
//! - **two-point** ([`FirstContact::TwoPoint`]): the push starts with both fingers on the
//!   equilibrium's branch (placed exactly by geometry's contact functions);
//! - **single-finger-first** ([`FirstContact::SingleFinger`]): one finger touches first and
//!   turns the part until the other catches it (on the thesis triangle at θ_o; Fig. 3.15a); the
//!   one-finger phase, the capture and the slide to θ_o are all in M_n.
//!
//! A side's [`MinPushTable`] holds its families; for each θ_n the family with the smallest
//! M_n that covers it places the push.

use graspless_core_types::Pose2;
use serde::{Deserialize, Serialize};

/// How a family's pushes first touch the part.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum FirstContact {
    /// Both fingers at once, on the equilibrium's branch of two-point contacts.
    TwoPoint,
    /// One finger first (its index: 0 = A₁, 1 = A₂); the other catches the part later.
    SingleFinger(usize),
}

/// One start of a family: a reorientation, its placement and its M_n.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct PushStart {
    /// |θ_n| (rad).
    pub theta: f64,
    /// M_n (m): the referee's finger travel from this state to within the settle tolerance
    /// of θ_o.
    pub min_push: f64,
    /// The part's pose in the agent frame with the fingers at travel 0 touching it (its
    /// orientation is `θ_o ∓ |θ_n|`).
    pub pose: Pose2,
    /// Whether both fingers touch here (a state on the branch).
    pub two_point: bool,
}

/// The pushes read off one referee trajectory (see the module doc).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct PushFamily {
    /// Two-point or single-finger-first.
    pub first_contact: FirstContact,
    /// The reorientation |θ_n| of the referee push the family was read from: the basin
    /// the referee confirms on this side (rad).
    pub reach: f64,
    /// Starts with increasing |θ_n| (at most `reach` less the basin margin), M_n
    /// non-decreasing.
    pub starts: Vec<PushStart>,
}

impl PushFamily {
    /// The smallest and largest |θ_n| the family covers.
    pub fn range(&self) -> (f64, f64) {
        match (self.starts.first(), self.starts.last()) {
            (Some(a), Some(b)) => (a.theta, b.theta),
            _ => (f64::NAN, f64::NAN),
        }
    }

    /// Whether `abs_theta` lies in the family's range.
    pub fn covers(&self, abs_theta: f64) -> bool {
        let (lo, hi) = self.range();
        abs_theta >= lo - 1e-12 && abs_theta <= hi + 1e-12
    }

    /// The bracketing starts of `abs_theta` (clamped to the range) and the fraction between.
    fn bracket(&self, abs_theta: f64) -> (PushStart, PushStart, f64) {
        let s = &self.starts;
        if s.len() == 1 {
            return (s[0], s[0], 0.0);
        }
        let k = s
            .partition_point(|p| p.theta < abs_theta)
            .clamp(1, s.len() - 1);
        let (a, b) = (s[k - 1], s[k]);
        let f = if b.theta > a.theta {
            ((abs_theta - a.theta) / (b.theta - a.theta)).clamp(0.0, 1.0)
        } else {
            1.0
        };
        (a, b, f)
    }

    /// M_n at `abs_theta` by linear interpolation (clamped to the range).
    pub fn min_push(&self, abs_theta: f64) -> f64 {
        if self.starts.is_empty() {
            return f64::NAN;
        }
        let (a, b, f) = self.bracket(abs_theta);
        a.min_push + f * (b.min_push - a.min_push)
    }

    /// The placement at `abs_theta`: `None` where both bracketing starts are two-point
    /// (the caller places the part exactly on the branch), else the interpolated pose.
    pub fn placement(&self, abs_theta: f64) -> Option<Pose2> {
        if self.starts.is_empty() || self.first_contact == FirstContact::TwoPoint {
            return None;
        }
        let (a, b, f) = self.bracket(abs_theta);
        if a.two_point && b.two_point {
            return None;
        }
        let (p, q) = (a.pose, b.pose);
        Some(Pose2::new(
            p.x + f * (q.x - p.x),
            p.y + f * (q.y - p.y),
            p.theta + f * (q.theta - p.theta),
        ))
    }
}

/// Minimum push distance M_n against the reorientation θ_n, on one side of the basin: the
/// side's push families.
#[derive(Debug, Clone, PartialEq, Default, Serialize, Deserialize)]
pub struct MinPushTable {
    /// The families (their ranges together cover `[0, max_angle]` without a gap).
    pub families: Vec<PushFamily>,
}

impl MinPushTable {
    /// The family that places a push of `abs_theta`: of those covering it, the one with
    /// the smallest M_n; beyond every range, the nearest family (clamped).
    pub fn family(&self, abs_theta: f64) -> Option<&PushFamily> {
        let covering = self
            .families
            .iter()
            .filter(|f| f.covers(abs_theta))
            .min_by(|a, b| a.min_push(abs_theta).total_cmp(&b.min_push(abs_theta)));
        covering.or_else(|| {
            let dist = |f: &PushFamily| {
                let (lo, hi) = f.range();
                (lo - abs_theta).max(abs_theta - hi)
            };
            self.families
                .iter()
                .filter(|f| !f.starts.is_empty())
                .min_by(|a, b| dist(a).total_cmp(&dist(b)))
        })
    }

    /// M_n(|θ_n|) (m) of the family that places the push.
    pub fn eval(&self, abs_theta: f64) -> f64 {
        self.family(abs_theta)
            .map_or(f64::NAN, |f| f.min_push(abs_theta))
    }

    /// The largest |θ_n| the table covers.
    pub fn max_angle(&self) -> f64 {
        self.families
            .iter()
            .filter(|f| !f.starts.is_empty())
            .map(|f| f.range().1)
            .fold(0.0, f64::max)
    }

    /// The basin the referee confirmed on this side: the largest reach of a family (rad).
    pub fn reach(&self) -> f64 {
        self.families
            .iter()
            .filter(|f| !f.starts.is_empty())
            .map(|f| f.reach)
            .fold(0.0, f64::max)
    }

    /// Keeps the families whose ranges join up without a gap wider than `gap` (rad), the
    /// first starting within `start` of 0: a family beyond a gap would leave reorientations
    /// that no push places. (Below the first start, pushes are placed on the branch and
    /// given the first start's M_n, an upper bound: M_n grows with |θ_n|.)
    pub fn keep_contiguous(&mut self, start: f64, gap: f64) {
        self.families.retain(|f| !f.starts.is_empty());
        self.families
            .sort_by(|a, b| a.range().0.total_cmp(&b.range().0));
        let mut covered = 0.0f64;
        let mut kept = Vec::new();
        for f in std::mem::take(&mut self.families) {
            let (lo, hi) = f.range();
            let allowed = if kept.is_empty() { start } else { gap };
            if lo <= covered + allowed {
                covered = covered.max(hi);
                kept.push(f);
            }
        }
        self.families = kept;
    }
}
