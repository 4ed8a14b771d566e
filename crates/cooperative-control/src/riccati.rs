//! Continuous algebraic Riccati and Lyapunov equations on faer.
//!
//! # The equations
//!
//! The general continuous algebraic Riccati equation (CARE)
//!
//! ```text
//! AᵀX + XA − X G X + Q = 0,   G = B R⁻¹ Bᵀ ⪰ 0,  Q = Qᵀ ⪰ 0,
//! ```
//!
//! and its special case G = 0, the Lyapunov equation `AᵀX + XA + Q = 0`. The H∞ design's
//! Riccati-like equation (6.22) is this CARE with `G = B (R_c⁻¹ − γ⁻² I) Bᵀ`, which is positive
//! semi-definite exactly when `R_c ⪯ γ² I` (6.27); with `R_c = γ² I` it is a Lyapunov equation
//! (ERRATA 18).
//!
//! # Method
//!
//! [`solve_care_g`] uses the eigenvector method on the Hamiltonian
//! `H = [[A, −G], [−Q, −Aᵀ]]` (faer's real eigendecomposition): the n eigenvectors of the
//! stable eigenvalues, a complex pair taken as its real and imaginary parts, span the stable
//! invariant subspace `[U₁; U₂]`, and `X = U₂ U₁⁻¹` (symmetrised). When its relative residual
//! is above 1e-13 (X not yet at the rounding level), one Newton–Kleinman step (a Lyapunov solve
//! on the closed loop `A − G X`) polishes X, kept if it lowers the residual. The residual
//! `‖AᵀX + XA − XGX + Q‖_F / (‖Q‖_F + 2‖A‖_F‖X‖_F + ‖G‖_F‖X‖_F²)` is checked against the
//! tolerance: a solution that does not satisfy the equation is an error, never a result.
//! [`solve_lyapunov`] solves the n² × n² Kronecker system `(I ⊗ Aᵀ + Aᵀ ⊗ I) vec X = −vec Q`
//! by LU (O(n⁶): meant for the small systems of control design, n ≤ [`MAX_LYAPUNOV_ORDER`]).

use faer::linalg::solvers::Solve;
use faer::Mat;
use nalgebra::DMatrix;
use serde::{Deserialize, Serialize};
use thiserror::Error;

/// Largest order accepted by the Kronecker Lyapunov solver (its system is n² × n²).
pub const MAX_LYAPUNOV_ORDER: usize = 40;
/// Default relative residual a Riccati or Lyapunov solution must reach.
pub const DEFAULT_RESIDUAL_TOLERANCE: f64 = 1e-9;
/// Relative residual above which the eigenvector solution of the CARE is polished by a
/// Newton–Kleinman step. Below it X is at the rounding level of the residual's own evaluation
/// (on random stabilisable systems of order ≤ 6 the eigenvector method alone reaches ≤ 1e-14),
/// and the step, a Kronecker Lyapunov solve, would cost as much as the eigendecomposition.
const POLISH_THRESHOLD: f64 = 1e-13;

