//! Force distribution: the coordination QP (5.20) and the min-max LP (6.30)–(6.32), by clarabel.
//!
//! # The problems
//!
//! With the stacked contact forces `u = (F₁ⁿ, F₁ᵗ, …, F_Nⁿ, F_Nᵗ)` and the body-frame wrench
//! matrix `W = [W₁ … W_N]` (eq. (5.2)), the generalized force ū (world frame) is produced when
//! `W u = Rᵀ ū` (5.7). Every agent obeys the friction cone `|Fᵢᵗ| ≤ μᵢ Fᵢⁿ` (5.3), pushes
//! only, `Fᵢⁿ ≥ 0` (5.4) — (5.7) is the equality, (5.3)–(5.4) the inequalities (ERRATA 16) —
//! and optionally a force limit `Fᵢⁿ ≤ F_max`. Then
//!
//! - [`Objective::Quadratic`], (5.20): minimise `½ uᵀ Q u` (Q diagonal, default I);
//! - [`Objective::MinMax`], (6.32): minimise g subject to `Fᵢⁿ ≤ g` (6.31), the largest normal force.
//!
//! Printed (6.30) drops the friction cone; (6.32) keeps it, and so do we. An optional
//! smoothing weight w adds `½ w ‖u − u_prev‖²` (the force jumps §6.4 complains of).
//!
//! clarabel's form is `min ½xᵀPx + qᵀx` s.t. `Ax + s = b`, `s ∈ K`: the wrench equality is a
//! zero cone, each cone side, sign and limit a row of the non-negative cone.
//!
//! # Infeasibility
//!
//! When the wrench is outside the contacts' wrench cone, clarabel returns a certificate of
//! primal infeasibility and [`ForceDistributor::distribute`] a typed
//! [`ControlError::Infeasible`] — or, with [`InfeasiblePolicy::LeastViolation`], the forces
//! whose wrench is nearest the required one (in the metric `(F_x, F_y, τ / r)`, r the part's
//! radius), found by a first QP on the violation; a second problem then applies the objective
//! among the forces producing that nearest wrench. The violation is reported, never hidden.

use crate::error::{ControlError, SolverOutcome};
use clarabel::algebra::CscMatrix;
use clarabel::solver::{DefaultSettings, DefaultSolver, IPSolver, SolverStatus, SupportedConeT};
use nalgebra::DMatrix;
use serde::{Deserialize, Serialize};

/// What the distribution minimises.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum Objective {
    /// (5.20): `½ uᵀ Q u` with `Q = diag(weights)`; empty weights = identity.
    Quadratic {
        /// Diagonal of Q (2N positive entries) or empty for I.
        #[serde(default)]
        weights: Vec<f64>,
    },
    /// (6.32): the largest normal force.
    MinMax,
}

/// What to do when the wrench cannot be produced.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum InfeasiblePolicy {
    /// Return [`ControlError::Infeasible`].
    Error,
    /// Return the least-violation forces with the violation reported.
    LeastViolation,
}

/// Settings of the force distribution. Every field has a documented default.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(default)]
pub struct DistributionSettings {
    /// The objective. Default [`Objective::MinMax`].
    pub objective: Objective,
    /// Per-agent normal-force limit F_max (N), or none. Default `None`.
    pub force_limit: Option<f64>,
    /// Weight w (1/N for the LP's objective in N; dimensionless for the QP) of the force-change
    /// penalty `½ w ‖u − u_prev‖²`. Default 0 (none).
    pub smoothing: f64,
    /// Behaviour on an infeasible wrench. Default [`InfeasiblePolicy::Error`].
    pub infeasible: InfeasiblePolicy,
    /// Relative tolerance of the wrench equality and of the cone check. Default `1e-7`.
    pub tolerance: f64,
}

impl Default for DistributionSettings {
    fn default() -> Self {
        Self {
            objective: Objective::MinMax,
            force_limit: None,
            smoothing: 0.0,
            infeasible: InfeasiblePolicy::Error,
            tolerance: 1e-7,
        }
    }
}

impl DistributionSettings {
    /// The settings if every field is in range, else the first offending field.
    pub fn validate(&self, agents: usize) -> Result<(), ControlError> {
        if let Objective::Quadratic { weights } = &self.objective {
            if !weights.is_empty() && weights.len() != 2 * agents {
                return Err(ControlError::setting(
                    "objective.weights",
                    format!("needs {} entries, got {}", 2 * agents, weights.len()),
                ));
            }
            if weights.iter().any(|w| !(w.is_finite() && *w > 0.0)) {
                return Err(ControlError::setting(
                    "objective.weights",
                    "must be finite and positive",
                ));
            }
        }
        if let Some(l) = self.force_limit {
            if !(l.is_finite() && l > 0.0) {
                return Err(ControlError::setting(
                    "force_limit",
                    format!("must be finite and positive, got {l}"),
                ));
            }
        }
        if !(self.smoothing.is_finite() && self.smoothing >= 0.0) {
            return Err(ControlError::setting(
                "smoothing",
                format!("must be finite and >= 0, got {}", self.smoothing),
            ));
        }
        if !(self.tolerance > 0.0 && self.tolerance <= 1e-2) {
            return Err(ControlError::setting(
                "tolerance",
                format!("must be in (0, 1e-2], got {}", self.tolerance),
            ));
        }
        Ok(())
    }
}

