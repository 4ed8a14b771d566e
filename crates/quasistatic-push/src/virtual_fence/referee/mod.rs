//! The referee: a quasi-static simulator of two fingers pushing a part (§3.1.1).
//!
//! Fingers `A₁` (at the agent frame's origin) and `A₂` (at `(x_a2, y_a2)` in it) translate
//! together along the agent frame's +Y at unit speed. While no finger touches, the part rests;
//! the first contact is found by casting the fingers along +Y against the part
//! (geometry's `query::cast_finger`, finished by conservative advancement on the exact
//! `Boundary::nearest`). While fingers touch,
//! the part moves with the minimum-power twist of `quasi_static` (frictionless fingers, or
//! the Coulomb modes of fingers with friction μ_f), integrated with Heun's method on SE(2)
//! (exact constant-twist steps) and projected back onto the touching contacts after each step.
//! A finger that starts to penetrate ends the step at its contact (bisection on the step);
//! a contact whose force would be negative is released by the mode choice. Once both fingers
//! touch and the part no longer turns, the rest of the push is one rigid translation.
//!
//! The referee knows only the part, its support and the finger positions: it does not call
//! `depth_function`, `equilibria` or `contact_at`.

mod quasi_static;

use super::{FenceError, FencePush, RefereeSettings, SupportModel};
use graspless_core_types::{Pose2, Twist2};
use graspless_geometry::{FingerSpacing, Part};
use nalgebra::Vector2;
use quasi_static::{integrate, ContactGeom, Mode, Problem};
use serde::{Deserialize, Serialize};

/// Which finger.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, Serialize, Deserialize)]
pub enum Finger {
    /// `A₁`, at the agent frame's origin.
    A1,
    /// `A₂`, at `(x_a2, y_a2)`.
    A2,
}

/// A contact made or broken during a push.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct ContactEvent {
    /// Finger travel at the event (m).
    pub travel: f64,
    /// The finger.
    pub finger: Finger,
    /// `true` when the contact is made, `false` when it breaks.
    pub made: bool,
}

/// One sample of a push.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct RefereeSample {
    /// Finger travel (m).
    pub travel: f64,
    /// The part's pose (world).
    pub pose: Pose2,
    /// Whether `A₁`, `A₂` touch.
    pub touching: [bool; 2],
}

/// The referee's account of one push.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct PushRun {
    /// The part's pose before the push.
    pub start_pose: Pose2,
    /// The part's pose after it.
    pub final_pose: Pose2,
    /// Finger travel at the first contact, if any (m).
    pub first_contact: Option<f64>,
    /// The trajectory.
    pub samples: Vec<RefereeSample>,
    /// Contacts made and broken, in order.
    pub events: Vec<ContactEvent>,
    /// Whether both fingers touch at the end.
    pub both_touching_at_end: bool,
    /// Complete push (§3.1.2): both fingers touch at the end and no contact broke after
    /// both had touched.
    pub complete: bool,
    /// Finger travel at which the part stopped turning relative to the fingers (m), if it did.
    pub settled_at: Option<f64>,
    /// Largest scaled residual of the quasi-static solves.
    pub max_residual: f64,
    /// Largest finger normal force during the push (N).
    pub peak_normal_force: f64,
    /// Integration steps.
    pub steps: usize,
}

/// The referee's account of a plan.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct RefereeRun {
    /// The part's pose after the last push.
    pub final_pose: Pose2,
    /// Each push.
    pub pushes: Vec<PushRun>,
}

/// The quasi-static two-finger push simulator.
#[derive(Debug, Clone)]
pub struct FenceReferee {
    part: Part,
    support: SupportModel,
    settings: RefereeSettings,
    limit: f64,
}

struct FingerState {
    gap: f64,
    geom: ContactGeom,
}

impl FenceReferee {
    /// A referee for `part` on `support`.
    pub fn new(
        part: Part,
        support: SupportModel,
        settings: RefereeSettings,
    ) -> Result<Self, FenceError> {
        let settings = settings.validate()?;
        let w = support.load(&part, &Twist2::new(1.0, 0.0, 0.0));
        let limit = w.force().norm();
        if !(limit.is_finite() && limit > 0.0) {
            return Err(FenceError::QuasiStatic {
                travel: 0.0,
                reason: "the support's friction limit is not finite and positive",
            });
        }
        Ok(Self {
            part,
            support,
            settings,
            limit,
        })
    }

