//! Generalized-force laws: backstepping (5.8)–(5.18) and the H∞ tracking law (6.9)–(6.23).
//!
//! Both act on the fully actuated model (5.6)/(6.6) `q̈ = f(q) + d + M_t ū`, with q = (X, Y, θ)
//! world frame, `f(q) = (F_X/m, F_Y/m, T/I₀)` the modelled support friction and
//! `M_t = diag(1/m, 1/m, 1/I₀)`.
//!
//! - **Backstepping**, eq. (5.18): with `q̃₁ = q − q_d` (5.8) and `q̃₂ = q̇ − q̇_d + λ₁ q̃₁` (5.12),
//!   `ū = M_t⁻¹ (−q̃₁ − f(q) + q̈_d − λ₁ q̃̇₁ − λ₂ q̃₂)`, so `V̇₂ = −λ₁|q̃₁|² − λ₂|q̃₂|²` (5.19) and the
//!   error obeys `q̃̈₁ = −(1 + λ₁λ₂) q̃₁ − (λ₁ + λ₂) q̃̇₁`.
//! - **H∞**, eq. (6.20)–(6.21): `ū = M_t⁻¹ (q̈_d − K₁ q̃₁ − K₂ q̃̇₁ + u₀ − f(q))`,
//!   `u₀ = −R_c⁻¹ Bᵀ P e` with e = (q̃₁, q̃̇₁) (6.11), A, B of (6.14) and P the stabilising solution of
//!   (6.22) `PA + AᵀP + Q − P B (R_c⁻¹ − γ⁻² I) Bᵀ P = 0`, which needs `R_c ⪯ γ² I` (6.27) and is the
//!   Lyapunov equation `PA + AᵀP + Q = 0` when `R_c = γ² I` (ERRATA 18). The worst-case disturbance
//!   is `d* = γ⁻² Bᵀ P e` (6.23).
//!
//! Either way the tracking error obeys the linear law `ë = −K_p e − K_d ė` (per unit mass, once
//! f is cancelled), which [`DesignedLaw::error_gains`] returns for the sampling check.

use crate::error::ControlError;
use crate::riccati::{self, RiccatiSolution};
use crate::trajectory::DesiredState;
use crate::{PlantState, PushedPlant};
use graspless_core_types::{Twist2, Wrench2};
use nalgebra::{DMatrix, Matrix3, Matrix6, Vector3, Vector6};
use serde::{Deserialize, Serialize};

/// The generalized-force controller and its gains.
#[allow(clippy::large_enum_variant)]
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(tag = "kind", rename_all = "snake_case")]
pub enum Controller {
    /// Backstepping (5.18) with λ₁, λ₂ > 0 (1/s).
    Backstepping {
        /// λ₁ of (5.12).
        lambda1: f64,
        /// λ₂ of (5.18).
        lambda2: f64,
    },
    /// H∞ tracking (6.20)–(6.22).
    HInfinity {
        /// K₁ (1/s²), 3 × 3.
        k1: Matrix3<f64>,
        /// K₂ (1/s), 3 × 3.
        k2: Matrix3<f64>,
        /// Attenuation level γ > 0.
        gamma: f64,
        /// State weight Q = Qᵀ ≻ 0 (6 × 6).
        q: Matrix6<f64>,
        /// Control weight R_c = R_cᵀ ≻ 0 with R_c ⪯ γ² I (3 × 3).
        r_c: Matrix3<f64>,
    },
}

impl Controller {
    /// The thesis's §6.3.1 design: K₁ = diag(3, 2, 8), K₂ = diag(9, 7, 5), Q = 100 I₆, R_c = γ² I.
    pub fn thesis_h_infinity(gamma: f64) -> Self {
        Controller::HInfinity {
            k1: Matrix3::from_diagonal(&Vector3::new(3.0, 2.0, 8.0)),
            k2: Matrix3::from_diagonal(&Vector3::new(9.0, 7.0, 5.0)),
            gamma,
            q: Matrix6::identity() * 100.0,
            r_c: Matrix3::identity() * gamma * gamma,
        }
    }