/// The contact forces of one tick.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct ContactForces {
    /// `u = (F₁ⁿ, F₁ᵗ, …)` (N), contact frames.
    pub forces: Vec<f64>,
    /// The body-frame wrench `W u` they produce (N, N, N·m).
    pub achieved: [f64; 3],
    /// Required minus achieved body wrench (0 up to tolerance when feasible).
    pub violation: [f64; 3],
    /// Whether the least-violation fallback was used (the wrench was infeasible).
    pub least_violation: bool,
    /// The largest normal force (N).
    pub max_normal: f64,
    /// The largest cone or sign violation `max(|Fᵗ| − μFⁿ, −Fⁿ, 0)` (N).
    pub cone_violation: f64,
    /// Whether some agent's normal force sits at the force limit.
    pub at_limit: bool,
}

/// Distributes a body wrench over fixed point contacts.
#[derive(Debug, Clone)]
pub struct ForceDistributor {
    w: DMatrix<f64>,
    mu: Vec<f64>,
    torque_scale: f64,
    settings: DistributionSettings,
}

fn status_outcome(s: SolverStatus) -> SolverOutcome {
    match s {
        SolverStatus::MaxIterations => SolverOutcome::MaxIterations,
        SolverStatus::MaxTime => SolverOutcome::MaxTime,
        SolverStatus::NumericalError | SolverStatus::InsufficientProgress => {
            SolverOutcome::Numerical
        }
        SolverStatus::DualInfeasible | SolverStatus::AlmostDualInfeasible => {
            SolverOutcome::DualInfeasible
        }
        _ => SolverOutcome::Other,
    }
}

/// Dense → CSC; `upper` keeps only the upper triangle (clarabel's P).
fn csc(rows: usize, cols: usize, at: impl Fn(usize, usize) -> f64, upper: bool) -> CscMatrix<f64> {
    let mut colptr = vec![0];
    let (mut rowval, mut nzval) = (Vec::new(), Vec::new());
    for c in 0..cols {
        for r in 0..rows {
            if upper && r > c {
                continue;
            }
            let v = at(r, c);
            if v != 0.0 {
                rowval.push(r);
                nzval.push(v);
            }
        }
        colptr.push(nzval.len());
    }
    CscMatrix::new(rows, cols, colptr, rowval, nzval)
}

/// Outcome of one clarabel solve.
enum Solve {
    Solved(Vec<f64>),
    Infeasible,
}

impl ForceDistributor {
    /// A distributor for the body-frame wrench matrix `w` (3 × 2N, eq. (5.2)), contact
    /// friction coefficients `mu` (N, ≥ 0) and the part's radius `torque_scale` (m, for the
    /// least-violation metric).
    pub fn new(
        w: DMatrix<f64>,
        mu: Vec<f64>,
        torque_scale: f64,
        settings: DistributionSettings,
    ) -> Result<Self, ControlError> {
        let n = mu.len();
        if n == 0 || w.nrows() != 3 || w.ncols() != 2 * n {
            return Err(ControlError::setting(
                "contacts",
                format!(
                    "wrench matrix is {}x{}, expected 3x{} for {n} agents (at least one)",
                    w.nrows(),
                    w.ncols(),
                    2 * n
                ),
            ));
        }
        if w.iter().any(|v| !v.is_finite()) {
            return Err(ControlError::setting(
                "contacts",
                "wrench matrix has a non-finite entry",
            ));
        }
        if mu.iter().any(|m| !(m.is_finite() && *m >= 0.0)) {
            return Err(ControlError::setting(
                "contacts.mu",
                "must be finite and >= 0",
            ));
        }
        if !(torque_scale.is_finite() && torque_scale > 0.0) {
            return Err(ControlError::setting(
                "torque_scale",
                "must be finite and positive",
            ));
        }
        settings.validate(n)?;
        Ok(Self {
            w,
            mu,
            torque_scale,
            settings,
        })
    }

    /// The number of agents N.
    pub fn agents(&self) -> usize {
        self.mu.len()
    }

    /// The body-frame wrench matrix W.
    pub fn wrench_matrix(&self) -> &DMatrix<f64> {
        &self.w
    }

    /// The settings.
    pub fn settings(&self) -> &DistributionSettings {
        &self.settings
    }

