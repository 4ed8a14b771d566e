//! The second platform's two tilt actuators: their limits (angle, rate, acceleration) and
//! the one profile step both the stage-3 loop (its truth and its prediction) and the
//! hardware agents' tilt platform simulator use.
//!
//! Per axis and tick `h` (acceleration limit `a`, rate limit `r`): the new rate `w` is the
//! fastest towards the set-point within `[v − a h, v + a h] ∩ [−r, r]` (v the current rate)
//! such that a tick at `w` followed by braking by `a h` a tick still stops on the set-point
//! (found by bisection: the travel is monotone in `w`); the axis then moves by `w h`. The
//! angle is piecewise linear in time (constant rate over a tick), its rate piecewise
//! constant: a rest-to-rest profile that brakes in time.

use crate::error::{positive, TransferError};
use graspless_geometry::support::Tilt;
use serde::{Deserialize, Serialize};

/// The largest tilt the platform model accepts (rad, 10°): the small-angle model of
/// geometry's `support::platform` and its neglected terms are stated up to here.
pub const MAX_TILT: f64 = 0.175;
/// The largest tilt rate accepted (rad/s): the rotating-frame terms of the platform's motion
/// grow with it (modelled in the truth, neglected by the controller's point-mass model; see
/// geometry's `support::platform`).
pub const MAX_TILT_RATE: f64 = 0.5;
/// The largest tilt acceleration accepted (rad/s²): the platform's angular acceleration
/// loads each cell by its lever (the Euler term of geometry's `support::platform`, in the
/// truth; the controller's model neglects it); at this ceiling a point 0.1 m from the axis is
/// pushed by 1 m/s², about the friction deceleration of μ = 0.1.
pub const MAX_TILT_ACCEL: f64 = 10.0;

/// A part in 10⁹ taken off the rate and acceleration limits, so that the rate and the
/// acceleration measured back from the angles never exceed the limits by a rounding.
const MARGIN: f64 = 1.0 - 1e-9;

/// The second platform's actuators: angle, rate and acceleration limits (task key
/// `platform2`), the same for both axes.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct TiltLimits {
    /// Largest |α| and |β| (rad, in (0, [`MAX_TILT`]]; default 5° = 0.0873).
    pub max_tilt: f64,
    /// Largest rate of each angle (rad/s, in (0, [`MAX_TILT_RATE`]]; default 0.2).
    pub max_tilt_rate: f64,
    /// Largest acceleration of each angle (rad/s², in (0, [`MAX_TILT_ACCEL`]]; default 10, a
    /// servo-driven platform; at 2 rad/s² the rate limit takes 0.1 s to reach and the share
    /// of the example task's runs within 1 mm and 0.01 rad falls from 100 % to 99.4 %, 1000
    /// runs, with the guidance's hedge; 94.6 % without it): a real actuator cannot jump its
    /// rate.
    #[serde(default = "default_max_tilt_accel")]
    pub max_tilt_accel: f64,
}

fn default_max_tilt_accel() -> f64 {
    TiltLimits::default().max_tilt_accel
}

impl Default for TiltLimits {
    fn default() -> Self {
        Self {
            max_tilt: 0.0873,
            max_tilt_rate: 0.2,
            max_tilt_accel: 10.0,
        }
    }
}

impl TiltLimits {
    /// Checks the three limits.
    pub fn validate(&self) -> Result<Self, TransferError> {
        for (key, value, max, why) in [
            (
                "platform2.max_tilt",
                self.max_tilt,
                MAX_TILT,
                "rad (the small-angle model)",
            ),
            (
                "platform2.max_tilt_rate",
                self.max_tilt_rate,
                MAX_TILT_RATE,
                "rad/s (the platform-motion terms)",
            ),
            (
                "platform2.max_tilt_accel",
                self.max_tilt_accel,
                MAX_TILT_ACCEL,
                "rad/s² (the platform-motion terms)",
            ),
        ] {
            positive(key, value)?;
            if value > max {
                return Err(TransferError::setting(
                    key,
                    format!("must be at most {max} {why}"),
                ));
            }
        }
        Ok(*self)
    }

