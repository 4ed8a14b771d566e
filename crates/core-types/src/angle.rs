//! Angle helpers: wrapping and directed sweeps (radians, CCW positive).

use std::f64::consts::{PI, TAU};

/// Wraps an angle to the half-open interval (-π, π].
///
/// Non-finite input is returned unchanged (NaN stays NaN).
pub fn wrap_pi(a: f64) -> f64 {
    if !a.is_finite() {
        return a;
    }
    let mut r = a.rem_euclid(TAU); // [0, 2π)
    if r > PI {
        r -= TAU;
    }
    r
}

/// Wraps an angle to [0, 2π).
pub fn wrap_two_pi(a: f64) -> f64 {
    if !a.is_finite() {
        return a;
    }
    let r = a.rem_euclid(TAU);
    // rem_euclid can round up to exactly TAU for tiny negative input.
    if r >= TAU {
        0.0
    } else {
        r
    }
}

/// The counter-clockwise turn in [0, 2π) that carries angle `from` to angle `to`.
pub fn ccw_sweep(from: f64, to: f64) -> f64 {
    wrap_two_pi(to - from)
}

/// The clockwise turn (as a non-negative magnitude) in [0, 2π) that carries `from` to `to`.
pub fn cw_sweep(from: f64, to: f64) -> f64 {
    wrap_two_pi(from - to)
}

/// The signed shortest difference `to - from`, wrapped to (-π, π].
pub fn shortest_diff(from: f64, to: f64) -> f64 {
    wrap_pi(to - from)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn wrap_pi_range_and_boundaries() {
        assert_eq!(wrap_pi(PI), PI);
        assert!((wrap_pi(-PI) - PI).abs() < 1e-15);
        assert!((wrap_pi(3.0 * PI / 2.0) + PI / 2.0).abs() < 1e-15);
        assert_eq!(wrap_pi(0.0), 0.0);
        for k in -50..50 {
            let a = 0.3 + k as f64 * 0.77;
            let w = wrap_pi(a);
            assert!(w > -PI && w <= PI);
            assert!(((a - w) / TAU - ((a - w) / TAU).round()).abs() < 1e-9);
        }
    }

    #[test]
    fn sweeps_are_complementary() {
        let (a, b) = (0.4, 2.0);
        assert!((ccw_sweep(a, b) - 1.6).abs() < 1e-15);
        assert!((cw_sweep(a, b) - (TAU - 1.6)).abs() < 1e-12);
        assert_eq!(ccw_sweep(1.0, 1.0), 0.0);
        assert!(wrap_two_pi(-1e-300) < TAU);
    }
}