    /// The part.
    pub fn part(&self) -> &Part {
        &self.part
    }

    /// The settings.
    pub fn settings(&self) -> &RefereeSettings {
        &self.settings
    }

    /// Executes a plan push by push from `start`, using only each push's agent pose, the
    /// spacing and the distance.
    pub fn execute(
        &self,
        start: Pose2,
        spacing: &FingerSpacing,
        pushes: &[FencePush],
    ) -> Result<RefereeRun, FenceError> {
        super::error::finite_pose("start", &start)?;
        let mut pose = start;
        let mut runs = Vec::with_capacity(pushes.len());
        for p in pushes {
            let run = self.push(pose, &p.agent_pose, spacing, p.distance)?;
            pose = run.final_pose;
            runs.push(run);
        }
        Ok(RefereeRun {
            final_pose: pose,
            pushes: runs,
        })
    }

    /// Simulates one push: the part starts at `part_pose`, the fingers in the agent frame
    /// `agent_pose` and travel `distance` along its +Y.
    pub fn push(
        &self,
        part_pose: Pose2,
        agent_pose: &Pose2,
        spacing: &FingerSpacing,
        distance: f64,
    ) -> Result<PushRun, FenceError> {
        super::error::finite_pose("part", &part_pose)?;
        super::error::finite_pose("agent", agent_pose)?;
        let spacing = FingerSpacing::new(spacing.x_a2, spacing.y_a2)?;
        if !(distance.is_finite() && distance >= 0.0) {
            return Err(FenceError::setting(
                "distance",
                format!("push distance must be finite and ≥ 0, got {distance}"),
            ));
        }
        let set = &self.settings;
        let dir = agent_pose.rotate(Vector2::new(0.0, 1.0));
        let origins = [
            agent_pose.position(),
            agent_pose.transform_point(Vector2::new(spacing.x_a2, spacing.y_a2)),
        ];
        let finger_at = |i: usize, s: f64| origins[i] + dir * s;
        let tol = set.contact_tolerance;
        let load = |xi: &Twist2, pose: &Pose2| {
            self.support
                .load(&self.part, &xi.world_to_body(pose))
                .body_to_world(pose)
        };

        let mut run = PushRun {
            start_pose: part_pose,
            final_pose: part_pose,
            first_contact: None,
            samples: Vec::new(),
            events: Vec::new(),
            both_touching_at_end: false,
            complete: false,
            settled_at: None,
            max_residual: 0.0,
            peak_normal_force: 0.0,
            steps: 0,
        };
        let mut pose = part_pose;
        let mut s = 0.0;
        let mut touching = [false; 2];
        let mut both_since: Option<f64> = None;
        let mut broke_after_both = false;
        let mut modes: Option<Vec<(usize, Mode)>> = None;
        let mut guess = Twist2::new(dir.x, dir.y, 0.0);
        let record = |run: &mut PushRun, s: f64, pose: Pose2, touching: [bool; 2]| {
            run.samples.push(RefereeSample {
                travel: s,
                pose,
                touching,
            });
        };
        record(&mut run, 0.0, pose, touching);

        let mut steps = 0usize;
        while s < distance {
            steps += 1;
            if steps > set.max_steps {
                return Err(FenceError::StepBudget {
                    max_steps: set.max_steps,
                });
            }
            let states = [
                self.finger_state(&pose, finger_at(0, s), dir),
                self.finger_state(&pose, finger_at(1, s), dir),
            ];
            let now: [bool; 2] = [states[0].gap <= tol, states[1].gap <= tol];
            self.note_events(
                &mut run,
                s,
                &mut touching,
                now,
                &mut both_since,
                &mut broke_after_both,
            );
            if !now[0] && !now[1] {
                // The part rests: cast both fingers to the first contact.
                let hit = (0..2)
                    .filter_map(|i| self.cast(&pose, finger_at(i, s), dir, distance - s))
                    .fold(None, |a: Option<f64>, h| Some(a.map_or(h, |a| a.min(h))));
                match hit {
                    Some(h) => {
                        s += h;
                        record(&mut run, s, pose, touching);
                        continue;
                    }
                    None => break,
                }
            }
            let idx: Vec<usize> = (0..2).filter(|&i| now[i]).collect();
            let contacts = [states[0].geom, states[1].geom];
            let problem = Problem {
                load: &|xi| load(xi, &pose),
                scale: self.part.radius(),
                limit: self.limit,
                mu_f: set.finger_friction,
                tol: set.newton_tolerance,
                max_iter: set.max_newton_iterations,
            };
            let sol = problem
                .solve(&contacts, &idx, modes.as_deref(), &guess)
                .ok_or(FenceError::QuasiStatic {
                    travel: s,
                    reason: "no consistent contact mode",
                })?;
            run.max_residual = run.max_residual.max(sol.residual);
            run.peak_normal_force = sol
                .normal_force
                .iter()
                .fold(run.peak_normal_force, |a, &b| a.max(b));
            let xi = sol.twist;
            // Settled: both fingers carry the part and it translates with them.
            let rel = (xi.linear() - dir).norm() + xi.omega.abs() * self.part.radius();
            if sol.modes.len() == 2 && xi.omega.abs() < set.settled_spin && rel < 1e-6 {
                run.settled_at.get_or_insert(s);
                pose = Pose2::new(
                    pose.x + dir.x * (distance - s),
                    pose.y + dir.y * (distance - s),
                    pose.theta,
                );
                s = distance;
                record(&mut run, s, pose, touching);
                break;
            }
            let active: Vec<usize> = sol.modes.iter().map(|&(i, _)| i).collect();
            let mut ds = set.max_step.min(distance - s);
            if xi.omega.abs() * ds > set.max_turn_step {
                ds = set.max_turn_step / xi.omega.abs();
            }
            // Heun step with projection onto the active contacts.
            let pred = self.project(
                integrate(&pose, &xi, ds),
                &active,
                |i| finger_at(i, s + ds),
                dir,
            );
            let pred_states = [
                self.finger_state(&pred, finger_at(0, s + ds), dir),
                self.finger_state(&pred, finger_at(1, s + ds), dir),
            ];
            let pc = [pred_states[0].geom, pred_states[1].geom];
            let problem2 = Problem {
                load: &|x| load(x, &pred),
                ..problem
            };
            let xi2 = problem2
                .solve(&pc, &active, Some(&sol.modes), &xi)
                .map_or(xi, |s2| s2.twist);
            // A fraction `f` of the step moves with Heun's twist for the shorter step to
            // first order, `ξ + (f/2)(ξ₂ − ξ)` (it is `avg` at `f = 1`), so that a shortened
            // step does not carry the curvature of the full one.
            let twist_for = |f: f64| {
                Twist2::new(
                    xi.vx + 0.5 * f * (xi2.vx - xi.vx),
                    xi.vy + 0.5 * f * (xi2.vy - xi.vy),
                    xi.omega + 0.5 * f * (xi2.omega - xi.omega),
                )
            };
            let step_to = |f: f64| {
                self.project(
                    integrate(&pose, &twist_for(f), ds * f),
                    &active,
                    |i| finger_at(i, s + ds * f),
                    dir,
                )
            };
            let mut next = step_to(1.0);
            let mut frac = 1.0;
            // A finger not carrying the part may not penetrate more than the contact
            // tolerance, nor more than it already does: a step that would ends where it
            // reaches that depth (bisection on the step).
            let floor: [f64; 2] = [(-tol).min(states[0].gap), (-tol).min(states[1].gap)];
            let pen = |p: &Pose2, f: f64| {
                (0..2)
                    .filter(|i| !active.contains(i))
                    .map(|i| self.finger_state(p, finger_at(i, s + ds * f), dir).gap - floor[i])
                    .fold(f64::INFINITY, f64::min)
            };
            if pen(&next, 1.0) < 0.0 {
                let (mut lo, mut hi) = (0.0, 1.0);
                for _ in 0..60 {
                    let mid = 0.5 * (lo + hi);
                    if pen(&step_to(mid), mid) < 0.0 {
                        hi = mid;
                    } else {
                        lo = mid;
                    }
                    if (hi - lo) * ds < 0.1 * tol {
                        break;
                    }
                }
                frac = hi;
                next = step_to(hi);
            }
            pose = next;
            s += ds * frac;
            modes = Some(sol.modes);
            guess = twist_for(frac);
            record(&mut run, s, pose, touching);
        }
        let end = [
            self.finger_state(&pose, finger_at(0, distance), dir).gap <= 10.0 * tol,
            self.finger_state(&pose, finger_at(1, distance), dir).gap <= 10.0 * tol,
        ];
        self.note_events(
            &mut run,
            distance,
            &mut touching,
            end,
            &mut both_since,
            &mut broke_after_both,
        );
        run.final_pose = pose;
        run.both_touching_at_end = end[0] && end[1];
        run.complete = run.both_touching_at_end && !broke_after_both;
        run.steps = steps;
        if run.samples.last().is_none_or(|l| l.travel < distance) {
            record(&mut run, distance, pose, touching);
        }
        Ok(run)
    }

