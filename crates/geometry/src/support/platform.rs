//! A support made of two platforms (Fig. 1.2): the first, level one the pushers work on, and
//! a second one beyond a straight boundary line, with its own friction coefficient and a
//! small tilt (α, β) that two actuators set (§1.1, §7.2).
//!
//! # The model
//!
//! The second platform is a plane turned by β about the world y axis, then by α about the
//! world x axis (the rotation `R_x(α) R_y(β)`; the order only matters at second order in the
//! angles). In its own coordinates, gravity −g e_z has the in-plane component
//! `g_t = (g sin β cos α, −g sin α)` and the normal component `g cos α cos β`: an element
//! `dA` of the part resting on it is pulled along the plane by `ρ g_t dA` and pressed onto it
//! by `cos α cos β` of its weight, so its Coulomb friction is `−μ₂ cos α cos β p v̂ dA`
//! (eqs. (4.1)–(4.17) with the normal load reduced by the cosine). The first platform is
//! level (`g_t = 0`, full weight). While the part straddles the boundary line, **each cell of
//! its footprint takes its own platform's μ, normal load and pull**: the part's density (or
//! pressure) regions are cut along the line and each side is integrated as its platform
//! says. The in-plane pull of the cells beyond the line then has a torque about the centre of
//! mass; once the part lies wholly on one platform the pull acts at the centre of mass.
//!
//! # The platform's motion
//!
//! While the actuators move, the platform turns about its tilt axes, which cross at its
//! [pivot](SecondPlatform::pivot): a part on it feels the rotating-frame terms
//! `−2 Ω × v − Ω × (Ω × r) − Ω̇ × r` (module `motion`, [`PlatformMotion`]). Ω lies nearly in
//! the plane, so the Coriolis and Euler terms change each cell's normal load (the Euler term
//! linearly across the footprint, hence a friction torque too) and the rest pulls along the
//! plane. They are **not small against a 1 mm goal** and are modelled
//! ([`SupportModel::load_moving`], [`SupportModel::pull_moving`]): at the default limits
//! (0.2 rad/s, 10 rad/s²) the Euler term `|Ω̇||r|` leaves at times only 73 % of the weight
//! on the platform, and leaving the terms out moves a stage-3 run's end by up to 0.58 mm and
//! 1.5 mrad (`tests/tests/stage3_reference.rs`, against the independent tilted reference
//! with its terms on, which agrees with the crate's plant with them to 2.5 µm and 3 µrad).
//!
//! # What is neglected
//!
//! - How an actuator's rate change is spread in time: a schedule's `(α̈, β̈)` is taken as
//!   given (the stage-3 loop spreads each tick's rate change over that tick). Centring the
//!   changes on the 10 ms ticks instead moves a run's end by 58 µm and 0.13 mrad; the
//!   hw-agents platform's 1 ms profile played in the plant and in the reference agree to
//!   8 µm and 19 µrad (`stage3_reference.rs`).
//! - The part's height above the plane: the in-plane pulls (gravity's along the plane and
//!   the motion's) act at the centre of mass, at a height h, and tip the load across the
//!   footprint, by about `6 a_t h / (g L)` of it at the edges of a footprint of length L
//!   (an estimate, not measured; the tilted reference neglects it too).
//! - For a graded density the product of its gradient and the normal load's (module
//!   `motion`); exact for uniform parts.
//! - The projection of the tilted plane on the horizontal: poses are the part's coordinates
//!   in its platform's plane (the horizontal distance differs by `1 − cos` ≤ 0.4 % at 5°).
//! - The height step the two platforms make at the boundary when the second is tilted (the
//!   part is taken to rest on both planes, each cell on its own).

use super::SupportModel;
use crate::density::Region;
use crate::mass::moments;
use crate::part::Part;
use crate::GeometryError;
use graspless_core_types::{ensure_length, FrictionCoefficient, Pose2, Twist2, Wrench2};
use nalgebra::Vector2;
use serde::{Deserialize, Serialize};

mod motion;
pub use motion::PlatformMotion;

