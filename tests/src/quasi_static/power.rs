//! The support's friction power over the cell cloud, and the solve of one contact mode.
//!
//! Scaled variables (`L` the outline's radius): twists `ξ = (v_x, v_y, ω L)` in the body
//! frame, wrenches `(f_x, f_y, τ / L)`, positions `q = p / L`, so that `ξ · w` is a power.
//! A cell of weight `m` at `q` moving at `v = (ξ₀ − ξ₂ q_y, ξ₁ + ξ₂ q_x)`, with second
//! moment `σ²` per unit area and axis about `q` (`h²/12` for a square of side h),
//! dissipates `m √(|v|² + c ξ₂²)` per unit μg with `c = σ² / L²`: the mean of |v| over the
//! cell to second order in its size (the midpoint rule alone misses the cell's own spin
//! term), and smooth where the centre of rotation crosses the cell.
//! `P(ξ) = Σ m √(…)` is convex and homogeneous of degree 1; its gradient is the friction
//! wrench with the sign flipped (per unit μg).
//!
//! A mode gives `k` velocity rows `V ξ = b` and `k` force generators `G` (the wrench of a
//! unit multiplier of each contact force): quasi-static balance is `∇P(ξ) = G λ`. When
//! `G = Vᵀ` (frictionless or sticking contacts) the mode's twist minimises `P` on the affine
//! set `V ξ = b` (damped Newton on the analytic Hessian); a single sliding contact is the
//! minimum of `P` on `gᵀ ξ = 1`, scaled to its velocity row; two rows with a sliding
//! contact are a root on the line `V ξ = b` (Newton, then a scan of the whole line).

use nalgebra::{Matrix3, Vector3};

type V3 = Vector3<f64>;

/// The cloud, scaled (see the module docs).
#[derive(Debug, Clone)]
pub(crate) struct Power {
    qx: Vec<f64>,
    qy: Vec<f64>,
    m: Vec<f64>,
    c: Vec<f64>,
    total: f64,
}

impl Power {
    /// Cells at body-frame points `p` with weights `m` and spreads `σ²`, scaled by `l`.
    pub fn new(points: &[(f64, f64)], weights: &[f64], spreads: &[f64], l: f64) -> Self {
        Self {
            qx: points.iter().map(|p| p.0 / l).collect(),
            qy: points.iter().map(|p| p.1 / l).collect(),
            m: weights.to_vec(),
            c: spreads.iter().map(|a| a / (l * l)).collect(),
            total: weights.iter().sum(),
        }
    }

    /// Total weight (kg for a weight-proportional pressure).
    pub fn total(&self) -> f64 {
        self.total
    }

    /// `P`, `∇P`, and the Hessian when asked.
    pub fn eval(&self, xi: &V3, hessian: bool) -> (f64, V3, Matrix3<f64>) {
        let (mut p, mut g) = (0.0, [0.0; 3]);
        let mut h = [0.0; 6]; // xx, xy, xw, yy, yw, ww
        for i in 0..self.m.len() {
            let (qx, qy, m, c) = (self.qx[i], self.qy[i], self.m[i], self.c[i]);
            let vx = xi.x - xi.z * qy;
            let vy = xi.y + xi.z * qx;
            let s2 = vx * vx + vy * vy + c * xi.z * xi.z;
            if s2 <= 0.0 {
                continue;
            }
            let s = s2.sqrt();
            p += m * s;
            let gw = -qy * vx + qx * vy + c * xi.z;
            let ms = m / s;
            g[0] += ms * vx;
            g[1] += ms * vy;
            g[2] += ms * gw;
            if hessian {
                // m (BᵀB / s − (Bᵀe)(Bᵀe)ᵀ / s³).
                let ms3 = ms / s2;
                h[0] += ms - ms3 * vx * vx;
                h[1] -= ms3 * vx * vy;
                h[2] += -ms * qy - ms3 * vx * gw;
                h[3] += ms - ms3 * vy * vy;
                h[4] += ms * qx - ms3 * vy * gw;
                h[5] += ms * (qx * qx + qy * qy + c) - ms3 * gw * gw;
            }
        }
        let hm = Matrix3::new(h[0], h[1], h[2], h[1], h[3], h[4], h[2], h[4], h[5]);
        (p, V3::new(g[0], g[1], g[2]), hm)
    }
}

