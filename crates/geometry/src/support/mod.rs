//! Coulomb friction of the support on a part moving with a rigid twist
//! (eqs. (4.1)–(4.17)).
//!
//! Every element `dA` at `r` carries a normal load `p(r) dA` (for a part resting on its own
//! weight, `p = ρ g`) and a friction force `−μ p(r) v̂(r) dA` opposite to its velocity
//! `v(r) = v + ω × r`. The net force `F = −μ ∫ p v̂ dA` (4.13) and torque about the centre of
//! mass `T = −μ ∫ r × p v̂ dA` (4.14) are what this module integrates.
//!
//! The integrand is discontinuous at the instantaneous centre of rotation `c`. When `c` is
//! inside or near the part, the integral is taken over fans with their apex at `c`: along a
//! ray from `c` the velocity direction is constant, so the radial integral is done in closed
//! form (the field is linear on each region), and along the boundary a Gauss rule is
//! refined geometrically toward the point nearest to `c` (where the direction turns
//! fastest). When `c` is more than five part radii away (or for a pure translation) the integrand is smooth and a
//! plain fan rule from an interior point is exact to rounding. Its nodes and weights (the
//! field folded in) depend on the region only, so a region keeps them from its second use on
//! (a part's regions, a pressure's; not the cuts of a part straddling two platforms, used
//! once) and a call only evaluates the direction field there — the same sums, bit for bit.
//!
//! This module holds the model itself ([`SupportModel`], [`SupportPressure`]: values, serde
//! form, validation) and knows nothing of parts; what the support does to a part (the load,
//! the power, a pressure built over a part) is in `on_part`.

mod jacobian;
mod on_part;
mod platform;
// The friction integral, for the limit surfaces of `crate::limit_surface`.
pub use jacobian::LoadJacobian;
pub(crate) use on_part::friction_wrench;
pub use platform::{Footprint, PlatformMotion, SecondPlatform, Tilt};

use crate::density::Region;
use crate::mass::integrate_regions;
use crate::GeometryError;
use graspless_core_types::{ensure_finite, FrictionCoefficient, Positive};
use serde::{Deserialize, Serialize};

/// The centre of rotation is the fan apex while it is within this many part radii of the
/// centre of mass; farther away the smooth rule is used.
pub(crate) const COR_FAN_RANGE: f64 = 5.0;

/// Standard gravity used by the thesis and by every crate of the workspace (m/s²).
pub const DEFAULT_GRAVITY: f64 = 9.8;

/// The support a part slides or is pushed on: Coulomb friction coefficient μ, gravity g,
/// and the normal load — the part's own weight (pressure `ρ g`) or a given
/// [`SupportPressure`]. The one support model of the workspace; validated once, here: every
/// constructor and the deserialiser check μ, g and the pressure, and no field can be set
/// otherwise, so nothing downstream validates a model again.
///
/// Optionally a second platform beyond a boundary line, with its own μ and a tilt given
/// to its load ([`SecondPlatform`], [`Tilt`], module `platform`): the friction coefficient
/// then varies over the plane, and [`SupportModel::load_at`] takes the part's pose.
///
/// Serialised as `{"mu": .., "gravity": .., "pressure": .., "platform2": ..}` (`gravity`
/// defaults to [`DEFAULT_GRAVITY`], `pressure` is omitted for the weight, `platform2` for
/// one platform); deserialisation validates like [`SupportModel::new`].
///
/// ```
/// use graspless_geometry::{support::SupportModel, Part};
/// use graspless_core_types::Twist2;
/// let part = Part::disk(0.05, 10.0).unwrap();
/// let support = SupportModel::new(0.2, 9.8).unwrap();
/// let w = support.load(&part, &Twist2::new(0.3, 0.0, 0.0));
/// assert!((w.fx + 0.2 * part.mass() * 9.8).abs() < 1e-9);
/// assert!(SupportModel::new(-0.2, 9.8).is_err() && SupportModel::new(0.2, 0.0).is_err());
/// ```
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(try_from = "SupportModelSpec", into = "SupportModelSpec")]
pub struct SupportModel {
    mu: FrictionCoefficient,
    gravity: f64,
    pressure: Option<SupportPressure>,
    /// A second platform beyond a boundary line ([`SecondPlatform`], Fig. 1.2).
    second: Option<SecondPlatform>,
}

/// The serde form of [`SupportModel`].
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
struct SupportModelSpec {
    mu: f64,
    #[serde(default = "default_gravity")]
    gravity: f64,
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pressure: Option<SupportPressure>,
    #[serde(default, skip_serializing_if = "Option::is_none")]
    platform2: Option<SecondPlatform>,
}

fn default_gravity() -> f64 {
    DEFAULT_GRAVITY
}

impl TryFrom<SupportModelSpec> for SupportModel {
    type Error = GeometryError;
    fn try_from(s: SupportModelSpec) -> Result<Self, Self::Error> {
        let model = Self {
            second: s.platform2,
            ..Self::new(s.mu, s.gravity)?
        };
        match s.pressure {
            None => Ok(model),
            Some(p) => Ok(Self {
                pressure: Some(p.validate()?),
                ..model
            }),
        }
    }
}

