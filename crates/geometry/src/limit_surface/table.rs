//! A limit surface sampled once on a cube map over the sphere of twist directions and
//! interpolated: the exact surface at the cost of a table look-up.
//!
//! A scaled twist direction `d = (v_x, v_y, ω L)` is sent to the cube face of its largest
//! component `k` (after `d → −d` when that component is negative: the surface is odd) with
//! face coordinates `(a, b) = (d_{k+1}, d_{k+2}) / d_k ∈ [−1, 1]²`. Each of the three faces
//! holds the scaled load on an `(N + 3)²` grid of spacing `2 / N` (one node beyond the face
//! on each side), interpolated by the tensor-product Catmull–Rom cubic: continuous with a
//! continuous gradient, third-order accurate where the surface is smooth.

use super::{half_sphere_directions, LimitSurface, LimitSurfaceError};
use graspless_core_types::{Twist2, Wrench2};
use nalgebra::Vector3;

/// Directions at which a new table's interpolation error is measured.
const ERROR_SAMPLES: usize = 1500;

/// A tabulated limit surface (see the module documentation).
#[derive(Debug, Clone)]
pub struct TabulatedLimitSurface {
    n: usize,
    scale: f64,
    limit: f64,
    nodes: Vec<[f64; 3]>,
    max_error: f64,
}

/// The axis permutation of face `k`: the face's normal axis first.
fn face_axes(k: usize) -> [usize; 3] {
    [k, (k + 1) % 3, (k + 2) % 3]
}

/// Catmull–Rom weights of the four nodes around `t ∈ [0, 1]`.
#[inline]
fn cr_weights(t: f64) -> [f64; 4] {
    let (t2, t3) = (t * t, t * t * t);
    [
        0.5 * (-t3 + 2.0 * t2 - t),
        0.5 * (3.0 * t3 - 5.0 * t2 + 2.0),
        0.5 * (-3.0 * t3 + 4.0 * t2 + t),
        0.5 * (t3 - t2),
    ]
}

impl TabulatedLimitSurface {
    /// Smallest resolution (cells per face side).
    pub const MIN_RESOLUTION: usize = 4;
    /// Largest resolution (cells per face side): `3 (N + 3)²` samples of the surface.
    pub const MAX_RESOLUTION: usize = 512;

    /// Samples `surface` on a table of `resolution` cells per face side and measures the
    /// interpolation error on 1500 directions spread over the sphere.
    pub fn new(surface: &dyn LimitSurface, resolution: usize) -> Result<Self, LimitSurfaceError> {
        LimitSurfaceError::count(
            "limit-surface table resolution",
            resolution,
            Self::MIN_RESOLUTION,
            Self::MAX_RESOLUTION,
        )?;
        let n = resolution;
        let side = n + 3;
        let h = 2.0 / n as f64;
        let mut nodes = Vec::with_capacity(3 * side * side);
        for k in 0..3 {
            let ax = face_axes(k);
            for i in 0..side {
                let a = -1.0 + (i as f64 - 1.0) * h;
                for j in 0..side {
                    let b = -1.0 + (j as f64 - 1.0) * h;
                    let mut d = Vector3::zeros();
                    d[ax[0]] = 1.0;
                    d[ax[1]] = a;
                    d[ax[2]] = b;
                    let w = surface.scaled_load(&d);
                    if !w.iter().all(|v| v.is_finite()) {
                        return Err(LimitSurfaceError::Degenerate(
                            "a sampled load is not finite",
                        ));
                    }
                    nodes.push([w.x, w.y, w.z]);
                }
            }
        }
        let mut table = Self {
            n,
            scale: surface.length_scale(),
            limit: surface.force_limit(),
            nodes,
            max_error: 0.0,
        };
        table.max_error = half_sphere_directions(ERROR_SAMPLES)
            .iter()
            .map(|d| (table.interpolate(d) - surface.scaled_load(d)).norm())
            .fold(0.0, f64::max);
        Ok(table)
    }

