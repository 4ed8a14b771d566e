//! The one tick loop of the workspace: a sampled-data controller on a true pushed-body plant.
//!
//! Every tick k of a [`TickRule`] (t_k = k/rate, the last tick ending at the duration) the
//! controller reads the truth's state and says what it holds over the tick
//! ([`HeldInput`]): the agents' wrench, fixed in the part's frame as pushers in contact apply
//! it; an optional disturbance of the truth's friction; and the tilt of the support's second
//! platform, ramped linearly over the tick from where it was to where the actuators bring it
//! (its rate the ramp's slope, its angular acceleration the one held). The truth then
//! advances over the tick ([`PushedPlant::advance_moving`]: the platform's motion too) and the controller
//! sees the new state. The pushers' closed loop ([`crate::ClosedLoop`], ch. 5–6) and the
//! transfer's stage-3 tilt feedback are controllers of this one loop.

use crate::closed_loop::TickRule;
use crate::error::ControlError;
use crate::{PlantState, PushedPlant};
use graspless_core_types::Wrench2;
use graspless_geometry::support::{PlatformMotion, Tilt};
use nalgebra::Vector3;

/// What a controller holds over one tick.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct HeldInput {
    /// The agents' wrench in the part's body frame (force and torque about the centre of
    /// mass), held in contact with the part.
    pub body_wrench: Wrench2,
    /// Disturbance factors ε ξ applied componentwise to the truth's friction (F_X, F_Y, T)
    /// (zero: none).
    pub disturbance: Vector3<f64>,
    /// The second platform's tilt at the start and at the end of the tick (linear between).
    pub tilt: (Tilt, Tilt),
    /// The second platform's angular acceleration `(α̈, β̈)` over the tick (rad/s²; zero: the
    /// rate changes between ticks only, and its change acts on the truth nowhere).
    pub tilt_acceleration: [f64; 2],
}

impl HeldInput {
    /// A body wrench alone, on a level support.
    pub fn wrench(body_wrench: Wrench2) -> Self {
        Self {
            body_wrench,
            disturbance: Vector3::zeros(),
            tilt: (Tilt::LEVEL, Tilt::LEVEL),
            tilt_acceleration: [0.0, 0.0],
        }
    }

    /// No agents; the second platform moving from `from` to `to` over the tick.
    pub fn tilt(from: Tilt, to: Tilt) -> Self {
        Self {
            body_wrench: Wrench2::ZERO,
            disturbance: Vector3::zeros(),
            tilt: (from, to),
            tilt_acceleration: [0.0, 0.0],
        }
    }

    /// [`HeldInput::tilt`] with the platform's angular acceleration `(α̈, β̈)` over the tick.
    pub fn tilt_moving(from: Tilt, to: Tilt, acceleration: [f64; 2]) -> Self {
        Self {
            tilt_acceleration: acceleration,
            ..Self::tilt(from, to)
        }
    }
}

/// A controller of the tick loop.
pub trait SampledController {
    /// At the start of tick `k` (time `t`, length `h`) in the truth's `state`: what is held
    /// over the tick.
    fn command(
        &mut self,
        k: usize,
        t: f64,
        h: f64,
        state: &PlantState,
    ) -> Result<HeldInput, ControlError>;

    /// After tick `k`, the truth's new `state` at `t + h`; `false` stops the run.
    fn after(&mut self, _k: usize, _t: f64, _h: f64, _state: &PlantState) -> bool {
        true
    }
}

/// How a run of the tick loop ended.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct SampledEnd {
    /// The truth's state after the last tick.
    pub state: PlantState,
    /// Ticks run.
    pub ticks: usize,
    /// Whether the controller stopped the run before the rule's last tick.
    pub stopped: bool,
}

/// Runs `controller` on `truth` from `initial` over the ticks of `rule`.
pub fn run_sampled(
    truth: &PushedPlant,
    rule: &TickRule,
    initial: PlantState,
    controller: &mut dyn SampledController,
) -> Result<SampledEnd, ControlError> {
    let mut state = initial;
    for k in 0..rule.ticks {
        let (t, h) = (rule.time(k), rule.step(k));
        let held = controller.command(k, t, h, &state)?;
        let (a, b) = held.tilt;
        let moving = a != b && h > 0.0;
        let rate = if moving {
            [(b.alpha - a.alpha) / h, (b.beta - a.beta) / h]
        } else {
            [0.0, 0.0]
        };
        let ramp = |tau: f64| {
            let tilt = if moving {
                let s = ((tau - t) / h).clamp(0.0, 1.0);
                Tilt {
                    alpha: a.alpha + s * (b.alpha - a.alpha),
                    beta: a.beta + s * (b.beta - a.beta),
                }
            } else {
                b
            };
            PlatformMotion {
                tilt,
                rate,
                acceleration: held.tilt_acceleration,
            }
        };
        let xi = held.disturbance;
        let disturbed = xi != Vector3::zeros();
        state = truth.advance_moving(&state, t, h, ramp, |tau, st| {
            let mut w = held.body_wrench.body_to_world(&st.pose);
            if disturbed {
                let fr = truth.support_wrench_moving(st, &ramp(tau));
                w += Wrench2::new(xi[0] * fr.fx, xi[1] * fr.fy, xi[2] * fr.torque);
            }
            w
        })?;
        if !controller.after(k, t, h, &state) {
            return Ok(SampledEnd {
                state,
                ticks: k + 1,
                stopped: true,
            });
        }
    }
    Ok(SampledEnd {
        state,
        ticks: rule.ticks,
        stopped: false,
    })
}
