//! Small planar vector algebra shared by every module of the workspace: the scalar cross
//! product and the quarter turn. (The 3-vector cross product is nalgebra's
//! `Vector3::cross`; no local copy.)

use nalgebra::Vector2;

/// `a × b`, the z component of the 3-D cross product of `(a, 0)` and `(b, 0)`.
#[inline]
pub fn cross(a: Vector2<f64>, b: Vector2<f64>) -> f64 {
    a.x * b.y - a.y * b.x
}

/// `v` turned by +90° (counter-clockwise): `(−v_y, v_x)`; `cross(a, b) = perp(a) · b`.
#[inline]
pub fn perp(v: Vector2<f64>) -> Vector2<f64> {
    Vector2::new(-v.y, v.x)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn cross_is_perp_dot() {
        let (a, b) = (Vector2::new(0.3, -1.2), Vector2::new(2.0, 0.7));
        assert_eq!(cross(a, b), 0.3 * 0.7 + 1.2 * 2.0);
        assert!((cross(a, b) - perp(a).dot(&b)).abs() < 1e-15);
        assert_eq!(perp(Vector2::x()), Vector2::y());
    }
}