    /// The time a rest-to-rest move of `delta` rad takes (s): the trapezoid's
    /// `Δ/r + r/a`, or the triangle's `2 √(Δ/a)` for a short move (`Δ ≤ r²/a`).
    pub fn move_time(&self, delta: f64) -> f64 {
        let (r, a, d) = (self.max_tilt_rate, self.max_tilt_accel, delta.abs());
        if d > r * r / a {
            d / r + r / a
        } else {
            2.0 * (d / a).sqrt()
        }
    }
}

/// One actuator: its angle (rad) and rate (rad/s).
#[derive(Debug, Clone, Copy, PartialEq, Default, Serialize, Deserialize)]
pub struct Actuator {
    /// The angle (rad).
    pub angle: f64,
    /// Its rate (rad/s).
    pub rate: f64,
}

impl Actuator {
    /// One tick `h` towards `target`: the fastest new rate (within a tick's acceleration of
    /// the current one and the rate limit) from which braking by `a h` a tick still stops
    /// on the target; the hardest braking if none does (only after the set-point moved).
    /// The angle limit is held whatever the target.
    pub fn step(&mut self, target: f64, limits: &TiltLimits, h: f64) {
        let (a, r) = (
            limits.max_tilt_accel * MARGIN,
            limits.max_tilt_rate * MARGIN,
        );
        let e = target - self.angle;
        let s = if e != 0.0 {
            e.signum()
        } else {
            -self.rate.signum()
        };
        let (e, v) = (s * e, s * self.rate);
        // Travel of a tick at rate w, then braking by a h a tick to rest.
        let travel = |w: f64| {
            if w <= 0.0 {
                return w * h;
            }
            let n = floor_positive(w / (a * h));
            h * w + h * (n * w - a * h * n * (n + 1.0) / 2.0)
        };
        let lo = (v - a * h).max(-r);
        let hi = (v + a * h).min(r);
        let w = if travel(hi) <= e {
            hi
        } else if travel(lo) > e {
            lo
        } else if e == 0.0 && v == 0.0 && lo == -hi {
            // At rest on the target: the bisection below would give exactly 0 (its first
            // midpoint is 0, travel(0) = 0 ≤ e, and every positive rate overshoots).
            0.0
        } else {
            // travel is continuous, increasing and linear between its breakpoints
            // w_k = k a h (where it is a h² k (k + 1) / 2; w h below 0): solve travel(w) = e
            // on its piece, then step down by ulps while rounding leaves travel(w) above e
            // (the bisection of [lo, hi] it replaces converges to the same rate within 1e-15).
            let ah2 = a * h * h;
            let guess = if e <= 0.0 {
                e / h
            } else {
                let mut n = floor_positive(((8.0 * e / ah2 + 1.0).sqrt() - 1.0) / 2.0);
                for _ in 0..4 {
                    if ah2 * (n + 1.0) * (n + 2.0) / 2.0 <= e {
                        n += 1.0;
                    }
                    if n > 0.0 && ah2 * n * (n + 1.0) / 2.0 > e {
                        n -= 1.0;
                    }
                }
                (e + ah2 * n * (n + 1.0) / 2.0) / (h * (n + 1.0))
            };
            let mut x = guess.clamp(lo, hi);
            for _ in 0..4 {
                if x > lo && travel(x) > e {
                    x = next_down(x);
                } else {
                    break;
                }
            }
            x
        };
        self.rate = s * w;
        let next = self.angle + self.rate * h;
        // The angle limit is held whatever the set-points did (never bites for set-points
        // within the limit: braking for the nearer set-point stops short of the limit).
        if next.abs() > limits.max_tilt {
            let held = next.clamp(-limits.max_tilt, limits.max_tilt);
            self.rate = (held - self.angle) / h;
            self.angle = held;
        } else {
            self.angle = next;
        }
        if (target - self.angle).abs() < 1e-15 && self.rate.abs() <= a * h {
            self.angle = target;
        }
    }
}

/// The largest float below a finite `x` (`f64::next_down`, stable only after the workspace's
/// MSRV 1.85).
fn next_down(x: f64) -> f64 {
    if x > 0.0 {
        f64::from_bits(x.to_bits() - 1)
    } else if x == 0.0 {
        -f64::from_bits(1)
    } else {
        f64::from_bits(x.to_bits() + 1)
    }
}

