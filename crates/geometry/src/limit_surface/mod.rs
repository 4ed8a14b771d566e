//! Limit surfaces: the support's friction wrench on a part as a function of its twist
//! (Goyal's limit surface, eqs. (4.13)–(4.17)), behind one trait so that a quasi-static
//! simulator can trade accuracy for speed.
//!
//! A part sliding quasi-statically with the body twist `ξ` meets the friction wrench
//! `F(ξ) = −μ ∫ p(r) v̂(r) (1, r ×) dA` (force in body axes, torque about the centre of
//! mass). `F` depends on the direction of `ξ` only (homogeneous of degree 0) and is odd;
//! `−F` traces the limit surface, whose outward normal at `−F(ξ)` is `ξ` (the maximum-power
//! principle). Three models implement [`LimitSurface`]:
//!
//! - [`ExactLimitSurface`]: the integral itself ([`crate::SupportModel::load`], or a given
//!   pressure made of regions with linear fields). Accurate, a few hundred integrand
//!   evaluations per call.
//! - [`TabulatedLimitSurface`]: any limit surface sampled once on a cube-map table over the
//!   sphere of twist directions and interpolated (bicubic Catmull–Rom, continuously
//!   differentiable); its largest interpolation error, measured at build time against the
//!   surface it samples, is stated in [`TabulatedLimitSurface::max_error`]. Tables are
//!   linear in the pressure: [`TabulatedLimitSurface::combine`] adds weighted tables (a
//!   pressure made of basis fields).
//! - [`EllipsoidLimitSurface`]: the ellipsoidal approximation (Lee and Cutkosky; Howe and
//!   Cutkosky), `wᵀ A w = 1` with `A` fitted by least squares to samples of another limit
//!   surface; closed form, cheapest.
//!
//! All work in *scaled* units: twists as `(v_x, v_y, ω L)` and wrenches as
//! `(F_x, F_y, τ / L) / (μ N)`, with `L` the part's radius and `μ N` the friction force of
//! a pure translation ([`LimitSurface::force_limit`]).
//!
//! ```
//! use graspless_core_types::Twist2;
//! use graspless_geometry::limit_surface::{
//!     EllipsoidLimitSurface, ExactLimitSurface, LimitSurface, TabulatedLimitSurface,
//! };
//! use graspless_geometry::{Part, SupportModel};
//! let part = Part::polygon(&[[-0.05, -0.03], [0.05, -0.03], [0.05, 0.03], [-0.05, 0.03]], 10.0)
//!     .unwrap();
//! let exact = ExactLimitSurface::new(&part, &SupportModel::new(0.3, 9.8).unwrap()).unwrap();
//! // Pure translation: μ m g against the motion.
//! let w = exact.load(&Twist2::new(0.2, 0.0, 0.0));
//! assert!((w.fx + 0.3 * part.mass() * 9.8).abs() < 1e-9);
//! let table = TabulatedLimitSurface::new(&exact, 48).unwrap();
//! assert!(table.max_error() < 1e-3);
//! let xi = Twist2::new(0.01, 0.02, 0.4);
//! let (a, b) = (exact.load(&xi), table.load(&xi));
//! assert!((a - b).force().norm() < 1e-3 * exact.force_limit());
//! let ellipsoid = EllipsoidLimitSurface::fit(&exact, 8).unwrap();
//! assert!(ellipsoid.load(&xi).power(&xi) < 0.0); // friction dissipates
//! ```

mod ellipsoid;
mod exact;
mod table;

pub use ellipsoid::EllipsoidLimitSurface;
pub use exact::ExactLimitSurface;
pub use table::TabulatedLimitSurface;

use graspless_core_types::{Twist2, Wrench2};
use nalgebra::Vector3;

/// The support's friction wrench on a part as a function of its body twist.
pub trait LimitSurface: std::fmt::Debug + Send + Sync {
    /// The friction wrench (force in body axes, N; torque about the centre of mass, N·m)
    /// on the part moving with `body_twist` (body axes, velocity of the centre of mass).
    /// Homogeneous of degree 0 and odd in the twist; zero for a zero twist; NaN for a
    /// non-finite twist.
    fn load(&self, body_twist: &Twist2) -> Wrench2;

    /// The length `L` (m) of the scaled units (the part's radius).
    fn length_scale(&self) -> f64;