    /// Designs the law (solves (6.22) for H∞). The law does not depend on the part: its
    /// output is an acceleration, which the model plant's inverse dynamics turns into the
    /// generalized force ([`DesignedLaw::generalized_force`]).
    pub fn design(&self) -> Result<DesignedLaw, ControlError> {
        let kind = match self {
            Controller::Backstepping { lambda1, lambda2 } => {
                for (name, v) in [("lambda1", *lambda1), ("lambda2", *lambda2)] {
                    if !(v.is_finite() && v > 0.0) {
                        return Err(ControlError::setting(
                            name,
                            format!("must be finite and positive, got {v}"),
                        ));
                    }
                }
                LawKind::Backstepping {
                    lambda1: *lambda1,
                    lambda2: *lambda2,
                }
            }
            Controller::HInfinity {
                k1,
                k2,
                gamma,
                q,
                r_c,
            } => LawKind::HInfinity(Box::new(HInfinityDesign::new(k1, k2, *gamma, q, r_c)?)),
        };
        Ok(DesignedLaw { kind })
    }
}

/// The solved H∞ design of §6.2.1.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct HInfinityDesign {
    /// γ.
    pub gamma: f64,
    /// K₁.
    pub k1: Matrix3<f64>,
    /// K₂.
    pub k2: Matrix3<f64>,
    /// R_c.
    pub r_c: Matrix3<f64>,
    /// P of (6.22) (6 × 6).
    pub p: DMatrix<f64>,
    /// The relative residual of (6.22) at P.
    pub residual: f64,
    /// Whether R_c = γ² I reduced (6.22) to a Lyapunov equation (ERRATA 18).
    pub lyapunov: bool,
    /// Eigenvalues (re, im) of the nominal A of (6.14) (ERRATA 17).
    pub nominal_eigenvalues: Vec<[f64; 2]>,
    /// Eigenvalues of the closed loop `A − B R_c⁻¹ Bᵀ P` under (6.21).
    pub closed_loop_eigenvalues: Vec<[f64; 2]>,
    /// The auxiliary gain `R_c⁻¹ Bᵀ P` (3 × 6) of (6.21): u₀ = −gain · e.
    pub auxiliary_gain: DMatrix<f64>,
}

