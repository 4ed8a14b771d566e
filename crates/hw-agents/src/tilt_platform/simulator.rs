//! The tilt platform's back end: each actuator follows its latest set-point tick by tick
//! with the rate and the acceleration held, braking so as to stop on it.
//!
//! Per axis and tick: the one actuator profile of the workspace,
//! [`graspless_transfer::stage3::actuators`] (the stage-3 loop's truth and prediction run
//! it too, at the camera's tick): the fastest rate within a tick's acceleration and the rate
//! limit from which braking still stops on the set-point. The angle is piecewise linear in
//! time (constant rate over a tick), its rate piecewise constant.

use super::agent::{TiltCommand, TiltLimits, AGENT};
use crate::backend::{Backend, CommandStream};
use crate::AgentError;
use graspless_geometry::support::{PlatformMotion, Tilt};
use graspless_transfer::stage3::actuators::Actuator;
use serde::{Deserialize, Serialize};

/// The most ticks one execution may take (a stream longer than this is refused).
pub const MAX_TICKS: usize = 2_000_000;

/// The platform at one tick.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct TiltSample {
    /// Time (s).
    pub t: f64,
    /// The tilt reached.
    pub tilt: Tilt,
    /// `(α̇, β̇)` over the tick that ends here (rad/s).
    pub rate: [f64; 2],
}

/// What an execution did.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct TiltRun {
    /// The platform at every tick from 0 until both actuators rest on the last set-point.
    pub samples: Vec<TiltSample>,
    /// For each command, when the platform reached it (both axes within 1e-9 rad, at rest
    /// or not), or `None` when the next command came first.
    pub reached: Vec<Option<f64>>,
    /// The largest |α| or |β| of the run (rad).
    pub max_angle: f64,
    /// The largest |α̇| or |β̇| of the run (rad/s).
    pub max_rate: f64,
    /// The largest |α̈| or |β̈| of the run (rad/s², rate change per tick over the tick).
    pub max_acceleration: f64,
}

impl TiltRun {
    /// The tilt at the end of the run.
    pub fn final_tilt(&self) -> Tilt {
        self.samples.last().map_or(Tilt::LEVEL, |s| s.tilt)
    }

    /// The tilt at time `t` (linear between ticks; the first tilt before 0, the last after
    /// the end).
    pub fn tilt_at(&self, t: f64) -> Tilt {
        let (k, s) = self.interval(t);
        match k {
            None => s.tilt,
            Some(k) => {
                let (a, b) = (self.samples[k], self.samples[k + 1]);
                let w = (t - a.t) / (b.t - a.t);
                Tilt {
                    alpha: a.tilt.alpha + w * (b.tilt.alpha - a.tilt.alpha),
                    beta: a.tilt.beta + w * (b.tilt.beta - a.tilt.beta),
                }
            }
        }
    }

    /// `(α̇, β̇)` at time `t` (rad/s; zero outside the run).
    pub fn rate_at(&self, t: f64) -> [f64; 2] {
        match self.interval(t) {
            (Some(k), _) => self.samples[k + 1].rate,
            (None, _) => [0.0, 0.0],
        }
    }

    /// The platform's motion at time `t` (geometry's `PlatformMotion`, about the axes of the
    /// support's second platform, which cross at its pivot): the tilt and rate as
    /// [`TiltRun::tilt_at`] and [`TiltRun::rate_at`], and the acceleration each tick's rate
    /// change spread over that tick (the convention of the stage-3 loop's truth; zero
    /// outside the run).
    pub fn motion_at(&self, t: f64) -> PlatformMotion {
        let (k, _) = self.interval(t);
        let acceleration = match k {
            Some(k) => {
                let (a, b) = (self.samples[k], self.samples[k + 1]);
                let before = if k == 0 { [0.0, 0.0] } else { a.rate };
                let h = b.t - a.t;
                [(b.rate[0] - before[0]) / h, (b.rate[1] - before[1]) / h]
            }
            None => [0.0, 0.0],
        };
        PlatformMotion {
            tilt: self.tilt_at(t),
            rate: self.rate_at(t),
            acceleration,
        }
    }

    /// The tick interval holding `t`: `Some(k)` for `[t_k, t_{k+1})`, else the end sample.
    fn interval(&self, t: f64) -> (Option<usize>, TiltSample) {
        let first = self.samples[0];
        let last = *self.samples.last().expect("a run has samples");
        if !(t > first.t) {
            return (None, first);
        }
        if t >= last.t {
            return (None, last);
        }
        let k = self.samples.partition_point(|s| s.t <= t) - 1;
        (Some(k), self.samples[k])
    }
}