impl From<SupportModel> for SupportModelSpec {
    fn from(m: SupportModel) -> Self {
        Self {
            mu: m.mu.get(),
            gravity: m.gravity,
            pressure: m.pressure,
            platform2: m.second,
        }
    }
}

impl SupportModel {
    /// The part resting on its own weight (pressure `ρ g`) on a support with friction
    /// coefficient `mu`, under gravity `gravity`. Both finite and strictly positive.
    pub fn new(mu: f64, gravity: f64) -> Result<Self, GeometryError> {
        Ok(Self {
            mu: FrictionCoefficient::new(mu)?,
            gravity: Positive::named("gravity", gravity)?.get(),
            pressure: None,
            second: None,
        })
    }

    /// [`SupportModel::new`] with [`DEFAULT_GRAVITY`].
    pub fn with_friction(mu: f64) -> Result<Self, GeometryError> {
        Self::new(mu, DEFAULT_GRAVITY)
    }

    /// A given pressure distribution (the normal load) with friction coefficient `mu`;
    /// the pressure must have been built for the part the model is used with. The
    /// gravity is [`DEFAULT_GRAVITY`]: it does not enter the load, only the time scale of
    /// [`SupportModel::deceleration`].
    pub fn with_pressure(mu: f64, pressure: SupportPressure) -> Result<Self, GeometryError> {
        Ok(Self {
            pressure: Some(pressure.validate()?),
            ..Self::new(mu, DEFAULT_GRAVITY)?
        })
    }

    /// The same support (gravity and pressure shape) with the friction coefficient `mu`:
    /// what a friction error or an identified μ changes.
    pub fn with_mu(&self, mu: f64) -> Result<Self, GeometryError> {
        Ok(Self {
            mu: FrictionCoefficient::new(mu)?,
            ..self.clone()
        })
    }

    /// The same support under gravity `gravity` (finite, > 0).
    pub fn with_gravity(&self, gravity: f64) -> Result<Self, GeometryError> {
        Ok(Self {
            gravity: Positive::named("gravity", gravity)?.get(),
            ..self.clone()
        })
    }

    /// The Coulomb friction coefficient μ.
    pub fn mu(&self) -> f64 {
        self.mu.get()
    }

    /// The friction coefficient as a validated quantity.
    pub fn friction(&self) -> FrictionCoefficient {
        self.mu
    }

    /// Gravity g (m/s²).
    pub fn gravity(&self) -> f64 {
        self.gravity
    }

    /// The given pressure distribution, or `None` when the part rests on its weight.
    pub fn pressure(&self) -> Option<&SupportPressure> {
        self.pressure.as_ref()
    }

    /// μg (m/s²): the friction deceleration of a translating part on its weight (the
    /// time scale of the sliding simulator).
    pub fn deceleration(&self) -> f64 {
        self.mu.get() * self.gravity
    }
}

/// A support pressure distribution over a part (normal load per area, Pa, body frame),
/// for [`SupportModel::with_pressure`].
///
/// Deserialisation re-checks that the pressure is positive and its total finite.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(try_from = "SupportPressureSpec", into = "SupportPressureSpec")]
pub struct SupportPressure {
    regions: Vec<Region>,
    total: f64,
}

/// The serde form of [`SupportPressure`].
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
struct SupportPressureSpec {
    regions: Vec<Region>,
    total: f64,
}

impl TryFrom<SupportPressureSpec> for SupportPressure {
    type Error = GeometryError;
    fn try_from(s: SupportPressureSpec) -> Result<Self, Self::Error> {
        Self {
            regions: s.regions,
            total: s.total,
        }
        .validate()
    }
}

impl From<SupportPressure> for SupportPressureSpec {
    fn from(p: SupportPressure) -> Self {
        Self {
            regions: p.regions,
            total: p.total,
        }
    }
}

impl SupportPressure {
    pub(crate) fn from_regions(regions: Vec<Region>) -> Result<Self, GeometryError> {
        if regions.is_empty() {
            return Err(GeometryError::Degenerate);
        }
        let total = integrate_regions(&regions, |_| 1.0);
        ensure_finite("total normal load", total)?;
        Positive::named("total normal load", total)?;
        Ok(Self { regions, total })
    }

    /// Re-checks a pressure (deserialised or cloned): every region's field positive over
    /// its boundary and the stored total equal to the integral.
    fn validate(self) -> Result<Self, GeometryError> {
        for r in &self.regions {
            r.check_positive()?;
        }
        let checked = Self::from_regions(self.regions)?;
        if !((checked.total - self.total).abs() <= 1e-9 * checked.total) {
            return Err(GeometryError::Format(format!(
                "support pressure total {} does not match its regions ({})",
                self.total, checked.total
            )));
        }
        Ok(checked)
    }

    /// The total normal load ∫ p dA (N).
    pub fn total(&self) -> f64 {
        self.total
    }
}
