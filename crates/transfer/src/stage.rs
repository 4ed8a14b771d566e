//! The transfer's first stage: what delivers the part from rest at the start to the
//! release. [`IdealRelease`] hands over exactly the planned release state (the slide stage
//! alone); [`crate::tracking::TrackedRelease`] (the default) tracks the trajectory with
//! cooperative pushing on the pushed-body plant (ch. 5–6) and releases the part wherever the
//! tracking left it.

use crate::candidate::TransferCandidate;
use crate::correction::{SensedDelivery, Sensing};
use crate::error::{Refusal, TransferError};
use graspless_core_types::{Pose2, Twist2};
use graspless_geometry::{Part, SupportModel};
use serde::{Deserialize, Serialize};

/// A stage prepared, or why the candidate is refused.
pub type Prepared<T> = Result<T, Refusal>;

/// What the acceleration stage delivered.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct Delivered {
    /// The part's pose at release.
    pub pose: Pose2,
    /// Its velocity at release (world).
    pub velocity: Twist2,
    /// Largest normal force any one pusher applied (N); `None` when no pusher was simulated
    /// ([`IdealRelease`]).
    pub peak_force: Option<f64>,
    /// Each pusher's largest normal force (N), in contact order (empty for [`IdealRelease`]).
    pub pusher_peak_forces: Vec<f64>,
}

/// The first stage of the transfer: bring the part from rest at the start to the release.
///
/// [`AccelerationStage::prepare`] does what depends on the plan only (choosing contacts,
/// designing the law) once per candidate; [`PreparedStage::deliver`] runs the stage on one
/// true support, so a Monte Carlo prepares once and delivers many times.
pub trait AccelerationStage: Sync {
    /// A short name for reports (`"tracking"`, `"ideal-release"`).
    fn name(&self) -> &'static str;

    /// Prepares the stage for `candidate`, planned on the nominal model, or says why the
    /// stage refuses it (e.g. no contacts produce the acceleration within the force limit).
    fn prepare<'a>(
        &'a self,
        part: &'a Part,
        candidate: &TransferCandidate,
    ) -> Result<Prepared<Box<dyn PreparedStage + 'a>>, TransferError>;
}

/// An acceleration stage prepared for one candidate.
pub trait PreparedStage: Send + Sync {
    /// Runs the stage with the part on the true `support`.
    fn deliver(&self, support: &SupportModel) -> Result<Delivered, TransferError>;

    /// Runs the stage with its sensors on (issue 17): what it identified and, when asked
    /// for, the release corrected by it ([`crate::correction`]). The default (a stage
    /// without force sensors, such as [`IdealRelease`]) delivers as [`Self::deliver`] and
    /// identifies nothing.
    fn deliver_sensed(
        &self,
        support: &SupportModel,
        _sensing: &Sensing<'_>,
    ) -> Result<SensedDelivery, TransferError> {
        Ok(SensedDelivery {
            delivered: self.deliver(support)?,
            identification: None,
            correction: None,
        })
    }
}

/// Delivers exactly the planned release state: isolates the slide stage.
#[derive(Debug, Clone, Copy, Default)]
pub struct IdealRelease;

struct IdealPrepared(TransferCandidate);

impl PreparedStage for IdealPrepared {
    fn deliver(&self, _support: &SupportModel) -> Result<Delivered, TransferError> {
        Ok(Delivered {
            pose: self.0.release_pose,
            velocity: self.0.release_velocity(),
            peak_force: None,
            pusher_peak_forces: Vec::new(),
        })
    }
}

impl AccelerationStage for IdealRelease {
    fn name(&self) -> &'static str {
        "ideal-release"
    }

    fn prepare<'a>(
        &'a self,
        _part: &'a Part,
        candidate: &TransferCandidate,
    ) -> Result<Prepared<Box<dyn PreparedStage + 'a>>, TransferError> {
        Ok(Ok(Box::new(IdealPrepared(candidate.clone()))))
    }
}