/// The simulated tilt platform, starting at rest at a given tilt.
#[derive(Debug, Clone)]
pub struct TiltPlatformSimulator {
    limits: TiltLimits,
    start: Tilt,
}

impl TiltPlatformSimulator {
    /// A level platform at rest (limits validated).
    pub fn new(limits: TiltLimits) -> Result<Self, AgentError> {
        Ok(Self {
            limits: limits.validate()?,
            start: Tilt::LEVEL,
        })
    }

    /// The same platform starting at rest at `tilt` (refused beyond the angle limit).
    pub fn starting_at(mut self, tilt: Tilt) -> Result<Self, AgentError> {
        check(&self.limits, None, tilt.alpha, tilt.beta)?;
        self.start = tilt;
        Ok(self)
    }
}

/// A set-point (of command `index`, or the start) within the angle limit and finite.
fn check(
    limits: &TiltLimits,
    index: Option<usize>,
    alpha: f64,
    beta: f64,
) -> Result<(), AgentError> {
    for (axis, angle) in [("alpha", alpha), ("beta", beta)] {
        crate::error::finite(axis, angle)?;
        if angle.abs() > limits.max_tilt() {
            return Err(AgentError::TiltLimit {
                index,
                axis,
                angle,
                max: limits.max_tilt(),
            });
        }
    }
    Ok(())
}

impl Backend<TiltCommand> for TiltPlatformSimulator {
    type Report = TiltRun;

    fn agent(&self) -> &str {
        AGENT
    }

    fn execute(&mut self, stream: &CommandStream<TiltCommand>) -> Result<TiltRun, AgentError> {
        stream.validate()?;
        stream.expect_agent(AGENT)?;
        let l = self.limits;
        for (index, c) in stream.commands.iter().enumerate() {
            check(&l, Some(index), c.command.alpha, c.command.beta)?;
        }
        // Ticks: to the last command, then long enough to settle from anywhere.
        let a = l.actuators;
        let settle = 2.0 * a.max_tilt / a.max_tilt_rate + 2.0 * a.max_tilt_rate / a.max_tilt_accel;
        let ticks = ((stream.duration() + settle) / l.tick).ceil() + 1.0;
        if !(ticks <= MAX_TICKS as f64) {
            return Err(AgentError::Stream {
                index: stream.commands.len().saturating_sub(1),
                reason: format!(
                    "the stream lasts {} s: beyond {MAX_TICKS} ticks of {} s",
                    stream.duration(),
                    l.tick
                ),
            });
        }
        let mut axes = [
            Actuator {
                angle: self.start.alpha,
                rate: 0.0,
            },
            Actuator {
                angle: self.start.beta,
                rate: 0.0,
            },
        ];
        let mut target = [self.start.alpha, self.start.beta];
        let mut samples = vec![TiltSample {
            t: 0.0,
            tilt: self.start,
            rate: [0.0, 0.0],
        }];
        let mut reached = vec![None; stream.commands.len()];
        let mut next = 0; // the next command to take effect
        let mut current: Option<usize> = None;
        let (mut max_angle, mut max_rate, mut max_acc) = (self.start.magnitude(), 0.0f64, 0.0f64);
        for tick in 0..ticks as usize {
            let t = tick as f64 * l.tick;
            while next < stream.commands.len() && stream.commands[next].t <= t + 1e-12 * l.tick {
                let c = stream.commands[next].command;
                target = [c.alpha, c.beta];
                current = Some(next);
                next += 1;
            }
            if let Some(c) = current {
                if reached[c].is_none()
                    && (axes[0].angle - target[0]).abs() < 1e-9
                    && (axes[1].angle - target[1]).abs() < 1e-9
                {
                    reached[c] = Some(t);
                }
            }
            let settled = next == stream.commands.len()
                && axes
                    .iter()
                    .zip(target)
                    .all(|(ax, g)| ax.angle == g && ax.rate == 0.0);
            if settled {
                break;
            }
            let before = [axes[0].rate, axes[1].rate];
            for (ax, g) in axes.iter_mut().zip(target) {
                ax.step(g, &a, l.tick);
            }
            for i in 0..2 {
                max_angle = max_angle.max(axes[i].angle.abs());
                max_rate = max_rate.max(axes[i].rate.abs());
                max_acc = max_acc.max((axes[i].rate - before[i]).abs() / l.tick);
            }
            samples.push(TiltSample {
                t: t + l.tick,
                tilt: Tilt {
                    alpha: axes[0].angle,
                    beta: axes[1].angle,
                },
                rate: [axes[0].rate, axes[1].rate],
            });
        }
        Ok(TiltRun {
            samples,
            reached,
            max_angle,
            max_rate,
            max_acceleration: max_acc,
        })
    }
}

