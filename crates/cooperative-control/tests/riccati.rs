//! The CARE solver on random stabilisable systems, judged by the equation's residual and the
//! closed loop's stability (computed here with nalgebra, not the solver's faer eigenvalues).

use graspless_cooperative_control::riccati::{solve_care, solve_lyapunov, RiccatiError};
use graspless_core_types::strategies::cases;
use nalgebra::DMatrix;
use proptest::prelude::*;

fn matrix(rows: usize, cols: usize) -> impl Strategy<Value = DMatrix<f64>> {
    proptest::collection::vec(-3.0..3.0f64, rows * cols)
        .prop_map(move |v| DMatrix::from_row_slice(rows, cols, &v))
}

fn system() -> impl Strategy<Value = (DMatrix<f64>, DMatrix<f64>, DMatrix<f64>, DMatrix<f64>)> {
    (1usize..=6, 1usize..=3)
        .prop_flat_map(|(n, m)| (matrix(n, n), matrix(n, m), matrix(n, n), matrix(m, m)))
        .prop_map(|(a, b, c, r)| {
            let n = a.nrows();
            let m = b.ncols();
            // Q = CᵀC + 0.1 I (detectable), R = RᵀR + I (positive definite).
            let q = c.transpose() * &c + DMatrix::identity(n, n) * 0.1;
            let r = r.transpose() * &r + DMatrix::identity(m, m);
            (a, b, q, r)
        })
}

fn hurwitz(m: &DMatrix<f64>) -> bool {
    m.complex_eigenvalues().iter().all(|e| e.re < 0.0)
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(cases(256)))]

    /// With B random (a.s. controllable) and Q ≻ 0 a stabilising solution exists: it must
    /// satisfy the equation and stabilise A − B R⁻¹ Bᵀ X, and be symmetric positive definite.
    #[test]
    fn random_care_residual((a, b, q, r) in system()) {
        let sol = solve_care(&a, &b, &q, &r).unwrap();
        let x = &sol.x;
        let rinv = r.clone().try_inverse().unwrap();
        let res = a.transpose() * x + x * &a - x * &b * &rinv * b.transpose() * x + &q;
        let scale = q.norm() + 2.0 * a.norm() * x.norm() + (&b * &rinv * b.transpose()).norm() * x.norm_squared();
        prop_assert!(res.norm() / scale < 1e-9, "residual {}", res.norm() / scale);
        prop_assert!((x - x.transpose()).norm() <= 1e-12 * x.norm());
        prop_assert!(x.clone().symmetric_eigenvalues().min() > 0.0);
        prop_assert!(hurwitz(&(&a - &b * &rinv * b.transpose() * x)));
    }

    /// Lyapunov: residual, and for a stable A the solution is positive definite.
    #[test]
    fn random_lyapunov((a, _b, q, _r) in system()) {
        // Shift A to be stable.
        let n = a.nrows();
        let shift = a.complex_eigenvalues().iter().map(|e| e.re).fold(f64::NEG_INFINITY, f64::max);
        let a = a - DMatrix::identity(n, n) * (shift + 0.5);
        let sol = solve_lyapunov(&a, &q).unwrap();
        let res = a.transpose() * &sol.x + &sol.x * &a + &q;
        prop_assert!(res.norm() / (q.norm() + 2.0 * a.norm() * sol.x.norm()) < 1e-10);
        prop_assert!(sol.x.clone().symmetric_eigenvalues().min() > 0.0);
    }

    /// Non-finite input is a typed error, never a panic.
    #[test]
    fn non_finite_is_refused((a, b, q, r) in system(), i in 0usize..36, which in 0usize..3) {
        let (mut a, mut b, mut q) = (a, b, q);
        match which {
            0 => { let k = i % a.len(); a[k] = f64::NAN; }
            1 => { let k = i % b.len(); b[k] = f64::INFINITY; }
            _ => { let k = i % q.len(); q[k] = f64::NAN; }
        }
        let e = solve_care(&a, &b, &q, &r).unwrap_err();
        prop_assert!(matches!(e, RiccatiError::NonFinite(_) | RiccatiError::NotSymmetric(_)), "{e:?}");
    }
}