impl HInfinityDesign {
    /// Solves (6.22) after checking (6.27).
    pub fn new(
        k1: &Matrix3<f64>,
        k2: &Matrix3<f64>,
        gamma: f64,
        q: &Matrix6<f64>,
        r_c: &Matrix3<f64>,
    ) -> Result<Self, ControlError> {
        if !(gamma.is_finite() && gamma > 0.0) {
            return Err(ControlError::setting(
                "gamma",
                format!("must be finite and positive, got {gamma}"),
            ));
        }
        if k1
            .iter()
            .chain(k2.iter())
            .chain(q.iter())
            .chain(r_c.iter())
            .any(|v| !v.is_finite())
        {
            return Err(ControlError::setting(
                "gains",
                "K1, K2, Q and R_c must be finite",
            ));
        }
        let a = nominal_a(k1, k2);
        let nominal_eigenvalues = riccati::eigenvalues(&a)?;
        if nominal_eigenvalues.iter().any(|e| !(e[0] < 0.0)) {
            return Err(ControlError::setting(
                "K1, K2",
                "the nominal A of (6.14) must be Hurwitz",
            ));
        }
        let rc = DMatrix::from_fn(3, 3, |i, j| r_c[(i, j)]);
        let g2 = gamma * gamma;
        let excess = -riccati::min_symmetric_eigenvalue(&(DMatrix::identity(3, 3) * g2 - &rc));
        if excess > 1e-12 * g2 {
            return Err(ControlError::WeightAboveGamma { excess });
        }
        let rc_inv = rc
            .clone()
            .cholesky()
            .ok_or(ControlError::Riccati(riccati::RiccatiError::NotDefinite {
                name: "R_c",
                required: "positive definite",
                min_eigenvalue: riccati::min_symmetric_eigenvalue(&rc),
            }))?
            .inverse();
        let qd = DMatrix::from_fn(6, 6, |i, j| q[(i, j)]);
        let s = &rc_inv - DMatrix::identity(3, 3) / g2;
        let lyapunov = s.norm() <= 1e-12 * rc_inv.norm();
        let b = b_matrix();
        let sol: RiccatiSolution = if lyapunov {
            riccati::solve_lyapunov(&a, &qd)?
        } else {
            let g = &b * &s * b.transpose();
            riccati::solve_care_g(&a, &((&g + g.transpose()) * 0.5), &qd)?
        };
        if riccati::min_symmetric_eigenvalue(&sol.x) <= 0.0 {
            return Err(ControlError::Riccati(riccati::RiccatiError::NotDefinite {
                name: "P",
                required: "positive definite",
                min_eigenvalue: riccati::min_symmetric_eigenvalue(&sol.x),
            }));
        }
        let auxiliary_gain = &rc_inv * b.transpose() * &sol.x;
        let closed_loop_eigenvalues = riccati::eigenvalues(&(&a - &b * &auxiliary_gain))?;
        Ok(Self {
            gamma,
            k1: *k1,
            k2: *k2,
            r_c: *r_c,
            p: sol.x,
            residual: sol.residual,
            lyapunov,
            nominal_eigenvalues,
            closed_loop_eigenvalues,
            auxiliary_gain,
        })
    }

    /// The worst-case disturbance `d* = γ⁻² Bᵀ P e` (6.23) for the error e = (q̃₁, q̃̇₁).
    pub fn worst_case_disturbance(&self, e: &Vector6<f64>) -> Vector3<f64> {
        Vector3::from_fn(|k, _| {
            (0..6).map(|j| self.p[(3 + k, j)] * e[j]).sum::<f64>() / (self.gamma * self.gamma)
        })
    }
}

/// A of (6.14).
fn nominal_a(k1: &Matrix3<f64>, k2: &Matrix3<f64>) -> DMatrix<f64> {
    DMatrix::from_fn(6, 6, |i, j| match (i < 3, j < 3) {
        (true, true) => 0.0,
        (true, false) => f64::from(u8::from(j - 3 == i)),
        (false, true) => -k1[(i - 3, j)],
        (false, false) => -k2[(i - 3, j - 3)],
    })
}

/// B of (6.14).
fn b_matrix() -> DMatrix<f64> {
    DMatrix::from_fn(6, 3, |i, j| f64::from(u8::from(i == j + 3)))
}

#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
enum LawKind {
    Backstepping { lambda1: f64, lambda2: f64 },
    HInfinity(Box<HInfinityDesign>),
}

/// A designed generalized-force law.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct DesignedLaw {
    kind: LawKind,
}

impl DesignedLaw {
    /// The H∞ design, if this is an H∞ law.
    pub fn h_infinity(&self) -> Option<&HInfinityDesign> {
        match &self.kind {
            LawKind::HInfinity(d) => Some(d),
            LawKind::Backstepping { .. } => None,
        }
    }

    /// The gains of the linear error dynamics `ë = −K_p e − K_d ė` the law imposes.
    pub fn error_gains(&self) -> (Matrix3<f64>, Matrix3<f64>) {
        match &self.kind {
            LawKind::Backstepping { lambda1, lambda2 } => (
                Matrix3::identity() * (1.0 + lambda1 * lambda2),
                Matrix3::identity() * (lambda1 + lambda2),
            ),
            LawKind::HInfinity(d) => {
                let g = &d.auxiliary_gain;
                (
                    d.k1 + Matrix3::from_fn(|i, j| g[(i, j)]),
                    d.k2 + Matrix3::from_fn(|i, j| g[(i, j + 3)]),
                )
            }
        }
    }

