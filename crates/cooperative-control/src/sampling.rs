//! Sampled (zero-order-hold) stability of a design: the default control rate, the check that
//! refuses a rate too low, and the lowest stable rate.
//!
//! The thesis simulates in continuous time. A digital loop measures the state every
//! h = 1/rate seconds and holds the generalized force until the next tick. With the friction
//! cancelled, each law leaves the error dynamics `ë = −K_p e − K_d ė` (see
//! [`crate::law::DesignedLaw::error_gains`]); with the acceleration held over a tick the error
//! map is exactly
//!
//! ```text
//! e⁺ = (I − h²/2 K_p) e + (h I − h²/2 K_d) ė,   ė⁺ = −h K_p e + (I − h K_d) ė,
//! ```
//!
//! and the sampled loop is stable when this 6 × 6 map's spectral radius is below 1. The H∞ gains
//! are stiff: with R_c = γ² I the auxiliary gain is γ⁻² times P's lower rows, so at γ = 0.05 the
//! fastest pole is near −4500 s⁻¹ and a 1 kHz loop diverges.

use crate::error::ControlError;
use crate::riccati;
use nalgebra::{DMatrix, Matrix3};

/// Lowest default control rate (Hz).
pub const MIN_DEFAULT_RATE: f64 = 1000.0;
/// The default rate keeps `h |λ_max| ≤` this.
pub const DEFAULT_POLE_STEP: f64 = 0.5;

/// Spectral radius of the sampled error map at `rate` (Hz).
pub fn sampled_spectral_radius(
    kp: &Matrix3<f64>,
    kd: &Matrix3<f64>,
    rate: f64,
) -> Result<f64, ControlError> {
    let h = 1.0 / rate;
    let phi = DMatrix::from_fn(6, 6, |i, j| {
        let eye = f64::from(u8::from(i % 3 == j % 3));
        let (r, c) = (i % 3, j % 3);
        match (i < 3, j < 3) {
            (true, true) => eye - 0.5 * h * h * kp[(r, c)],
            (true, false) => h * eye - 0.5 * h * h * kd[(r, c)],
            (false, true) => -h * kp[(r, c)],
            (false, false) => eye - h * kd[(r, c)],
        }
    });
    let ev = riccati::eigenvalues(&phi)?;
    Ok(ev.iter().map(|e| e[0].hypot(e[1])).fold(0.0, f64::max))
}

/// The fastest pole |λ|max (1/s) of the continuous error dynamics.
pub fn fastest_pole(kp: &Matrix3<f64>, kd: &Matrix3<f64>) -> Result<f64, ControlError> {
    let a = DMatrix::from_fn(6, 6, |i, j| match (i < 3, j < 3) {
        (true, true) => 0.0,
        (true, false) => f64::from(u8::from(j - 3 == i)),
        (false, true) => -kp[(i - 3, j)],
        (false, false) => -kd[(i - 3, j - 3)],
    });
    let ev = riccati::eigenvalues(&a)?;
    Ok(ev.iter().map(|e| e[0].hypot(e[1])).fold(0.0, f64::max))
}

/// The lowest rate (Hz, to 0.1 %) at which the sampled loop is stable.
pub fn lowest_stable_rate(kp: &Matrix3<f64>, kd: &Matrix3<f64>) -> Result<f64, ControlError> {
    let stable = |r: f64| sampled_spectral_radius(kp, kd, r).map(|s| s < 1.0);
    let mut hi = 1e-3;
    while !stable(hi)? {
        hi *= 2.0;
        if hi > 1e9 {
            return Err(ControlError::setting(
                "gains",
                "no sampling rate below 1 GHz holds the design",
            ));
        }
    }
    let mut lo = hi / 2.0;
    if stable(lo)? {
        return Ok(lo);
    }
    while hi - lo > 1e-3 * hi {
        let mid = 0.5 * (lo + hi);
        if stable(mid)? {
            hi = mid;
        } else {
            lo = mid;
        }
    }
    Ok(hi)
}

/// The default rate: the smallest of 1, 2, 5 × 10ᵏ Hz at or above both
/// [`MIN_DEFAULT_RATE`] and `|λ_max| / DEFAULT_POLE_STEP`, and stable.
pub fn default_rate(kp: &Matrix3<f64>, kd: &Matrix3<f64>) -> Result<f64, ControlError> {
    let need = MIN_DEFAULT_RATE.max(fastest_pole(kp, kd)? / DEFAULT_POLE_STEP);
    let mut decade = 10f64.powi(need.log10().floor() as i32);
    loop {
        for m in [1.0, 2.0, 5.0] {
            let r = m * decade;
            if r >= need * (1.0 - 1e-12) && sampled_spectral_radius(kp, kd, r)? < 1.0 {
                return Ok(r);
            }
        }
        decade *= 10.0;
        if decade > 1e9 {
            return Err(ControlError::setting(
                "gains",
                "no sampling rate below 1 GHz holds the design",
            ));
        }
    }
}

/// `Ok(spectral radius)` if the rate holds the design, else [`ControlError::RateTooLow`].
pub fn check_rate(kp: &Matrix3<f64>, kd: &Matrix3<f64>, rate: f64) -> Result<f64, ControlError> {
    if !(rate.is_finite() && rate > 0.0) {
        return Err(ControlError::setting(
            "rate",
            format!("must be finite and positive, got {rate}"),
        ));
    }
    let rho = sampled_spectral_radius(kp, kd, rate)?;
    if rho < 1.0 {
        Ok(rho)
    } else {
        Err(ControlError::RateTooLow {
            rate,
            spectral_radius: rho,
            lowest_stable_rate: lowest_stable_rate(kp, kd)?,
        })
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn scalar_pd_boundary() {
        // Nearly pure damping k_d: the velocity map 1 − h k_d crosses −1 at h ≈ 2/k_d.
        let kp = Matrix3::identity() * 1e-3;
        let kd = Matrix3::identity() * 100.0;
        let r = lowest_stable_rate(&kp, &kd).unwrap();
        assert!((r - 50.0).abs() < 0.2, "{r}");
        assert!(matches!(
            check_rate(&kp, &kd, 40.0),
            Err(ControlError::RateTooLow { .. })
        ));
        assert!(check_rate(&kp, &kd, 60.0).is_ok());
    }
}
