//! The transfer's settings: the release choice and its pre-check ([`TransferSettings`]) and
//! the tracked acceleration stage ([`TrackingSettings`]). Every field has a documented
//! default; `validate` checks every range.

use crate::error::{positive, TransferError};
use graspless_sliding_dynamics::PlannerSettings;
use serde::{Deserialize, Serialize};

/// The most release fractions a task may list (each is planned and, with Monte Carlo, run).
pub const MAX_RELEASE_FRACTIONS: usize = 64;
/// The most time samples of a trajectory check.
pub const MAX_CHECK_SAMPLES: usize = 100_000;
/// The most boundary samples offered to the contact search (the search visits every 2- or
/// 3-subset).
pub const MAX_CONTACT_CANDIDATES: usize = 64;
/// The most trajectory samples of the contact search.
pub const MAX_PLACEMENT_SAMPLES: usize = 1_000;
/// The most release corrections of the tracking stage (each tracks the whole trajectory).
pub const MAX_CORRECTIONS: usize = 20;
/// The longest acceleration stage a candidate may ask for (s of simulated time): durations
/// of the candidate's grid beyond it are not considered, and a candidate whose every
/// duration exceeds it is refused ([`crate::Refusal::AccelerationTooLong`]), so the planner
/// moves on. 10 s is 2 000 ticks of the backstepping stage at 200 Hz and 10 000 of the H∞
/// stage at 1 kHz; the thesis's pushes take under 2 s, the default example's 1.4 s. Before
/// this ceiling a goal within the reach could choose a near-pure spin release (1 mm/s,
/// −12.8 rad/s) whose grid asked for 387 s of tracking (13 s of wall time, issue 15).
pub const MAX_ACCELERATION_TIME: f64 = 10.0;

/// Settings of the transfer planner.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(default, deny_unknown_fields)]
pub struct TransferSettings {
    /// Share of `count × max_force` the net pushing force may use in the pre-check (default
    /// 0.5: the rest is left to the distribution over contacts and to feedback).
    pub force_fraction: f64,
    /// Candidate release distances as fractions of the reach (default 0.25, 0.5, 0.75, 1;
    /// at most [`MAX_RELEASE_FRACTIONS`]).
    pub release_fractions: Vec<f64>,
    /// Time samples of the trajectory checks (default 200, from 10 to
    /// [`MAX_CHECK_SAMPLES`]).
    pub check_samples: usize,
    /// The ch. 4 release planner's settings (default).
    pub planner: PlannerSettings,
    /// The tracking stage's settings (default).
    pub tracking: TrackingSettings,
    /// With feedback, the share of the acceleration trajectory at which the release is
    /// corrected with the identified μ (default [`crate::correction::CORRECT_AT`] = 0.75,
    /// in (0, 1)).
    pub correct_at: f64,
    /// With feedback, the prior on the support's μ: its standard deviation relative to the
    /// nominal μ (default [`crate::identify::MU_PRIOR`] ≈ 0.058, that of a uniform ±10 %;
    /// in (0, 1]).
    pub mu_prior: f64,
}

impl Default for TransferSettings {
    fn default() -> Self {
        Self {
            force_fraction: 0.5,
            release_fractions: vec![0.25, 0.5, 0.75, 1.0],
            check_samples: 200,
            planner: PlannerSettings::default(),
            tracking: TrackingSettings::default(),
            correct_at: crate::correction::CORRECT_AT,
            mu_prior: crate::identify::MU_PRIOR,
        }
    }
}

