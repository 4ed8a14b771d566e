//! The final pose's Jacobian with respect to the release velocity: forward sensitivities
//! (the variational equations integrated with the slide) where the body gives the load's
//! twist Jacobian, else internal numerical differentiation on the nominal slide's steps.
//!
//! # Forward sensitivities
//!
//! With the scaled state `y = (z, u, ln σ, t)` of [`super`] and its right-hand side
//! `f(y) = (σ² û, ã − (û·ã) û, û·ã, σ)` (û = u/|u|, ã the scaled friction at the orientation
//! `θ₀ + z₃ L/k`), a column `s = ∂y/∂q_j` of the sensitivity matrix obeys `s' = (∂f/∂y) s`:
//!
//! ```text
//! dû = (I − ûûᵀ) s_u / |u|,   dθ = (L/k) s_z₃,   dã = (∂ã/∂û) dû + (∂ã/∂θ) dθ,
//! s_z' = σ² (dû + 2 û s_lnσ),   s_u' = dã − (dû·ã + û·dã) û − (û·ã) dû,
//! s_lnσ' = dû·ã + û·dã,   s_t' = σ s_lnσ,
//! ```
//!
//! with `∂ã/∂û` from the load's analytic twist Jacobian (geometry) turned into the world
//! frame, `∂ã/∂θ` from the frame turn, and on a support whose friction varies over the
//! plane the load's pose derivative (non-zero while the part straddles a boundary line)
//! adding `(∂ã/∂X) L s_z₁ + (∂ã/∂Y) L s_z₂` and its θ part. The three columns ride on the slide's own steps
//! (only the slide enters the step control), so the final pose is the plain slide's to the
//! bit and one call costs one slide with one Jacobian per load instead of four loads.

use super::dynamics::{norm3, Scales};
use super::{check_finite_pose, SlideSimulator, LN_S, M, TIME};
use crate::{SlideSensitivity, SlidingBody, SlidingError};
use graspless_core_types::{Pose2, Twist2, Wrench2};
use nalgebra::{Matrix2, Matrix3, Vector2, Vector3};
use std::cell::Cell;

/// The slide and its three sensitivity columns.
const B: usize = 4 * M;