/// `⌊q⌋` for the quotient of the travel above, without the libm call (`floor` is not
/// inlined on the baseline x86-64 target and was 7 % of a stage-3 run): for `0 ≤ q < 2⁵²` the
/// truncating cast is exact and equals `floor`; anything else (NaN too) goes to `floor`.
fn floor_positive(q: f64) -> f64 {
    if (0.0..4_503_599_627_370_496.0).contains(&q) {
        (q as u64) as f64
    } else {
        q.floor()
    }
}

/// The two actuators: α about the world x axis, β about the world y axis.
#[derive(Debug, Clone, Copy, PartialEq, Default, Serialize, Deserialize)]
pub struct TiltActuators {
    /// The α actuator.
    pub alpha: Actuator,
    /// The β actuator.
    pub beta: Actuator,
}

impl TiltActuators {
    /// Both actuators at rest at `tilt`.
    pub fn at_rest(tilt: Tilt) -> Self {
        Self {
            alpha: Actuator {
                angle: tilt.alpha,
                rate: 0.0,
            },
            beta: Actuator {
                angle: tilt.beta,
                rate: 0.0,
            },
        }
    }

    /// The tilt now.
    pub fn tilt(&self) -> Tilt {
        Tilt {
            alpha: self.alpha.angle,
            beta: self.beta.angle,
        }
    }

    /// `(α̇, β̇)` (rad/s).
    pub fn rates(&self) -> [f64; 2] {
        [self.alpha.rate, self.beta.rate]
    }