#[cfg(test)]
mod tests {
    use super::super::{ActuatorLimits, TiltPlan, TiltPlatformAgent};
    use super::*;
    use crate::backend::Timed;
    use graspless_core_types::Pose2;
    use proptest::prelude::*;

    fn plan(setpoints: &[(f64, Tilt)]) -> TiltPlan {
        TiltPlatformAgent::new(TiltLimits::default())
            .unwrap()
            .stream(setpoints, Pose2::IDENTITY, Pose2::IDENTITY)
            .unwrap()
    }

    fn run(setpoints: &[(f64, Tilt)]) -> TiltRun {
        TiltPlatformSimulator::new(TiltLimits::default())
            .unwrap()
            .execute(&plan(setpoints).stream)
            .unwrap()
    }

    /// A step from rest to rest: the trapezoid's time Δ/r + r/a (Δ > r²/a), to a few ticks;
    /// a short step the triangle's 2 √(Δ/a).
    #[test]
    fn steps_take_the_trapezoid_time() {
        let l = TiltLimits::default();
        let c = l.actuators;
        // Half the shortest step that reaches the rate limit: a triangle.
        let short = 0.5 * c.max_tilt_rate.powi(2) / c.max_tilt_accel;
        for (delta, time) in [
            (
                0.08,
                0.08 / c.max_tilt_rate + c.max_tilt_rate / c.max_tilt_accel,
            ),
            (short, 2.0 * (short / c.max_tilt_accel).sqrt()),
        ] {
            let r = run(&[(
                0.0,
                Tilt {
                    alpha: delta,
                    beta: -delta,
                },
            )]);
            let t = r.reached[0].unwrap();
            assert!((t - time).abs() < 5.0 * l.tick, "Δ {delta}: {t} vs {time}");
            assert_eq!(
                r.final_tilt(),
                Tilt {
                    alpha: delta,
                    beta: -delta
                }
            );
            assert!(r.max_angle <= delta + 1e-12);
        }
    }

    /// A set-point the next one supersedes before it is reached is reported unreached, and
    /// the interpolated tilt lies between the ticks' tilts.
    #[test]
    fn superseded_setpoints_and_interpolation() {
        let r = run(&[
            (
                0.0,
                Tilt {
                    alpha: 0.08,
                    beta: 0.0,
                },
            ),
            (
                0.1,
                Tilt {
                    alpha: -0.02,
                    beta: 0.03,
                },
            ),
        ]);
        assert_eq!(r.reached[0], None);
        assert!(r.reached[1].is_some());
        let (a, b) = (r.samples[40], r.samples[41]);
        let mid = r.tilt_at(0.5 * (a.t + b.t));
        assert!((mid.alpha - 0.5 * (a.tilt.alpha + b.tilt.alpha)).abs() < 1e-15);
        assert_eq!(r.rate_at(0.5 * (a.t + b.t)), b.rate);
        assert_eq!(r.tilt_at(-1.0), Tilt::LEVEL);
        assert_eq!(r.tilt_at(1e3), r.final_tilt());
    }

