//! The quadratic problem (5.20) of two agents in closed form: four forces, three wrench
//! equations, so the forces producing the wrench lie on a line `u = u₀ + t z` (`u₀` the
//! least-norm solution of `W u = w`, `z` spanning the null space of the 3 × 4 matrix W), the
//! cost `½ uᵀ P u + qᵀ u` (P diagonal, positive) is a parabola in t, and the cone, sign and
//! limit rows (5.3), (5.4) cut the line to an interval: the optimum is the parabola's vertex
//! clamped to the interval. That is the exact optimum clarabel's interior point method
//! approaches to its tolerances (1e-8), at a few hundred flops instead of a solve per tick.
//!
//! It answers only when the answer is clear: W of full rank, the interval wider than a
//! tolerance, the result checked against every row. Otherwise (an infeasible or barely
//! feasible wrench, a degenerate pair of contacts, more agents, the min-max objective) the
//! tick goes to clarabel as before.

use clarabel::algebra::CscMatrix;
use nalgebra::{Matrix3, Matrix3x4, Vector3, Vector4};

/// Relative tolerance of the checks (wrench residual, rows, the interval's width) against
/// the data's scale.
const TOL: f64 = 1e-9;

/// The optimum of `½ uᵀ diag(p) u + qᵀ u` subject to `A u + s = b`, the first three rows
/// equalities (the wrench) and the others `s ≥ 0`, for four unknowns; `None` when the
/// closed form does not apply clearly (see the module docs).
pub(super) fn solve(p: &[f64], q: &[f64], a: &CscMatrix<f64>, b: &[f64]) -> Option<Vec<f64>> {
    if p.len() != 4 || q.len() != 4 || a.n != 4 || a.m < 3 || b.len() != a.m {
        return None;
    }
    if p.iter().any(|v| !(v.is_finite() && *v > 0.0)) {
        return None;
    }
    // Dense rows of A.
    let mut rows = vec![[0.0; 4]; a.m];
    for (c, span) in a.colptr.windows(2).enumerate() {
        for k in span[0]..span[1] {
            rows[a.rowval[k]][c] += a.nzval[k];
        }
    }
    let w = Matrix3x4::from_fn(|r, c| rows[r][c]);
    let target = Vector3::new(b[0], b[1], b[2]);
    // Null direction: the signed 3 × 3 minors (the generalised cross product).
    let minor = |skip: usize| {
        let cols: Vec<usize> = (0..4).filter(|&c| c != skip).collect();
        Matrix3::from_fn(|r, c| w[(r, cols[c])]).determinant()
    };
    let z = Vector4::new(minor(0), -minor(1), minor(2), -minor(3));
    let w_scale = w.amax();
    let zn = z.norm();
    if !(zn.is_finite() && zn > 1e-6 * w_scale * w_scale * w_scale) {
        return None;
    }
    let z = z / zn;
    let u0 = w.transpose() * (w * w.transpose()).cholesky()?.solve(&target);
    let pz = Vector4::from_fn(|j, _| p[j] * z[j]);
    let curvature = pz.dot(&z);
    let slope = pz.dot(&u0) + Vector4::from_column_slice(q).dot(&z);
    let t_free = -slope / curvature;
    // The interval of t the inequality rows leave.
    let scale = 1.0 + u0.amax() + b.iter().map(|v| v.abs()).fold(0.0, f64::max) + t_free.abs();
    let (mut lo, mut hi) = (f64::NEG_INFINITY, f64::INFINITY);
    for (row, bi) in rows.iter().zip(b).skip(3) {
        let ai = Vector4::from_row_slice(row);
        let (s, r) = (ai.dot(&z), bi - ai.dot(&u0));
        if s.abs() <= TOL * ai.amax() {
            if r < TOL * scale * ai.amax().max(1.0) {
                return None;
            }
        } else if s > 0.0 {
            hi = hi.min(r / s);
        } else {
            lo = lo.max(r / s);
        }
    }
    if !(hi - lo > TOL * scale) {
        return None;
    }
    let u = u0 + z * t_free.clamp(lo, hi);
    // Checked against every row before it is used.
    let residual = (w * u - target).amax();
    let worst = rows
        .iter()
        .zip(b)
        .skip(3)
        .map(|(row, bi)| Vector4::from_row_slice(row).dot(&u) - bi)
        .fold(f64::NEG_INFINITY, f64::max);
    let ok = u.iter().all(|v| v.is_finite())
        && residual <= TOL * (1.0 + target.amax() + w_scale * u.amax())
        && worst <= TOL * scale;
    ok.then(|| u.iter().copied().collect())
}

