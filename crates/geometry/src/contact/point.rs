//! Point contacts of agents (fingers, pushers) on a part, their friction cones and wrench
//! matrices about the centre of mass (eqs. (5.1)–(5.4)).
//!
//! A contact sits at a body-frame point `L_i` of the boundary with the unit normal `n_i`
//! pointing into the part and the tangent `t_i = n_i` turned +90°, so that `n_i × t_i`
//! points out of the plane as in §5.1.1. A contact force `F_n n + F_t t` (normal and
//! tangential components in the contact frame) gives the body-frame wrench
//! `W_i (F_n, F_t)ᵀ` about the centre of mass with the wrench matrix (5.2)
//! `W_i = [[n_i, t_i], [L_i × n_i, L_i × t_i]]`. Pushing means `F_n ≥ 0` (5.4) and no
//! slip means `|F_t| ≤ μ_i F_n` (5.3): the force lies in the cone spanned by `n ± μ t`.
//!
//! The matrices are built from the geometry, never copied from the thesis (ERRATA 15: the
//! printed third rows of (5.23) and (5.24) do not follow from the printed `L_i`, `n_i`).

use crate::math::{cross, perp};
use crate::part::Part;
use crate::GeometryError;
use graspless_core_types::{ensure_finite, Positive, QuantityError, Wrench2};
use nalgebra::{DMatrix, Matrix3x2, Vector2};
use serde::{Deserialize, Serialize};

/// A point contact on a part's boundary (body frame: origin at the centre of mass).
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct PointContact {
    /// The contact point `L_i` (m, body frame).
    pub point: Vector2<f64>,
    /// Unit contact normal pointing into the part.
    pub normal: Vector2<f64>,
    /// Contact Coulomb friction coefficient μ_i ≥ 0 (0: frictionless).
    pub mu: f64,
}

impl PointContact {
    /// Validates finite values, a non-zero normal (normalised here) and a finite μ ≥ 0.
    pub fn new(
        point: Vector2<f64>,
        inward_normal: Vector2<f64>,
        mu: f64,
    ) -> Result<Self, GeometryError> {
        ensure_finite("contact point x", point.x)?;
        ensure_finite("contact point y", point.y)?;
        ensure_finite("contact normal x", inward_normal.x)?;
        ensure_finite("contact normal y", inward_normal.y)?;
        let len = Positive::named("contact normal length", inward_normal.norm())?.get();
        ensure_finite("contact friction", mu)?;
        if mu < 0.0 {
            return Err(QuantityError::NonPositive {
                name: "contact friction (must be ≥ 0)",
                value: mu,
            }
            .into());
        }
        Ok(Self {
            point,
            normal: inward_normal / len,
            mu,
        })
    }

    /// The contact at boundary parameter `t` of `part.boundary()` (finite; taken modulo 1,
    /// so `t ∈ [0, 1)` names every point once): the inward normal is minus the boundary's
    /// outward normal there (at a corner, that of the piece starting there).
    pub fn at_parameter(part: &Part, t: f64, mu: f64) -> Result<Self, GeometryError> {
        ensure_finite("boundary parameter", t)?;
        let b = part.boundary().at(t);
        Self::new(b.point, -b.normal, mu)
    }

    /// The contact at a body-frame point on the boundary
    /// ([`GeometryError::NotOnBoundary`] farther than `1e-9` perimeters from it).
    pub fn at_point(part: &Part, p: Vector2<f64>, mu: f64) -> Result<Self, GeometryError> {
        ensure_finite("contact point x", p.x)?;
        ensure_finite("contact point y", p.y)?;
        let t = part.boundary().param_of(p)?;
        let b = part.boundary().at(t);
        Self::new(p, -b.normal, mu)
    }

    /// The contact tangent `t = (−n_y, n_x)`: the normal turned +90°.
    pub fn tangent(&self) -> Vector2<f64> {
        perp(self.normal)
    }

    /// The body-frame wrench about the centre of mass of the contact force
    /// `f_n n + f_t t` applied at the contact point. Eq. (5.2).
    pub fn wrench(&self, f_n: f64, f_t: f64) -> Wrench2 {
        Wrench2::from_force_at(f_n * self.normal + f_t * self.tangent(), self.point)
    }

    /// The wrench matrix (5.2): columns `wrench(1, 0)` and `wrench(0, 1)`,
    /// `[[n_x, t_x], [n_y, t_y], [L × n, L × t]]`.
    pub fn wrench_matrix(&self) -> Matrix3x2<f64> {
        let (n, t) = (self.normal, self.tangent());
        Matrix3x2::new(
            n.x,
            t.x,
            n.y,
            t.y,
            cross(self.point, n),
            cross(self.point, t),
        )
    }