/// The tilt of the second platform (rad): β about the world y axis, then α about the world
/// x axis (`R_x(α) R_y(β)`). Level is `(0, 0)`.
#[derive(Debug, Clone, Copy, PartialEq, Default, Serialize, Deserialize)]
pub struct Tilt {
    /// Turn about the world x axis (rad): a positive α pulls towards −y.
    pub alpha: f64,
    /// Turn about the world y axis (rad): a positive β pulls towards +x.
    pub beta: f64,
}

impl Tilt {
    /// A level platform.
    pub const LEVEL: Tilt = Tilt {
        alpha: 0.0,
        beta: 0.0,
    };

    /// A tilt, both angles finite and below π/2 in magnitude.
    pub fn new(alpha: f64, beta: f64) -> Result<Self, GeometryError> {
        for (name, v) in [("tilt alpha", alpha), ("tilt beta", beta)] {
            graspless_core_types::ensure_finite(name, v)?;
            if !(v.abs() < std::f64::consts::FRAC_PI_2) {
                return Err(GeometryError::Format(format!(
                    "{name} must lie in (−π/2, π/2), got {v}"
                )));
            }
        }
        Ok(Self { alpha, beta })
    }

    /// The tilt that pulls with the in-plane acceleration `pull` (m/s², world axes) under
    /// gravity `g`: `sin α = −pull_y / g`, `sin β = pull_x / (g cos α)`; `None` when the pull
    /// is not below g.
    pub fn for_pull(pull: Vector2<f64>, g: f64) -> Option<Self> {
        let sa = -pull.y / g;
        if !(sa.abs() < 1.0) {
            return None;
        }
        let alpha = sa.asin();
        let sb = pull.x / (g * alpha.cos());
        if !(sb.abs() < 1.0) {
            return None;
        }
        Some(Self {
            alpha,
            beta: sb.asin(),
        })
    }

    /// Whether the platform is level.
    pub fn is_level(&self) -> bool {
        self.alpha == 0.0 && self.beta == 0.0
    }

    /// The in-plane component of gravity per unit mass (m/s², world axes):
    /// `(g sin β cos α, −g sin α)`.
    pub fn in_plane_gravity(&self, g: f64) -> Vector2<f64> {
        Vector2::new(
            g * self.beta.sin() * self.alpha.cos(),
            -g * self.alpha.sin(),
        )
    }

    /// The share of the weight pressing on the plane: `cos α cos β`.
    pub fn normal_factor(&self) -> f64 {
        self.alpha.cos() * self.beta.cos()
    }

    /// The larger of |α| and |β| (rad).
    pub fn magnitude(&self) -> f64 {
        self.alpha.abs().max(self.beta.abs())
    }
}

/// The second platform of a [`SupportModel`]: it lies to the **left** of the directed
/// boundary line from `boundary[0]` to `boundary[1]` (world frame), with its own friction
/// coefficient. Serialised as `{"boundary": [[x, y], [x, y]], "mu": ..}`.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(try_from = "SecondPlatformSpec", into = "SecondPlatformSpec")]
pub struct SecondPlatform {
    boundary: [[f64; 2]; 2],
    mu: FrictionCoefficient,
    /// Where the two tilt axes cross (world, in the plane), if given.
    pivot: Option<[f64; 2]>,
    /// Unit normal pointing into the second platform.
    normal: Vector2<f64>,
    /// `normal · p` on the line.
    offset: f64,
}

#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
struct SecondPlatformSpec {
    boundary: [[f64; 2]; 2],
    mu: f64,
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pivot: Option<[f64; 2]>,
}

impl TryFrom<SecondPlatformSpec> for SecondPlatform {
    type Error = GeometryError;
    fn try_from(s: SecondPlatformSpec) -> Result<Self, Self::Error> {
        let p = Self::new(s.boundary, s.mu)?;
        match s.pivot {
            None => Ok(p),
            Some(q) => p.with_pivot(q),
        }
    }
}

impl From<SecondPlatform> for SecondPlatformSpec {
    fn from(p: SecondPlatform) -> Self {
        Self {
            boundary: p.boundary,
            mu: p.mu.get(),
            pivot: p.pivot,
        }
    }
}