    /// The friction force of a pure translation, `μ N` (N, > 0).
    fn force_limit(&self) -> f64;

    /// [`LimitSurface::load`] in scaled units: `x = (v_x, v_y, ω L)` to
    /// `(F_x, F_y, τ / L) / (μ N)`.
    fn scaled_load(&self, x: &Vector3<f64>) -> Vector3<f64> {
        let l = self.length_scale();
        let w = self.load(&Twist2::new(x.x, x.y, x.z / l));
        Vector3::new(w.fx, w.fy, w.torque / l) / self.force_limit()
    }
}

impl<T: LimitSurface + ?Sized> LimitSurface for &T {
    fn load(&self, body_twist: &Twist2) -> Wrench2 {
        (**self).load(body_twist)
    }
    fn length_scale(&self) -> f64 {
        (**self).length_scale()
    }
    fn force_limit(&self) -> f64 {
        (**self).force_limit()
    }
    fn scaled_load(&self, x: &Vector3<f64>) -> Vector3<f64> {
        (**self).scaled_load(x)
    }
}

/// The limit-surface errors.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum LimitSurfaceError {
    /// A table resolution outside the documented range.
    #[error("table resolution must be between {min} and {max} cells per cube face, got {got}")]
    Resolution {
        /// Smallest allowed.
        min: usize,
        /// Largest allowed.
        max: usize,
        /// Given.
        got: usize,
    },
    /// A table resolution or fit sample count above its ceiling
    /// ([`TabulatedLimitSurface::MAX_RESOLUTION`], 100 for the ellipsoid fit); below the
    /// minimum it is [`LimitSurfaceError::Resolution`].
    #[error("too much work: `{what}` is {value}, the ceiling is {ceiling}")]
    TooMuchWork {
        /// What is counted (`"limit-surface table resolution"`).
        what: &'static str,
        /// Asked.
        value: f64,
        /// The ceiling.
        ceiling: f64,
    },
    /// Surfaces combined that do not share a length scale and resolution, or no surface.
    #[error("cannot combine these tables: {0}")]
    Combine(&'static str),
    /// A sampled or combined load that is not finite, or a friction limit that is not
    /// finite and positive.
    #[error("the limit surface is degenerate: {0}")]
    Degenerate(&'static str),
    /// A given pressure region is refused (non-finite or not positive).
    #[error(transparent)]
    Geometry(#[from] Box<crate::GeometryError>),
}

impl LimitSurfaceError {
    /// The refusal of work beyond a ceiling, if `self` is one
    /// ([`LimitSurfaceError::TooMuchWork`]).
    pub fn work_ceiling(&self) -> Option<graspless_core_types::WorkCeiling> {
        match self {
            Self::TooMuchWork {
                what,
                value,
                ceiling,
            } => Some(graspless_core_types::WorkCeiling::asked(
                what, *value, *ceiling,
            )),
            _ => None,
        }
    }

    /// `Ok` when `got` lies in `min ..= max`: below, [`LimitSurfaceError::Resolution`];
    /// above, [`LimitSurfaceError::TooMuchWork`] for `what`.
    pub(crate) fn count(
        what: &'static str,
        got: usize,
        min: usize,
        max: usize,
    ) -> Result<(), Self> {
        if got > max {
            Err(Self::TooMuchWork {
                what,
                value: got as f64,
                ceiling: max as f64,
            })
        } else if got < min {
            Err(Self::Resolution { min, max, got })
        } else {
            Ok(())
        }
    }
}

impl From<crate::GeometryError> for LimitSurfaceError {
    fn from(e: crate::GeometryError) -> Self {
        Self::Geometry(Box::new(e))
    }
}

/// Directions on the unit sphere of scaled twists, roughly even: a Fibonacci lattice of
/// `n` points on the upper half (`ω ≥ 0`; the surfaces are odd).
pub(crate) fn half_sphere_directions(n: usize) -> Vec<Vector3<f64>> {
    let golden = std::f64::consts::PI * (3.0 - 5f64.sqrt());
    (0..n)
        .map(|k| {
            let z = (k as f64 + 0.5) / n as f64;
            let r = (1.0 - z * z).max(0.0).sqrt();
            let a = golden * k as f64;
            Vector3::new(r * a.cos(), r * a.sin(), z)
        })
        .collect()
}

#[cfg(test)]
mod tests;
