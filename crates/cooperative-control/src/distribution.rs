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
//!
//! # Two agents in closed form
//!
//! With two agents and the quadratic objective the forces producing the wrench lie on a line
//! and (5.20) is a parabola on an interval: its optimum is computed in closed form (module
//! `line`), checked against every row, and clarabel solves only the ticks where that is not
//! clear (an infeasible or barely feasible wrench, degenerate contacts).
//!
//! # One solver per distributor
//!
//! The problem (5.20)/(6.32) has the same sparsity on every tick, so a [`ForceDistributor`]
//! builds its clarabel solver on the first call and afterwards only updates the wrench and the
//! smoothing pull (clarabel's data-update API); a change of P (the smoothing weight comes or
//! goes with the previous forces) or of the smoothing pull's scale rebuilds it. The tick solver skips iterative refinement of
//! the KKT solves; a tick that does not reach clarabel's full tolerances is solved again by a
//! fresh solver with clarabel's defaults, as are the two least-violation problems. `distribute`
//! keeps `&self`: the solver sits behind a mutex, and a call that finds it busy (another
//! thread) solves on a fresh one. A clone builds its own solver on first use.

mod line;
mod program;
mod settings;

pub use settings::{DistributionSettings, InfeasiblePolicy, Objective};

use crate::error::{ControlError, SolverOutcome};
use crate::{wrench_matrix, PointContact};
use clarabel::algebra::CscMatrix;
use clarabel::solver::SupportedConeT;
use graspless_core_types::Wrench2;
use nalgebra::DMatrix;
use program::{csc, run_once, ProgramCache, Solve, TickProgram};
use serde::{Deserialize, Serialize};
use std::sync::TryLockError;

/// The contact forces of one tick.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct ContactForces {
    /// `u = (F₁ⁿ, F₁ᵗ, …)` (N), contact frames.
    pub forces: Vec<f64>,
    /// The body-frame wrench `W u` they produce (N, N, N·m).
    pub achieved: Wrench2,
    /// Required minus achieved body wrench (0 up to tolerance when feasible).
    pub violation: Wrench2,
    /// Whether the least-violation fallback was used (the wrench was infeasible).
    pub least_violation: bool,
    /// The largest normal force (N).
    pub max_normal: f64,
    /// The largest cone, sign or limit violation `max(|Fᵗ| − μFⁿ, −Fⁿ, Fⁿ − F_max, 0)` (N).
    pub cone_violation: f64,
    /// Whether some agent's normal force sits at the force limit.
    pub at_limit: bool,
}

impl ContactForces {
    /// The size of the wrench violation, `|violation|` (Euclidean in N and N·m).
    pub fn wrench_violation(&self) -> f64 {
        let v = self.violation;
        (v.fx * v.fx + v.fy * v.fy + v.torque * v.torque).sqrt()
    }

    /// Agent `i`'s normal and tangential force `(Fᵢⁿ, Fᵢᵗ)` (N).
    pub fn agent(&self, i: usize) -> (f64, f64) {
        (self.forces[2 * i], self.forces[2 * i + 1])
    }
}

/// Distributes a body wrench over fixed point contacts.
#[derive(Debug, Clone)]
pub struct ForceDistributor {
    w: DMatrix<f64>,
    contacts: Vec<PointContact>,
    torque_scale: f64,
    settings: DistributionSettings,
    /// The tick problem's solver, built on first use and then updated (the `program` module).
    program: ProgramCache,
}

