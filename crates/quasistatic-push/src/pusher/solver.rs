//! The quasi-static twist of a part pushed by fingers: Mason's minimum-power principle,
//! solved exactly by an active-set Newton method on a limit surface's support load.
//!
//! With the part's twist `ξ = (v, ω)` (world frame, COM) and the support's friction wrench
//! `F(ξ)` (eqs. (4.13)–(4.17), homogeneous of degree 0 in ξ, `F = −∇P` with `P` the friction
//! power), a finger `i` touching at `c_i` with inward normal `n_i` and moving with `u_i`
//! must not penetrate: `w(n_i) · ξ ≥ n_i · u_i` with `w(f) = (f, r_i × f)`, `r_i = c_i − COM`
//! (the contact's wrench, geometry's [`PointContact::wrench`]). For frictionless fingers the
//! twist minimises `P(ξ)` over these constraints, whose KKT conditions are
//! `F(ξ) + Σ λ_i w(n_i) = 0`, `λ_i ≥ 0`, complementary with the gaps.
//!
//! A *mode* fixes which contacts are active and, for a finger with friction μ_i, whether it
//! sticks (velocity of `c_i` equal to the finger's; force `λ_n w(n) + λ_t w(t)` — the
//! columns of the wrench matrix (5.2) — with `|λ_t| ≤ μ_i λ_n`) or slides (normal velocity
//! constraint; force `λ w(n ± μ_i t)` on the friction-cone edge that opposes the slip,
//! [`PointContact::cone_edges`]). For a mode the conditions are square: 3 + m equations
//! `F(ξ) + G λ = 0`, `V ξ = b` in 3 + m unknowns, solved by damped Newton with a
//! forward-difference Jacobian of `F` (3 support loads). The modes are tried in order (the
//! previous step's first, then every contact set from the largest down, each contact
//! sliding one way, the other, or sticking) until one satisfies every sign condition: the
//! force in the cone, the slip opposite the friction, and no inactive touching finger
//! penetrating. For frictionless fingers that one is the unique minimum-power twist.
//!
//! Variables are scaled: twists as `(v_x, v_y, ω L)` with `L` the part radius, wrenches as
//! `(F_x, F_y, τ / L) / (μ N)`. Newton stops below the residual tolerance of
//! [`super::PushSettings::newton_tolerance`] in these units.

use graspless_core_types::{Pose2, Twist2, Wrench2};
use graspless_geometry::PointContact;
use nalgebra::{DMatrix, DVector, Vector2, Vector3};

/// Force generators and velocity rows `(row, rhs)` of a mode.
type ModeMatrices = (Vec<Vector3<f64>>, Vec<(Vector3<f64>, f64)>);

/// One contact's geometry (world axes, contact point relative to the COM) and the finger's
/// velocity there.
#[derive(Debug, Clone, Copy)]
pub(crate) struct ContactGeom {
    /// The contact: point relative to the COM, inward normal (from the finger into the
    /// part), the finger's friction coefficient.
    pub contact: PointContact,
    /// Finger velocity.
    pub u: Vector2<f64>,
}

/// A wrench in scaled units (torque divided by `l`).
fn scaled(w: Wrench2, l: f64) -> Vector3<f64> {
    Vector3::new(w.fx, w.fy, w.torque / l)
}

impl ContactGeom {
    pub fn n(&self) -> Vector2<f64> {
        self.contact.normal
    }
    pub fn tangent(&self) -> Vector2<f64> {
        self.contact.tangent()
    }
    /// Scaled wrench of a unit force `f` at the contact.
    fn w(&self, f: Vector2<f64>, l: f64) -> Vector3<f64> {
        scaled(Wrench2::from_force_at(f, self.contact.point), l)
    }
    /// Velocity of the part's contact point relative to the finger.
    pub fn slip(&self, xi: &Twist2) -> Vector2<f64> {
        xi.point_velocity(self.contact.point) - self.u
    }
}

/// How an active contact transmits force.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub(crate) enum Mode {
    /// Normal force only (μ_i = 0).
    Frictionless,
    /// No slip; normal and tangential force inside the cone.
    Stick,
    /// Slipping; force on the cone edge `n + s μ_i t` (`s = ±1`).
    Slide(i8),
}