/// Why a Riccati or Lyapunov equation was not solved.
#[derive(Debug, Clone, PartialEq, Error, Serialize, Deserialize)]
pub enum RiccatiError {
    /// The matrices' dimensions do not fit together.
    #[error("dimension mismatch: {0}")]
    Dimension(String),
    /// An entry is NaN or infinite.
    #[error("matrix {0} has a non-finite entry")]
    NonFinite(&'static str),
    /// A matrix that must be symmetric is not.
    #[error("matrix {0} is not symmetric")]
    NotSymmetric(&'static str),
    /// R is not positive definite, or G / Q is not positive semi-definite.
    #[error("matrix {name} is not {required} (smallest eigenvalue {min_eigenvalue})")]
    NotDefinite {
        /// Which matrix.
        name: &'static str,
        /// "positive definite" or "positive semi-definite".
        required: &'static str,
        /// Its smallest eigenvalue.
        min_eigenvalue: f64,
    },
    /// The eigen solver did not converge.
    #[error("the eigendecomposition did not converge")]
    EigenNoConvergence,
    /// The Hamiltonian has eigenvalues on the imaginary axis, so there is no stabilising
    /// solution ((A, B) not stabilisable or (A, Q) with unobservable modes on the axis).
    #[error("no stabilising solution: {stable} stable Hamiltonian eigenvalues of {order} needed (eigenvalue with real part {closest_real_part} on the imaginary axis)")]
    NoStableSubspace {
        /// Stable eigenvalues found.
        stable: usize,
        /// The state dimension n.
        order: usize,
        /// The real part closest to zero.
        closest_real_part: f64,
    },
    /// A has eigenvalues λᵢ + λⱼ = 0, so the Lyapunov equation is singular.
    #[error("the Lyapunov equation is singular (A has eigenvalues summing to zero)")]
    SingularLyapunov,
    /// The system is too large for the dense Kronecker Lyapunov solver.
    #[error("order {0} exceeds the Lyapunov solver's limit {MAX_LYAPUNOV_ORDER}")]
    TooLarge(usize),
    /// The computed solution does not satisfy the equation.
    #[error("the solution's relative residual {residual:e} exceeds {tolerance:e}")]
    Residual {
        /// The relative residual reached.
        residual: f64,
        /// The tolerance required.
        tolerance: f64,
    },
}

/// A solved Riccati or Lyapunov equation.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct RiccatiSolution {
    /// The symmetric solution X.
    pub x: DMatrix<f64>,
    /// Its relative residual (see the module docs).
    pub residual: f64,
    /// Eigenvalues (re, im) of the closed loop `A − G X`, all with negative real part for the
    /// stabilising CARE solution (for a Lyapunov equation: those of A).
    pub closed_loop_eigenvalues: Vec<[f64; 2]>,
}

fn to_faer(m: &DMatrix<f64>) -> Mat<f64> {
    Mat::from_fn(m.nrows(), m.ncols(), |i, j| m[(i, j)])
}

fn from_faer(m: &Mat<f64>) -> DMatrix<f64> {
    DMatrix::from_fn(m.nrows(), m.ncols(), |i, j| m[(i, j)])
}

fn check_square(name: &'static str, m: &DMatrix<f64>, n: usize) -> Result<(), RiccatiError> {
    if m.nrows() != n || m.ncols() != n {
        return Err(RiccatiError::Dimension(format!(
            "{name} is {}x{}, expected {n}x{n}",
            m.nrows(),
            m.ncols()
        )));
    }
    if m.iter().any(|v| !v.is_finite()) {
        return Err(RiccatiError::NonFinite(name));
    }
    Ok(())
}

fn check_symmetric(name: &'static str, m: &DMatrix<f64>) -> Result<(), RiccatiError> {
    let scale = m.norm().max(1.0);
    if (m - m.transpose()).norm() > 1e-10 * scale {
        return Err(RiccatiError::NotSymmetric(name));
    }
    Ok(())
}

/// Smallest eigenvalue of a symmetric matrix (nalgebra's symmetric eigen solver).
pub fn min_symmetric_eigenvalue(m: &DMatrix<f64>) -> f64 {
    let sym = (m + m.transpose()) * 0.5;
    sym.symmetric_eigenvalues().min()
}

fn check_psd(name: &'static str, m: &DMatrix<f64>, strict: bool) -> Result<(), RiccatiError> {
    let min = min_symmetric_eigenvalue(m);
    let scale = m.norm().max(f64::MIN_POSITIVE);
    let ok = if strict {
        min > 1e-12 * scale
    } else {
        min >= -1e-10 * scale
    };
    if ok {
        Ok(())
    } else {
        Err(RiccatiError::NotDefinite {
            name,
            required: if strict {
                "positive definite"
            } else {
                "positive semi-definite"
            },
            min_eigenvalue: min,
        })
    }
}

/// Eigenvalues (re, im) of a real square matrix, by faer.
pub fn eigenvalues(a: &DMatrix<f64>) -> Result<Vec<[f64; 2]>, RiccatiError> {
    if a.nrows() != a.ncols() {
        return Err(RiccatiError::Dimension(
            "eigenvalues of a non-square matrix".into(),
        ));
    }
    if a.iter().any(|v| !v.is_finite()) {
        return Err(RiccatiError::NonFinite("A"));
    }
    let vals = to_faer(a)
        .eigenvalues()
        .map_err(|_| RiccatiError::EigenNoConvergence)?;
    let mut out: Vec<[f64; 2]> = vals.iter().map(|c| [c.re, c.im]).collect();
    out.sort_by(|p, q| p[0].total_cmp(&q[0]).then(p[1].total_cmp(&q[1])));
    Ok(out)
}

/// The relative residual of `AᵀX + XA − XGX + Q = 0` (see the module docs).
pub fn care_residual(
    a: &DMatrix<f64>,
    g: &DMatrix<f64>,
    q: &DMatrix<f64>,
    x: &DMatrix<f64>,
) -> f64 {
    let r = a.transpose() * x + x * a - x * g * x + q;
    let scale = q.norm() + 2.0 * a.norm() * x.norm() + g.norm() * x.norm_squared();
    r.norm() / scale.max(f64::MIN_POSITIVE)
}

/// Solves the Lyapunov equation `AᵀX + XA + Q = 0` (Kronecker form, LU on faer).
///
/// Q must be symmetric; A need not be stable, only free of eigenvalue pairs λᵢ + λⱼ = 0.
pub fn solve_lyapunov(a: &DMatrix<f64>, q: &DMatrix<f64>) -> Result<RiccatiSolution, RiccatiError> {
    let n = a.nrows();
    check_square("A", a, n)?;
    check_square("Q", q, n)?;
    check_symmetric("Q", q)?;
    let x = lyapunov_unchecked(a, q)?;
    let residual = care_residual(a, &DMatrix::zeros(n, n), q, &x);
    if !(residual <= DEFAULT_RESIDUAL_TOLERANCE) {
        return Err(RiccatiError::Residual {
            residual,
            tolerance: DEFAULT_RESIDUAL_TOLERANCE,
        });
    }
    Ok(RiccatiSolution {
        x,
        residual,
        closed_loop_eigenvalues: eigenvalues(a)?,
    })
}

fn lyapunov_unchecked(a: &DMatrix<f64>, q: &DMatrix<f64>) -> Result<DMatrix<f64>, RiccatiError> {
    let n = a.nrows();
    if n > MAX_LYAPUNOV_ORDER {
        return Err(RiccatiError::TooLarge(n));
    }
    if n == 0 {
        return Ok(DMatrix::zeros(0, 0));
    }
    // vec is column-major: vec(AᵀX)[i + n j] = Σ_k A[k, i] X[k, j]; vec(XA)[i + n j] = Σ_k X[i, k] A[k, j].
    let nn = n * n;
    let mut m = Mat::<f64>::zeros(nn, nn);
    for j in 0..n {
        for i in 0..n {
            let row = i + n * j;
            for k in 0..n {
                m[(row, k + n * j)] += a[(k, i)];
                m[(row, i + n * k)] += a[(k, j)];
            }
        }
    }
    let mut rhs = Mat::<f64>::from_fn(nn, 1, |r, _| -q[(r % n, r / n)]);
    let lu = m.full_piv_lu();
    // A singular Kronecker operator (λᵢ + λⱼ = 0) shows as a vanishing pivot.
    let u = lu.U();
    let (mut umin, mut umax) = (f64::INFINITY, 0.0f64);
    for d in 0..nn {
        let v = u[(d, d)].abs();
        umin = umin.min(v);
        umax = umax.max(v);
    }
    if !(umin > 1e-13 * umax) {
        return Err(RiccatiError::SingularLyapunov);
    }
    lu.solve_in_place(rhs.as_mut());
    let x = DMatrix::from_fn(n, n, |i, j| rhs[(i + n * j, 0)]);
    Ok((&x + x.transpose()) * 0.5)
}

/// Solves the CARE `AᵀX + XA − X B R⁻¹ Bᵀ X + Q = 0` for its stabilising solution.
pub fn solve_care(
    a: &DMatrix<f64>,
    b: &DMatrix<f64>,
    q: &DMatrix<f64>,
    r: &DMatrix<f64>,
) -> Result<RiccatiSolution, RiccatiError> {
    let n = a.nrows();
    let m = b.ncols();
    check_square("A", a, n)?;
    if b.nrows() != n {
        return Err(RiccatiError::Dimension(format!(
            "B has {} rows, A has {n}",
            b.nrows()
        )));
    }
    if b.iter().any(|v| !v.is_finite()) {
        return Err(RiccatiError::NonFinite("B"));
    }
    check_square("R", r, m)?;
    check_symmetric("R", r)?;
    check_psd("R", r, true)?;
    let r_inv = r
        .clone()
        .cholesky()
        .ok_or(RiccatiError::NotDefinite {
            name: "R",
            required: "positive definite",
            min_eigenvalue: min_symmetric_eigenvalue(r),
        })?
        .inverse();
    let g = b * r_inv * b.transpose();
    solve_care_g(a, &((&g + g.transpose()) * 0.5), q)
}

/// Solves the CARE `AᵀX + XA − X G X + Q = 0` (G, Q symmetric positive semi-definite) for its
/// stabilising solution (A − G X Hurwitz), with the default residual tolerance.
pub fn solve_care_g(
    a: &DMatrix<f64>,
    g: &DMatrix<f64>,
    q: &DMatrix<f64>,
) -> Result<RiccatiSolution, RiccatiError> {
    let n = a.nrows();
    check_square("A", a, n)?;
    check_square("G", g, n)?;
    check_square("Q", q, n)?;
    check_symmetric("G", g)?;
    check_symmetric("Q", q)?;
    check_psd("G", g, false)?;
    check_psd("Q", q, false)?;
    if n == 0 {
        return Ok(RiccatiSolution {
            x: DMatrix::zeros(0, 0),
            residual: 0.0,
            closed_loop_eigenvalues: Vec::new(),
        });
    }
    let x0 = hamiltonian_solution(a, g, q)?;
    let mut x = x0;
    let mut residual = care_residual(a, g, q, &x);
    // One Newton–Kleinman step: (A − GX)ᵀ X⁺ + X⁺ (A − GX) + Q + XGX = 0, when X is not
    // already at the rounding level (the step costs as much as the eigendecomposition).
    if residual > POLISH_THRESHOLD && n <= MAX_LYAPUNOV_ORDER {
        let acl = a - g * &x;
        let rhs = q + &x * g * &x;
        if let Ok(x1) = lyapunov_unchecked(&acl, &((&rhs + rhs.transpose()) * 0.5)) {
            let r1 = care_residual(a, g, q, &x1);
            if r1 < residual {
                x = x1;
                residual = r1;
            }
        }
    }
    if !(residual <= DEFAULT_RESIDUAL_TOLERANCE) {
        return Err(RiccatiError::Residual {
            residual,
            tolerance: DEFAULT_RESIDUAL_TOLERANCE,
        });
    }
    let closed_loop_eigenvalues = eigenvalues(&(a - g * &x))?;
    if let Some(e) = closed_loop_eigenvalues.iter().find(|e| !(e[0] < 0.0)) {
        return Err(RiccatiError::NoStableSubspace {
            stable: closed_loop_eigenvalues
                .iter()
                .filter(|e| e[0] < 0.0)
                .count(),
            order: n,
            closest_real_part: e[0],
        });
    }
    Ok(RiccatiSolution {
        x,
        residual,
        closed_loop_eigenvalues,
    })
}

/// The eigenvector-method solution `X = U₂ U₁⁻¹` of the stable invariant subspace of H.
fn hamiltonian_solution(
    a: &DMatrix<f64>,
    g: &DMatrix<f64>,
    q: &DMatrix<f64>,
) -> Result<DMatrix<f64>, RiccatiError> {
    let n = a.nrows();
    let h = Mat::<f64>::from_fn(2 * n, 2 * n, |i, j| match (i < n, j < n) {
        (true, true) => a[(i, j)],
        (true, false) => -g[(i, j - n)],
        (false, true) => -q[(i - n, j)],
        (false, false) => -a[(j - n, i - n)],
    });
    let hnorm = from_faer(&h).norm().max(f64::MIN_POSITIVE);
    let evd = h.eigen().map_err(|_| RiccatiError::EigenNoConvergence)?;
    let (s, u) = (evd.S(), evd.U());
    let axis_tol = 1e-11 * hnorm;
    let mut basis = Mat::<f64>::zeros(2 * n, n);
    let mut col = 0;
    let mut closest = f64::INFINITY;
    for k in 0..2 * n {
        let lam = s[k];
        if lam.re.abs() < closest.abs() {
            closest = lam.re;
        }
        if !(lam.re < -axis_tol) {
            continue;
        }
        // Complex pairs: take the member with positive imaginary part as Re and Im.
        if lam.im.abs() > 1e-12 * hnorm {
            if lam.im < 0.0 {
                continue;
            }
            if col + 2 > n {
                col += 2;
                break;
            }
            for i in 0..2 * n {
                basis[(i, col)] = u[(i, k)].re;
                basis[(i, col + 1)] = u[(i, k)].im;
            }
            col += 2;
        } else {
            if col + 1 > n {
                col += 1;
                break;
            }
            for i in 0..2 * n {
                basis[(i, col)] = u[(i, k)].re;
            }
            col += 1;
        }
    }
    if col != n {
        return Err(RiccatiError::NoStableSubspace {
            stable: col,
            order: n,
            closest_real_part: closest,
        });
    }
    let u1 = Mat::<f64>::from_fn(n, n, |i, j| basis[(i, j)]);
    let mut x = Mat::<f64>::from_fn(n, n, |i, j| basis[(i + n, j)]);
    // X U₁ = U₂  ⇔  X = U₂ U₁⁻¹.
    let lu = u1.full_piv_lu();
    lu.rsolve_in_place(x.as_mut());
    let x = from_faer(&x);
    if x.iter().any(|v| !v.is_finite()) {
        return Err(RiccatiError::NoStableSubspace {
            stable: col,
            order: n,
            closest_real_part: closest,
        });
    }
    Ok((&x + x.transpose()) * 0.5)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn published_care_case() {
        // A = [[-3, 2], [1, 1]], B = [0, 1]ᵀ, Q = CᵀC with C = [1, -1], R = 3.
        let a = DMatrix::from_row_slice(2, 2, &[-3.0, 2.0, 1.0, 1.0]);
        let b = DMatrix::from_row_slice(2, 1, &[0.0, 1.0]);
        let c = DMatrix::from_row_slice(1, 2, &[1.0, -1.0]);
        let q = c.transpose() * &c;
        let r = DMatrix::from_element(1, 1, 3.0);
        let sol = solve_care(&a, &b, &q, &r).unwrap();
        let want = [0.5895, 1.8216, 1.8216, 8.8188];
        for (got, want) in sol.x.transpose().iter().zip(want) {
            assert!((got - want).abs() < 5e-5, "{got} vs {want}");
        }
        assert!(sol.residual < 1e-12);
        assert!(sol.closed_loop_eigenvalues.iter().all(|e| e[0] < 0.0));
    }

    #[test]
    fn lyapunov_matches_hand_solution() {
        // A = -I: 2X = Q.
        let a = -DMatrix::<f64>::identity(3, 3);
        let q = DMatrix::from_diagonal(&nalgebra::DVector::from_vec(vec![2.0, 4.0, 6.0]));
        let sol = solve_lyapunov(&a, &q).unwrap();
        assert!((sol.x.clone() - q * 0.5).norm() < 1e-12);
    }

    #[test]
    fn singular_lyapunov_is_refused() {
        let a = DMatrix::from_row_slice(2, 2, &[0.0, 1.0, -1.0, 0.0]);
        let q = DMatrix::<f64>::identity(2, 2);
        assert_eq!(solve_lyapunov(&a, &q), Err(RiccatiError::SingularLyapunov));
    }

    #[test]
    fn unstabilisable_care_is_refused() {
        // An unstable mode that B cannot reach.
        let a = DMatrix::from_row_slice(2, 2, &[1.0, 0.0, 0.0, -1.0]);
        let b = DMatrix::from_row_slice(2, 1, &[0.0, 1.0]);
        let q = DMatrix::<f64>::identity(2, 2);
        let r = DMatrix::from_element(1, 1, 1.0);
        assert!(matches!(
            solve_care(&a, &b, &q, &r),
            Err(RiccatiError::NoStableSubspace { .. })
        ));
    }

    #[test]
    fn bad_inputs_are_typed() {
        let a = DMatrix::<f64>::identity(2, 2);
        let b = DMatrix::from_row_slice(2, 1, &[0.0, 1.0]);
        let q = DMatrix::<f64>::identity(2, 2);
        let r = DMatrix::from_element(1, 1, -1.0);
        assert!(matches!(
            solve_care(&a, &b, &q, &r),
            Err(RiccatiError::NotDefinite { .. })
        ));
        let mut qn = q.clone();
        qn[(0, 0)] = f64::NAN;
        assert_eq!(
            solve_care(&a, &b, &qn, &r.abs()),
            Err(RiccatiError::NonFinite("Q"))
        );
        let qa = DMatrix::from_row_slice(2, 2, &[1.0, 1.0, 0.0, 1.0]);
        assert_eq!(
            solve_care(&a, &b, &qa, &r.abs()),
            Err(RiccatiError::NotSymmetric("Q"))
        );
        assert!(matches!(
            solve_care(&a, &DMatrix::zeros(3, 1), &q, &r.abs()),
            Err(RiccatiError::Dimension(_))
        ));
    }
}
