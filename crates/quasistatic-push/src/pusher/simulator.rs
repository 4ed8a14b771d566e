//! The stepping loop: approach, contact making and breaking, and the quasi-static motion
//! integrated with Heun's method on SE(2).

use super::solver::{integrate, ContactGeom, Mode, Problem, Solution};
use super::{
    error::finite_pose, ContactEvent, ContactMode, PushError, PushSample, PushSettings,
    PushTrajectory, Pusher,
};
use graspless_core_types::{Pose2, Twist2, Wrench2};
use graspless_geometry::limit_surface::LimitSurface;
use graspless_geometry::{Part, PointContact};
use nalgebra::Vector2;

/// The quasi-static simulator of a part on its support (a [`LimitSurface`]) pushed by the
/// fingers of a [`Pusher`]. See the module documentation.
#[derive(Debug, Clone)]
pub struct PushSimulator<L: LimitSurface> {
    part: Part,
    surface: L,
    settings: PushSettings,
}

/// Each finger's mode and contact force during a step.
type Reported = (Vec<ContactMode>, Vec<Vector2<f64>>);

/// No contact during a step (an approach).
const NONE: Reported = (Vec::new(), Vec::new());

/// A finger's gap to the part and the contact geometry there.
struct FingerState {
    gap: f64,
    geom: ContactGeom,
}

/// One straight segment of the pusher's path.
struct Segment {
    /// Travel at its start (m).
    s0: f64,
    /// Its length (m).
    len: f64,
    /// Unit direction (the fingers' velocity).
    dir: Vector2<f64>,
    /// Finger centres at its start.
    origins: Vec<Vector2<f64>>,
}

impl Segment {
    fn finger_at(&self, i: usize, s: f64) -> Vector2<f64> {
        self.origins[i] + self.dir * (s - self.s0)
    }
}

/// The loop's running state.
struct State {
    pose: Pose2,
    s: f64,
    touching: Vec<bool>,
    modes: Option<Vec<(usize, Mode)>>,
    guess: Twist2,
    steps: usize,
}

impl<L: LimitSurface> PushSimulator<L> {
    /// A simulator of `part` on the limit surface `surface` (built for this part).
    pub fn new(part: Part, surface: L, settings: PushSettings) -> Result<Self, PushError> {
        let settings = settings.validate()?;
        let limit = surface.force_limit();
        if !(limit.is_finite() && limit > 0.0) {
            return Err(PushError::QuasiStatic {
                travel: 0.0,
                reason: "the support's friction limit is not finite and positive",
            });
        }
        Ok(Self {
            part,
            surface,
            settings,
        })
    }

    /// The part.
    pub fn part(&self) -> &Part {
        &self.part
    }

    /// The limit surface.
    pub fn surface(&self) -> &L {
        &self.surface
    }

    /// The settings.
    pub fn settings(&self) -> &PushSettings {
        &self.settings
    }

