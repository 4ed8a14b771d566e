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
//! plain fan rule from an interior point is exact to rounding.

use crate::boundary::Piece;
use crate::density::{Region, ScalarField};
use crate::mass::{for_each_fan_ray, integrate_regions};
use crate::math::{cross, perp};
use crate::part::Part;
use crate::quadrature::{gauss12, gauss6, gauss8};
use crate::GeometryError;
use graspless_core_types::{ensure_finite, FrictionCoefficient, Positive, Twist2, Wrench2};
use nalgebra::Vector2;
use serde::{Deserialize, Serialize};

/// The centre of rotation is the fan apex while it is within this many part radii of the
/// centre of mass; farther away the smooth rule is used.
const COR_FAN_RANGE: f64 = 5.0;

/// Standard gravity used by the thesis and by every crate of the workspace (m/s²).
pub const DEFAULT_GRAVITY: f64 = 9.8;

/// The support a part slides or is pushed on: Coulomb friction coefficient μ, gravity g,
/// and the normal load — the part's own weight (pressure `ρ g`) or a given
/// [`SupportPressure`]. The one support model of the workspace; validated once, here.
///
/// Serialised as `{"mu": .., "gravity": .., "pressure": ..}` (`gravity` defaults to
/// [`DEFAULT_GRAVITY`], `pressure` is omitted for the weight); deserialisation validates
/// like [`SupportModel::new`].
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
}

fn default_gravity() -> f64 {
    DEFAULT_GRAVITY
}