impl SecondPlatform {
    /// The platform left of the line from `boundary[0]` to `boundary[1]` (two distinct finite
    /// points) with friction coefficient `mu`.
    pub fn new(boundary: [[f64; 2]; 2], mu: f64) -> Result<Self, GeometryError> {
        for p in boundary.iter().flatten() {
            ensure_length("platform boundary", *p)?;
        }
        let a = Vector2::from(boundary[0]);
        let b = Vector2::from(boundary[1]);
        let d = b - a;
        let len = d.norm();
        if !(len > 1e-9) {
            return Err(GeometryError::Format(
                "the platform boundary needs two distinct points".into(),
            ));
        }
        let normal = Vector2::new(-d.y, d.x) / len;
        Ok(Self {
            boundary,
            mu: FrictionCoefficient::new(mu)?,
            pivot: None,
            normal,
            offset: normal.dot(&a),
        })
    }

    /// The same platform with its tilt axes crossing at `pivot` (world, finite; serde key
    /// `pivot`). See [`SecondPlatform::pivot`].
    pub fn with_pivot(mut self, pivot: [f64; 2]) -> Result<Self, GeometryError> {
        for p in pivot {
            ensure_length("platform pivot", p)?;
        }
        self.pivot = Some(pivot);
        Ok(self)
    }

    /// Where the platform's two tilt axes cross (world, in the plane): the α axis is the
    /// world x direction through it, the β axis the world y direction. The point of the
    /// platform that does not move when it tilts, from which the rotating-frame terms of its
    /// motion take their lever ([`PlatformMotion`]). Default: the midpoint of the boundary's
    /// two points, on the line (an axis along the line tilts the platform without a step
    /// at the boundary).
    pub fn pivot(&self) -> Vector2<f64> {
        match self.pivot {
            Some(p) => Vector2::from(p),
            None => 0.5 * (Vector2::from(self.boundary[0]) + Vector2::from(self.boundary[1])),
        }
    }

    /// The boundary line's two points (world).
    pub fn boundary(&self) -> [[f64; 2]; 2] {
        self.boundary
    }

    /// The friction coefficient of the second platform.
    pub fn mu(&self) -> f64 {
        self.mu.get()
    }

    /// The unit normal of the boundary line pointing into the second platform.
    pub fn normal(&self) -> Vector2<f64> {
        self.normal
    }

    /// Signed distance of a world point from the line (positive on the second platform).
    pub fn distance(&self, p: Vector2<f64>) -> f64 {
        self.normal.dot(&p) - self.offset
    }

    /// Whether a world point lies on the second platform (the line included).
    pub fn contains(&self, p: Vector2<f64>) -> bool {
        self.distance(p) >= 0.0
    }
}

/// Where a part's footprint lies: wholly on one platform or straddling the line.
#[derive(Debug, Clone, PartialEq)]
pub enum Footprint {
    /// Every cell on the first platform.
    First,
    /// Every cell on the second platform.
    Second,
    /// The regions (body frame, centre of mass at the origin) on each side.
    Straddling {
        /// On the first platform.
        first: Vec<Region>,
        /// On the second platform.
        second: Vec<Region>,
    },
}

impl SupportModel {
    /// The same support with a second platform left of the line `boundary[0] → boundary[1]`
    /// with friction coefficient `mu` (see [`SecondPlatform`]).
    pub fn with_second_platform(
        &self,
        boundary: [[f64; 2]; 2],
        mu: f64,
    ) -> Result<Self, GeometryError> {
        Ok(Self {
            second: Some(SecondPlatform::new(boundary, mu)?),
            ..self.clone()
        })
    }

    /// The same support with the second platform's friction coefficient `mu` (refused
    /// without a second platform).
    pub fn with_second_mu(&self, mu: f64) -> Result<Self, GeometryError> {
        let second = self
            .second
            .as_ref()
            .ok_or_else(|| GeometryError::Format("the support has no second platform".into()))?;
        Ok(Self {
            second: Some(SecondPlatform {
                mu: FrictionCoefficient::new(mu)?,
                ..second.clone()
            }),
            ..self.clone()
        })
    }

