//! Seeded noise for simulated sensors and back ends and for Monte Carlo draws (wheel speeds,
//! encoder jitter, friction errors): reproducible from one `u64` seed for a given version of
//! the crate `rand` (its `StdRng` algorithm may change between major versions).

use rand::rngs::StdRng;
use rand::{RngExt, SeedableRng};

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
}