impl TransferSettings {
    /// Checks every field.
    pub fn validate(&self) -> Result<Self, TransferError> {
        if !(self.force_fraction > 0.0 && self.force_fraction <= 1.0) {
            return Err(TransferError::setting(
                "force_fraction",
                "must be in (0, 1]",
            ));
        }
        TransferError::at_most(
            "release_fractions",
            self.release_fractions.len() as f64,
            MAX_RELEASE_FRACTIONS as f64,
        )?;
        if self.release_fractions.is_empty()
            || self
                .release_fractions
                .iter()
                .any(|f| !(*f > 0.0 && *f <= 1.0))
        {
            return Err(TransferError::setting(
                "release_fractions",
                format!("need 1 to {MAX_RELEASE_FRACTIONS} values in (0, 1]"),
            ));
        }
        TransferError::at_most(
            "check_samples",
            self.check_samples as f64,
            MAX_CHECK_SAMPLES as f64,
        )?;
        if !(10..=MAX_CHECK_SAMPLES).contains(&self.check_samples) {
            return Err(TransferError::setting(
                "check_samples",
                format!("must be in 10..={MAX_CHECK_SAMPLES}"),
            ));
        }
        if !(self.correct_at > 0.0 && self.correct_at < 1.0) {
            return Err(TransferError::setting("correct_at", "must be in (0, 1)"));
        }
        if !(self.mu_prior > 0.0 && self.mu_prior <= 1.0) {
            return Err(TransferError::setting("mu_prior", "must be in (0, 1]"));
        }
        self.planner.validate()?;
        self.tracking.validate()?;
        Ok(self.clone())
    }
}

/// Settings of the tracking stage. Every field has a documented default.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(default, deny_unknown_fields)]
pub struct TrackingSettings {
    /// Control rate (Hz, zero-order hold). Default `None`: 200 Hz for backstepping (error
    /// poles near −4 s⁻¹), the cooperative-control default rate of the design for H∞ (the
    /// §6.3.1 design needs more than 565 Hz). Refused when the sampled design is unstable.
    pub rate: Option<f64>,
    /// Boundary samples offered to the contact search (evenly spaced in the boundary
    /// parameter, half a step off the first corner). Default 12, from 3 to
    /// [`MAX_CONTACT_CANDIDATES`].
    pub contact_candidates: usize,
    /// Trajectory samples of the contact search. Default 41, from 2 to
    /// [`MAX_PLACEMENT_SAMPLES`].
    pub placement_samples: usize,
    /// Attenuation γ of the ch. 6 H∞ design (§6.3.1 gains). Default 0.1.
    pub gamma: f64,
    /// Release corrections on the nominal model (see [`crate::tracking`]). Default 2, at
    /// most [`MAX_CORRECTIONS`].
    pub corrections: usize,
}

impl Default for TrackingSettings {
    fn default() -> Self {
        Self {
            rate: None,
            contact_candidates: 12,
            placement_samples: 41,
            gamma: 0.1,
            corrections: 2,
        }
    }
}

impl TrackingSettings {
    /// Checks every field.
    pub fn validate(&self) -> Result<Self, TransferError> {
        if let Some(r) = self.rate {
            positive("tracking.rate", r)?;
        }
        positive("tracking.gamma", self.gamma)?;
        TransferError::at_most(
            "tracking.contact_candidates",
            self.contact_candidates as f64,
            MAX_CONTACT_CANDIDATES as f64,
        )?;
        TransferError::at_most(
            "tracking.placement_samples",
            self.placement_samples as f64,
            MAX_PLACEMENT_SAMPLES as f64,
        )?;
        TransferError::at_most(
            "tracking.corrections",
            self.corrections as f64,
            MAX_CORRECTIONS as f64,
        )?;
        if !(3..=MAX_CONTACT_CANDIDATES).contains(&self.contact_candidates) {
            return Err(TransferError::setting(
                "tracking.contact_candidates",
                format!("must be in 3..={MAX_CONTACT_CANDIDATES}"),
            ));
        }
        if !(2..=MAX_PLACEMENT_SAMPLES).contains(&self.placement_samples) {
            return Err(TransferError::setting(
                "tracking.placement_samples",
                format!("must be in 2..={MAX_PLACEMENT_SAMPLES}"),
            ));
        }
        Ok(*self)
    }
}