    fn note_events(
        &self,
        run: &mut PushRun,
        s: f64,
        touching: &mut [bool; 2],
        now: [bool; 2],
        both_since: &mut Option<f64>,
        broke_after_both: &mut bool,
    ) {
        for i in 0..2 {
            if now[i] != touching[i] {
                let finger = if i == 0 { Finger::A1 } else { Finger::A2 };
                run.events.push(ContactEvent {
                    travel: s,
                    finger,
                    made: now[i],
                });
                if now[i] {
                    run.first_contact.get_or_insert(s);
                } else if both_since.is_some() {
                    *broke_after_both = true;
                }
            }
        }
        *touching = now;
        if now[0] && now[1] {
            both_since.get_or_insert(s);
        }
    }

    /// Gap and contact geometry of a finger centred at `a` (world) against the part at `pose`.
    fn finger_state(&self, pose: &Pose2, a: Vector2<f64>, dir: Vector2<f64>) -> FingerState {
        let b = self.part.boundary();
        let pb = pose.inverse_transform_point(a);
        let (t, d) = b.nearest(pb);
        let c = b.point(t);
        let inside = self.part.contains(pb);
        let signed = if inside { -d } else { d };
        let nb = if !inside && d > 1e-12 * self.part.radius() {
            (c - pb) / d
        } else {
            -b.at(t).normal
        };
        let n = pose.rotate(nb);
        let r = pose.rotate(c);
        FingerState {
            gap: signed - self.settings.effective_radius(),
            geom: ContactGeom { n, r, u: dir },
        }
    }