#[cfg(test)]
mod tests {
    use super::super::program::{run_once, Solve};
    use super::super::{DistributionSettings, ForceDistributor, Objective};
    use super::*;
    use crate::PointContact;
    use nalgebra::Vector2;

    /// A small deterministic generator (xorshift) for the cases.
    struct Rng(u64);
    impl Rng {
        fn next(&mut self) -> f64 {
            self.0 ^= self.0 << 13;
            self.0 ^= self.0 >> 7;
            self.0 ^= self.0 << 17;
            (self.0 >> 11) as f64 / (1u64 << 53) as f64
        }
        fn range(&mut self, a: f64, b: f64) -> f64 {
            a + (b - a) * self.next()
        }
    }

    /// On random pairs of contacts, feasible wrenches (made of cone forces), with and without
    /// smoothing and a force limit: the closed form answers most ticks, and where it answers
    /// its forces are clarabel's optimum (fresh solver, defaults) within clarabel's accuracy,
    /// with a cost no higher; a pulled wrench (infeasible) is never answered.
    #[test]
    fn closed_form_is_clarabels_optimum() {
        let mut rng = Rng(0x9e37_79b9_7f4a_7c15);
        let (mut answered, mut cases) = (0, 0);
        for case in 0..300 {
            let contacts: Vec<PointContact> = (0..2)
                .map(|_| {
                    let a = rng.range(0.0, std::f64::consts::TAU);
                    PointContact {
                        point: Vector2::new(rng.range(-0.1, 0.1), rng.range(-0.1, 0.1)),
                        normal: Vector2::new(a.cos(), a.sin()),
                        mu: rng.range(0.0, 1.0),
                    }
                })
                .collect();
            let settings = DistributionSettings {
                objective: Objective::Quadratic {
                    weights: if case % 3 == 0 {
                        vec![]
                    } else {
                        (0..4).map(|_| rng.range(0.5, 2.0)).collect()
                    },
                },
                force_limit: (case % 2 == 0).then(|| rng.range(5.0, 20.0)),
                smoothing: if case % 5 < 2 {
                    0.0
                } else {
                    rng.range(0.1, 1.0)
                },
                ..DistributionSettings::default()
            };
            let d = ForceDistributor::new(&contacts, 0.1, settings).unwrap();
            let u: Vec<f64> = contacts
                .iter()
                .flat_map(|c| {
                    let fnn = rng.range(0.0, 4.0);
                    [fnn, rng.range(-1.0, 1.0) * c.mu * fnn]
                })
                .collect();
            let w = d.wrench_of(&u);
            let prev: Vec<f64> = (0..4).map(|_| rng.range(-2.0, 4.0)).collect();
            let previous = (case % 4 != 1).then_some(prev.as_slice());
            let (p_diag, q) = d.objective(previous);
            let pm = d.p_matrix(&p_diag, 4);
            let cost = |x: &[f64]| {
                x.iter()
                    .zip(&p_diag)
                    .zip(&q)
                    .map(|((x, p), q)| 0.5 * p * x * x + q * x)
                    .sum::<f64>()
            };
            // The wrench of cone forces (feasible), and the pulled one (often infeasible).
            for (pulled, target) in [(false, w), (true, w.map(|v| -v))] {
                let (a, b, cones) = d.constraints(target, 4, None, None);
                let fresh = run_once(&pm, &q, &a, &b, &cones, 4).unwrap();
                let got = solve(&p_diag, &q, &a, &b);
                if !pulled {
                    cases += 1;
                    answered += usize::from(got.is_some());
                }
                match (got, fresh) {
                    (None, _) => {}
                    (Some(x), Solve::Solved(y)) => {
                        let scale = 1.0 + y.iter().map(|v| v.abs()).fold(0.0, f64::max);
                        for (xi, yi) in x.iter().zip(&y) {
                            assert!(
                                (xi - yi).abs() <= 1e-5 * scale,
                                "case {case}: {x:?} vs {y:?}"
                            );
                        }
                        assert!(cost(&x) <= cost(&y) + 1e-7 * scale * scale, "case {case}");
                    }
                    (Some(x), Solve::Infeasible) => {
                        panic!("case {case}: {x:?} for a wrench clarabel finds infeasible")
                    }
                }
            }
        }
        assert!(answered * 10 >= cases * 8, "{answered} of {cases}");
    }
}