    /// `Σ w_k T_k`: the table of the pressure `Σ w_k p_k` when each `T_k` is the table of
    /// the pressure `p_k` (the friction integral is linear in the pressure). The tables must
    /// share resolution and length scale; the combined pressure must be positive (the
    /// caller's to ensure), and the combined friction limit finite and positive. The
    /// error bound is `Σ |w_k| μN_k ε_k / μN`.
    pub fn combine(parts: &[(f64, &TabulatedLimitSurface)]) -> Result<Self, LimitSurfaceError> {
        let (_, first) = parts
            .first()
            .ok_or(LimitSurfaceError::Combine("no table"))?;
        if parts
            .iter()
            .any(|(_, t)| t.n != first.n || t.scale != first.scale)
        {
            return Err(LimitSurfaceError::Combine(
                "the tables differ in resolution or length scale",
            ));
        }
        if parts.iter().any(|(w, _)| !w.is_finite()) {
            return Err(LimitSurfaceError::Combine("a weight is not finite"));
        }
        let mut nodes = vec![[0.0; 3]; first.nodes.len()];
        for (w, t) in parts {
            let k = w * t.limit;
            for (acc, v) in nodes.iter_mut().zip(&t.nodes) {
                for c in 0..3 {
                    acc[c] += k * v[c];
                }
            }
        }
        let mut table = Self {
            n: first.n,
            scale: first.scale,
            limit: 1.0,
            nodes,
            max_error: 0.0,
        };
        let limit = table.interpolate(&Vector3::x()).xy().norm();
        if !(limit.is_finite() && limit > 0.0) {
            return Err(LimitSurfaceError::Degenerate(
                "the combined friction limit is not finite and positive",
            ));
        }
        for v in &mut table.nodes {
            for c in v.iter_mut() {
                *c /= limit;
            }
        }
        table.limit = limit;
        table.max_error = parts
            .iter()
            .map(|(w, t)| w.abs() * t.limit * t.max_error)
            .sum::<f64>()
            / limit;
        Ok(table)
    }

    /// The largest interpolation error measured when the table was built (scaled units: a
    /// fraction of the friction limit μN), or the bound of [`Self::combine`].
    pub fn max_error(&self) -> f64 {
        self.max_error
    }

    /// Cells per face side.
    pub fn resolution(&self) -> usize {
        self.n
    }

    /// The interpolated scaled load in the direction `d` (any length; zero gives zero).
    fn interpolate(&self, d: &Vector3<f64>) -> Vector3<f64> {
        let (mut k, mut big) = (0, d.x.abs());
        if d.y.abs() > big {
            (k, big) = (1, d.y.abs());
        }
        if d.z.abs() > big {
            (k, big) = (2, d.z.abs());
        }
        if !(big > 0.0 && big.is_finite()) {
            return if big == 0.0 {
                Vector3::zeros()
            } else {
                Vector3::repeat(f64::NAN)
            };
        }
        let ax = face_axes(k);
        let sign = d[ax[0]].signum();
        let inv = 1.0 / d[ax[0]];
        let (a, b) = (d[ax[1]] * inv, d[ax[2]] * inv);
        let h = 2.0 / self.n as f64;
        let cell = |u: f64| {
            let s = (u + 1.0) / h;
            let i = (s.floor() as isize).clamp(0, self.n as isize - 1) as usize;
            (i, s - i as f64)
        };
        let ((i, ta), (j, tb)) = (cell(a), cell(b));
        let (wa, wb) = (cr_weights(ta), cr_weights(tb));
        let side = self.n + 3;
        let base = k * side * side;
        let mut out = [0.0; 3];
        for (p, wp) in wa.iter().enumerate() {
            let row = base + (i + p) * side + j;
            let mut acc = [0.0; 3];
            for (q, wq) in wb.iter().enumerate() {
                let v = &self.nodes[row + q];
                acc[0] += wq * v[0];
                acc[1] += wq * v[1];
                acc[2] += wq * v[2];
            }
            out[0] += wp * acc[0];
            out[1] += wp * acc[1];
            out[2] += wp * acc[2];
        }
        Vector3::new(out[0], out[1], out[2]) * sign
    }
}

impl LimitSurface for TabulatedLimitSurface {
    fn load(&self, body_twist: &Twist2) -> Wrench2 {
        let l = self.scale;
        let d = Vector3::new(body_twist.vx, body_twist.vy, body_twist.omega * l);
        let w = self.interpolate(&d) * self.limit;
        Wrench2::new(w.x, w.y, w.z * l)
    }

    fn scaled_load(&self, x: &Vector3<f64>) -> Vector3<f64> {
        self.interpolate(x)
    }

    fn length_scale(&self) -> f64 {
        self.scale
    }

    fn force_limit(&self) -> f64 {
        self.limit
    }
}