    /// The friction cone's edge forces (contact frame turned to body axes):
    /// `n + μ t` and `n − μ t` (5.3)–(5.4).
    pub fn cone_edges(&self) -> [Vector2<f64>; 2] {
        let t = self.tangent();
        [self.normal + self.mu * t, self.normal - self.mu * t]
    }

    /// The friction cone (5.3)–(5.4) as linear inequalities on the contact-frame force
    /// `f = (f_n, f_t)`: the force is in the cone when `row · f ≤ 0` for each row, `(−1, 0)`
    /// (pushing only, (5.4)) and `(−μ, 1)`, `(−μ, −1)` (no slip, (5.3)). The dual description
    /// of the cone [`PointContact::cone_edges`] span; the force distribution's cone rows.
    pub fn cone_rows(&self) -> [Vector2<f64>; 3] {
        [
            Vector2::new(-1.0, 0.0),
            Vector2::new(-self.mu, 1.0),
            Vector2::new(-self.mu, -1.0),
        ]
    }

    /// How far the contact-frame force `(f_n, f_t)` lies outside the friction cone:
    /// `max(row · f, 0)` over [`PointContact::cone_rows`] (N; 0 inside).
    pub fn cone_violation(&self, f_n: f64, f_t: f64) -> f64 {
        self.cone_rows()
            .iter()
            .fold(0.0f64, |m, r| m.max(r.x * f_n + r.y * f_t))
    }

    /// The wrenches about the centre of mass of the two cone edges: the generators of the
    /// contact's wrench cone.
    pub fn cone_wrenches(&self) -> [Wrench2; 2] {
        self.cone_edges()
            .map(|f| Wrench2::from_force_at(f, self.point))
    }
}

/// The stacked wrench matrix `[W_1 … W_N]` (3 × 2N) of a set of contacts, acting on
/// `u = (f_n1, f_t1, …, f_nN, f_tN)`: the body-frame wrench about the centre of mass of
/// all contact forces, as in (5.1).
pub fn wrench_matrix(contacts: &[PointContact]) -> DMatrix<f64> {
    let mut w = DMatrix::zeros(3, 2 * contacts.len());
    for (i, c) in contacts.iter().enumerate() {
        w.fixed_view_mut::<3, 2>(0, 2 * i)
            .copy_from(&c.wrench_matrix());
    }
    w
}

#[cfg(test)]
mod tests {
    use super::*;

    /// The chapter 5 triangle of Fig. 5.2: AB = 0.2 m along x, AC = 0.17 m at ∠A = π/6,
    /// ρ = 200 kg/m² (m = 1.7 kg, I₀ ≈ 0.00373 kg·m²).
    fn triangle() -> Part {
        let a = std::f64::consts::FRAC_PI_6;
        Part::polygon(
            &[[0.0, 0.0], [0.2, 0.0], [0.17 * a.cos(), 0.17 * a.sin()]],
            200.0,
        )
        .unwrap()
    }

