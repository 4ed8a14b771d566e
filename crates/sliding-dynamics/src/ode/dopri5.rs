//! The Dormand–Prince 5(4) pair with Hairer's dense output (`DOPRI5`).

/// Coefficients of the Dormand–Prince 5(4) tableau.
mod tableau {
    pub const A21: f64 = 1.0 / 5.0;
    pub const A31: f64 = 3.0 / 40.0;
    pub const A32: f64 = 9.0 / 40.0;
    pub const A41: f64 = 44.0 / 45.0;
    pub const A42: f64 = -56.0 / 15.0;
    pub const A43: f64 = 32.0 / 9.0;
    pub const A51: f64 = 19372.0 / 6561.0;
    pub const A52: f64 = -25360.0 / 2187.0;
    pub const A53: f64 = 64448.0 / 6561.0;
    pub const A54: f64 = -212.0 / 729.0;
    pub const A61: f64 = 9017.0 / 3168.0;
    pub const A62: f64 = -355.0 / 33.0;
    pub const A63: f64 = 46732.0 / 5247.0;
    pub const A64: f64 = 49.0 / 176.0;
    pub const A65: f64 = -5103.0 / 18656.0;
    pub const A71: f64 = 35.0 / 384.0;
    pub const A73: f64 = 500.0 / 1113.0;
    pub const A74: f64 = 125.0 / 192.0;
    pub const A75: f64 = -2187.0 / 6784.0;
    pub const A76: f64 = 11.0 / 84.0;
    pub const E1: f64 = 71.0 / 57600.0;
    pub const E3: f64 = -71.0 / 16695.0;
    pub const E4: f64 = 71.0 / 1920.0;
    pub const E5: f64 = -17253.0 / 339200.0;
    pub const E6: f64 = 22.0 / 525.0;
    pub const E7: f64 = -1.0 / 40.0;
    pub const D1: f64 = -12715105075.0 / 11282082432.0;
    pub const D3: f64 = 87487479700.0 / 32700410799.0;
    pub const D4: f64 = -10690763975.0 / 1880347072.0;
    pub const D5: f64 = 701980252875.0 / 199316789632.0;
    pub const D6: f64 = -1453857185.0 / 822651844.0;
    pub const D7: f64 = 69997945.0 / 29380423.0;
}
use tableau::*;

/// The continuous extension of one accepted step: `y(τ₀ + θh)` for θ ∈ [0, 1].
#[derive(Debug, Clone)]
pub(crate) struct Dense<const N: usize> {
    r: [[f64; N]; 5],
}

impl<const N: usize> Dense<N> {
    /// The interpolated state at the fraction `theta` of the step.
    pub fn eval(&self, theta: f64) -> [f64; N] {
        let t1 = 1.0 - theta;
        let mut y = [0.0; N];
        for (i, yi) in y.iter_mut().enumerate() {
            *yi = self.r[0][i]
                + theta
                    * (self.r[1][i]
                        + t1 * (self.r[2][i] + theta * (self.r[3][i] + t1 * self.r[4][i])));
        }
        y
    }

    /// One interpolated component at the fraction `theta` of the step.
    pub fn eval_component(&self, i: usize, theta: f64) -> f64 {
        let t1 = 1.0 - theta;
        self.r[0][i]
            + theta
                * (self.r[1][i] + t1 * (self.r[2][i] + theta * (self.r[3][i] + t1 * self.r[4][i])))
    }
}

/// A Dormand–Prince integrator for `y' = f(y)` on `[f64; N]`.
pub(crate) struct Dopri5<const N: usize, F: FnMut(&[f64; N]) -> [f64; N]> {
    f: F,
    /// Number of leading components that enter the error norm.
    n_err: usize,
    /// Absolute and relative tolerance (the same for every component).
    tol: f64,
    /// Right-hand-side evaluations so far.
    pub evaluations: usize,
}

/// Result of one attempted step.
pub(crate) struct StepOutcome<const N: usize> {
    /// The fifth-order solution at the end of the step.
    pub y_new: [f64; N],
    /// `f(y_new)` (first stage of the next step).
    pub f_new: [f64; N],
    /// The scaled error norm (≤ 1 accepts the step).
    pub err: f64,
    /// The continuous extension.
    pub dense: Dense<N>,
}

#[inline]
fn axpy<const N: usize>(y: &[f64; N], h: f64, terms: &[(&[f64; N], f64)]) -> [f64; N] {
    let mut out = *y;
    for (i, o) in out.iter_mut().enumerate() {
        let mut acc = 0.0;
        for (k, c) in terms {
            acc += c * k[i];
        }
        *o += h * acc;
    }
    out
}

impl<const N: usize, F: FnMut(&[f64; N]) -> [f64; N]> Dopri5<N, F> {
    /// A new integrator.
    pub fn new(f: F, n_err: usize, tol: f64) -> Self {
        Self {
            f,
            n_err: n_err.min(N),
            tol,
            evaluations: 0,
        }
    }

    /// Evaluates the right-hand side.
    pub fn rhs(&mut self, y: &[f64; N]) -> [f64; N] {
        self.evaluations += 1;
        (self.f)(y)
    }