impl<B2: SlidingBody + ?Sized> SlideSimulator<'_, B2> {
    /// The pose at rest and its Jacobian with respect to the release velocity.
    ///
    /// By forward sensitivities when the body gives its load's Jacobians (a part at its
    /// Table 4.1 velocity: 1.15–1.27 slides of work on one platform, 1.11–1.21 on two,
    /// callgrind counts of `examples/sensitivity_cost.rs`); otherwise by internal numerical
    /// differentiation: three copies of the slide, each with one velocity component
    /// perturbed by `relative_step` (times the release speed, divided by k for the spin),
    /// integrated on the nominal slide's steps (the derivative of the discrete solution, free
    /// of the noise that step-size control puts into plain finite differences; about four
    /// slides). `relative_step` must lie in (0, 0.1) either way.
    pub fn final_pose_sensitivity(
        &self,
        start: &Pose2,
        velocity: &Twist2,
        relative_step: f64,
    ) -> Result<SlideSensitivity, SlidingError> {
        if !(relative_step.is_finite() && relative_step > 0.0 && relative_step < 0.1) {
            return Err(SlidingError::setting(
                "relative_step",
                format!("must be in (0, 0.1), got {relative_step}"),
            ));
        }
        let (sc, y0) = self.prepare(start, velocity)?;
        let Some(sc) = sc else {
            return Err(SlidingError::ZeroRelease);
        };
        if self.has_forward_sensitivities() {
            self.forward_sensitivity(&sc, y0)
        } else {
            self.internal_differentiation(&sc, y0, velocity, relative_step)
        }
    }

    /// Whether [`SlideSimulator::final_pose_sensitivity`] integrates forward sensitivities
    /// (the body gives its load's Jacobians on this support) rather than differentiating
    /// internally.
    pub fn has_forward_sensitivities(&self) -> bool {
        self.body
            .support_load_and_jacobian(&Pose2::IDENTITY, &Twist2::new(1.0, 0.0, 0.0), &self.support)
            .is_some()
    }

    /// The slide with its forward sensitivities (see the module docs).
    fn forward_sensitivity(
        &self,
        sc: &Scales,
        y0: [f64; M],
    ) -> Result<SlideSensitivity, SlidingError> {
        let k = self.props.gyration_radius;
        let mut y = [0.0; B];
        y[..M].copy_from_slice(&y0);
        // ∂y₀/∂q_j: the direction u = q/s₀ and ln(s/s₀) (the nominal's scales held fixed).
        for j in 0..3 {
            let o = (j + 1) * M;
            for i in 0..3 {
                let e = if i == j { 1.0 } else { 0.0 };
                y[o + 3 + i] = (e - y0[3 + i] * y0[3 + j]) / sc.s0;
            }
            y[o + LN_S] = y0[3 + j] / sc.s0;
        }
        let missing = Cell::new(false);
        let rhs =
            |y: &[f64; B], bad: &Cell<Option<Twist2>>| self.rhs_sensitivity(sc, y, bad, &missing);
        let end = self.run_with(sc, y, rhs, 1, 1, |_, _, _| false)?;
        if missing.get() {
            // The body stopped giving its Jacobian on the way (a friction field whose pose
            // dependence it cannot differentiate): it is not a forward-sensitivity body.
            return Err(SlidingError::setting(
                "support",
                "the body gave no load Jacobian along the slide",
            ));
        }
        let (p0, t0) = self.close(sc, &end.y[..M], &end.f[..M]);
        check_finite_pose(&p0)?;
        // The closing's tail σ²/(2 rate) û and its first-order change.
        let sigma = end.y[LN_S].exp();
        let rate = -end.f[LN_S];
        let rate = if rate > 1e-12 { rate } else { 1.0 };
        let u = Vector3::new(end.y[3], end.y[4], end.y[5]);
        let n = u.norm();
        let uh = u / n;
        let tail = sigma * sigma / (2.0 * rate);
        // Column j: ∂(X, Y, θ)_f/∂q_j; q = (Ẋ, Ẏ, kθ̇), so ∂/∂θ̇ = k ∂/∂q₃.
        let column = |j: usize| {
            let o = (j + 1) * M;
            let su = Vector3::new(end.y[o + 3], end.y[o + 4], end.y[o + 5]);
            let du = (su - uh * uh.dot(&su)) / n;
            let dtail = tail * (2.0 * end.y[o + LN_S] + end.f[o + LN_S] / rate);
            let dz = Vector3::new(end.y[o], end.y[o + 1], end.y[o + 2]) + uh * dtail + du * tail;
            let dq = if j == 2 { k } else { 1.0 };
            [
                sc.length * dz[0] * dq,
                sc.length * dz[1] * dq,
                sc.length / k * dz[2] * dq,
            ]
        };
        let cols = [column(0), column(1), column(2)];
        let jac: [[f64; 3]; 3] = std::array::from_fn(|i| std::array::from_fn(|j| cols[j][i]));
        if jac.iter().flatten().any(|v| !v.is_finite()) {
            return Err(SlidingError::NonFiniteJacobian);
        }
        Ok(SlideSensitivity {
            final_pose: p0,
            travel_time: t0,
            jacobian: jac,
            stats: end.stats,
        })
    }

    /// The slide's right-hand side and the variational equations of its three columns.
    fn rhs_sensitivity(
        &self,
        sc: &Scales,
        y: &[f64; B],
        bad: &Cell<Option<Twist2>>,
        missing: &Cell<bool>,
    ) -> [f64; B] {
        let k = self.props.gyration_radius;
        let mut out = [0.0; B];
        let sigma = y[LN_S].exp();
        let uraw = Vector3::new(y[3], y[4], y[5]);
        let n = uraw.norm();
        let u = uraw / n;
        let pose = self.pose_of(sc, &y[..M]);
        let (sn, cs) = pose.theta.sin_cos();
        let rot = Matrix2::new(cs, -sn, sn, cs);
        let drot = Matrix2::new(-sn, -cs, cs, -sn);
        let lin = Vector2::new(u[0], u[1]);
        let bl = rot.transpose() * lin;
        let body = Twist2::new(bl.x, bl.y, u[2] / k);
        let Some(lj) = self
            .body
            .support_load_and_jacobian(&pose, &body, &self.support)
        else {
            missing.set(true);
            return out;
        };
        let wb = lj.load;
        let jb = Matrix3::from_fn(|i, j| lj.twist[i][j]);
        let jp = Matrix3::from_fn(|i, j| lj.pose[i][j]);
        // World load and its derivatives in û (through the body twist) and in θ.
        let fb = Vector2::new(wb.fx, wb.fy);
        let fw = rot * fb;
        let a = self.scale_load(&Wrench2::new(fw.x, fw.y, wb.torque));
        let a = Vector3::from(a);
        if !a.iter().all(|v| v.is_finite()) {
            bad.set(Some(body));
            return out;
        }
        let scale = Vector3::from(self.scale_load(&Wrench2::new(1.0, 1.0, 1.0)));
        // ∂W_w/∂û = blockdiag(R, 1) J_b blockdiag(Rᵀ, 1/k).
        let mut left = Matrix3::identity();
        left.fixed_view_mut::<2, 2>(0, 0).copy_from(&rot);
        let mut right = Matrix3::identity();
        right
            .fixed_view_mut::<2, 2>(0, 0)
            .copy_from(&rot.transpose());
        right[(2, 2)] = 1.0 / k;
        let ju = Matrix3::from_diagonal(&scale) * left * jb * right;
        // ∂W_w/∂θ = (R' F_b, 0) + blockdiag(R, 1) J_b (R'ᵀ û_lin, 0).
        let dl = drot.transpose() * lin;
        // The pose's own effect on the body-frame load (the cut along a boundary line).
        let jdl = jb * Vector3::new(dl.x, dl.y, 0.0) + jp.column(2);
        let df = drot * fb + rot * Vector2::new(jdl[0], jdl[1]);
        let jt = scale.component_mul(&Vector3::new(df.x, df.y, jdl[2]));
        // ∂ã/∂(X, Y): the frame turn of the body-frame position derivatives.
        let jxy = |c: usize| {
            let f = rot * Vector2::new(jp[(0, c)], jp[(1, c)]);
            scale.component_mul(&Vector3::new(f.x, f.y, jp[(2, c)]))
        };
        let (jx, jy) = (jxy(0), jxy(1));
        let dot = u.dot(&a);
        let s2 = sigma * sigma;
        for i in 0..3 {
            out[i] = s2 * u[i];
            out[3 + i] = a[i] - dot * u[i];
        }
        out[LN_S] = dot;
        out[TIME] = sigma;
        let dtheta_dz = sc.length / k;
        for j in 1..4 {
            let o = j * M;
            let su = Vector3::new(y[o + 3], y[o + 4], y[o + 5]);
            let du = (su - u * u.dot(&su)) / n;
            let ds = y[o + LN_S];
            let da =
                ju * du + jt * (dtheta_dz * y[o + 2]) + (jx * y[o] + jy * y[o + 1]) * sc.length;
            let ddot = du.dot(&a) + u.dot(&da);
            for i in 0..3 {
                out[o + i] = s2 * (du[i] + 2.0 * u[i] * ds);
                out[o + 3 + i] = da[i] - ddot * u[i] - dot * du[i];
            }
            out[o + LN_S] = ddot;
            out[o + TIME] = sigma * ds;
        }
        out
    }

    /// Internal numerical differentiation (see [`SlideSimulator::final_pose_sensitivity`]).
    fn internal_differentiation(
        &self,
        sc: &Scales,
        y0: [f64; M],
        velocity: &Twist2,
        relative_step: f64,
    ) -> Result<SlideSensitivity, SlidingError> {
        let k = self.props.gyration_radius;
        let q = [velocity.vx, velocity.vy, k * velocity.omega];
        let dq = relative_step * sc.s0;
        let mut y = [0.0; B];
        y[..M].copy_from_slice(&y0);
        for j in 0..3 {
            let mut qj = q;
            qj[j] += dq;
            let sj = norm3(&qj);
            let o = (j + 1) * M;
            y[o + 3] = qj[0] / sj;
            y[o + 4] = qj[1] / sj;
            y[o + 5] = qj[2] / sj;
            y[o + LN_S] = (sj / sc.s0).ln();
        }
        let end = self.run(sc, y, |_, _, _| false)?;
        let (p0, t0) = self.close(sc, &end.y[..M], &end.f[..M]);
        check_finite_pose(&p0)?;
        // Column j: the pose at rest of member j + 1, differenced against the nominal.
        let column = |j: usize| {
            let o = (j + 1) * M;
            let (pj, _) = self.close(sc, &end.y[o..o + M], &end.f[o..o + M]);
            let step = if j == 2 { dq / k } else { dq };
            [
                (pj.x - p0.x) / step,
                (pj.y - p0.y) / step,
                (pj.theta - p0.theta) / step,
            ]
        };
        let cols = [column(0), column(1), column(2)];
        let jac: [[f64; 3]; 3] = std::array::from_fn(|i| std::array::from_fn(|j| cols[j][i]));
        if jac.iter().flatten().any(|v| !v.is_finite()) {
            return Err(SlidingError::NonFiniteJacobian);
        }
        Ok(SlideSensitivity {
            final_pose: p0,
            travel_time: t0,
            jacobian: jac,
            stats: end.stats,
        })
    }
}
