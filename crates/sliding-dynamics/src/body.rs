//! What the simulator needs of a sliding part. The support it slides on is geometry's
//! [`SupportModel`], the one support model of the workspace.

use crate::SlidingError;
use graspless_core_types::{ensure_finite, Pose2, Twist2, Wrench2};
use graspless_geometry::support::{LoadJacobian, Tilt};
use graspless_geometry::{MassProperties, Part, SupportModel};
use serde::{Deserialize, Serialize};

/// A rigid part sliding flat on a horizontal support: its mass properties and the Coulomb
/// friction load of the support (eqs. 4.13–4.17).
///
/// Implemented for [`graspless_geometry::Part`], which computes the load once for the whole
/// workspace; the simulator only calls these methods.
pub trait SlidingBody {
    /// Mass m (kg, eq. (A.1)), centre of mass and moment of inertia I₀ about it (kg·m²,
    /// eq. (A.6)): geometry's one mass-properties type.
    fn mass_properties(&self) -> MassProperties;
    /// The support friction force (body axes) and torque about the centre of mass for the
    /// part at `pose` moving with `body_twist` (velocity of the COM in body axes, spin) on
    /// `support` (level), eqs. (4.13)–(4.17). The pose matters only on a support whose
    /// friction varies over the plane.
    fn support_load(&self, pose: &Pose2, body_twist: &Twist2, support: &SupportModel) -> Wrench2;
    /// The same load and its Jacobians with respect to the body twist and the pose, when the
    /// body can give them (the simulator's forward sensitivities); `None` (the default) makes
    /// the simulator differentiate internally instead.
    fn support_load_and_jacobian(
        &self,
        _pose: &Pose2,
        _body_twist: &Twist2,
        _support: &SupportModel,
    ) -> Option<LoadJacobian> {
        None
    }
    /// ∫∫ r ρ dA (kg·m): the first radial moment of the mass about the centre of mass, which
    /// sets the friction torque of a spin in place (eq. 4.64 with ERRATA 9).
    fn radial_moment(&self) -> f64;
    /// A label of the smooth piece of the support load at `pose` with the body-frame centre
    /// of rotation `cor` (relative to the centre of mass) on `support`: the load is C¹ but
    /// not C² where the label changes, and the simulator ends a step on each such
    /// crossing (its second derivative is log-singular where the centre of rotation
    /// crosses the footprint's boundary, a density line or the platforms' line, and jumps
    /// where the platforms' line crosses a corner of the footprint). `None` (the default):
    /// the body does not say, and no crossing is located.
    fn load_piece(&self, _pose: &Pose2, _cor: [f64; 2], _support: &SupportModel) -> Option<u64> {
        None
    }
    /// The second moments `[∫∫ ρ x² dA, ∫∫ ρ x y dA, ∫∫ ρ y² dA]` about the centre of mass in
    /// the body frame (kg·m²); their trace is I₀ (A.6)–(A.8). They set how fast a spin decays
    /// during a fast translation (used for initial guesses only).
    fn second_moments(&self) -> [f64; 3];
    /// The third moments `[∫∫ ρ x³, ∫∫ ρ x² y, ∫∫ ρ x y², ∫∫ ρ y³]` about the centre of mass in
    /// the body frame (kg·m³): with the second moments they set the friction load of a fast
    /// translation to second order in the spin (used for initial guesses only). The default
    /// is zero (a body symmetric about its centre of mass).
    fn third_moments(&self) -> [f64; 4] {
        [0.0; 4]
    }
}

