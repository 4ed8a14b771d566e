//! Running the closed loop: the pushers' law and distribution as a controller of the one
//! tick loop ([`crate::sampled`]), the run's bookkeeping and recorded ticks, and an observer
//! hook for estimators.

use super::{ClosedLoop, ClosedLoopRun, ClosedLoopSample, ClosedLoopStatus};
use crate::distribution::{ContactForces, ForceDistributor};
use crate::error::ControlError;
use crate::rng::SplitMix64;
use crate::sampled::{run_sampled, HeldInput, SampledController};
use crate::trajectory::{DesiredState, Trajectory};
use crate::{PlantState, PointContact, PushedPlant, SupportModel};
use graspless_core_types::{Twist2, Wrench2};
use nalgebra::Vector3;

impl ClosedLoop {
    /// Simulates the loop from `initial` over the settings' duration with the model plant as
    /// the truth.
    pub fn run(
        &self,
        trajectory: &dyn Trajectory,
        initial: PlantState,
    ) -> Result<ClosedLoopRun, ControlError> {
        self.run_on(&self.model, trajectory, initial)
    }

    /// Simulates the loop from `initial` over the settings' duration on the `truth` plant
    /// (e.g. the model's part on a support with another friction): every tick the law reads
    /// the truth's state and computes the forces on the model; the forces are held over the
    /// tick on the truth, with the settings' disturbance of the truth's friction.
    ///
    /// Each run distributes on its own solver, so a run's forces do not depend on earlier or
    /// concurrent runs.
    pub fn run_on(
        &self,
        truth: &PushedPlant,
        trajectory: &dyn Trajectory,
        initial: PlantState,
    ) -> Result<ClosedLoopRun, ControlError> {
        self.run_observed(truth, trajectory, initial, &mut |_| None)
    }

    /// [`ClosedLoop::run_on`] with an `observer` called at every tick with what the tick
    /// measured and applied ([`TickObservation`]): the hook for estimators that read the
    /// agents' force sensors and a camera (the transfer's identification of μ). The observer
    /// may return a support for the law's model plant from the next tick on (certainty
    /// equivalence: the feed-forward then cancels the identified friction; the law's gains
    /// stay), and, through a trajectory with interior mutability, correct the trajectory
    /// while the run goes on.
    pub fn run_observed(
        &self,
        truth: &PushedPlant,
        trajectory: &dyn Trajectory,
        initial: PlantState,
        observer: &mut dyn FnMut(&TickObservation) -> Option<SupportModel>,
    ) -> Result<ClosedLoopRun, ControlError> {
        initial.pose.validate()?;
        Twist2::try_new(initial.twist.vx, initial.twist.vy, initial.twist.omega)?;
        let rule = self.rule;
        let n = self.distributor.contacts().len();
        let mut pushers = Pushers {
            cl_loop: self,
            distributor: self.distributor.clone(),
            trajectory,
            rng: SplitMix64::new(self.settings.seed),
            previous: None,
            samples: Vec::with_capacity(
                rule.ticks
                    .checked_div(self.settings.record_every)
                    .map_or(0, |n| n + 1),
            ),
            run: ClosedLoopRun {
                status: ClosedLoopStatus::Tracked,
                rate: self.rate,
                ticks: 0,
                duration: 0.0,
                spectral_radius: self.spectral_radius,
                lowest_stable_rate: self.lowest_stable_rate,
                samples: Vec::new(),
                final_pose: initial.pose,
                final_velocity: initial.twist,
                max_position_error: 0.0,
                final_position_error: 0.0,
                max_orientation_error: 0.0,
                final_orientation_error: 0.0,
                max_normal_force: 0.0,
                peak_normal_force: vec![0.0; n],
                max_cone_violation: 0.0,
                max_wrench_violation: 0.0,
                max_generalized_force: 0.0,
                saturated_ticks: 0,
                least_violation_ticks: 0,
                limited_ticks: 0,
                kept_pushing: vec![true; n],
                min_normal_force: vec![f64::INFINITY; n],
                mean_force_change: 0.0,
                max_force_change: 0.0,
                tracking_cost: 0.0,
            },
            diverged: false,
            observer,
            model: None,
        };
        let end = run_sampled(truth, &rule, initial, &mut pushers)?;
        let Pushers {
            mut run,
            samples,
            diverged,
            ..
        } = pushers;
        let state = end.state;
        run.ticks = end.ticks;
        let t_end = rule.time(run.ticks - 1) + rule.step(run.ticks - 1);
        run.duration = t_end;
        let (pe, oe) = tracking_errors(&state, &trajectory.desired(t_end));
        run.final_position_error = pe;
        run.final_orientation_error = oe;
        run.final_pose = state.pose;
        run.final_velocity = state.twist;
        if !diverged {
            run.max_position_error = run.max_position_error.max(pe);
            run.max_orientation_error = run.max_orientation_error.max(oe);
        }
        run.status = if diverged || !pe.is_finite() {
            ClosedLoopStatus::Diverged
        } else if pe > self.settings.tracking_tolerance {
            ClosedLoopStatus::Missed
        } else if run.saturated_ticks + run.least_violation_ticks > 0 {
            ClosedLoopStatus::Saturated
        } else {
            ClosedLoopStatus::Tracked
        };
        run.samples = samples;
        Ok(run)
    }
}