impl TryFrom<SupportModelSpec> for SupportModel {
    type Error = GeometryError;
    fn try_from(s: SupportModelSpec) -> Result<Self, Self::Error> {
        let model = Self::new(s.mu, s.gravity)?;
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

    /// Re-checks a model built by hand or deserialised.
    pub fn validate(&self) -> Result<Self, GeometryError> {
        let model = Self::new(self.mu.get(), self.gravity)?;
        Ok(Self {
            pressure: self.pressure.clone().map(|p| p.validate()).transpose()?,
            ..model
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

    /// Support friction on `part` moving with `body_twist` — the velocity of its centre of
    /// mass in body axes and its spin: force in body axes and torque about the centre of
    /// mass. Eqs. (4.13)–(4.17).
    ///
    /// A zero twist gives a zero wrench (static friction is not determined by the twist).
    /// NaN or infinite input gives NaN output.
    pub fn load(&self, part: &Part, body_twist: &Twist2) -> Wrench2 {
        match &self.pressure {
            None => {
                friction_wrench(part.regions(), body_twist, part.radius())
                    * (self.mu.get() * self.gravity)
            }
            Some(p) => friction_wrench(&p.regions, body_twist, part.radius()) * self.mu.get(),
        }
    }

    /// Power dissipated by the support friction for `body_twist` (W, non-negative):
    /// `−(F · v + T ω)`.
    pub fn power(&self, part: &Part, body_twist: &Twist2) -> f64 {
        -self.load(part, body_twist).power(body_twist)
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
    /// A pressure field given in the part file's coordinates, positive over the part.
    pub fn new(part: &Part, field: &ScalarField) -> Result<Self, GeometryError> {
        let regions: Vec<Region> = field
            .regions(part.file_boundary())?
            .iter()
            .map(|r| r.recentred(part.com()))
            .collect();
        Self::from_regions(regions)
    }

    /// A uniform pressure carrying a total normal load `normal_force` (N).
    pub fn uniform(part: &Part, normal_force: f64) -> Result<Self, GeometryError> {
        let f = Positive::named("normal force", normal_force)?.get();
        let area = part.integrate_area(|_| 1.0);
        Self::new(part, &ScalarField::Uniform(f / area))
    }

    fn from_regions(regions: Vec<Region>) -> Result<Self, GeometryError> {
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

/// Friction wrench `(F, T)` per unit μ (i.e. `−∫ p v̂ dA`, `−∫ r × p v̂ dA`) over `regions`
/// whose coordinates have the centre of mass at the origin. `scale` is the largest distance
/// from the origin to the part.
pub(crate) fn friction_wrench(regions: &[Region], twist: &Twist2, scale: f64) -> Wrench2 {
    let v = twist.linear();
    let w = twist.omega;
    let vn = v.norm();
    if !(vn.is_finite() && w.is_finite()) {
        return Wrench2::new(f64::NAN, f64::NAN, f64::NAN);
    }
    if vn == 0.0 && w == 0.0 {
        return Wrench2::ZERO;
    }
    // Centre of rotation, if it is within a few part sizes.
    // c = (−vy/ω, vx/ω): where v + ω × c = 0.
    let near_cor = (w != 0.0)
        .then(|| Vector2::new(-v.y / w, v.x / w))
        .filter(|c| c.norm() <= COR_FAN_RANGE * scale);
    match near_cor {
        Some(c) => regions
            .iter()
            .map(|r| cor_fan(r, c, w.signum(), scale))
            .fold(Wrench2::ZERO, |a, b| a + b),
        None => regions
            .iter()
            .map(|r| smooth_fan(r, twist))
            .fold(Wrench2::ZERO, |a, b| a + b),
    }
}

/// The plain fan rule from an interior point, for a centre of rotation far away (or a pure
/// translation): the direction field is smooth over the part. One pass for all three
/// components.
fn smooth_fan(region: &Region, twist: &Twist2) -> Wrench2 {
    let centre = region.boundary.interior_point();
    let rs = gauss8();
    let mut w = Wrench2::ZERO;
    for_each_fan_ray(
        region,
        centre,
        gauss8(),
        std::f64::consts::FRAC_PI_4,
        |d, wz| {
            for (sn, sw) in rs.nodes.iter().zip(&rs.weights) {
                let p = centre + d * *sn;
                let v = twist.point_velocity(p);
                let n = v.norm();
                if n > 0.0 {
                    let k = -(wz * sw * sn * region.value(p)) / n;
                    w += Wrench2::new(v.x * k, v.y * k, cross(p, v) * k);
                }
            }
        },
    );
    w
}

/// The fan from the centre of rotation `c` over one region; `sign` is the sign of ω.
fn cor_fan(region: &Region, c: Vector2<f64>, sign: f64, scale: f64) -> Wrench2 {
    let rho_c = region.value(c);
    let mut f = Vector2::zeros();
    let mut t = 0.0;
    for piece in region.boundary.pieces() {
        let (u_star, h) = piece.nearest(c);
        if piece.is_straight() && h <= 1e-14 * scale {
            // c on the line of a segment and on it: the fan triangle has no area.
            continue;
        }
        let mut add = |u: f64, wt: f64| {
            let d = piece.point(u) - c;
            let dn = d.norm();
            if dn == 0.0 {
                return;
            }
            let jac = cross(d, piece.derivative(u));
            let beta = region.b.dot(&d);
            let m0 = rho_c / 2.0 + beta / 3.0; // ∫ ρ(c + s d) s ds
            let m1 = rho_c / 3.0 + beta / 4.0; // ∫ ρ(c + s d) s² ds
            let uhat = perp(d) * (sign / dn);
            f -= uhat * (jac * m0 * wt);
            // r × û with r = c + s d; d × û = sign |d|.
            t -= (cross(c, uhat) * m0 + sign * dn * m1) * jac * wt;
        };
        for (a, b) in piece.intervals(std::f64::consts::FRAC_PI_8) {
            for (lo, hi, rule) in graded(a, b, u_star, h, piece, scale) {
                let len = hi - lo;
                for (zn, zw) in rule.nodes.iter().zip(&rule.weights) {
                    add(lo + len * zn, zw * len);
                }
            }
        }
    }
    Wrench2::new(f.x, f.y, t)
}

/// Cuts `[a, b]` into intervals graded geometrically toward `u_star` (the parameter nearest
/// to the centre of rotation, at distance `h`), so that each interval sees a smooth
/// direction field.
fn graded(
    a: f64,
    b: f64,
    u_star: f64,
    h: f64,
    piece: &Piece,
    scale: f64,
) -> Vec<(f64, f64, &'static crate::quadrature::GaussRule)> {
    let speed = piece
        .derivative(u_star.clamp(a, b))
        .norm()
        .max(f64::MIN_POSITIVE);
    let len = (b - a) * speed;
    if h >= 0.5 * len {
        return vec![(a, b, gauss12())];
    }
    let delta0 = h.max(1e-10 * scale) / speed;
    let centre = u_star.clamp(a, b);
    let mut cuts = vec![a, b];
    let mut k = delta0;
    while k < (b - a) {
        for s in [centre - k, centre + k] {
            if s > a && s < b {
                cuts.push(s);
            }
        }
        k *= 2.5;
    }
    if centre > a && centre < b {
        cuts.push(centre);
    }
    cuts.sort_by(f64::total_cmp);
    cuts.dedup();
    cuts.windows(2)
        .filter(|w| w[1] > w[0])
        .map(|w| (w[0], w[1], gauss6()))
        .collect()
}
