//! The thesis's scenarios (§5.3, §6.3): the triangle, its edge contacts, trajectories and gains.
//!
//! The triangle has sides AB = a = 0.2 m and AC = b = 0.17 m enclosing ∠A = π/6, areal density
//! ρ = 200 kg/m²: m = 1.7 kg and I₀ = 0.0037 kg·m² as printed ([`PRINTED_MASS`],
//! [`PRINTED_INERTIA`]; ours is 0.003726), with AB, AC the sides *at* A (a and b read as the
//! sides opposite A and B would give 2.79 kg). AB lies on the x axis with the part
//! above it, so the inward normal on AB is (0, 1) as in (5.21). The printed normals and contact
//! points (5.21)–(5.22) belong to a 30°-60°-90° triangle (AC = 0.1732 rounded to 0.17): on the
//! triangle as specified BC's inward normal is (−0.849, −0.528), not (−√3/2, −½), and the printed
//! L₂ is 3.4 mm off BC. We put each contact at the nearest point of its edge to the printed Lᵢ and
//! take the normal from the boundary; the wrench matrices follow from eq. (5.2) (ERRATA 15).

use crate::distribution::{DistributionSettings, Objective};
use crate::law::Controller;
use crate::trajectory::{Harmonic, Polynomial, TrajectorySpec};
use crate::{ControlError, PointContact, SupportModel};
use graspless_geometry::Part;
use nalgebra::{Vector2, Vector3};

/// The triangle's mass as printed in §5.3 and §6.3 (kg).
pub const PRINTED_MASS: f64 = 1.7;
/// The triangle's moment of inertia about its centre of mass as printed in §5.3 and §6.3
/// (kg·m², two significant digits; the specified triangle has 0.003726).
pub const PRINTED_INERTIA: f64 = 0.0037;
/// Support friction μ between the triangle and the plane.
pub const SUPPORT_MU: f64 = 0.5;
/// Friction μᵢ between each agent and the triangle.
pub const CONTACT_MU: f64 = 0.8;
/// The support of §5.3/§6.3: μ = [`SUPPORT_MU`] under the workspace's default gravity.
pub fn support() -> Result<SupportModel, ControlError> {
    Ok(SupportModel::with_friction(SUPPORT_MU)?)
}
/// Printed contact points (5.22)/(6.34), body frame (m): on AC, BC, AB.
pub const PRINTED_POINTS: [[f64; 2]; 3] =
    [[-0.0167, 0.0289], [0.0500, 0.00289], [-0.0400, -0.0283]];
/// Printed wrench matrices (5.23)–(5.25), columns (w_n, w_t) stacked per agent, rows (x, y, τ).
pub const PRINTED_WRENCH: [[[f64; 2]; 3]; 3] = [
    [[0.5, 0.8660], [-0.8660, 0.5], [0.0476, -0.0333]],
    [[-0.8660, 0.5], [-0.5, -0.8660], [-0.0278, 0.0481]],
    [[0.0, -1.0], [1.0, 0.0], [-0.04, -0.0283]],
];

/// The printed P of (6.22) for §6.3.1's design (γ = 0.1, R_c = γ² I, Q = 100 I₆): its
/// nine non-zero entries of the upper triangle as `(row, column, value)`, 0-based.
pub const PRINTED_P: [(usize, usize, f64); 9] = [
    (0, 0, 172.2222),
    (1, 1, 196.4286),
    (2, 2, 121.25),
    (0, 3, 16.6667),
    (1, 4, 25.0),
    (2, 5, 6.25),
    (3, 3, 7.4074),
    (4, 4, 10.7143),
    (5, 5, 11.25),
];

/// The triangle's vertices A, B, C in its file frame (m).
pub fn triangle_vertices() -> [[f64; 2]; 3] {
    let (s, c) = (std::f64::consts::FRAC_PI_6).sin_cos();
    [[0.0, 0.0], [0.2, 0.0], [0.17 * c, 0.17 * s]]
}

/// The triangle part (ρ = 200 kg/m²).
pub fn triangle() -> Result<Part, ControlError> {
    Ok(Part::polygon(&triangle_vertices(), 200.0)?)
}

/// The edges the agents push on.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Edge {
    /// AC (agent 1).
    Ac,
    /// BC (agent 2).
    Bc,
    /// AB (agent 3).
    Ab,
}