    /// One tick `h` of both actuators towards `target` (each clamped to ±`max_tilt`):
    /// [`Actuator::step`] per axis. Returns the tilt reached.
    pub fn step(&mut self, target: &Tilt, limits: &TiltLimits, h: f64) -> Tilt {
        let m = limits.max_tilt;
        self.alpha.step(target.alpha.clamp(-m, m), limits, h);
        self.beta.step(target.beta.clamp(-m, m), limits, h);
        self.tilt()
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// A rest-to-rest step at the stage-3 tick (10 ms) takes the trapezoid's time to a
    /// tick or two, and holds the rate and acceleration limits at every tick.
    #[test]
    fn a_step_takes_the_trapezoid_time_inside_the_limits() {
        let l = TiltLimits::default();
        let h = 0.01;
        let mut act = TiltActuators::default();
        let target = Tilt {
            alpha: 0.06,
            beta: -0.005,
        };
        let mut reached = [None, None];
        let mut prev = act;
        for k in 1..1000 {
            act.step(&target, &l, h);
            for (i, (now, before)) in [(act.alpha, prev.alpha), (act.beta, prev.beta)]
                .into_iter()
                .enumerate()
            {
                assert!(((now.angle - before.angle) / h).abs() <= l.max_tilt_rate);
                assert!(((now.rate - before.rate) / h).abs() <= l.max_tilt_accel);
                let goal = [target.alpha, target.beta][i];
                if reached[i].is_none() && now.angle == goal && now.rate.abs() < 1e-12 {
                    reached[i] = Some(k as f64 * h);
                }
            }
            prev = act;
        }
        for (i, d) in [0.06f64, 0.005].into_iter().enumerate() {
            let t = reached[i].expect("reached");
            assert!((t - l.move_time(d)).abs() <= 3.0 * h, "{d}: {t}");
        }
    }

    /// The plain step (libm `floor`, all 60 halvings, no shortcut): what
    /// [`Actuator::step`] computed before its speed-ups (the closed form of the rate), kept
    /// to check they change nothing that matters.
    fn plain_step(act: &mut Actuator, target: f64, limits: &TiltLimits, h: f64) {
        let (a, r) = (
            limits.max_tilt_accel * MARGIN,
            limits.max_tilt_rate * MARGIN,
        );
        let e = target - act.angle;
        let s = if e != 0.0 {
            e.signum()
        } else {
            -act.rate.signum()
        };
        let (e, v) = (s * e, s * act.rate);
        let travel = |w: f64| {
            if w <= 0.0 {
                return w * h;
            }
            let n = (w / (a * h)).floor();
            h * w + h * (n * w - a * h * n * (n + 1.0) / 2.0)
        };
        let lo = (v - a * h).max(-r);
        let hi = (v + a * h).min(r);
        let w = if travel(hi) <= e {
            hi
        } else if travel(lo) > e {
            lo
        } else {
            let (mut x, mut y) = (lo, hi);
            for _ in 0..60 {
                let m = 0.5 * (x + y);
                if travel(m) <= e {
                    x = m;
                } else {
                    y = m;
                }
            }
            x
        };
        act.rate = s * w;
        let next = act.angle + act.rate * h;
        if next.abs() > limits.max_tilt {
            let held = next.clamp(-limits.max_tilt, limits.max_tilt);
            act.rate = (held - act.angle) / h;
            act.angle = held;
        } else {
            act.angle = next;
        }
        if (target - act.angle).abs() < 1e-15 && act.rate.abs() <= a * h {
            act.angle = target;
        }
    }

    /// The step's shortcuts (at rest on the target, the closed form of the rate on its
    /// piece, the cast for `floor`) give the plain bisection's result to 1e-15 (rad, rad/s;
    /// the bisection itself stops within 2⁻⁶⁰ of its 0.2 rad/s bracket, 2e-19, and the closed
    /// form lands within ulps of the rate whose travel reaches the set-point): from a grid
    /// of states, and along moves to set-points that jump every few ticks (braking,
    /// overshoot, rest). A wrong piece or a sign slip moves the rate by a tick's acceleration
    /// (0.1 rad/s) and fails it.
    #[test]
    fn the_step_agrees_with_the_plain_bisection() {
        let same = |x: Actuator, y: Actuator| {
            (x.angle - y.angle).abs() <= 1e-15 && (x.rate - y.rate).abs() <= 1e-15
        };
        for l in [
            TiltLimits::default(),
            TiltLimits {
                max_tilt_accel: 2.0,
                ..TiltLimits::default()
            },
        ] {
            let h = 0.01;
            let m = l.max_tilt;
            for i in -8..=8 {
                for j in -8..=8 {
                    for k in -8..=8 {
                        let start = Actuator {
                            angle: m * f64::from(i) / 8.0,
                            rate: l.max_tilt_rate * f64::from(j) / 8.0,
                        };
                        let target = m * f64::from(k) / 8.0;
                        let (mut fast, mut plain) = (start, start);
                        fast.step(target, &l, h);
                        plain_step(&mut plain, target, &l, h);
                        assert!(same(fast, plain), "{start:?} → {target}");
                    }
                }
            }
            let (mut fast, mut plain) = (Actuator::default(), Actuator::default());
            let mut seed = 0x2545_F491_4F6C_DD1Du64;
            let mut target = 0.0;
            for tick in 0..20_000 {
                if tick % 37 == 0 {
                    seed ^= seed << 13;
                    seed ^= seed >> 7;
                    seed ^= seed << 17;
                    // Every fourth jump is back to the current angle (a stop on the spot).
                    target = if seed % 4 == 0 {
                        fast.angle
                    } else {
                        m * ((seed >> 11) as f64 / (1u64 << 53) as f64 * 2.0 - 1.0)
                    };
                }
                fast.step(target, &l, h);
                plain_step(&mut plain, target, &l, h);
                assert!(same(fast, plain), "tick {tick}: {fast:?} vs {plain:?}");
            }
        }
    }

    #[test]
    fn limits_beyond_their_ceilings_are_refused_by_name() {
        let l = TiltLimits::default();
        for (bad, key) in [
            (
                TiltLimits {
                    max_tilt_accel: 11.0,
                    ..l
                },
                "platform2.max_tilt_accel",
            ),
            (
                TiltLimits {
                    max_tilt_accel: 0.0,
                    ..l
                },
                "platform2.max_tilt_accel",
            ),
            (
                TiltLimits {
                    max_tilt_rate: f64::NAN,
                    ..l
                },
                "platform2.max_tilt_rate",
            ),
            (TiltLimits { max_tilt: 0.2, ..l }, "platform2.max_tilt"),
        ] {
            let e = bad.validate().unwrap_err().to_string();
            assert!(e.contains(key), "{e}");
        }
    }
}
