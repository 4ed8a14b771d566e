//! Seeded noise for simulated sensors and back ends and for Monte Carlo draws (wheel speeds,
//! encoder jitter, friction errors): reproducible from one `u64` seed for a given version of
//! the crate `rand` (its `StdRng` algorithm may change between major versions).
//!
//! Two sensor noise models: [`ReadingNoise`] (a reading with a Gaussian error of a share of
//! the reading plus a floor, e.g. a force sensor's 2 % + 0.05 N) and [`PoseNoise`] (a
//! camera's Gaussian position and orientation errors, e.g. 0.3 mm and 0.003 rad).

use crate::{Pose2, QuantityError};
use rand::rngs::StdRng;
use rand::{RngExt, SeedableRng};
use serde::{Deserialize, Serialize};

/// A reading `x` measured with an independent Gaussian error of standard deviation
/// `relative |x| + absolute` (e.g. a force sensor: 2 % of the reading + 0.05 N).
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct ReadingNoise {
    /// Standard deviation as a share of the reading (≥ 0).
    pub relative: f64,
    /// Standard deviation floor, in the reading's unit (≥ 0).
    pub absolute: f64,
}

impl ReadingNoise {
    /// No noise.
    pub const NONE: ReadingNoise = ReadingNoise {
        relative: 0.0,
        absolute: 0.0,
    };

    /// Checks both shares finite and non-negative.
    pub fn validate(&self) -> Result<Self, QuantityError> {
        non_negative("noise relative", self.relative)?;
        non_negative("noise absolute", self.absolute)?;
        Ok(*self)
    }

    /// The standard deviation for a reading `x`.
    pub fn sigma(&self, x: f64) -> f64 {
        self.relative * x.abs() + self.absolute
    }

    /// `x` plus a seeded error drawn from `noise`.
    pub fn measure(&self, x: f64, noise: &mut GaussianNoise) -> f64 {
        x + self.sigma(x) * noise.standard()
    }
}

/// A pose measured with independent Gaussian errors: `position` (m) on each coordinate and
/// `orientation` (rad) on θ (e.g. a camera: 0.3 mm and 0.003 rad).
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct PoseNoise {
    /// Standard deviation of x and of y (m, ≥ 0).
    pub position: f64,
    /// Standard deviation of θ (rad, ≥ 0).
    pub orientation: f64,
}

impl PoseNoise {
    /// No noise.
    pub const NONE: PoseNoise = PoseNoise {
        position: 0.0,
        orientation: 0.0,
    };

    /// Checks both deviations finite and non-negative.
    pub fn validate(&self) -> Result<Self, QuantityError> {
        non_negative("pose noise position", self.position)?;
        non_negative("pose noise orientation", self.orientation)?;
        Ok(*self)
    }

    /// `pose` plus seeded errors drawn from `noise`.
    pub fn measure(&self, pose: &Pose2, noise: &mut GaussianNoise) -> Pose2 {
        Pose2::new(
            pose.x + self.position * noise.standard(),
            pose.y + self.position * noise.standard(),
            pose.theta + self.orientation * noise.standard(),
        )
    }
}

fn non_negative(name: &'static str, v: f64) -> Result<f64, QuantityError> {
    let v = crate::ensure_finite(name, v)?;
    if v >= 0.0 {
        Ok(v)
    } else {
        Err(QuantityError::Negative { name, value: v })
    }
}

/// A seeded source of standard normal samples (Box–Muller on the crate `rand`'s `StdRng`).
#[derive(Debug)]
pub struct GaussianNoise {
    rng: StdRng,
    spare: Option<f64>,
}

impl GaussianNoise {
    /// A source seeded with `seed`.
    pub fn new(seed: u64) -> Self {
        Self {
            rng: StdRng::seed_from_u64(seed),
            spare: None,
        }
    }

    /// A sample of N(0, 1).
    pub fn standard(&mut self) -> f64 {
        if let Some(s) = self.spare.take() {
            return s;
        }
        // u1 in (0, 1] so that ln is finite.
        let u1 = 1.0 - self.rng.random::<f64>();
        let u2 = self.rng.random::<f64>();
        let r = (-2.0 * u1.ln()).sqrt();
        let (s, c) = (std::f64::consts::TAU * u2).sin_cos();
        self.spare = Some(r * s);
        r * c
    }

    /// A uniform sample in [lo, hi).
    pub fn uniform(&mut self, lo: f64, hi: f64) -> f64 {
        lo + (hi - lo) * self.rng.random::<f64>()
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn moments_and_reproducibility() {
        let mut a = GaussianNoise::new(7);
        let xs: Vec<f64> = (0..20_000).map(|_| a.standard()).collect();
        let mean = xs.iter().sum::<f64>() / xs.len() as f64;
        let var = xs.iter().map(|x| (x - mean).powi(2)).sum::<f64>() / xs.len() as f64;
        assert!(
            mean.abs() < 0.03 && (var - 1.0).abs() < 0.05,
            "{mean} {var}"
        );
        let mut b = GaussianNoise::new(7);
        assert_eq!(
            xs[..5],
            (0..5).map(|_| b.standard()).collect::<Vec<_>>()[..]
        );
    }

    #[test]
    fn sensor_models_scale_their_errors() {
        let force = ReadingNoise {
            relative: 0.02,
            absolute: 0.05,
        };
        assert!((force.sigma(-2.0) - 0.09).abs() < 1e-15);
        let mut g = GaussianNoise::new(3);
        let errs: Vec<f64> = (0..20_000)
            .map(|_| force.measure(2.0, &mut g) - 2.0)
            .collect();
        let sd = (errs.iter().map(|e| e * e).sum::<f64>() / errs.len() as f64).sqrt();
        assert!((sd - 0.09).abs() < 0.003, "{sd}");
        assert_eq!(ReadingNoise::NONE.measure(1.5, &mut g), 1.5);
        let cam = PoseNoise {
            position: 3e-4,
            orientation: 3e-3,
        };
        let p = Pose2::new(0.1, 0.2, 0.3);
        let m = cam.measure(&p, &mut GaussianNoise::new(1));
        assert_eq!(m, cam.measure(&p, &mut GaussianNoise::new(1)));
        assert!(m.distance(&p) < 5e-3 && m != p);
        assert!(ReadingNoise {
            relative: -0.1,
            absolute: 0.0
        }
        .validate()
        .is_err());
        assert!(PoseNoise {
            position: f64::NAN,
            orientation: 0.0
        }
        .validate()
        .is_err());
    }
}