    /// The wrench matrices of §5.3 built from the geometry (contacts on the boundary nearest
    /// to the printed L_i of (5.22)) against the printed (5.21)–(5.25), ERRATA 15:
    /// the first two rows are n_i and t_i; W₃'s third row matches; the third rows of W₁ and
    /// W₂ do not follow from the printed L_i, n_i.
    #[test]
    fn chapter_5_triangle_wrench_matrices_against_the_thesis() {
        let part = triangle();
        assert!((part.mass() - 1.7).abs() < 1e-12);
        assert!((part.inertia() - 0.00373).abs() < 1e-5);
        let s3 = 3f64.sqrt() / 2.0;
        let printed_l = [[-0.0167, 0.0289], [0.0500, 0.00289], [-0.0400, -0.0283]];
        let printed_n = [[0.5, -s3], [-s3, -0.5], [0.0, 1.0]];
        let printed_t = [[s3, 0.5], [0.5, -s3], [-1.0, 0.0]];
        let printed_row3 = [[0.0476, -0.0333], [-0.0278, 0.0481], [-0.0400, -0.0283]];
        // L₁ and L₃ lie on AC and AB to the printed digits; L₂ is 1.26 cm inside BC.
        let off_boundary = [1e-4, 0.0127, 1e-4];
        let contacts: Vec<PointContact> = printed_l
            .iter()
            .zip(off_boundary)
            .map(|(l, tol)| {
                let (t, d) = part.boundary().nearest(Vector2::from(*l));
                assert!(d < tol, "{l:?} is {d} m off the boundary");
                PointContact::at_parameter(&part, t, 0.8).unwrap()
            })
            .collect();
        let w = wrench_matrix(&contacts);
        assert_eq!(w.shape(), (3, 6));
        for (i, c) in contacts.iter().enumerate() {
            assert_eq!(w.fixed_view::<3, 2>(0, 2 * i), c.wrench_matrix());
            // Columns are the wrenches of unit normal and tangential forces.
            let (wn, wt) = (c.wrench(1.0, 0.0), c.wrench(0.0, 1.0));
            assert_eq!(
                Vector2::new(w[(2, 2 * i)], w[(2, 2 * i + 1)]),
                Vector2::new(wn.torque, wt.torque)
            );
        }
        // Agents 1 (edge AC) and 3 (edge AB): normals and tangents as printed, exactly.
        for i in [0, 2] {
            let (n, t) = (contacts[i].normal, contacts[i].tangent());
            assert!(
                (n - Vector2::from(printed_n[i])).norm() < 1e-12,
                "n{}",
                i + 1
            );
            assert!(
                (t - Vector2::from(printed_t[i])).norm() < 1e-12,
                "t{}",
                i + 1
            );
        }
        // W₃ is consistent with the printed L₃ (four-digit rounding).
        assert!(
            (w[(2, 4)] - printed_row3[2][0]).abs() < 2e-4,
            "{}",
            w[(2, 4)]
        );
        assert!(
            (w[(2, 5)] - printed_row3[2][1]).abs() < 2e-4,
            "{}",
            w[(2, 5)]
        );
        // W₁: L₁ × t₁ matches, L₁ × n₁ is 0 (a push through the COM), not 0.0476.
        assert!(
            (w[(2, 1)] - printed_row3[0][1]).abs() < 2e-4,
            "{}",
            w[(2, 1)]
        );
        assert!(w[(2, 0)].abs() < 2e-4, "{}", w[(2, 0)]);
        assert!((w[(2, 0)] - printed_row3[0][0]).abs() > 0.04);
        // The printed W₁, W₂ third rows are not even consistent with the printed L, n, t.
        let from_print = |i: usize| {
            let (l, n, t) = (
                Vector2::from(printed_l[i]),
                Vector2::from(printed_n[i]),
                Vector2::from(printed_t[i]),
            );
            [cross(l, n), cross(l, t)]
        };
        assert!((from_print(0)[0] - 0.0476).abs() > 0.04); // ≈ 0
        assert!((from_print(1)[0] - (-0.0225)).abs() < 2e-4); // printed −0.0278
        assert!((from_print(1)[0] - printed_row3[1][0]).abs() > 5e-3);
        assert!((from_print(2)[0] - printed_row3[2][0]).abs() < 1e-12);
        // Agent 2 (edge BC): the true normal of BC is 1.9° away from the printed n₂ (the
        // print takes ∠B = π/3; the triangle's ∠B is 58.1°).
        let n2 = contacts[1].normal;
        let off = cross(Vector2::from(printed_n[1]), n2).asin().abs();
        assert!(off > 0.02 && off < 0.05, "{off}");
    }

    #[test]
    fn cone_edges_and_refusals() {
        let part = triangle();
        let c = PointContact::at_parameter(&part, 0.1, 0.8).unwrap();
        let [a, b] = c.cone_edges();
        assert!((a + b - 2.0 * c.normal).norm() < 1e-15);
        // The rows hold the edges on their boundary and the normal inside.
        let in_frame = |f: Vector2<f64>| (f.dot(&c.normal), f.dot(&c.tangent()));
        for e in [a, b] {
            let (f_n, f_t) = in_frame(e);
            assert!(c.cone_violation(f_n, f_t) < 1e-15);
            assert!(c
                .cone_rows()
                .iter()
                .any(|r| (r.x * f_n + r.y * f_t).abs() < 1e-15));
        }
        assert_eq!(c.cone_violation(1.0, 0.0), 0.0);
        assert!((c.cone_violation(1.0, 1.0) - 0.2).abs() < 1e-15);
        assert_eq!(c.cone_violation(-2.0, 0.0), 2.0);
        assert!((cross(c.normal, a) - 0.8).abs() < 1e-15);
        assert!((c.normal.norm() - 1.0).abs() < 1e-15);
        // The inward normal points toward the centre of mass of this convex part.
        assert!(c.normal.dot(&(-c.point)) > 0.0);
        let p = c.point;
        let again = PointContact::at_point(&part, p, 0.8).unwrap();
        assert!((again.normal - c.normal).norm() < 1e-12);
        assert!(matches!(
            PointContact::at_point(&part, Vector2::zeros(), 0.8),
            Err(GeometryError::NotOnBoundary { .. })
        ));
        for bad in [-0.1, f64::NAN, f64::INFINITY] {
            assert!(PointContact::new(p, c.normal, bad).is_err());
            assert!(PointContact::at_parameter(&part, 0.1, bad).is_err());
        }
        assert!(PointContact::new(p, Vector2::zeros(), 0.1).is_err());
        assert!(PointContact::new(p, Vector2::new(f64::NAN, 1.0), 0.1).is_err());
        assert!(PointContact::at_parameter(&part, f64::NAN, 0.1).is_err());
        let scaled = PointContact::new(p, 3.0 * c.normal, 0.0).unwrap();
        assert!((scaled.normal - c.normal).norm() < 1e-15);
    }
}