    /// The contact forces for the body-frame wrench `wrench = Rᵀ ū` (eqs. (5.20) / (6.32)),
    /// `previous` the last tick's forces for the smoothing penalty.
    pub fn distribute(
        &self,
        wrench: [f64; 3],
        previous: Option<&[f64]>,
    ) -> Result<ContactForces, ControlError> {
        if wrench.iter().any(|v| !v.is_finite()) {
            return Err(ControlError::setting("wrench", "must be finite"));
        }
        if let Some(p) = previous {
            if p.len() != 2 * self.agents() || p.iter().any(|v| !v.is_finite()) {
                return Err(ControlError::setting(
                    "previous",
                    "must hold 2N finite forces",
                ));
            }
        }
        match self.solve(wrench, previous, None)? {
            Solve::Solved(u) => Ok(self.report(wrench, u, false)),
            Solve::Infeasible => match self.settings.infeasible {
                InfeasiblePolicy::Error => Err(ControlError::Infeasible {
                    fx: wrench[0],
                    fy: wrench[1],
                    tau: wrench[2],
                }),
                InfeasiblePolicy::LeastViolation => {
                    let nearest = self.nearest_wrench(wrench)?;
                    let u = match self.solve(wrench, previous, Some(&nearest))? {
                        Solve::Solved(u) => u,
                        // The nearest wrench is on the cone's boundary; if the second problem
                        // is numerically infeasible keep the first problem's forces.
                        Solve::Infeasible => nearest.1,
                    };
                    Ok(self.report(wrench, u, true))
                }
            },
        }
    }

    fn report(&self, wrench: [f64; 3], u: Vec<f64>, least_violation: bool) -> ContactForces {
        let n = self.agents();
        let wu = &self.w * nalgebra::DVector::from_column_slice(&u);
        let achieved = [wu[0], wu[1], wu[2]];
        let mut max_normal = f64::NEG_INFINITY;
        let mut cone_violation = 0.0f64;
        let mut at_limit = false;
        for i in 0..n {
            let (f_n, f_t) = (u[2 * i], u[2 * i + 1]);
            max_normal = max_normal.max(f_n);
            cone_violation = cone_violation.max(f_t.abs() - self.mu[i] * f_n).max(-f_n);
            if let Some(l) = self.settings.force_limit {
                at_limit |= f_n >= l * (1.0 - 1e-6);
                cone_violation = cone_violation.max(f_n - l);
            }
        }
        ContactForces {
            achieved,
            violation: [
                wrench[0] - achieved[0],
                wrench[1] - achieved[1],
                wrench[2] - achieved[2],
            ],
            forces: u,
            least_violation,
            max_normal,
            cone_violation,
            at_limit,
        }
    }

    /// Stage one of the least-violation fallback: the cone forces whose wrench is nearest.
    fn nearest_wrench(&self, wrench: [f64; 3]) -> Result<([f64; 3], Vec<f64>), ControlError> {
        let n = self.agents();
        let nu = 2 * n;
        // x = (u, v), W u + v = w, minimise ½ (v_x² + v_y² + v_τ²/r²) + ε ½‖u‖².
        let nx = nu + 3;
        let scale = wrench.iter().map(|v| v.abs()).fold(1.0, f64::max);
        let eps = 1e-10 / scale.max(1.0);
        let r2 = self.torque_scale * self.torque_scale;
        let p = csc(
            nx,
            nx,
            |r, c| {
                if r != c {
                    0.0
                } else if r < nu {
                    eps
                } else if r == nu + 2 {
                    1.0 / r2
                } else {
                    1.0
                }
            },
            true,
        );
        let q = vec![0.0; nx];
        let (a, b, cones) = self.constraints(wrench, nx, Some(nu), None);
        match run(&p, &q, &a, &b, &cones, nx)? {
            Solve::Solved(x) => {
                let u = x[..nu].to_vec();
                let wu = &self.w * nalgebra::DVector::from_column_slice(&u);
                Ok(([wu[0], wu[1], wu[2]], u))
            }
            // With the violation free the problem is always feasible.
            Solve::Infeasible => Err(ControlError::Solver(SolverOutcome::Other)),
        }
    }