impl SlidingBody for Part {
    fn mass_properties(&self) -> MassProperties {
        Part::mass_properties(self)
    }
    fn support_load(&self, pose: &Pose2, body_twist: &Twist2, support: &SupportModel) -> Wrench2 {
        support.load_at(self, pose, body_twist, &Tilt::LEVEL)
    }
    /// Geometry's [`SupportModel::load_at_and_jacobian`] (level).
    fn support_load_and_jacobian(
        &self,
        pose: &Pose2,
        body_twist: &Twist2,
        support: &SupportModel,
    ) -> Option<LoadJacobian> {
        Some(support.load_at_and_jacobian(self, pose, body_twist))
    }
    fn radial_moment(&self) -> f64 {
        self.integrate(|p| p.norm())
    }
    /// The density region holding the centre of rotation ([`Part::regions`]) and the
    /// platform under it; on two platforms also which corners of the regions, and which
    /// points of their arcs extreme along the line's normal, lie on the second (the first
    /// 48 such points).
    fn load_piece(&self, pose: &Pose2, cor: [f64; 2], support: &SupportModel) -> Option<u64> {
        let c = nalgebra::Vector2::new(cor[0], cor[1]);
        let tol = 1e-12 * self.radius() * self.radius();
        let regions = self.regions();
        let second = support.second_platform();
        let on_second = |p| second.is_some_and(|s| s.contains(pose.transform_point(p)));
        let mut label = match regions.iter().position(|r| r.boundary.contains(c, tol)) {
            Some(i) => 1 + 2 * i as u64 + u64::from(on_second(c)),
            None => 0,
        };
        if let Some(s) = second {
            // The line crosses a corner, or touches an arc where the arc is extreme along
            // the line's normal.
            let n = pose.inverse_rotate(s.normal());
            let mut bit = 16;
            let mut mark = |on: bool| {
                if bit < 64 {
                    label |= u64::from(on) << bit;
                    bit += 1;
                }
            };
            for piece in regions.iter().flat_map(|r| r.boundary.pieces()) {
                mark(on_second(piece.start()));
                if let Some((_, ea, eb)) = piece.ellipse_axes() {
                    let u = n.dot(&eb).atan2(n.dot(&ea));
                    for u in [u, u + std::f64::consts::PI] {
                        mark(
                            piece
                                .arc_param(u)
                                .is_some_and(|u| on_second(piece.point(u))),
                        );
                    }
                }
            }
        }
        Some(label)
    }
    fn second_moments(&self) -> [f64; 3] {
        [
            self.integrate(|p| p.x * p.x),
            self.integrate(|p| p.x * p.y),
            self.integrate(|p| p.y * p.y),
        ]
    }
    fn third_moments(&self) -> [f64; 4] {
        [
            self.integrate(|p| p.x * p.x * p.x),
            self.integrate(|p| p.x * p.x * p.y),
            self.integrate(|p| p.x * p.y * p.y),
            self.integrate(|p| p.y * p.y * p.y),
        ]
    }
}

/// The validated mass properties the dynamics (4.18) need (geometry's [`MassProperties`]),
/// with the scales derived from them: the radius of gyration k = sqrt(I₀/m) that makes
/// translation and spin commensurate, the mean contact radius and the second and third
/// moments.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct BodyScales {
    /// Mass, centre of mass and inertia I₀ about it.
    pub mass_properties: MassProperties,
    /// Radius of gyration k = sqrt(I₀/m) (m).
    pub gyration_radius: f64,
    /// Mean contact radius r̄ = ∫∫ r ρ dA / m (m).
    pub mean_radius: f64,
    /// `[∫∫ ρ x², ∫∫ ρ x y, ∫∫ ρ y²]` about the COM, body frame (kg·m²).
    pub second_moments: [f64; 3],
    /// `[∫∫ ρ x³, ∫∫ ρ x² y, ∫∫ ρ x y², ∫∫ ρ y³]` about the COM, body frame (kg·m³).
    pub third_moments: [f64; 4],
    /// Four point masses `[x, y, fraction of m]` (body frame about the COM, m) with the
    /// body's mass, centre of mass and second moments and, where four positive weights can
    /// carry them, its third moments: the default release guess's stand-in for the body
    /// (kept here so that a guess does not rebuild it).
    pub mass_points: [[f64; 3]; 4],
}

impl BodyScales {
    /// Reads and checks the body's mass properties.
    pub fn of<B: SlidingBody + ?Sized>(body: &B) -> Result<Self, SlidingError> {
        let mass_properties = body.mass_properties();
        let m = mass_properties.mass;
        let i = mass_properties.inertia;
        let r = body.radial_moment();
        let bad = |what: &'static str, value: f64| SlidingError::InvalidBody { what, value };
        if !(m.is_normal() && m > 0.0) {
            return Err(bad("mass", m));
        }
        if !(i.is_normal() && i > 0.0) {
            return Err(bad("inertia", i));
        }
        if !(r.is_normal() && r > 0.0) {
            return Err(bad("radial moment", r));
        }
        let j = body.second_moments();
        if !(j[0].is_finite() && j[1].is_finite() && j[2].is_finite() && j[0] >= 0.0 && j[2] >= 0.0)
        {
            return Err(SlidingError::SecondMoments(j));
        }
        let third = body.third_moments();
        if let Some(&bad_moment) = third.iter().find(|v| !v.is_finite()) {
            return Err(bad("third moment", bad_moment));
        }
        let k = (i / m).sqrt();
        Ok(Self {
            mass_properties,
            gyration_radius: k,
            mass_points: crate::planner::four_point_rule(m, k, &j, &third),
            mean_radius: r / m,
            second_moments: j,
            third_moments: third,
        })
    }

    /// Mass m (kg).
    pub fn mass(&self) -> f64 {
        self.mass_properties.mass
    }

    /// Inertia I₀ about the centre of mass (kg·m²).
    pub fn inertia(&self) -> f64 {
        self.mass_properties.inertia
    }
}

/// Checks that a twist is finite.
pub(crate) fn finite_twist(what: &'static str, t: &Twist2) -> Result<Twist2, SlidingError> {
    ensure_finite(what, t.vx)?;
    ensure_finite(what, t.vy)?;
    ensure_finite(what, t.omega)?;
    Ok(*t)
}