impl ForceDistributor {
    /// A distributor for `contacts` (at least one): the wrench matrix (5.2) and the cone rows
    /// (5.3)–(5.4) come from geometry's contact layer; `torque_scale` is the part's radius
    /// (m, for the least-violation metric).
    pub fn new(
        contacts: &[PointContact],
        torque_scale: f64,
        settings: DistributionSettings,
    ) -> Result<Self, ControlError> {
        let n = contacts.len();
        if n == 0 {
            return Err(ControlError::setting(
                "contacts",
                "at least one contact is needed",
            ));
        }
        let w = wrench_matrix(contacts);
        if w.iter().any(|v| !v.is_finite()) {
            return Err(ControlError::setting(
                "contacts",
                "wrench matrix has a non-finite entry",
            ));
        }
        if contacts.iter().any(|c| !(c.mu.is_finite() && c.mu >= 0.0)) {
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
        let settings = settings.validate()?;
        if let Objective::Quadratic { weights } = &settings.objective {
            if !weights.is_empty() && weights.len() != 2 * n {
                return Err(ControlError::setting(
                    "objective.weights",
                    format!("needs {} entries, got {}", 2 * n, weights.len()),
                ));
            }
        }
        Ok(Self {
            w,
            contacts: contacts.to_vec(),
            torque_scale,
            settings,
            program: ProgramCache::default(),
        })
    }

    /// The number of agents N.
    pub fn agents(&self) -> usize {
        self.contacts.len()
    }

    /// The contacts.
    pub fn contacts(&self) -> &[PointContact] {
        &self.contacts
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
    /// `previous` the last tick's forces for the smoothing penalty. A wrench outside the
    /// contacts' wrench cone is [`ControlError::Infeasible`] under [`InfeasiblePolicy::Error`]
    /// (see [`ForceDistributor::try_distribute`] for the outcome without an error).
    pub fn distribute(
        &self,
        wrench: &Wrench2,
        previous: Option<&[f64]>,
    ) -> Result<ContactForces, ControlError> {
        self.try_distribute(wrench, previous)?
            .ok_or(ControlError::Infeasible {
                fx: wrench.fx,
                fy: wrench.fy,
                tau: wrench.torque,
            })
    }

    /// [`ForceDistributor::distribute`] with infeasibility as an outcome: `Ok(None)` when the
    /// wrench is outside the contacts' wrench cone and the policy is
    /// [`InfeasiblePolicy::Error`]; errors only for invalid input and solver faults.
    pub fn try_distribute(
        &self,
        wrench: &Wrench2,
        previous: Option<&[f64]>,
    ) -> Result<Option<ContactForces>, ControlError> {
        let wrench = [wrench.fx, wrench.fy, wrench.torque];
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
            Solve::Solved(u) => Ok(Some(self.report(wrench, u, false))),
            Solve::Infeasible => match self.settings.infeasible {
                InfeasiblePolicy::Error => Ok(None),
                InfeasiblePolicy::LeastViolation => {
                    let nearest = self.nearest_wrench(wrench)?;
                    let u = match self.solve(wrench, previous, Some(&nearest))? {
                        Solve::Solved(u) => u,
                        // The nearest wrench is on the cone's boundary; if the second problem
                        // is numerically infeasible keep the first problem's forces.
                        Solve::Infeasible => nearest.1,
                    };
                    Ok(Some(self.report(wrench, u, true)))
                }
            },
        }
    }

    fn report(&self, wrench: [f64; 3], u: Vec<f64>, least_violation: bool) -> ContactForces {
        let achieved = self.wrench_of(&u);
        let mut max_normal = f64::NEG_INFINITY;
        let mut cone_violation = 0.0f64;
        let mut at_limit = false;
        for (i, c) in self.contacts.iter().enumerate() {
            let (f_n, f_t) = (u[2 * i], u[2 * i + 1]);
            max_normal = max_normal.max(f_n);
            cone_violation = cone_violation.max(c.cone_violation(f_n, f_t));
            if let Some(l) = self.settings.force_limit {
                at_limit |= f_n >= l * (1.0 - 1e-6);
                cone_violation = cone_violation.max(f_n - l);
            }
        }
        ContactForces {
            achieved: Wrench2::new(achieved[0], achieved[1], achieved[2]),
            violation: Wrench2::new(
                wrench[0] - achieved[0],
                wrench[1] - achieved[1],
                wrench[2] - achieved[2],
            ),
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
            |_, _| false,
            true,
        );
        let q = vec![0.0; nx];
        let (a, b, cones) = self.constraints(wrench, nx, Some(nu), None);
        match run_once(&p, &q, &a, &b, &cones, nx)? {
            Solve::Solved(mut x) => {
                x.truncate(nu);
                Ok((self.wrench_of(&x), x))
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
        for (i, c) in self.contacts.iter().enumerate() {
            let (fnn, ft) = (2 * i, 2 * i + 1);
            // The friction cone's rows (5.3)–(5.4) from the contact layer: row · (Fⁿ, Fᵗ) ≤ 0.
            for r in c.cone_rows() {
                let mut row = vec![(fnn, r.x)];
                if r.y != 0.0 {
                    row.push((ft, r.y));
                }
                rows.push(row);
                b.push(0.0);
            }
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
        (
            csc(m, nx, |r, c| dense[r * nx + c], |_, _| false, false),
            b,
            cones,
        )
    }

    /// P's diagonal over u (Q of (5.20) plus the smoothing weight when `previous` is given)
    /// and q (the smoothing pull −w u_prev, and 1 on g for (6.32)).
    fn objective(&self, previous: Option<&[f64]>) -> (Vec<f64>, Vec<f64>) {
        let nu = 2 * self.agents();
        let minmax = matches!(self.settings.objective, Objective::MinMax);
        let w_s = if previous.is_some() {
            self.settings.smoothing
        } else {
            0.0
        };
        let p: Vec<f64> = match &self.settings.objective {
            Objective::Quadratic { weights } if !weights.is_empty() => {
                weights.iter().map(|w| w + w_s).collect()
            }
            Objective::Quadratic { .. } => vec![1.0 + w_s; nu],
            Objective::MinMax => vec![w_s; nu],
        };
        let mut q = vec![0.0; nu + usize::from(minmax)];
        if let Some(prev) = previous {
            for (qj, pj) in q.iter_mut().zip(prev) {
                *qj = -w_s * pj;
            }
        }
        if minmax {
            q[nu] = 1.0;
        }
        (p, q)
    }

    /// Whether P has structural entries (its diagonal over u): always for (5.20), for (6.32)
    /// only with a smoothing weight.
    fn has_quadratic(&self) -> bool {
        !matches!(self.settings.objective, Objective::MinMax) || self.settings.smoothing > 0.0
    }

    /// P (upper triangle) with the diagonal `p_diag` over u when [`Self::has_quadratic`].
    fn p_matrix(&self, p_diag: &[f64], nx: usize) -> CscMatrix<f64> {
        let nu = p_diag.len();
        let quadratic = self.has_quadratic();
        csc(
            nx,
            nx,
            |r, c| if r == c && r < nu { p_diag[r] } else { 0.0 },
            |r, c| quadratic && r == c && r < nu,
            true,
        )
    }

    /// Solves the problem (5.20)/(6.32) for `wrench`; with `nearest`, the least-violation
    /// fallback's second problem (the equality relaxed to a box around the nearest wrench).
    fn solve(
        &self,
        wrench: [f64; 3],
        previous: Option<&[f64]>,
        nearest: Option<&([f64; 3], Vec<f64>)>,
    ) -> Result<Solve, ControlError> {
        let nu = 2 * self.agents();
        let (p_diag, q) = self.objective(previous);
        let nx = q.len();
        let solved = match nearest {
            None if nx == 4 && !matches!(self.settings.objective, Objective::MinMax) => {
                let (a, b, _) = self.constraints(wrench, nx, None, None);
                match line::solve(&p_diag, &q, &a, &b) {
                    Some(u) => Solve::Solved(u),
                    None => self.solve_tick(wrench, &p_diag, q)?,
                }
            }
            None => self.solve_tick(wrench, &p_diag, q)?,
            Some(t) => {
                let p = self.p_matrix(&p_diag, nx);
                let (a, b, cones) = self.constraints(wrench, nx, None, Some(&t.0));
                run_once(&p, &q, &a, &b, &cones, nx)?
            }
        };
        Ok(match solved {
            Solve::Solved(mut x) => {
                x.truncate(nu);
                Solve::Solved(x)
            }
            Solve::Infeasible => Solve::Infeasible,
        })
    }

    /// The tick problem on the kept solver: built on first use, afterwards only its data
    /// (wrench, q, P's diagonal) are updated. A concurrent caller holding the solver makes this
    /// call solve on a fresh one instead of waiting.
    fn solve_tick(
        &self,
        wrench: [f64; 3],
        p_diag: &[f64],
        q: Vec<f64>,
    ) -> Result<Solve, ControlError> {
        let nx = q.len();
        let mut guard = match self.program.0.try_lock() {
            Ok(g) => g,
            Err(TryLockError::WouldBlock) => {
                let p = self.p_matrix(p_diag, nx);
                let (a, b, cones) = self.constraints(wrench, nx, None, None);
                return run_once(&p, &q, &a, &b, &cones, nx);
            }
            // A panic mid-solve may have left the solver half-updated: rebuild it.
            Err(TryLockError::Poisoned(p)) => {
                let mut g = p.into_inner();
                *g = None;
                g
            }
        };
        let p_vals: &[f64] = if self.has_quadratic() { p_diag } else { &[] };
        if let Some(program) = guard.as_mut().filter(|g| g.fits(p_vals, &q)) {
            if let Err(e) = program.update(&q, &wrench) {
                *guard = None;
                return Err(e);
            }
        } else {
            let p = self.p_matrix(p_diag, nx);
            let (a, b, cones) = self.constraints(wrench, nx, None, None);
            *guard = Some(TickProgram::new(&p, q.clone(), &a, b, &cones)?);
        }
        let program = guard
            .as_mut()
            .ok_or(ControlError::Solver(SolverOutcome::Other))?;
        match program.solve() {
            Some(result) => result,
            None => {
                drop(guard);
                let p = self.p_matrix(p_diag, nx);
                let (a, b, cones) = self.constraints(wrench, nx, None, None);
                run_once(&p, &q, &a, &b, &cones, nx)
            }
        }
    }

    /// The body wrench `W u` (5.2).
    fn wrench_of(&self, u: &[f64]) -> [f64; 3] {
        let mut out = [0.0; 3];
        for (k, o) in out.iter_mut().enumerate() {
            *o = u.iter().enumerate().map(|(j, v)| self.w[(k, j)] * v).sum();
        }
        out
    }
}