    /// Builds the constraint rows. `slack` = index of a violation vector v added to the
    /// equality; `box_around` replaces the equality by `|W u − w*| ≤ tol` around w*.
    fn constraints(
        &self,
        wrench: [f64; 3],
        nx: usize,
        slack: Option<usize>,
        box_around: Option<&[f64; 3]>,
    ) -> (CscMatrix<f64>, Vec<f64>, Vec<SupportedConeT<f64>>) {
        let n = self.agents();
        let minmax = matches!(self.settings.objective, Objective::MinMax) && slack.is_none();
        let g = 2 * n; // index of g when minmax
        let mut rows: Vec<Vec<(usize, f64)>> = Vec::new();
        let mut b = Vec::new();
        let mut cones = Vec::new();
        match box_around {
            None => {
                for (k, wk) in wrench.iter().enumerate() {
                    let mut row: Vec<(usize, f64)> =
                        (0..2 * n).map(|j| (j, self.w[(k, j)])).collect();
                    if let Some(s) = slack {
                        row.push((s + k, 1.0));
                    }
                    rows.push(row);
                    b.push(*wk);
                }
                cones.push(SupportedConeT::ZeroConeT(3));
            }
            Some(target) => {
                let tol =
                    self.settings.tolerance * target.iter().map(|v| v.abs()).fold(1.0, f64::max);
                for (k, tk) in target.iter().enumerate() {
                    rows.push((0..2 * n).map(|j| (j, self.w[(k, j)])).collect());
                    b.push(tk + tol);
                    rows.push((0..2 * n).map(|j| (j, -self.w[(k, j)])).collect());
                    b.push(-tk + tol);
                }
            }
        }
        for i in 0..n {
            let (fnn, ft) = (2 * i, 2 * i + 1);
            rows.push(vec![(fnn, -1.0)]);
            b.push(0.0);
            rows.push(vec![(fnn, -self.mu[i]), (ft, 1.0)]);
            b.push(0.0);
            rows.push(vec![(fnn, -self.mu[i]), (ft, -1.0)]);
            b.push(0.0);
            if let Some(l) = self.settings.force_limit {
                rows.push(vec![(fnn, 1.0)]);
                b.push(l);
            }
            if minmax {
                rows.push(vec![(fnn, 1.0), (g, -1.0)]);
                b.push(0.0);
            }
        }
        let m = rows.len();
        let n_ineq = m - if box_around.is_none() { 3 } else { 0 };
        cones.push(SupportedConeT::NonnegativeConeT(n_ineq));
        let mut dense = vec![0.0; m * nx];
        for (r, row) in rows.iter().enumerate() {
            for &(c, v) in row {
                dense[r * nx + c] += v;
            }
        }
        (csc(m, nx, |r, c| dense[r * nx + c], false), b, cones)
    }

    fn solve(
        &self,
        wrench: [f64; 3],
        previous: Option<&[f64]>,
        nearest: Option<&([f64; 3], Vec<f64>)>,
    ) -> Result<Solve, ControlError> {
        let n = self.agents();
        let nu = 2 * n;
        let minmax = matches!(self.settings.objective, Objective::MinMax);
        let nx = nu + usize::from(minmax);
        let w_s = self.settings.smoothing;
        let weights: Vec<f64> = match &self.settings.objective {
            Objective::Quadratic { weights } if !weights.is_empty() => weights.clone(),
            Objective::Quadratic { .. } => vec![1.0; nu],
            Objective::MinMax => vec![0.0; nu],
        };
        let p = csc(
            nx,
            nx,
            |r, c| {
                if r == c && r < nu {
                    weights[r] + if previous.is_some() { w_s } else { 0.0 }
                } else {
                    0.0
                }
            },
            true,
        );
        let mut q = vec![0.0; nx];
        if let Some(prev) = previous {
            for j in 0..nu {
                q[j] = -w_s * prev[j];
            }
        }
        if minmax {
            q[nu] = 1.0;
        }
        let (a, b, cones) = self.constraints(wrench, nx, None, nearest.map(|t| &t.0));
        Ok(match run(&p, &q, &a, &b, &cones, nx)? {
            Solve::Solved(x) => Solve::Solved(x[..nu].to_vec()),
            Solve::Infeasible => Solve::Infeasible,
        })
    }
}

fn run(
    p: &CscMatrix<f64>,
    q: &[f64],
    a: &CscMatrix<f64>,
    b: &[f64],
    cones: &[SupportedConeT<f64>],
    nx: usize,
) -> Result<Solve, ControlError> {
    let settings = DefaultSettings {
        verbose: false,
        presolve_enable: false,
        ..DefaultSettings::default()
    };
    let mut solver = DefaultSolver::new(p, q, a, b, cones, settings)
        .map_err(|_| ControlError::Solver(SolverOutcome::Other))?;
    solver.solve();
    let sol = &solver.solution;
    match sol.status {
        SolverStatus::Solved | SolverStatus::AlmostSolved => {
            let x = sol.x[..nx].to_vec();
            if x.iter().all(|v| v.is_finite()) {
                Ok(Solve::Solved(x))
            } else {
                Err(ControlError::Solver(SolverOutcome::Numerical))
            }
        }
        SolverStatus::PrimalInfeasible | SolverStatus::AlmostPrimalInfeasible => {
            Ok(Solve::Infeasible)
        }
        s => Err(ControlError::Solver(status_outcome(s))),
    }
}
