//! # graspless-geometry
//!
//! Convex parts and the geometry and physics every method crate shares (thesis §3.2,
//! §4.1 and appendix A):
//!
//! - [`shape`]: validated convex outlines — polygons (on parry2d: at least three finite
//!   vertices, normalised to counter-clockwise, duplicate and collinear vertices removed,
//!   reflex or self-intersecting outlines refused), disks, ellipses, polygons with circular
//!   arc edges (the thesis's "curved" part) and sampled convex curves.
//! - [`boundary`]: the arc-length parametrisation `t ∈ [0, 1)` of eqs. (3.1)–(3.6): point,
//!   tangent and outward normal at `t`, and the parameter of a boundary point.
//! - [`contact`]: point contacts with friction cones and wrench matrices (eq. (5.2)), the
//!   wrench-cone margin, and two-finger contact, depth and width functions, complete-push
//!   test and equilibrium orientations with their virtual edges (eqs. (3.7)–(3.11)).
//! - [`density`] and [`mass`]: uniform, step and linear ("slope") density fields; mass,
//!   centre of mass and moment of inertia by fan partition and Gauss rules (appendix A);
//!   a general area quadrature ([`Part::integrate`]).
//! - [`support`]: the one support model ([`SupportModel`]: μ, g, the part's weight or a
//!   given pressure) and its Coulomb friction force and torque on a part moving with a
//!   twist (eqs. (4.13)–(4.17)), accurate when the centre of rotation is inside the part.
//! - [`limit_surface`]: the support's friction load as a limit surface behind one trait —
//!   exact, tabulated (interpolated with a measured error) or ellipsoidal.
//! - [`query`]: the part as a parry2d support map, and finger distance and first-contact
//!   (shape cast) queries by parry's GJK/EPA.
//! - [`math`]: the planar cross product and quarter turn every module shares.
//!
//! A [`Part`]'s body frame has the file's axes and its origin at the centre of mass.
//!
//! ```
//! use graspless_geometry::{Part, SupportModel};
//! use graspless_core_types::Twist2;
//!
//! // The chapter 5 triangle: a = 0.2 m, b = 0.17 m, ∠A = π/6, ρ = 200 kg/m².
//! let (b, c) = (0.17_f64, 0.2_f64);
//! let a = std::f64::consts::FRAC_PI_6;
//! let part = Part::polygon(&[[0.0, 0.0], [b, 0.0], [c * a.cos(), c * a.sin()]], 200.0).unwrap();
//! assert!((part.mass() - 1.7).abs() < 1e-12);
//! assert!((part.inertia() - 0.00373).abs() < 1e-5);
//!
//! // Pure translation: friction μ m g against the motion, no torque about the COM.
//! let support = SupportModel::new(0.2, 9.8).unwrap();
//! let w = support.load(&part, &Twist2::new(0.3, 0.0, 0.0));
//! assert!((w.fx + 0.2 * 1.7 * 9.8).abs() < 1e-9 && w.torque.abs() < 1e-9);
//!
//! // Bad input is a typed error, not a panic.
//! assert!(Part::polygon(&[[0.0, 0.0], [1.0, 0.0], [2.0, 0.0]], 1.0).is_err());
//! assert!(Part::from_json_str(r#"{"disk": {"radius": -1}, "areal_density": 1}"#).is_err());
//! assert!(SupportModel::new(-0.2, 9.8).is_err());
//! ```
//!
//! Example program: `cargo run -p graspless-geometry --example part_properties` (a part file's mass properties, equilibria and support load).

#![warn(missing_docs)]

pub mod boundary;
pub mod contact;
pub mod density;
mod error;
pub mod limit_surface;
pub mod mass;
pub mod math;
mod parry_bridge;
mod part;
pub mod quadrature;
pub mod query;
pub mod shape;
#[cfg(feature = "proptest-support")]
pub mod strategies;
pub mod support;

pub use boundary::{Boundary, BoundaryPoint, Piece};
pub use contact::{Equilibrium, FingerSpacing, PointContact, TwoPointContact};
pub use density::{Region, ScalarField};
pub use error::{GeometryError, IoError, JsonError};
pub use mass::MassProperties;
pub use part::{DiskSpec, EllipseSpec, Part, PartSpec, Thickness};
pub use shape::{ArcEdge, Shape};
pub use support::{SupportModel, SupportPressure, DEFAULT_GRAVITY};

/// Convex hull of a point cloud (parry2d), counter-clockwise; for building test parts.
pub fn convex_hull(points: &[nalgebra::Vector2<f64>]) -> Vec<nalgebra::Vector2<f64>> {
    parry_bridge::convex_hull(points)
}