/// One mode's equations: rows `V ξ = b`, generators `G`.
#[derive(Debug, Clone, Default)]
pub(crate) struct System {
    pub rows: Vec<V3>,
    pub rhs: Vec<f64>,
    pub gens: Vec<V3>,
}

/// A mode's solution.
#[derive(Debug, Clone)]
pub(crate) struct Solved {
    /// Scaled body twist.
    pub xi: V3,
    /// Multipliers (per unit μg, kg), one per generator.
    pub lambda: Vec<f64>,
    /// For four generators (two sticking contacts), the null direction of `G`: every
    /// `λ + t z` balances too (statically indeterminate).
    pub null: Option<Vec<f64>>,
    /// `P(ξ)`.
    pub power: f64,
}

const NEWTON_MAX: usize = 60;

impl System {
    fn symmetric(&self) -> bool {
        self.rows == self.gens
    }

    /// Solves the mode from the warm start `guess` (scaled body twist).
    pub fn solve(&self, power: &Power, guess: &V3) -> Option<Solved> {
        let k = self.rows.len();
        let tiny = 1e-14;
        if k == 0 || self.rhs.iter().all(|b| b.abs() < tiny) {
            // Nothing to push: the part rests and no contact carries force.
            return Some(Solved {
                xi: V3::zeros(),
                lambda: vec![0.0; self.gens.len()],
                null: None,
                power: 0.0,
            });
        }
        let xi = match k {
            1 | 2 if self.symmetric() => minimise(power, &self.rows, &self.rhs, guess)?,
            1 => {
                // ∇P ∥ g: the minimum of P on gᵀξ = 1, scaled onto the velocity row.
                let unit = minimise(power, &self.gens, &[1.0], guess)?;
                let along = self.rows[0].dot(&unit);
                let alpha = self.rhs[0] / along;
                if !(alpha.is_finite() && alpha > 0.0) {
                    return None;
                }
                unit * alpha
            }
            2 => root_on_line(power, self, guess)?,
            3 => {
                let v = Matrix3::from_rows(&[
                    self.rows[0].transpose(),
                    self.rows[1].transpose(),
                    self.rows[2].transpose(),
                ]);
                v.lu()
                    .solve(&V3::new(self.rhs[0], self.rhs[1], self.rhs[2]))?
            }
            _ => {
                // Over-determined rows (two sticking contacts): consistent only for a rigid
                // motion; least squares, then checked.
                let vt = nalgebra::DMatrix::from_fn(k, 3, |r, c| self.rows[r][c]);
                let b = nalgebra::DVector::from_column_slice(&self.rhs);
                let x = (vt.transpose() * &vt).lu().solve(&(vt.transpose() * &b))?;
                let xi = V3::new(x[0], x[1], x[2]);
                let res = (&vt * nalgebra::DVector::from_column_slice(xi.as_slice()) - b).norm();
                if res > 1e-9 * (1.0 + xi.norm()) {
                    return None;
                }
                xi
            }
        };
        let (p, grad, _) = power.eval(&xi, false);
        let (lambda, null) = multipliers(&self.gens, &grad)?;
        // Balance must hold (it does by construction except for a failed solve).
        let back: V3 = self
            .gens
            .iter()
            .zip(&lambda)
            .map(|(g, l)| g * *l)
            .fold(V3::zeros(), |a, b| a + b);
        if (back - grad).norm() > 1e-8 * power.total() {
            return None;
        }
        Some(Solved {
            xi,
            lambda,
            null,
            power: p,
        })
    }
}

