//! The ellipsoidal limit surface (Lee and Cutkosky 1991; Howe and Cutkosky 1996).
//!
//! In scaled units the surface is `wᵀ A w = 1` with `A` symmetric positive definite; the
//! wrench on it whose outward normal is the twist `x` is `w = A⁻¹ x / sqrt(xᵀ A⁻¹ x)`, and
//! the friction load is `−w`. `A` is fitted to another limit surface by linear least
//! squares on `wᵀ A w = 1` over its wrenches in evenly spread twist directions.

use super::{half_sphere_directions, LimitSurface, LimitSurfaceError};
use graspless_core_types::{Twist2, Wrench2};
use nalgebra::{DMatrix, DVector, Matrix3, Vector3};

/// An ellipsoidal limit surface (see the module documentation).
#[derive(Debug, Clone)]
pub struct EllipsoidLimitSurface {
    /// `A⁻¹` (scaled units).
    a_inv: Matrix3<f64>,
    scale: f64,
    limit: f64,
    max_error: f64,
}

impl EllipsoidLimitSurface {
    /// Fits the ellipsoid to `surface` on `samples²` twist directions (`samples` ≥ 3,
    /// ≤ 100) and measures its largest deviation from `surface` on those directions.
    pub fn fit(surface: &dyn LimitSurface, samples: usize) -> Result<Self, LimitSurfaceError> {
        LimitSurfaceError::count("ellipsoid fit samples", samples, 3, 100)?;
        let dirs = half_sphere_directions(samples * samples);
        let ws: Vec<Vector3<f64>> = dirs.iter().map(|d| -surface.scaled_load(d)).collect();
        if ws.iter().any(|w| !w.iter().all(|v| v.is_finite())) {
            return Err(LimitSurfaceError::Degenerate(
                "a sampled load is not finite",
            ));
        }
        let m = DMatrix::from_fn(ws.len(), 6, |r, c| {
            let w = &ws[r];
            match c {
                0 => w.x * w.x,
                1 => w.y * w.y,
                2 => w.z * w.z,
                3 => 2.0 * w.x * w.y,
                4 => 2.0 * w.x * w.z,
                _ => 2.0 * w.y * w.z,
            }
        });
        let rhs = DVector::from_element(ws.len(), 1.0);
        let coef = m
            .svd(true, true)
            .solve(&rhs, 1e-12)
            .map_err(|_| LimitSurfaceError::Degenerate("the ellipsoid fit failed"))?;
        let a = Matrix3::new(
            coef[0], coef[3], coef[4], coef[3], coef[1], coef[5], coef[4], coef[5], coef[2],
        );
        let a_inv = a
            .cholesky()
            .ok_or(LimitSurfaceError::Degenerate(
                "the fitted ellipsoid is not positive definite",
            ))?
            .inverse();
        let mut e = Self {
            a_inv,
            scale: surface.length_scale(),
            limit: surface.force_limit(),
            max_error: 0.0,
        };
        e.max_error = dirs
            .iter()
            .zip(&ws)
            .map(|(d, w)| (e.scaled_load(d) + w).norm())
            .fold(0.0, f64::max);
        Ok(e)
    }

    /// `A⁻¹` in scaled units (the ellipsoid's semi-axes are the square roots of its
    /// eigenvalues).
    pub fn inverse_matrix(&self) -> Matrix3<f64> {
        self.a_inv
    }

    /// The largest deviation from the fitted surface on the fit's directions (scaled
    /// units: a fraction of μN).
    pub fn max_error(&self) -> f64 {
        self.max_error
    }
}

impl LimitSurface for EllipsoidLimitSurface {
    fn load(&self, body_twist: &Twist2) -> Wrench2 {
        let l = self.scale;
        let w = self.scaled_load(&Vector3::new(
            body_twist.vx,
            body_twist.vy,
            body_twist.omega * l,
        )) * self.limit;
        Wrench2::new(w.x, w.y, w.z * l)
    }

    fn scaled_load(&self, x: &Vector3<f64>) -> Vector3<f64> {
        let y = self.a_inv * x;
        let q = x.dot(&y);
        if q == 0.0 {
            return Vector3::zeros();
        }
        -y / q.sqrt()
    }

    fn length_scale(&self) -> f64 {
        self.scale
    }

    fn force_limit(&self) -> f64 {
        self.limit
    }
}