/// What one tick of a closed-loop run measured and applied, for an observer
/// ([`ClosedLoop::run_observed`]).
#[derive(Debug, Clone, Copy)]
pub struct TickObservation<'a> {
    /// Tick index.
    pub k: usize,
    /// Start time of the tick (s).
    pub t: f64,
    /// Its length (s).
    pub h: f64,
    /// The truth's state at the start of the tick (what the law measured).
    pub state: &'a PlantState,
    /// The desired state.
    pub desired: &'a DesiredState,
    /// The contact forces held over the tick (in the contact frames).
    pub forces: &'a ContactForces,
    /// The contacts (body frame).
    pub contacts: &'a [PointContact],
    /// Their net wrench on the part (body frame, about the centre of mass), held over the
    /// tick.
    pub body_wrench: Wrench2,
}

fn tracking_errors(state: &PlantState, d: &DesiredState) -> (f64, f64) {
    (
        (state.pose.position() - d.pose.position()).norm(),
        (state.pose.theta - d.pose.theta).abs(),
    )
}

/// The pushers' law as a controller of the one tick loop: law and distribution every tick,
/// the run's bookkeeping, the recorded ticks, the observer.
struct Pushers<'a, 'o> {
    cl_loop: &'a ClosedLoop,
    distributor: ForceDistributor,
    trajectory: &'a dyn Trajectory,
    rng: SplitMix64,
    previous: Option<Vec<f64>>,
    samples: Vec<ClosedLoopSample>,
    run: ClosedLoopRun,
    diverged: bool,
    observer: &'o mut dyn FnMut(&TickObservation) -> Option<SupportModel>,
    /// The law's model plant once the observer replaced its support.
    model: Option<PushedPlant>,
}

impl SampledController for Pushers<'_, '_> {
    fn command(
        &mut self,
        k: usize,
        t: f64,
        h: f64,
        state: &PlantState,
    ) -> Result<HeldInput, ControlError> {
        let cl = self.cl_loop;
        let s = &cl.settings;
        let ticks = cl.rule.ticks;
        let tick = cl.tick_with(
            self.model.as_ref().unwrap_or(&cl.model),
            &self.distributor,
            self.trajectory,
            t,
            state,
            self.previous.as_deref(),
        )?;
        let run = &mut self.run;
        let (pe, oe) = tracking_errors(state, &tick.desired);
        run.max_position_error = run.max_position_error.max(pe);
        run.max_orientation_error = run.max_orientation_error.max(oe);
        run.tracking_cost += pe * pe * h;
        let f = &tick.forces;
        run.max_normal_force = run.max_normal_force.max(f.max_normal);
        run.max_cone_violation = run.max_cone_violation.max(f.cone_violation);
        run.max_wrench_violation = run.max_wrench_violation.max(f.wrench_violation());
        run.max_generalized_force = run
            .max_generalized_force
            .max(tick.generalized_force.force().norm());
        run.saturated_ticks += usize::from(f.at_limit);
        run.least_violation_ticks += usize::from(f.least_violation);
        run.limited_ticks += usize::from(f.at_limit || f.least_violation);
        let contacts = self.distributor.contacts();
        for i in 0..contacts.len() {
            let (fn_i, _) = f.agent(i);
            run.min_normal_force[i] = run.min_normal_force[i].min(fn_i);
            run.peak_normal_force[i] = run.peak_normal_force[i].max(fn_i);
            run.kept_pushing[i] &= fn_i > 1e-9 * f.max_normal.max(1e-12);
        }
        if let Some(p) = &self.previous {
            let d = p
                .iter()
                .zip(&f.forces)
                .map(|(a, b)| (a - b) * (a - b))
                .sum::<f64>()
                .sqrt();
            run.mean_force_change += d / (ticks.max(2) - 1) as f64;
            run.max_force_change = run.max_force_change.max(d);
        }
        let xi = if s.disturbance > 0.0 {
            Vector3::from_fn(|_, _| s.disturbance * self.rng.symmetric())
        } else {
            Vector3::zeros()
        };
        if s.record_every > 0 && k % s.record_every == 0 {
            self.samples.push(ClosedLoopSample {
                t,
                pose: state.pose,
                velocity: state.twist,
                desired: tick.desired,
                generalized_force: tick.generalized_force,
                forces: tick.forces.clone(),
                disturbance: xi,
            });
        }
        let body = contacts
            .iter()
            .enumerate()
            .fold(Wrench2::ZERO, |acc, (i, c)| {
                let (f_n, f_t) = f.agent(i);
                acc + c.wrench(f_n, f_t)
            });
        let switch = (self.observer)(&TickObservation {
            k,
            t,
            h,
            state,
            desired: &tick.desired,
            forces: &tick.forces,
            contacts,
            body_wrench: body,
        });
        if let Some(support) = switch {
            let m = &cl.model;
            self.model = Some(PushedPlant::new(m.part().clone(), support, *m.settings())?);
        }
        self.previous = Some(tick.forces.forces);
        Ok(HeldInput {
            disturbance: xi,
            ..HeldInput::wrench(body)
        })
    }

    fn after(&mut self, _k: usize, t: f64, h: f64, state: &PlantState) -> bool {
        let (pe, _) = tracking_errors(state, &self.trajectory.desired(t + h));
        if !(pe <= self.cl_loop.settings.divergence_limit) {
            self.diverged = true;
            return false;
        }
        true
    }
}