    /// Simulates `pusher` moving along its whole path with the part starting at `start`
    /// (world pose of its centre of mass).
    pub fn simulate(&self, start: Pose2, pusher: &Pusher) -> Result<PushTrajectory, PushError> {
        finite_pose("start", &start)?;
        let k = pusher.fingers().len();
        let mut run = PushTrajectory {
            start_pose: start,
            final_pose: start,
            first_contact: None,
            samples: Vec::new(),
            events: Vec::new(),
            touching_at_end: vec![false; k],
            settled_at: None,
            max_residual: 0.0,
            peak_normal_force: 0.0,
            steps: 0,
        };
        let path = pusher.path();
        let first_dir = path
            .windows(2)
            .next()
            .map_or(Vector2::new(0.0, 1.0), |w| (w[1] - w[0]).normalize());
        let mut st = State {
            pose: start,
            s: 0.0,
            touching: vec![false; k],
            modes: None,
            guess: Twist2::new(first_dir.x, first_dir.y, 0.0),
            steps: 0,
        };
        self.record(&mut run, &st, &NONE);
        let mut s0 = 0.0;
        let mut last: Option<Segment> = None;
        for w in path.windows(2) {
            let d = w[1] - w[0];
            let len = d.norm();
            let seg = Segment {
                s0,
                len,
                dir: d / len,
                origins: pusher.fingers().iter().map(|(o, _)| w[0] + o).collect(),
            };
            self.segment(pusher, &seg, &mut st, &mut run)?;
            s0 += len;
            st.s = s0;
            last = Some(seg);
        }
        // The contacts at the end.
        let end: Vec<bool> = match &last {
            Some(seg) => (0..k)
                .map(|i| {
                    self.finger_state(&st.pose, seg.finger_at(i, s0), pusher.fingers()[i].1)
                        .gap
                        <= 10.0 * self.settings.contact_tolerance
                })
                .collect(),
            None => (0..k)
                .map(|i| {
                    let (o, f) = pusher.fingers()[i];
                    self.finger_state(&st.pose, path[0] + o, f).gap
                        <= 10.0 * self.settings.contact_tolerance
                })
                .collect(),
        };
        self.note_events(&mut run, s0, &mut st.touching, &end);
        run.final_pose = st.pose;
        run.touching_at_end = end;
        run.steps = st.steps;
        if run.samples.last().is_none_or(|l| l.travel < s0) {
            self.record(&mut run, &st, &NONE);
        }
        Ok(run)
    }

