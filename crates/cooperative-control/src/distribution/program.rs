//! The clarabel side of the distribution: dense → CSC, one-shot solves, and the tick program
//! of (5.20)/(6.32) that is built once and then only has its data updated.
//!
//! Between ticks the sparsity of P and A never changes: A holds the wrench rows W (5.7) and the
//! cone, sign, limit and min-max rows (5.3), (5.4), (6.31), all fixed by the contacts; only b's
//! first three entries (the wrench) and q (the smoothing pull −w u_prev and the min-max cost)
//! move, and P's diagonal when the smoothing weight comes or goes with the previous forces.
//! [`TickProgram`] keeps one `DefaultSolver` and feeds it b and q through clarabel's
//! data-update API (presolve off, structural zeros kept), which skips the symbolic
//! factorisation and the equilibration that a fresh solver costs every tick. A change of P, or of
//! q's scale by more than a factor 2, rebuilds it, so that the equilibration fits the data (see
//! [`TickProgram::fits`]); in a closed loop that is a handful of rebuilds per run.

use crate::error::{ControlError, SolverOutcome};
use clarabel::algebra::CscMatrix;
use clarabel::solver::{DefaultSettings, DefaultSolver, IPSolver, SolverStatus, SupportedConeT};

/// Outcome of one clarabel solve.
pub(super) enum Solve {
    Solved(Vec<f64>),
    Infeasible,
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

/// Dense → CSC; `upper` keeps only the upper triangle (clarabel's P). Zeros are dropped
/// unless `keep(r, c)` asks for the entry (structural zeros a data update may fill).
pub(super) fn csc(
    rows: usize,
    cols: usize,
    at: impl Fn(usize, usize) -> f64,
    keep: impl Fn(usize, usize) -> bool,
    upper: bool,
) -> CscMatrix<f64> {
    let mut colptr = Vec::with_capacity(cols + 1);
    colptr.push(0);
    let (mut rowval, mut nzval) = (Vec::new(), Vec::new());
    for c in 0..cols {
        for r in 0..rows {
            if upper && r > c {
                continue;
            }
            let v = at(r, c);
            if v != 0.0 || keep(r, c) {
                rowval.push(r);
                nzval.push(v);
            }
        }
        colptr.push(nzval.len());
    }
    CscMatrix::new(rows, cols, colptr, rowval, nzval)
}

/// clarabel's defaults, quiet, with the problem kept as given (no presolve, structural zeros
/// kept) so that its data can be updated.
fn careful_settings() -> DefaultSettings<f64> {
    DefaultSettings {
        verbose: false,
        presolve_enable: false,
        input_sparse_dropzeros: false,
        ..DefaultSettings::default()
    }
}

/// The tick program's settings: [`careful_settings`] without iterative refinement of the KKT
/// solves. On the thesis scenarios refinement costs a third of the solve and buys nothing the
/// tolerances see (largest wrench residual 1e-11 N either way, same iteration counts); a tick
/// that does not end `Solved` or `PrimalInfeasible` is solved again with refinement.
fn tick_settings() -> DefaultSettings<f64> {
    DefaultSettings {
        iterative_refinement_enable: false,
        ..careful_settings()
    }
}

/// The first `nx` entries of the solution, or the infeasibility, or a typed solver failure.
fn outcome(solver: &DefaultSolver<f64>, nx: usize) -> Result<Solve, ControlError> {
    let sol = &solver.solution;
    match sol.status {
        SolverStatus::Solved | SolverStatus::AlmostSolved => {
            let x = sol
                .x
                .get(..nx)
                .ok_or(ControlError::Solver(SolverOutcome::Other))?;
            if x.iter().all(|v| v.is_finite()) {
                Ok(Solve::Solved(x.to_vec()))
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

/// One problem, solved once by a fresh solver (the least-violation fallback's problems).
pub(super) fn run_once(
    p: &CscMatrix<f64>,
    q: &[f64],
    a: &CscMatrix<f64>,
    b: &[f64],
    cones: &[SupportedConeT<f64>],
    nx: usize,
) -> Result<Solve, ControlError> {
    let mut solver = DefaultSolver::new(p, q, a, b, cones, careful_settings())
        .map_err(|_| ControlError::Solver(SolverOutcome::Other))?;
    solver.solve();
    outcome(&solver, nx)
}

/// The tick problem (5.20)/(6.32) with its solver, kept across ticks.
pub(super) struct TickProgram {
    solver: DefaultSolver<f64>,
    /// The values of P's structural entries (its diagonal over u, or none for the plain LP).
    p: Vec<f64>,
    /// q and b as last given to the solver.
    q: Vec<f64>,
    b: Vec<f64>,
    nx: usize,
    /// [`cost_scale`] of the data the solver was built with.
    cost_scale: f64,
}

/// Largest change of the cost's scale a kept solver accepts.
const RESCALE: f64 = 2.0;

/// The scale of the cost `½xᵀPx + qᵀx`: `max(‖q‖∞, largest P value)`, at least the smallest
/// normal f64 (P and q both zero).
fn cost_scale(p: &[f64], q: &[f64]) -> f64 {
    p.iter()
        .chain(q)
        .fold(f64::MIN_POSITIVE, |m, v| m.max(v.abs()))
}

impl TickProgram {
    /// Builds the solver for P (upper triangle, with its final sparsity), q, A, b and cones.
    pub(super) fn new(
        p: &CscMatrix<f64>,
        q: Vec<f64>,
        a: &CscMatrix<f64>,
        b: Vec<f64>,
        cones: &[SupportedConeT<f64>],
    ) -> Result<Self, ControlError> {
        let nx = q.len();
        let solver = DefaultSolver::new(p, &q, a, &b, cones, tick_settings())
            .map_err(|_| ControlError::Solver(SolverOutcome::Other))?;
        if !solver.is_data_update_allowed() {
            return Err(ControlError::Solver(SolverOutcome::Other));
        }
        Ok(Self {
            cost_scale: cost_scale(&p.nzval, &q),
            solver,
            p: p.nzval.clone(),
            q,
            b,
            nx,
        })
    }

    /// Whether the kept solver fits P's structural values `p` and q: the same P, and q of the
    /// same scale (within a factor [`RESCALE`]) as when it was built. Otherwise the program is
    /// rebuilt rather than updated: clarabel's equilibration, computed once, scales the cost by
    /// about `1 / max(‖q‖∞, ‖P‖)`, and a stale cost scale (the smoothing pull −w u_prev when the
    /// forces move from kilonewtons to newtons) costs accuracy — 3e-5 of the optimal value on
    /// a random case where q had grown 7000-fold.
    pub(super) fn fits(&self, p: &[f64], q: &[f64]) -> bool {
        let ratio = cost_scale(p, q) / self.cost_scale;
        self.p.as_slice() == p && (1.0 / RESCALE..=RESCALE).contains(&ratio)
    }

    /// Sets q and the first entries of b (the rest keep their values), telling the solver only
    /// what changed.
    pub(super) fn update(&mut self, q: &[f64], b_head: &[f64]) -> Result<(), ControlError> {
        let bad = |_| ControlError::Solver(SolverOutcome::Other);
        if q.len() != self.q.len() || b_head.len() > self.b.len() {
            return Err(ControlError::Solver(SolverOutcome::Other));
        }
        if q != self.q.as_slice() {
            self.q.copy_from_slice(q);
            self.solver.update_q(&self.q).map_err(bad)?;
        }
        if b_head != &self.b[..b_head.len()] {
            self.b[..b_head.len()].copy_from_slice(b_head);
            self.solver.update_b(&self.b).map_err(bad)?;
        }
        Ok(())
    }

    /// Solves with the current data: the solution or the infeasibility when clarabel reached
    /// its full tolerances, else `None` (solve again with [`run_once`]).
    pub(super) fn solve(&mut self) -> Option<Result<Solve, ControlError>> {
        self.solver.solve();
        match self.solver.solution.status {
            SolverStatus::Solved | SolverStatus::PrimalInfeasible => {
                Some(outcome(&self.solver, self.nx))
            }
            _ => None,
        }
    }
}

/// A lazily built [`TickProgram`] behind a mutex: `&self` distribution keeps its signature and
/// the distributor stays `Send + Sync`. A clone starts empty (the solver is rebuilt on first use).
#[derive(Default)]
pub(super) struct ProgramCache(pub(super) std::sync::Mutex<Option<TickProgram>>);

impl Clone for ProgramCache {
    fn clone(&self) -> Self {
        Self::default()
    }
}

impl std::fmt::Debug for ProgramCache {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        let built = self.0.try_lock().map(|g| g.is_some()).ok();
        f.debug_struct("ProgramCache")
            .field("built", &built)
            .finish()
    }
}