    /// The same support with the second platform's tilt axes crossing at `pivot` (refused
    /// without a second platform; see [`SecondPlatform::pivot`]).
    pub fn with_platform_pivot(&self, pivot: [f64; 2]) -> Result<Self, GeometryError> {
        let second = self
            .second
            .as_ref()
            .ok_or_else(|| GeometryError::Format("the support has no second platform".into()))?;
        Ok(Self {
            second: Some(second.clone().with_pivot(pivot)?),
            ..self.clone()
        })
    }

    /// The second platform, if any.
    pub fn second_platform(&self) -> Option<&SecondPlatform> {
        self.second.as_ref()
    }

    /// Whether the support is one level platform (its load does not depend on the pose).
    pub fn is_uniform(&self) -> bool {
        self.second.is_none()
    }

    /// The friction coefficient under a world point.
    pub fn mu_at(&self, p: Vector2<f64>) -> f64 {
        match &self.second {
            Some(s) if s.contains(p) => s.mu(),
            _ => self.mu(),
        }
    }

    /// Which platform the part at `pose` rests on (cut along the line when it straddles).
    pub fn footprint(&self, part: &Part, pose: &Pose2) -> Footprint {
        let Some(s) = &self.second else {
            return Footprint::First;
        };
        let dist = s.distance(pose.position());
        if dist >= part.radius() {
            return Footprint::Second;
        }
        if dist <= -part.radius() {
            return Footprint::First;
        }
        // The line in the body frame: n_b · p_b = d − n · p_com.
        let (sn, cs) = pose.theta.sin_cos();
        let nb = Vector2::new(
            cs * s.normal.x + sn * s.normal.y,
            -sn * s.normal.x + cs * s.normal.y,
        );
        let db = -dist;
        let regions = match &self.pressure {
            None => part.regions(),
            Some(p) => &p.regions,
        };
        cut(regions, nb, db)
    }

    /// Support friction on `part` at `pose` moving with `body_twist` (COM velocity in body
    /// axes, spin) when the second platform is tilted by `tilt`: body-frame force and torque
    /// about the centre of mass, each cell with its own platform's μ and normal load (see the
    /// module docs). Equals [`SupportModel::load`] on one level platform.
    pub fn load_at(&self, part: &Part, pose: &Pose2, body_twist: &Twist2, tilt: &Tilt) -> Wrench2 {
        if self.second.is_none() {
            return self.load(part, body_twist);
        }
        let [a, b] = self.platform_loads(part, pose, body_twist, tilt);
        a + b
    }

    /// [`SupportModel::load_at`] split by platform: the friction of the cells on the first
    /// and on the second platform (body frame, about the centre of mass), each with its own
    /// μ and normal load. What an estimator of one platform's μ needs (the load is linear in
    /// each μ).
    pub fn platform_loads(
        &self,
        part: &Part,
        pose: &Pose2,
        body_twist: &Twist2,
        tilt: &Tilt,
    ) -> [Wrench2; 2] {
        let Some(s) = &self.second else {
            return [self.load(part, body_twist), Wrench2::ZERO];
        };
        let unit = self.load_unit();
        let second = s.mu() * tilt.normal_factor() * unit;
        let fw = super::on_part::friction_wrench;
        match self.footprint(part, pose) {
            Footprint::First => [self.load(part, body_twist), Wrench2::ZERO],
            Footprint::Second => [
                Wrench2::ZERO,
                fw(self.regions_of(part), body_twist, part.radius()) * second,
            ],
            Footprint::Straddling {
                first,
                second: beyond,
            } => [
                fw(&first, body_twist, part.radius()) * (self.mu() * unit),
                fw(&beyond, body_twist, part.radius()) * second,
            ],
        }
    }

    /// Power dissipated by the support friction at `pose` (W, non-negative).
    pub fn power_at(&self, part: &Part, pose: &Pose2, body_twist: &Twist2, tilt: &Tilt) -> f64 {
        -self.load_at(part, pose, body_twist, tilt).power(body_twist)
    }