/// `λ` with `G λ = ∇P` (least squares for k ≤ 3; minimum norm and the null direction for 4).
fn multipliers(gens: &[V3], grad: &V3) -> Option<(Vec<f64>, Option<Vec<f64>>)> {
    let k = gens.len();
    let g = nalgebra::DMatrix::from_fn(3, k, |r, c| gens[c][r]);
    let rhs = nalgebra::DVector::from_column_slice(grad.as_slice());
    if k <= 3 {
        let gtg = g.transpose() * &g;
        let l = gtg.lu().solve(&(g.transpose() * rhs))?;
        return Some((l.iter().copied().collect(), None));
    }
    let ggt = &g * g.transpose();
    let y = ggt.lu().solve(&rhs)?;
    let l = g.transpose() * y;
    Some((l.iter().copied().collect(), Some(null_of_rows(&g))))
}

/// A unit vector orthogonal to the rows of a 3×4 matrix (signed 3×3 minors).
fn null_of_rows(m: &nalgebra::DMatrix<f64>) -> Vec<f64> {
    let minor = |skip: usize| {
        let cols: Vec<usize> = (0..4).filter(|&c| c != skip).collect();
        Matrix3::from_fn(|r, c| m[(r, cols[c])]).determinant()
    };
    let z: Vec<f64> = (0..4)
        .map(|j| if j % 2 == 0 { minor(j) } else { -minor(j) })
        .collect();
    let n = z.iter().map(|v| v * v).sum::<f64>().sqrt();
    z.iter().map(|v| v / n).collect()
}

/// An orthonormal basis of the rows' span and of its complement, and the minimum-norm `ξ₀`
/// with `V ξ₀ = b`.
fn affine(rows: &[V3], rhs: &[f64]) -> Option<(V3, Vec<V3>)> {
    let mut q: Vec<V3> = Vec::new();
    for r in rows {
        let mut v = *r;
        for b in &q {
            v -= b * b.dot(&v);
        }
        let n = v.norm();
        if n < 1e-12 * r.norm().max(1e-300) {
            return None;
        }
        q.push(v / n);
    }
    let k = rows.len();
    let vm = nalgebra::DMatrix::from_fn(k, 3, |r, c| rows[r][c]);
    let b = nalgebra::DVector::from_column_slice(rhs);
    let y = (&vm * vm.transpose()).lu().solve(&b)?;
    let x0 = vm.transpose() * y;
    let xi0 = V3::new(x0[0], x0[1], x0[2]);
    let null = match k {
        1 => {
            let a = q[0];
            let e = [V3::x(), V3::y(), V3::z()]
                .into_iter()
                .min_by(|u, v| a.dot(u).abs().total_cmp(&a.dot(v).abs()))
                .unwrap();
            let n1 = (e - a * a.dot(&e)).normalize();
            vec![n1, a.cross(&n1)]
        }
        2 => vec![q[0].cross(&q[1]).normalize()],
        _ => Vec::new(),
    };
    Some((xi0, null))
}