/// The contact on `edge` nearest to the printed point of that edge's agent.
pub fn edge_contact(part: &Part, edge: Edge) -> Result<PointContact, ControlError> {
    let [a, b, c] = triangle_vertices().map(|v| Vector2::new(v[0], v[1]) - part.com());
    let (p, q, printed) = match edge {
        Edge::Ac => (a, c, PRINTED_POINTS[0]),
        Edge::Bc => (b, c, PRINTED_POINTS[1]),
        Edge::Ab => (a, b, PRINTED_POINTS[2]),
    };
    let l = Vector2::new(printed[0], printed[1]);
    let d = q - p;
    let s = ((l - p).dot(&d) / d.norm_squared()).clamp(0.0, 1.0);
    let point = p + d * s;
    contact_at(part, point)
}

/// A contact at a body-frame boundary point of a polygonal part, inward normal from the boundary.
pub fn contact_at(part: &Part, point: Vector2<f64>) -> Result<PointContact, ControlError> {
    Ok(PointContact::at_point(part, point, CONTACT_MU)?)
}

/// Contacts on the named edges, in order.
pub fn edge_contacts(part: &Part, edges: &[Edge]) -> Result<Vec<PointContact>, ControlError> {
    edges.iter().map(|e| edge_contact(part, *e)).collect()
}

/// Trajectory (5.26)–(5.27) = (6.39)–(6.40): X = −t²/10, Y = −t²/5, θ = 0.
pub fn trajectory_translation() -> TrajectorySpec {
    TrajectorySpec::Polynomial(Polynomial {
        c0: Vector3::zeros(),
        c1: Vector3::zeros(),
        c2: Vector3::new(-0.1, -0.2, 0.0),
    })
}

/// Trajectory (5.28): X = −t²/10, Y = −t²/5, θ = −t²/10.
pub fn trajectory_translation_rotation() -> TrajectorySpec {
    TrajectorySpec::Polynomial(Polynomial {
        c0: Vector3::zeros(),
        c1: Vector3::zeros(),
        c2: Vector3::new(-0.1, -0.2, -0.1),
    })
}

/// Trajectory (6.38): X = sin t, Y = cos t, θ = ½ sin t.
pub fn trajectory_circle() -> TrajectorySpec {
    TrajectorySpec::Harmonic(Harmonic {
        offset: Vector3::zeros(),
        sin: Vector3::new(1.0, 0.0, 0.5),
        cos: Vector3::new(0.0, 1.0, 0.0),
        omega: 1.0,
    })
}

/// Our backstepping gains for chapter 5 (the thesis does not print λ₁, λ₂): λ₁ = λ₂ = 4 s⁻¹,
/// error poles −4 ± i.
pub fn backstepping() -> Controller {
    Controller::Backstepping {
        lambda1: 4.0,
        lambda2: 4.0,
    }
}

/// The QP distribution of (5.20) with Q = I.
pub fn quadratic_distribution() -> DistributionSettings {
    DistributionSettings {
        objective: Objective::Quadratic {
            weights: Vec::new(),
        },
        ..DistributionSettings::default()
    }
}

/// The min-max LP of (6.32).
pub fn minmax_distribution() -> DistributionSettings {
    DistributionSettings {
        objective: Objective::MinMax,
        ..DistributionSettings::default()
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn triangle_mass_and_inertia() {
        let part = triangle().unwrap();
        assert!((part.mass() - 1.7).abs() < 1e-9);
        assert!(
            (part.inertia() - 0.003726).abs() < 2e-6,
            "{}",
            part.inertia()
        );
    }

    #[test]
    fn edge_contacts_are_on_their_edges_with_inward_normals() {
        let part = triangle().unwrap();
        let cs = edge_contacts(&part, &[Edge::Ac, Edge::Bc, Edge::Ab]).unwrap();
        assert!((cs[2].normal - Vector2::new(0.0, 1.0)).norm() < 1e-12);
        assert!((cs[0].normal - Vector2::new(0.5, -(3f64.sqrt()) / 2.0)).norm() < 1e-12);
        for c in &cs {
            // Inward: pointing from the contact towards the COM side.
            assert!(c.normal.dot(&(-c.point)) > 0.0);
        }
    }
}