    /// Travel (≤ `max`) until a finger centred at `a` moving along `dir` touches the part
    /// at rest: geometry's `query::cast_finger` (parry shape cast on the exact boundary),
    /// finished by conservative advancement on the exact distance so that the finger ends
    /// within the contact tolerance.
    fn cast(&self, pose: &Pose2, a: Vector2<f64>, dir: Vector2<f64>, max: f64) -> Option<f64> {
        let tol = self.settings.contact_tolerance;
        let r = self.settings.effective_radius();
        let hit = graspless_geometry::query::cast_finger(&self.part, pose, a, dir, r, max + 1e-9)?;
        // Back off a little and close the gap exactly.
        let mut s = (hit.distance - 1e-6 * self.part.radius()).max(0.0);
        for _ in 0..10_000 {
            let g = self.finger_state(pose, a + dir * s, dir).gap;
            if g <= 0.5 * tol {
                return (s <= max).then_some(s);
            }
            s += g;
            if s > max {
                return None;
            }
        }
        None
    }

    /// Moves the part so that the fingers in `active` touch it exactly (Gauss–Newton on the
    /// gaps, minimum-norm corrections).
    fn project(
        &self,
        mut pose: Pose2,
        active: &[usize],
        finger: impl Fn(usize) -> Vector2<f64>,
        dir: Vector2<f64>,
    ) -> Pose2 {
        let l = self.part.radius();
        for _ in 0..4 {
            let st: Vec<FingerState> = active
                .iter()
                .map(|&i| self.finger_state(&pose, finger(i), dir))
                .collect();
            if st
                .iter()
                .all(|f| f.gap.abs() < 1e-3 * self.settings.contact_tolerance)
            {
                break;
            }
            // Rows d gap / d (x, y, θ L).
            let rows: Vec<[f64; 3]> = st
                .iter()
                .map(|f| {
                    let g = &f.geom;
                    [g.n.x, g.n.y, (g.r.x * g.n.y - g.r.y * g.n.x) / l]
                })
                .collect();
            let m = rows.len();
            let jm = nalgebra::DMatrix::from_fn(m, 3, |r, c| rows[r][c]);
            let gaps = nalgebra::DVector::from_fn(m, |r, _| -st[r].gap);
            let Some(y) = (&jm * jm.transpose()).lu().solve(&gaps) else {
                break;
            };
            let dq = jm.transpose() * y;
            pose = Pose2::new(pose.x + dq[0], pose.y + dq[1], pose.theta + dq[2] / l);
        }
        pose
    }
}

#[cfg(test)]
mod tests;