    /// The pull of gravity along the tilted second platform on `part` at `pose`: world-frame
    /// force and torque about the centre of mass, `∫ ρ g_t dA` and `∫ (R r) × ρ g_t dA` over
    /// the cells beyond the line (zero for a level platform or a part wholly on the first).
    pub fn gravity_at(&self, part: &Part, pose: &Pose2, tilt: &Tilt) -> Wrench2 {
        if self.second.is_none() || tilt.is_level() {
            return Wrench2::ZERO;
        }
        match self.mass_beyond(part, pose) {
            Beyond::None => Wrench2::ZERO,
            Beyond::All => self.gravity_beyond(part, pose, tilt, None),
            Beyond::Cut(beyond) => self.gravity_beyond(part, pose, tilt, Some(moments(&beyond))),
        }
    }

    /// [`SupportModel::gravity_at`] on a tilted platform from what lies beyond the line: all
    /// of the part (`None`) or the cells of mass and first moment `[m, m x, m y]` (body frame).
    pub(crate) fn gravity_beyond(
        &self,
        part: &Part,
        pose: &Pose2,
        tilt: &Tilt,
        cut: Option<[f64; 3]>,
    ) -> Wrench2 {
        let gt = tilt.in_plane_gravity(self.gravity);
        match cut {
            None => Wrench2::new(part.mass() * gt.x, part.mass() * gt.y, 0.0),
            Some([m2, mx, my]) => {
                let r = Pose2::new(0.0, 0.0, pose.theta).rotate(Vector2::new(mx, my));
                Wrench2::new(m2 * gt.x, m2 * gt.y, r.x * gt.y - r.y * gt.x)
            }
        }
    }

    /// The part's mass (its density regions, not the pressure's) on the second platform at
    /// `pose`: none, all, or the regions beyond the line (body frame).
    pub(crate) fn mass_beyond(&self, part: &Part, pose: &Pose2) -> Beyond {
        let Some(s) = &self.second else {
            return Beyond::None;
        };
        match self.footprint(part, pose) {
            Footprint::First => Beyond::None,
            Footprint::Second => Beyond::All,
            Footprint::Straddling { second, .. } if self.pressure.is_none() => Beyond::Cut(second),
            Footprint::Straddling { .. } => {
                let nb = Pose2::new(0.0, 0.0, pose.theta).inverse_rotate(s.normal);
                match cut(part.regions(), nb, -s.distance(pose.position())) {
                    Footprint::Straddling { second, .. } => Beyond::Cut(second),
                    Footprint::Second => Beyond::All,
                    Footprint::First => Beyond::None,
                }
            }
        }
    }

    /// The factor the friction integral per unit μ is multiplied by: g for a part on its
    /// weight, 1 for a given pressure (already a load).
    pub(crate) fn load_unit(&self) -> f64 {
        if self.pressure.is_some() {
            1.0
        } else {
            self.gravity
        }
    }

    /// The regions the friction integral runs over: the part's density, or the pressure's.
    pub(crate) fn regions_of<'a>(&'a self, part: &'a Part) -> &'a [Region] {
        match &self.pressure {
            None => part.regions(),
            Some(p) => &p.regions,
        }
    }
}

/// Where a part's mass lies on the second platform.
pub(crate) enum Beyond {
    /// Wholly on the first platform.
    None,
    /// Wholly on the second.
    All,
    /// The density regions beyond the line (body frame).
    Cut(Vec<Region>),
}

/// Cuts body-frame regions along `nb · p = db`: the side `≤` is the first platform.
fn cut(regions: &[Region], nb: Vector2<f64>, db: f64) -> Footprint {
    let mut first = Vec::new();
    let mut second = Vec::new();
    for r in regions {
        if let Some(b) = r.boundary.clip(nb, db) {
            first.push(Region::new(b, r.a, r.b));
        }
        if let Some(b) = r.boundary.clip(-nb, -db) {
            second.push(Region::new(b, r.a, r.b));
        }
    }
    match (first.is_empty(), second.is_empty()) {
        (false, true) => Footprint::First,
        (true, false) => Footprint::Second,
        _ => Footprint::Straddling { first, second },
    }
}
