//! Gauss–Legendre rules on [0, 1] and the fan quadrature over a convex region.
//!
//! A convex region bounded by pieces γ(z) is the union of the "fans" `c + s (γ(z) − c)`,
//! `s ∈ [0, 1]`, from any centre `c` (signed when `c` is outside). With this collapsed
//! (Duffy) map, `dA = s (d × γ'(z)) ds dz`, `d = γ(z) − c`: the same transformation as
//! eqs. (A.9)–(A.14) of appendix A, but with the apex at a chosen point. Putting the apex at
//! the instantaneous centre of rotation makes the friction direction field depend on `z`
//! only, which removes the discontinuity that slows plain Gauss rules (see `support`).

use std::sync::OnceLock;

/// A Gauss–Legendre rule on [0, 1]: nodes and weights (weights sum to 1).
#[derive(Debug, Clone)]
pub struct GaussRule {
    /// Nodes in (0, 1).
    pub nodes: Vec<f64>,
    /// Weights, summing to 1.
    pub weights: Vec<f64>,
}

impl GaussRule {
    /// The `n`-point rule, exact for polynomials of degree `2n − 1`.
    pub fn new(n: usize) -> Self {
        let n = n.max(1);
        let mut nodes = vec![0.0; n];
        let mut weights = vec![0.0; n];
        for i in 0..n {
            // Initial guess (Tricomi) and Newton on P_n.
            let mut x = (std::f64::consts::PI * (i as f64 + 0.75) / (n as f64 + 0.5)).cos();
            let mut dp = 1.0;
            for _ in 0..100 {
                let (mut p0, mut p1) = (1.0, x);
                for k in 2..=n {
                    let p2 = ((2 * k - 1) as f64 * x * p1 - (k - 1) as f64 * p0) / k as f64;
                    p0 = p1;
                    p1 = p2;
                }
                let pn = if n == 1 { x } else { p1 };
                let pnm1 = if n == 1 { 1.0 } else { p0 };
                dp = n as f64 * (x * pn - pnm1) / (x * x - 1.0);
                let dx = pn / dp;
                x -= dx;
                if dx.abs() < 1e-16 {
                    break;
                }
            }
            nodes[i] = 0.5 * (1.0 - x);
            weights[i] = 1.0 / ((1.0 - x * x) * dp * dp); // 2/((1-x²)P'²) halved for [0,1]
        }
        Self { nodes, weights }
    }

    /// Integrates `f` over `[a, b]`.
    pub fn integrate(&self, a: f64, b: f64, mut f: impl FnMut(f64) -> f64) -> f64 {
        let h = b - a;
        self.nodes
            .iter()
            .zip(&self.weights)
            .map(|(x, w)| w * f(a + h * x))
            .sum::<f64>()
            * h
    }
}

macro_rules! cached_rule {
    ($name:ident, $n:expr) => {
        /// A cached Gauss–Legendre rule.
        pub fn $name() -> &'static GaussRule {
            static R: OnceLock<GaussRule> = OnceLock::new();
            R.get_or_init(|| GaussRule::new($n))
        }
    };
}

cached_rule!(gauss4, 4);
cached_rule!(gauss6, 6);
cached_rule!(gauss8, 8);
cached_rule!(gauss12, 12);
cached_rule!(gauss16, 16);

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn exact_for_polynomials() {
        for n in [1, 2, 4, 8, 16] {
            let r = GaussRule::new(n);
            assert!((r.weights.iter().sum::<f64>() - 1.0).abs() < 1e-14);
            let deg = 2 * n - 1;
            let v = r.integrate(0.0, 2.0, |x| x.powi(deg as i32));
            let exact = 2f64.powi(deg as i32 + 1) / (deg as f64 + 1.0);
            assert!((v - exact).abs() < 1e-12 * exact, "n={n}");
        }
    }
}