    /// Attempts a step of size `h` from `y` with `k1 = f(y)`; component `i` of the error
    /// is measured against `weight[i] · tol · (1 + |y_i|)` (`weight` shorter than `n_err`
    /// counts as 1).
    pub fn step(&mut self, y: &[f64; N], k1: &[f64; N], h: f64, weight: &[f64]) -> StepOutcome<N> {
        let y2 = axpy(y, h, &[(k1, A21)]);
        let k2 = self.rhs(&y2);
        let y3 = axpy(y, h, &[(k1, A31), (&k2, A32)]);
        let k3 = self.rhs(&y3);
        let y4 = axpy(y, h, &[(k1, A41), (&k2, A42), (&k3, A43)]);
        let k4 = self.rhs(&y4);
        let y5 = axpy(y, h, &[(k1, A51), (&k2, A52), (&k3, A53), (&k4, A54)]);
        let k5 = self.rhs(&y5);
        let y6 = axpy(
            y,
            h,
            &[(k1, A61), (&k2, A62), (&k3, A63), (&k4, A64), (&k5, A65)],
        );
        let k6 = self.rhs(&y6);
        let y_new = axpy(
            y,
            h,
            &[(k1, A71), (&k3, A73), (&k4, A74), (&k5, A75), (&k6, A76)],
        );
        let k7 = self.rhs(&y_new);
        let mut sum = 0.0;
        for i in 0..self.n_err {
            let e =
                h * (E1 * k1[i] + E3 * k3[i] + E4 * k4[i] + E5 * k5[i] + E6 * k6[i] + E7 * k7[i]);
            let wi = weight.get(i).copied().unwrap_or(1.0);
            let sc = wi * self.tol * (1.0 + y[i].abs().max(y_new[i].abs()));
            sum += (e / sc) * (e / sc);
        }
        let err = if self.n_err == 0 {
            0.0
        } else {
            (sum / self.n_err as f64).sqrt()
        };
        let mut r = [[0.0; N]; 5];
        for i in 0..N {
            let ydiff = y_new[i] - y[i];
            let bspl = h * k1[i] - ydiff;
            r[0][i] = y[i];
            r[1][i] = ydiff;
            r[2][i] = bspl;
            r[3][i] = ydiff - h * k7[i] - bspl;
            r[4][i] =
                h * (D1 * k1[i] + D3 * k3[i] + D4 * k4[i] + D5 * k5[i] + D6 * k6[i] + D7 * k7[i]);
        }
        StepOutcome {
            y_new,
            f_new: k7,
            err: if err.is_finite() { err } else { f64::INFINITY },
            dense: Dense { r },
        }
    }
}

/// The step-size factor after a step with scaled error `err` (order 5, safety 0.9).
pub(crate) fn step_factor(err: f64) -> f64 {
    if !err.is_finite() {
        return 0.2;
    }
    if err == 0.0 {
        return 5.0;
    }
    (0.9 * err.powf(-0.2)).clamp(0.2, 5.0)
}

#[cfg(test)]
mod tests {
    use super::*;

    /// y' = -y from 0 to 1 with fixed steps: fifth-order convergence and dense output.
    #[test]
    fn exponential_decay_converges_at_order_five() {
        let run = |n: usize| {
            let mut ode = Dopri5::new(|y: &[f64; 1]| [-y[0]], 1, 1.0);
            let mut y = [1.0];
            let h = 1.0 / n as f64;
            for _ in 0..n {
                let k1 = ode.rhs(&y);
                y = ode.step(&y, &k1, h, &[]).y_new;
            }
            (y[0] - (-1.0f64).exp()).abs()
        };
        let (e1, e2) = (run(4), run(8));
        assert!(e1 / e2 > 25.0, "ratio {}", e1 / e2);
        // Dense output: fourth order, so its mid-step error falls 32-fold per halving.
        let dense_err = |h: f64| {
            let mut ode = Dopri5::new(|y: &[f64; 1]| [-y[0]], 1, 1.0);
            let k1 = ode.rhs(&[1.0]);
            let out = ode.step(&[1.0], &k1, h, &[]);
            (out.dense.eval(0.5)[0] - (-0.5 * h).exp()).abs()
        };
        let (d1, d2) = (dense_err(0.1), dense_err(0.05));
        assert!(d1 < 1e-8 && d1 / d2 > 25.0, "dense errors {d1:e}, {d2:e}");
        let mut ode = Dopri5::new(|y: &[f64; 1]| [-y[0]], 1, 1.0);
        let k1 = ode.rhs(&[1.0]);
        let out = ode.step(&[1.0], &k1, 0.1, &[]);
        assert!((out.dense.eval_component(0, 0.5) - out.dense.eval(0.5)[0]).abs() < 1e-16);
        assert!((out.dense.eval(1.0)[0] - out.y_new[0]).abs() < 1e-15);
    }

    #[test]
    fn step_factor_is_bounded() {
        assert_eq!(step_factor(f64::NAN), 0.2);
        assert_eq!(step_factor(0.0), 5.0);
        assert!(step_factor(1.0) < 1.0);
    }
}