    /// Runs one straight segment from `st.s = seg.s0` to its end.
    fn segment(
        &self,
        pusher: &Pusher,
        seg: &Segment,
        st: &mut State,
        run: &mut PushTrajectory,
    ) -> Result<(), PushError> {
        let set = &self.settings;
        let fingers: Vec<_> = pusher.fingers().iter().map(|(_, f)| *f).collect();
        let k = fingers.len();
        let dir = seg.dir;
        let end = seg.s0 + seg.len;
        let tol = set.contact_tolerance;
        let l = self.part.radius();
        // The support load at a pose, world axes (`Pose2::inverse_rotate` / `rotate` with
        // the pose's sine and cosine computed once).
        let load_at = |pose: &Pose2| {
            let (sn, cs) = pose.theta.sin_cos();
            move |xi: &Twist2| {
                let body = Twist2::new(cs * xi.vx + sn * xi.vy, -sn * xi.vx + cs * xi.vy, xi.omega);
                let w = self.surface.load(&body);
                Wrench2::new(cs * w.fx - sn * w.fy, sn * w.fx + cs * w.fy, w.torque)
            }
        };
        let states_at = |pose: &Pose2, s: f64| -> Vec<FingerState> {
            (0..k)
                .map(|i| self.finger_state(pose, seg.finger_at(i, s), fingers[i]))
                .map(|mut f| {
                    f.geom.u = dir;
                    f
                })
                .collect()
        };
        while st.s < end {
            st.steps += 1;
            if st.steps > set.max_steps {
                return Err(PushError::StepBudget {
                    max_steps: set.max_steps,
                });
            }
            let (pose, s) = (st.pose, st.s);
            let states = states_at(&pose, s);
            let now: Vec<bool> = states.iter().map(|f| f.gap <= tol).collect();
            self.note_events(run, s, &mut st.touching, &now);
            if now.iter().all(|t| !t) {
                // The part rests: cast every finger to the first contact.
                let hit = (0..k)
                    .filter_map(|i| self.cast(&pose, seg.finger_at(i, s), dir, end - s, fingers[i]))
                    .fold(None, |a: Option<f64>, h| Some(a.map_or(h, |a| a.min(h))));
                match hit {
                    Some(h) => {
                        st.s += h;
                        self.record(run, st, &NONE);
                        continue;
                    }
                    None => {
                        st.s = end;
                        break;
                    }
                }
            }
            let idx: Vec<usize> = (0..k).filter(|&i| now[i]).collect();
            let contacts: Vec<ContactGeom> = states.iter().map(|f| f.geom).collect();
            let load_here = load_at(&pose);
            let problem = Problem {
                load: &load_here,
                scale: l,
                limit: self.surface.force_limit(),
                tol: set.newton_tolerance,
                max_iter: set.max_newton_iterations,
            };
            let sol: Solution = problem
                .solve(&contacts, &idx, st.modes.as_deref(), &st.guess)
                .ok_or(PushError::QuasiStatic {
                    travel: s,
                    reason: "no consistent contact mode",
                })?;
            run.max_residual = run.max_residual.max(sol.residual);
            run.peak_normal_force = sol
                .normal_force
                .iter()
                .fold(run.peak_normal_force, |a, &b| a.max(b));
            let xi = sol.twist;
            let reported = self.report_modes(&contacts, &sol);
            // Settled: two or more fingers carry the part and it translates with them.
            let rel = (xi.linear() - dir).norm() + xi.omega.abs() * l;
            if sol.modes.len() >= 2 && xi.omega.abs() < set.settled_spin && rel < 1e-6 {
                run.settled_at.get_or_insert(s);
                st.pose = Pose2::new(
                    pose.x + dir.x * (end - s),
                    pose.y + dir.y * (end - s),
                    pose.theta,
                );
                st.s = end;
                self.record(run, st, &reported);
                break;
            }
            let active: Vec<usize> = sol.modes.iter().map(|&(i, _)| i).collect();
            let mut ds = set.max_step.min(end - s);
            if xi.omega.abs() * ds > set.max_turn_step {
                ds = set.max_turn_step / xi.omega.abs();
            }
            let finger = |i: usize, s: f64| (seg.finger_at(i, s), fingers[i]);
            // Heun step with projection onto the active contacts.
            let pred = self.project(integrate(&pose, &xi, ds), &active, |i| finger(i, s + ds));
            let pc: Vec<ContactGeom> = states_at(&pred, s + ds).iter().map(|f| f.geom).collect();
            let load_pred = load_at(&pred);
            let problem2 = Problem {
                load: &load_pred,
                ..problem
            };
            let xi2 = problem2
                .solve(&pc, &active, Some(&sol.modes), &xi)
                .map_or(xi, |s2| s2.twist);
            // A fraction `f` of the step moves with Heun's twist for the shorter step to
            // first order, `ξ + (f/2)(ξ₂ − ξ)` (it is the average at `f = 1`), so that a
            // shortened step does not carry the curvature of the full one.
            let twist_for = |f: f64| {
                Twist2::new(
                    xi.vx + 0.5 * f * (xi2.vx - xi.vx),
                    xi.vy + 0.5 * f * (xi2.vy - xi.vy),
                    xi.omega + 0.5 * f * (xi2.omega - xi.omega),
                )
            };
            let step_to = |f: f64| {
                self.project(integrate(&pose, &twist_for(f), ds * f), &active, |i| {
                    finger(i, s + ds * f)
                })
            };
            let mut next = step_to(1.0);
            let mut frac = 1.0;
            // A finger not carrying the part may not penetrate more than the contact
            // tolerance, nor more than it already does: a step that would ends where it
            // reaches that depth (bisection on the step).
            let floor: Vec<f64> = states.iter().map(|f| (-tol).min(f.gap)).collect();
            let pen = |p: &Pose2, f: f64| {
                (0..k)
                    .filter(|i| !active.contains(i))
                    .map(|i| {
                        let (a, fi) = finger(i, s + ds * f);
                        self.finger_state(p, a, fi).gap - floor[i]
                    })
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
            st.pose = next;
            st.s = s + ds * frac;
            st.modes = Some(sol.modes);
            st.guess = twist_for(frac);
            self.record(run, st, &reported);
        }
        Ok(())
    }

    /// The reported mode and force of each finger for a solution.
    fn report_modes(&self, contacts: &[ContactGeom], sol: &Solution) -> Reported {
        let mut out = vec![ContactMode::Separate; contacts.len()];
        let mut forces = vec![Vector2::zeros(); contacts.len()];
        for (&i, f) in sol.modes.iter().map(|(i, _)| i).zip(&sol.forces) {
            forces[i] = *f;
        }
        for &(i, m) in &sol.modes {
            let slip = contacts[i].slip(&sol.twist).dot(&contacts[i].tangent());
            out[i] = match m {
                Mode::Stick => ContactMode::Stick,
                Mode::Slide(s) if s > 0 => ContactMode::SlideRight,
                Mode::Slide(_) => ContactMode::SlideLeft,
                Mode::Frictionless if slip.abs() <= 1e-9 => ContactMode::Stick,
                Mode::Frictionless if slip > 0.0 => ContactMode::SlideLeft,
                Mode::Frictionless => ContactMode::SlideRight,
            };
        }
        (out, forces)
    }

    fn record(&self, run: &mut PushTrajectory, st: &State, reported: &Reported) {
        let first = run.samples.is_empty();
        if !(self.settings.record_samples || first) {
            return;
        }
        let k = st.touching.len();
        let (modes, forces) = if reported.0.is_empty() {
            (vec![ContactMode::Separate; k], vec![Vector2::zeros(); k])
        } else {
            reported.clone()
        };
        run.samples.push(PushSample {
            travel: st.s,
            pose: st.pose,
            touching: st.touching.clone(),
            modes,
            forces,
        });
    }

    fn note_events(&self, run: &mut PushTrajectory, s: f64, touching: &mut [bool], now: &[bool]) {
        for i in 0..now.len() {
            if now[i] != touching[i] {
                run.events.push(ContactEvent {
                    travel: s,
                    finger: i,
                    made: now[i],
                });
                if now[i] {
                    run.first_contact.get_or_insert(s);
                }
            }
        }
        touching.copy_from_slice(now);
    }

    /// Gap and contact geometry of a finger centred at `a` (world) against the part at
    /// `pose` (finger velocity left zero).
    fn finger_state(&self, pose: &Pose2, a: Vector2<f64>, finger: super::Finger) -> FingerState {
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
        FingerState {
            gap: signed - finger.effective_radius(),
            geom: ContactGeom {
                contact: PointContact {
                    point: pose.rotate(c),
                    normal: pose.rotate(nb),
                    mu: finger.friction,
                },
                u: Vector2::zeros(),
            },
        }
    }

    /// Travel (≤ `max`) until a finger centred at `a` moving along `dir` touches the part
    /// at rest: geometry's `query::cast_finger` (parry shape cast on the exact boundary),
    /// finished by conservative advancement on the exact distance so that the finger ends
    /// within the contact tolerance.
    fn cast(
        &self,
        pose: &Pose2,
        a: Vector2<f64>,
        dir: Vector2<f64>,
        max: f64,
        finger: super::Finger,
    ) -> Option<f64> {
        let tol = self.settings.contact_tolerance;
        let r = finger.effective_radius();
        let hit = graspless_geometry::query::cast_finger(&self.part, pose, a, dir, r, max + 1e-9)?;
        // Back off a little and close the gap exactly.
        let mut s = (hit.distance - 1e-6 * self.part.radius()).max(0.0);
        for _ in 0..10_000 {
            let g = self.finger_state(pose, a + dir * s, finger).gap;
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
        finger: impl Fn(usize) -> (Vector2<f64>, super::Finger),
    ) -> Pose2 {
        let l = self.part.radius();
        for _ in 0..4 {
            let st: Vec<FingerState> = active
                .iter()
                .map(|&i| {
                    let (a, f) = finger(i);
                    self.finger_state(&pose, a, f)
                })
                .collect();
            if st
                .iter()
                .all(|f| f.gap.abs() < 1e-3 * self.settings.contact_tolerance)
            {
                break;
            }
            // Rows d gap / d (x, y, θ L): the contact's normal wrench, scaled.
            let rows: Vec<[f64; 3]> = st
                .iter()
                .map(|f| {
                    let w = f.geom.contact.wrench(1.0, 0.0);
                    [w.fx, w.fy, w.torque / l]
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