    /// The commanded acceleration `q̈_c` (world frame: m/s², m/s², rad/s²) for the measured
    /// `state` and the desired state: eq. (5.18) or (6.20) without the friction term, so that
    /// `ū = M q̈_c − F_support(q, q̇)` — the model's inverse dynamics of `q̈_c`.
    ///
    /// Backstepping: `q̈_c = q̈_d − q̃₁ − λ₁ q̃̇₁ − λ₂ q̃₂`; H∞: `q̈_c = q̈_d − K₁ q̃₁ − K₂ q̃̇₁ + u₀`.
    pub fn commanded_acceleration(&self, state: &PlantState, desired: &DesiredState) -> Twist2 {
        let e1 = Vector3::from(state.pose) - Vector3::from(desired.pose);
        let e1d = Vector3::from(state.twist) - Vector3::from(desired.velocity);
        let qdd = Vector3::from(desired.acceleration);
        let acc = match &self.kind {
            LawKind::Backstepping { lambda1, lambda2 } => {
                let e2 = e1d + e1 * *lambda1;
                -e1 + qdd - e1d * *lambda1 - e2 * *lambda2
            }
            LawKind::HInfinity(d) => {
                let g = &d.auxiliary_gain;
                let u0 = Vector3::from_fn(|k, _| {
                    -(0..3)
                        .map(|j| g[(k, j)] * e1[j] + g[(k, j + 3)] * e1d[j])
                        .sum::<f64>()
                });
                qdd - d.k1 * e1 - d.k2 * e1d + u0
            }
        };
        Twist2::from(acc)
    }

    /// The generalized force ū (world frame, about the COM: N, N, N·m) for the measured
    /// `state`, eq. (5.18) or (6.20): the `model` plant's inverse dynamics
    /// ([`PushedPlant::required_wrench`]) of the commanded acceleration, so the modelled
    /// support friction `f(q)` is cancelled.
    pub fn generalized_force(
        &self,
        model: &PushedPlant,
        state: &PlantState,
        desired: &DesiredState,
    ) -> Wrench2 {
        model.required_wrench(state, &self.commanded_acceleration(state, desired))
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn thesis_p_and_eigenvalues() {
        let law = Controller::thesis_h_infinity(0.1).design().unwrap();
        let d = law.h_infinity().unwrap();
        assert!(d.lyapunov);
        for (i, j, v) in crate::thesis::PRINTED_P {
            assert!(
                (d.p[(i, j)] - v).abs() < 5e-4,
                "P[{i},{j}] = {} vs {v}",
                d.p[(i, j)]
            );
        }
        // ERRATA 17: the θ channel s² + 5 s + 8.
        let theta = d.nominal_eigenvalues.iter().find(|e| e[1] > 0.0).unwrap();
        assert!((theta[0] + 2.5).abs() < 1e-9 && (theta[1] - 7f64.sqrt() / 2.0).abs() < 1e-9);
    }

    #[test]
    fn gamma_condition_is_checked() {
        let mut c = Controller::thesis_h_infinity(0.1);
        if let Controller::HInfinity { r_c, .. } = &mut c {
            *r_c = Matrix3::identity() * 0.02;
        }
        assert!(matches!(
            c.design(),
            Err(ControlError::WeightAboveGamma { .. })
        ));
    }

    #[test]
    fn general_weight_uses_riccati() {
        let mut c = Controller::thesis_h_infinity(0.1);
        if let Controller::HInfinity { r_c, .. } = &mut c {
            *r_c = Matrix3::identity() * 0.005;
        }
        let law = c.design().unwrap();
        let d = law.h_infinity().unwrap();
        assert!(!d.lyapunov && d.residual < 1e-9);
        assert!(d.closed_loop_eigenvalues.iter().all(|e| e[0] < 0.0));
    }
}