/// The minimum of `P` on `V ξ = b` (k = 1 or 2): damped Newton in the null-space
/// coordinates, Armijo backtracking on `P`.
fn minimise(power: &Power, rows: &[V3], rhs: &[f64], guess: &V3) -> Option<V3> {
    let (xi0, null) = affine(rows, rhs)?;
    let m = null.len();
    let at = |z: &[f64]| {
        let mut x = xi0;
        for (j, n) in null.iter().enumerate() {
            x += n * z[j];
        }
        x
    };
    let mut z: Vec<f64> = null.iter().map(|n| n.dot(&(guess - xi0))).collect();
    let tol = 1e-13 * power.total();
    let (mut f, mut g3, mut h3) = power.eval(&at(&z), true);
    for _ in 0..NEWTON_MAX {
        let g: Vec<f64> = null.iter().map(|n| n.dot(&g3)).collect();
        let gn = g.iter().map(|v| v * v).sum::<f64>().sqrt();
        if gn <= tol {
            return Some(at(&z));
        }
        let hz = nalgebra::DMatrix::from_fn(m, m, |r, c| null[r].dot(&(h3 * null[c])));
        let step = match hz
            .clone()
            .cholesky()
            .map(|ch| ch.solve(&nalgebra::DVector::from_column_slice(&g)))
        {
            Some(s) => s.iter().map(|v| -v).collect::<Vec<f64>>(),
            None => g.iter().map(|v| -v / power.total()).collect(),
        };
        let slope: f64 = g.iter().zip(&step).map(|(a, b)| a * b).sum();
        let mut t = 1.0;
        let mut accepted = false;
        for _ in 0..60 {
            let zt: Vec<f64> = z.iter().zip(&step).map(|(a, b)| a + t * b).collect();
            let (ft, gt, ht) = power.eval(&at(&zt), true);
            if ft <= f + 1e-4 * t * slope || (ft - f).abs() <= 1e-15 * f.abs() {
                z = zt;
                (f, g3, h3) = (ft, gt, ht);
                accepted = true;
                break;
            }
            t *= 0.5;
        }
        if !accepted {
            // No decrease left at rounding level: converged as far as it can.
            let g: Vec<f64> = null.iter().map(|n| n.dot(&g3)).collect();
            let gn = g.iter().map(|v| v * v).sum::<f64>().sqrt();
            return (gn <= 1e-9 * power.total()).then(|| at(&z));
        }
    }
    // The iteration budget spent on steps that no longer change `P` (rounding level near
    // the minimum): converged if the gradient is as small as the no-decrease exit takes.
    let g: Vec<f64> = null.iter().map(|n| n.dot(&g3)).collect();
    let gn = g.iter().map(|v| v * v).sum::<f64>().sqrt();
    (gn <= 1e-9 * power.total()).then(|| at(&z))
}

/// Two rows with a generator that is not a row (a sliding contact): the root of
/// `n_G · ∇P(ξ₀ + z n_V)` on the line `V ξ = b` (`n_G ⟂ G`) nearest to the guess — Newton
/// from the guess, else every root of a scan of the whole line (`z = tan u`).
fn root_on_line(power: &Power, sys: &System, guess: &V3) -> Option<V3> {
    let (xi0, null) = affine(&sys.rows, &sys.rhs)?;
    let nv = null[0];
    let ng = sys.gens[0].cross(&sys.gens[1]).normalize();
    let r = |z: f64| {
        let (_, g, h) = power.eval(&(xi0 + nv * z), true);
        (ng.dot(&g), ng.dot(&(h * nv)))
    };
    let tol = 1e-13 * power.total();
    let z0 = nv.dot(&(guess - xi0));
    let mut z = z0;
    for _ in 0..NEWTON_MAX {
        let (f, df) = r(z);
        if f.abs() <= tol {
            return Some(xi0 + nv * z);
        }
        if df.abs() < 1e-300 {
            break;
        }
        let step = (-f / df).clamp(-1.0 - z.abs(), 1.0 + z.abs());
        z += step;
    }
    // Scan u ∈ (−π/2, π/2) for sign changes, bisect each, take the root nearest z₀.
    let n = 96;
    let zs: Vec<f64> = (1..n)
        .map(|i| (std::f64::consts::PI * (i as f64 / n as f64 - 0.5)).tan())
        .collect();
    let fs: Vec<f64> = zs.iter().map(|&z| r(z).0).collect();
    let mut best: Option<f64> = None;
    for i in 0..zs.len() - 1 {
        if fs[i] == 0.0 || fs[i].signum() != fs[i + 1].signum() {
            let (mut a, mut b, fa) = (zs[i], zs[i + 1], fs[i]);
            for _ in 0..200 {
                let mid = 0.5 * (a + b);
                let fm = r(mid).0;
                if fm.signum() == fa.signum() {
                    a = mid;
                } else {
                    b = mid;
                }
                if (b - a).abs() <= 1e-14 * (1.0 + mid.abs()) {
                    break;
                }
            }
            let root = 0.5 * (a + b);
            if r(root).0.abs() <= 1e-9 * power.total()
                && best.is_none_or(|bz| (root - z0).abs() < (bz - z0).abs())
            {
                best = Some(root);
            }
        }
    }
    best.map(|z| xi0 + nv * z)
}
