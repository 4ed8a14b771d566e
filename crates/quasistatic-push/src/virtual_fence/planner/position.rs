//! Position control by equilibrium pushes (§3.5.2–3.5.3): the reachable-cone test (3.45),
//! Theorem 3.4's analytic optimum (at most two pushes, on the directions angularly nearest to
//! `b` on either side), and the LP (3.46)–(3.50) by clarabel to cross-check it.

use crate::virtual_fence::FenceError;
use graspless_geometry::math::cross;
use nalgebra::Vector2;

/// Eq. (3.45): `b` lies in the cone spanned by `v_0` and `v_J` (for a sequence whose
/// directions sweep less than π from `v_0` to `v_J`).
pub fn in_reachable_cone(v0: Vector2<f64>, vj: Vector2<f64>, b: Vector2<f64>) -> bool {
    let s = cross(v0, vj);
    s * cross(v0, b) >= 0.0 && s * cross(b, vj) >= 0.0
}

/// Theorem 3.4: the optimal equilibrium pushes `m_e ≥ 0` with `Σ m_e v_k = b` minimising
/// `Σ m_e`, as `(index, distance)` pairs (at most two), or `None` when `b` is outside the
/// cone of the directions. Eq. (3.57) on the directions nearest to `b` on each side.
pub fn optimal_equilibrium_pushes(
    dirs: &[Vector2<f64>],
    b: Vector2<f64>,
) -> Option<Vec<(usize, f64)>> {
    let nb = b.norm();
    if nb <= 1e-15 {
        return Some(Vec::new());
    }
    let bh = b / nb;
    // Signed angle from b to each direction.
    let mut left: Option<(usize, f64)> = None; // smallest positive angle
    let mut right: Option<(usize, f64)> = None; // smallest negative angle magnitude
    for (i, v) in dirs.iter().enumerate() {
        let a = cross(bh, *v).atan2(bh.dot(v));
        if a.abs() < 1e-12 {
            return Some(vec![(i, nb / v.norm())]);
        }
        if a > 0.0 && left.is_none_or(|l| a < l.1) {
            left = Some((i, a));
        }
        if a < 0.0 && right.is_none_or(|r| -a < r.1) {
            right = Some((i, -a));
        }
    }
    let ((i, alpha), (j, beta)) = (right?, left?);
    if alpha + beta >= std::f64::consts::PI - 1e-12 {
        return None;
    }
    // (3.57): m_i = sin β / sin(α + β) |b|, m_j = sin α / sin(α + β) |b|.
    let s = (alpha + beta).sin();
    let mut out = vec![(i, beta.sin() / s * nb), (j, alpha.sin() / s * nb)];
    out.sort_by_key(|p| p.0);
    Some(out)
}

/// The LP (3.46)–(3.50) solved by clarabel: `min 1ᵀ m` s.t. `A m = b`, `m ≥ 0` with
/// `A = [v_0 … v_J]`. `Ok(None)` when clarabel finds it infeasible.
pub fn equilibrium_lp(
    dirs: &[Vector2<f64>],
    b: Vector2<f64>,
) -> Result<Option<Vec<f64>>, FenceError> {
    use clarabel::algebra::CscMatrix;
    use clarabel::solver::{
        DefaultSettingsBuilder, DefaultSolver, IPSolver, NonnegativeConeT, SolverStatus, ZeroConeT,
    };
    let n = dirs.len();
    if n == 0 {
        return Ok((b.norm() == 0.0).then(Vec::new));
    }
    let p = CscMatrix::zeros((n, n));
    let q = vec![1.0; n];
    // Rows: A m = b (zero cone), −m ≤ 0 (nonnegative cone: s = 0 − (−m) = m ≥ 0).
    let mut rows = vec![vec![0.0; n]; 2 + n];
    for (k, v) in dirs.iter().enumerate() {
        rows[0][k] = v.x;
        rows[1][k] = v.y;
        rows[2 + k][k] = -1.0;
    }
    let a = CscMatrix::from(&rows);
    let mut rhs = vec![b.x, b.y];
    rhs.extend(std::iter::repeat_n(0.0, n));
    let cones = [ZeroConeT(2), NonnegativeConeT(n)];
    let settings = DefaultSettingsBuilder::default()
        .verbose(false)
        .tol_gap_abs(1e-12)
        .tol_gap_rel(1e-12)
        .tol_feas(1e-12)
        .build()
        .map_err(|e| FenceError::Lp {
            status: format!("{e:?}"),
        })?;
    let mut solver =
        DefaultSolver::new(&p, &q, &a, &rhs, &cones, settings).map_err(|e| FenceError::Lp {
            status: format!("{e:?}"),
        })?;
    solver.solve();
    match solver.solution.status {
        SolverStatus::Solved | SolverStatus::AlmostSolved => Ok(Some(solver.solution.x.clone())),
        SolverStatus::PrimalInfeasible | SolverStatus::AlmostPrimalInfeasible => Ok(None),
        s => Err(FenceError::Lp {
            status: format!("{s:?}"),
        }),
    }
}