/// The solved twist of a mode.
#[derive(Debug, Clone)]
pub(crate) struct Solution {
    /// World-frame twist of the COM.
    pub twist: Twist2,
    /// Active contacts and their modes.
    pub modes: Vec<(usize, Mode)>,
    /// Normal force of each active contact (N).
    pub normal_force: Vec<f64>,
    /// Contact force of each active contact on the part (world axes, N).
    pub forces: Vec<Vector2<f64>>,
    /// Final scaled residual.
    pub residual: f64,
}

/// The solver's fixed data.
pub(crate) struct Problem<'a> {
    /// Support load: world twist → world wrench about the COM.
    pub load: &'a dyn Fn(&Twist2) -> Wrench2,
    /// Part radius L (m).
    pub scale: f64,
    /// μ N, the support's friction limit (N).
    pub limit: f64,
    /// Residual tolerance.
    pub tol: f64,
    /// Newton iteration budget.
    pub max_iter: usize,
}

impl Problem<'_> {
    fn scaled_load(&self, x: &Vector3<f64>) -> Vector3<f64> {
        let w = (self.load)(&Twist2::new(x.x, x.y, x.z / self.scale));
        Vector3::new(w.fx, w.fy, w.torque / self.scale) / self.limit
    }

    /// Generators (force columns) and velocity rows of a mode.
    fn mode_matrices(&self, contacts: &[ContactGeom], modes: &[(usize, Mode)]) -> ModeMatrices {
        let l = self.scale;
        let mut g = Vec::new();
        let mut v = Vec::new();
        for &(i, m) in modes {
            let c = &contacts[i];
            let (n, t) = (c.n(), c.tangent());
            v.push((c.w(n, l), n.dot(&c.u)));
            match m {
                Mode::Frictionless => g.push(c.w(n, l)),
                Mode::Stick => {
                    // The wrench matrix (5.2): columns w(n), w(t).
                    let wm = c.contact.wrench_matrix();
                    let (wn, wt) = (wm.column(0), wm.column(1));
                    g.push(Vector3::new(wn[0], wn[1], wn[2] / l));
                    g.push(Vector3::new(wt[0], wt[1], wt[2] / l));
                    v.push((c.w(t, l), t.dot(&c.u)));
                }
                Mode::Slide(s) => {
                    // The cone edge n + s μ t that opposes the slip.
                    let [plus, minus] = c.contact.cone_edges();
                    g.push(c.w(if s > 0 { plus } else { minus }, l));
                }
            }
        }
        (g, v)
    }

    /// Solves one mode from the guess `xi0`; `None` if Newton fails.
    pub fn solve_mode(
        &self,
        contacts: &[ContactGeom],
        modes: &[(usize, Mode)],
        xi0: &Twist2,
    ) -> Option<(Vector3<f64>, DVector<f64>, f64)> {
        let (g, v) = self.mode_matrices(contacts, modes);
        let m = g.len();
        let dim = 3 + m;
        // Start on the velocity constraints: min-norm correction of the guess.
        let mut x = Vector3::new(xi0.vx, xi0.vy, xi0.omega * self.scale);
        let vm = DMatrix::from_fn(m, 3, |r, c| v[r].0[c]);
        let bv = DVector::from_fn(m, |r, _| v[r].1);
        let gap = &bv - &vm * DVector::from_column_slice(x.as_slice());
        let vvt = &vm * vm.transpose();
        let corr = vm.transpose() * vvt.clone().lu().solve(&gap)?;
        x += Vector3::new(corr[0], corr[1], corr[2]);
        let gm = DMatrix::from_fn(3, m, |r, c| g[c][r]);
        // Multipliers by least squares on the force balance.
        let f0 = self.scaled_load(&x);
        let gtg = gm.transpose() * &gm;
        let mut lam = gtg
            .lu()
            .solve(&(-(gm.transpose() * DVector::from_column_slice(f0.as_slice()))))?;
        let residual = |x: &Vector3<f64>, lam: &DVector<f64>, f: &Vector3<f64>| {
            let mut r = DVector::zeros(dim);
            let fb = f + Vector3::from_iterator((&gm * lam).iter().copied());
            r.rows_mut(0, 3)
                .copy_from(&DVector::from_column_slice(fb.as_slice()));
            let vx = &vm * DVector::from_column_slice(x.as_slice()) - &bv;
            r.rows_mut(3, m).copy_from(&vx);
            r
        };
        let mut f = f0;
        let mut r = residual(&x, &lam, &f);
        for _ in 0..self.max_iter {
            let rn = r.norm();
            if !rn.is_finite() {
                return None;
            }
            if rn < self.tol {
                return Some((x, lam, rn));
            }
            // Forward-difference Jacobian of the scaled load.
            let h = 1e-7 * x.norm().max(1e-3);
            let mut jac = DMatrix::zeros(dim, dim);
            for k in 0..3 {
                let mut xp = x;
                xp[k] += h;
                let df = (self.scaled_load(&xp) - f) / h;
                for row in 0..3 {
                    jac[(row, k)] = df[row];
                }
            }
            jac.view_mut((0, 3), (3, m)).copy_from(&gm);
            jac.view_mut((3, 0), (m, 3)).copy_from(&vm);
            let step = jac.lu().solve(&(-&r))?;
            // Damped step on the residual norm.
            let mut alpha = 1.0;
            let mut accepted = false;
            for _ in 0..30 {
                let xn = x + Vector3::new(step[0], step[1], step[2]) * alpha;
                let ln = &lam + step.rows(3, m) * alpha;
                let fnew = self.scaled_load(&xn);
                let rnew = residual(&xn, &ln, &fnew);
                if rnew.norm() < (1.0 - 1e-4 * alpha) * rn || rnew.norm() < self.tol {
                    x = xn;
                    lam = ln;
                    f = fnew;
                    r = rnew;
                    accepted = true;
                    break;
                }
                alpha *= 0.5;
            }
            if !accepted {
                return None;
            }
        }
        let rn = r.norm();
        (rn < self.tol * 1e3).then_some((x, lam, rn))
    }

    /// Checks the sign conditions of a solved mode; returns the solution if consistent.
    fn accept(
        &self,
        contacts: &[ContactGeom],
        touching: &[usize],
        modes: &[(usize, Mode)],
        x: Vector3<f64>,
        lam: &DVector<f64>,
        residual: f64,
    ) -> Option<Solution> {
        let eps = 1e-8;
        let twist = Twist2::new(x.x, x.y, x.z / self.scale);
        let mut k = 0;
        let mut normal_force = Vec::new();
        let mut forces = Vec::new();
        for &(i, m) in modes {
            let c = &contacts[i];
            let slip_t = c.slip(&twist).dot(&c.tangent());
            match m {
                Mode::Frictionless => {
                    if lam[k] < -eps {
                        return None;
                    }
                    normal_force.push(lam[k] * self.limit);
                    forces.push(c.n() * (lam[k] * self.limit));
                    k += 1;
                }
                Mode::Stick => {
                    let (ln, lt) = (lam[k], lam[k + 1]);
                    if ln < -eps || lt.abs() > c.contact.mu * ln + eps {
                        return None;
                    }
                    normal_force.push(ln * self.limit);
                    forces.push((c.n() * ln + c.tangent() * lt) * self.limit);
                    k += 2;
                }
                Mode::Slide(s) => {
                    // Force +s μ t on the part opposes its slip: s · slip_t ≤ 0.
                    if lam[k] < -eps || f64::from(s) * slip_t > eps {
                        return None;
                    }
                    normal_force.push(lam[k] * self.limit);
                    let [plus, minus] = c.contact.cone_edges();
                    forces.push(if s > 0 { plus } else { minus } * (lam[k] * self.limit));
                    k += 1;
                }
            }
        }
        for &i in touching {
            if modes.iter().any(|&(j, _)| j == i) {
                continue;
            }
            let c = &contacts[i];
            if c.n().dot(&c.slip(&twist)) < -eps {
                return None; // would penetrate
            }
        }
        Some(Solution {
            twist,
            modes: modes.to_vec(),
            normal_force,
            forces,
            residual,
        })
    }

    /// The quasi-static twist with the fingers `touching` (indices into `contacts`), trying
    /// `preferred` modes first, the part at rest (every touching finger separating) last.
    /// `None` when no mode is consistent.
    pub fn solve(
        &self,
        contacts: &[ContactGeom],
        touching: &[usize],
        preferred: Option<&[(usize, Mode)]>,
        guess: &Twist2,
    ) -> Option<Solution> {
        if touching.is_empty() {
            return Some(Solution {
                twist: Twist2::ZERO,
                modes: Vec::new(),
                normal_force: Vec::new(),
                forces: Vec::new(),
                residual: 0.0,
            });
        }
        let try_mode = |modes: &[(usize, Mode)]| -> Option<Option<Solution>> {
            for start in [
                *guess,
                Twist2::new(contacts[modes[0].0].u.x, contacts[modes[0].0].u.y, 0.0),
            ] {
                if let Some((x, lam, res)) = self.solve_mode(contacts, modes, &start) {
                    // Converged: consistent, or not (then the next mode).
                    return Some(self.accept(contacts, touching, modes, x, &lam, res));
                }
            }
            None
        };
        let mut candidates: Vec<Vec<(usize, Mode)>> = Vec::new();
        if let Some(p) = preferred {
            if p.iter().all(|(i, _)| touching.contains(i)) && !p.is_empty() {
                // The previous step's mode usually still holds: try it before building the
                // others.
                if let Some(Some(s)) = try_mode(p) {
                    return Some(s);
                }
                candidates.push(p.to_vec());
            }
        }
        let tried = candidates.len();
        let per_contact = |i: usize| -> &'static [Mode] {
            if contacts[i].contact.mu == 0.0 {
                &[Mode::Frictionless]
            } else {
                &[Mode::Slide(1), Mode::Slide(-1), Mode::Stick]
            }
        };
        // Larger active sets first (a trapped part), then smaller ones, each set's members
        // in `touching` order.
        let k = touching.len();
        let mut sets: Vec<Vec<usize>> = Vec::new();
        for size in (1..=k).rev() {
            for mask in 0u32..(1 << k) {
                if mask.count_ones() as usize == size {
                    sets.push(
                        (0..k)
                            .filter(|b| mask & (1 << b) != 0)
                            .map(|b| touching[b])
                            .collect(),
                    );
                }
            }
        }
        for set in &sets {
            let mut combos: Vec<Vec<(usize, Mode)>> = vec![Vec::new()];
            for &i in set {
                combos = combos
                    .into_iter()
                    .flat_map(|c| {
                        per_contact(i).iter().map(move |&m| {
                            let mut c2 = c.clone();
                            c2.push((i, m));
                            c2
                        })
                    })
                    .collect();
            }
            for c in combos {
                if !candidates.contains(&c) {
                    candidates.push(c);
                }
            }
        }
        for modes in &candidates[tried..] {
            if let Some(Some(s)) = try_mode(modes) {
                return Some(s);
            }
        }
        // Every touching finger separating: the part rests, which is consistent when none
        // of them moves into it (a finger grazing a corner or leaving tangentially).
        let separating = touching.iter().all(|&i| {
            let c = &contacts[i];
            c.n().dot(&c.slip(&Twist2::ZERO)) >= -1e-8
        });
        separating.then(|| Solution {
            twist: Twist2::ZERO,
            modes: Vec::new(),
            normal_force: Vec::new(),
            forces: Vec::new(),
            residual: 0.0,
        })
    }
}

/// The pose after moving with the constant world twist `xi` for time `dt` (exact).
pub(crate) fn integrate(pose: &Pose2, xi: &Twist2, dt: f64) -> Pose2 {
    let dth = xi.omega * dt;
    if dth.abs() < 1e-12 {
        return Pose2::new(pose.x + xi.vx * dt, pose.y + xi.vy * dt, pose.theta + dth);
    }
    // Rotation about the centre of rotation c = p + (−v_y, v_x)/ω.
    let c = Vector2::new(pose.x - xi.vy / xi.omega, pose.y + xi.vx / xi.omega);
    let d = Vector2::new(pose.x, pose.y) - c;
    let (s, co) = dth.sin_cos();
    let q = c + Vector2::new(co * d.x - s * d.y, s * d.x + co * d.y);
    Pose2::new(q.x, q.y, pose.theta + dth)
}