    #[test]
    fn bad_input_gets_typed_errors() {
        let l = TiltLimits::default();
        let c = l.actuators;
        for bad in [
            TiltLimits {
                actuators: ActuatorLimits {
                    max_tilt_rate: 0.0,
                    ..c
                },
                ..l
            },
            TiltLimits {
                actuators: ActuatorLimits {
                    max_tilt: f64::NAN,
                    ..c
                },
                ..l
            },
            TiltLimits {
                actuators: ActuatorLimits { max_tilt: 1.0, ..c },
                ..l
            },
            TiltLimits {
                actuators: ActuatorLimits {
                    max_tilt_accel: -1.0,
                    ..c
                },
                ..l
            },
            TiltLimits {
                tick: f64::INFINITY,
                ..l
            },
        ] {
            assert!(matches!(
                TiltPlatformAgent::new(bad),
                Err(AgentError::Quantity(_)
                    | AgentError::Setting { .. }
                    | AgentError::Transfer(graspless_transfer::TransferError::Setting { .. }))
            ));
            assert!(TiltPlatformSimulator::new(bad).is_err());
        }
        let agent = TiltPlatformAgent::new(l).unwrap();
        let nan = Tilt {
            alpha: f64::NAN,
            beta: 0.0,
        };
        assert!(matches!(
            agent.stream(&[(0.0, nan)], Pose2::IDENTITY, Pose2::IDENTITY),
            Err(AgentError::Quantity(_))
        ));
        let level = Tilt::LEVEL;
        assert!(matches!(
            agent.stream(
                &[(1.0, level), (0.5, level)],
                Pose2::IDENTITY,
                Pose2::IDENTITY
            ),
            Err(AgentError::Stream { index: 1, .. })
        ));
        // The back end refuses what the agent would have clamped.
        let mut sim = TiltPlatformSimulator::new(l).unwrap();
        let far = TiltCommand {
            alpha: 0.0,
            beta: -0.2,
        };
        let stream = CommandStream::new(
            AGENT,
            Pose2::IDENTITY,
            Pose2::IDENTITY,
            vec![
                Timed::new(
                    0.0,
                    TiltCommand {
                        alpha: 0.0,
                        beta: 0.0,
                    },
                ),
                Timed::new(0.2, far),
            ],
        )
        .unwrap();
        assert!(matches!(
            sim.execute(&stream),
            Err(AgentError::TiltLimit {
                index: Some(1),
                axis: "beta",
                ..
            })
        ));
        let mut nan_stream = stream.clone();
        nan_stream.commands[1].command.alpha = f64::NAN;
        assert!(matches!(
            sim.execute(&nan_stream),
            Err(AgentError::Quantity(_))
        ));
        let mut other = stream.clone();
        other.agent = "camera".into();
        assert!(matches!(
            sim.execute(&other),
            Err(AgentError::WrongAgent { .. })
        ));
        let mut long = stream.clone();
        long.commands[1] = Timed::new(
            1e7,
            TiltCommand {
                alpha: 0.0,
                beta: 0.0,
            },
        );
        assert!(matches!(sim.execute(&long), Err(AgentError::Stream { .. })));
        assert!(matches!(
            TiltPlatformSimulator::new(l).unwrap().starting_at(Tilt {
                alpha: 0.5,
                beta: 0.0
            }),
            Err(AgentError::TiltLimit { index: None, .. })
        ));
    }

    proptest! {
        #![proptest_config(ProptestConfig { cases: std::env::var("PROPTEST_CASES").ok().and_then(|c| c.parse().ok()).unwrap_or(32), ..ProptestConfig::default() })]
        /// Whatever the set-points (beyond the limit too, clamped by the agent), the platform
        /// holds its angle, rate and acceleration limits at every tick, and ends on the last
        /// (clamped) set-point.
        #[test]
        fn limits_are_held(
            raw in proptest::collection::vec((0.0..0.4f64, -0.15..0.15f64, -0.15..0.15f64), 1..8),
        ) {
            let l = TiltLimits::default();
        let c = l.actuators;
            let mut t = 0.0;
            let setpoints: Vec<(f64, Tilt)> = raw
                .iter()
                .map(|(dt, a, b)| {
                    t += dt;
                    (t, Tilt { alpha: *a, beta: *b })
                })
                .collect();
            let p = plan(&setpoints);
            for (k, (_, s)) in setpoints.iter().enumerate() {
                let over = s.alpha.abs() > c.max_tilt || s.beta.abs() > c.max_tilt;
                prop_assert_eq!(p.clamped.contains(&k), over);
            }
            let r = TiltPlatformSimulator::new(l).unwrap().execute(&p.stream).unwrap();
            let eps = 1e-12;
            prop_assert!(r.max_angle <= c.max_tilt + eps);
            prop_assert!(r.max_rate <= c.max_tilt_rate + eps);
            prop_assert!(r.max_acceleration <= c.max_tilt_accel * (1.0 + 1e-9));
            for w in r.samples.windows(2) {
                let (a, b) = (w[0], w[1]);
                for (x, y) in [(a.tilt.alpha, b.tilt.alpha), (a.tilt.beta, b.tilt.beta)] {
                    prop_assert!(y.abs() <= c.max_tilt + eps);
                    prop_assert!((y - x).abs() <= c.max_tilt_rate * l.tick * (1.0 + 1e-9));
                }
                for i in 0..2 {
                    prop_assert!((b.rate[i] - a.rate[i]).abs() <= c.max_tilt_accel * l.tick * (1.0 + 1e-9));
                }
            }
            let last = p.stream.commands.last().unwrap().command;
            prop_assert_eq!(r.final_tilt(), last.tilt());
            prop_assert!(r.reached.last().unwrap().is_some());
        }
    }
}
