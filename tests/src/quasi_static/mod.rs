//! A deliberately independent quasi-static pusher: a part on its support pushed by one or
//! more round (or point) fingers with friction that translate rigidly together, sharing no
//! code with `graspless-quasistatic-push` or `graspless_geometry::{support, contact, query}`.
//! It judges the virtual-fence plans (`tests/tests/fence_reference.rs`) and the gripper's
//! execution of them, its finger paths replayed move by move (`gripper.rs`,
//! `tests/tests/gripper_reference.rs`).
//!
//! - **Its own support.** The [`CellCloud`] of the part (built from [`Part::contains`] and
//!   [`Part::density_at`] only) carries the support pressure: the weight of each cell
//!   ([`Pressure::Weight`]) or its area ([`Pressure::Uniform`]). Its friction power
//!   `P(ξ) = Σ m_i |v_i(ξ)|` per unit μg, each cell's speed taken to second order over the
//!   cell (`power.rs`).
//! - **Its own contacts.** The part's [`Outline`] from its file shape, grown by the finger
//!   radius; contact modes with complementarity conditions (`contact.rs`): frictionless
//!   fingers (normal force ≥ 0, gap opening), Coulomb fingers (stick, slide either way),
//!   point fingers at corners (pinned with the force in the corner's cone, sliding onto
//!   either facet, leaving).
//! - **Its own solve.** For every combination of the touching fingers' modes, the twist that
//!   balances the support's friction with the contact forces (the minimum of `P` on the
//!   mode's velocity constraints — Mason's minimum-power principle — when the generators
//!   are the constraint rows; a root otherwise). Of the combinations whose signs all hold,
//!   the one of least power moves the part (for frictionless fingers the minimum-power
//!   motion; for frictional ones this resolves the rare ambiguity by the same rule).
//! - **Its own integrator.** Classical RK4 on the world pose against the finger travel `s`
//!   (the fingers move at unit speed), the mode held over a step; steps of at most
//!   [`PusherSettings::max_step`], [`PusherSettings::max_turn`] of turn and
//!   [`PusherSettings::max_slip`] of slip at a contact. A step that would let a finger
//!   penetrate, carry a finger past a corner, or break a sign of its mode is cut back to the
//!   event (regula falsi on the step), and the modes are chosen anew. Approaches with no
//!   contact are one exact cast.
//!
//! Accuracy (checked in `tests/tests/reference_pusher.rs`): closed forms to 1e-9 m
//! (translation through a symmetric part's centre, a disk straight under one finger, a
//! frictionless finger's off-centre disk path `x = R (sin φ − sin φ₀)`,
//! `tan(φ/2) = tan(φ₀/2) e^{s/R}`); the fence equilibrium of the §3.6 triangle to 1e-7 rad;
//! the pressure-dependent travel of a push to the cloud's convergence (see that file).

mod contact;
mod gripper;
mod power;

use crate::cell_cloud::CellCloud;
use crate::outline::Outline;
pub use crate::outline::OutlineError;
use contact::{assemble, Contact, Feature, Mode};
use graspless_core_types::Pose2;
use graspless_geometry::Part;
pub use gripper::{GripperReplay, ReplayedMove, TRANSIT_SAMPLE};
use nalgebra::{Vector2, Vector3};
use power::{Power, Solved};

type V2 = Vector2<f64>;
type V3 = Vector3<f64>;

/// The fingers: all alike.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Fingers {
    /// Radius (m, ≥ 0; 0 is a point finger).
    pub radius: f64,
    /// Coulomb friction between finger and part (≥ 0).
    pub friction: f64,
}

impl Fingers {
    /// Frictionless point fingers (the thesis's fence).
    pub const POINT: Fingers = Fingers {
        radius: 0.0,
        friction: 0.0,
    };
}

/// The support pressure.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Pressure {
    /// Proportional to the part's areal density (its weight).
    Weight,
    /// Uniform over the part's area (the same total).
    Uniform,
}

/// Resolution of the reference.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct PusherSettings {
    /// Cells across the part's bounding square (default 40).
    pub cells: usize,
    /// Refinements of cells cut by the boundary or a density jump (default 3).
    pub depth: u32,
    /// Largest finger travel per step (m, default 5e-3; at most 5e-3, half the relaxation
    /// length of the drift correction).
    pub max_step: f64,
    /// Largest turn of the part per step (rad, default 0.03).
    pub max_turn: f64,
    /// Largest slip of a finger along a sampled curve per step (m, default 2.5e-4: a step
    /// slides over many facets, whose normals RK4 samples at four stages; straight facets
    /// need no limit).
    pub max_slip: f64,
    /// Largest change of the twist over a step, relative to its size or to a tenth of the
    /// finger speed, whichever is larger (default 0.05; a step that changes it more is
    /// halved).
    pub max_change: f64,
    /// Step budget of one push (default 20 000; a push of 40 part radii takes about 700,
    /// and a step at most ~150 solves of the mode: the work of a push is bounded, and a
    /// push that spends it ends in [`QuasiStaticError::StepBudget`]).
    pub max_steps: usize,
}

impl Default for PusherSettings {
    fn default() -> Self {
        Self {
            cells: 40,
            depth: 3,
            max_step: 5e-3,
            max_turn: 0.03,
            max_slip: 2.5e-4,
            max_change: 0.05,
            max_steps: 20_000,
        }
    }
}

/// Why a reference push failed.
#[derive(Debug, Clone, PartialEq)]
pub enum QuasiStaticError {
    /// The outline could not be built.
    Outline(OutlineError),
    /// Non-finite or out-of-range input.
    Input(String),
    /// No combination of contact modes is consistent.
    NoMode {
        /// Finger travel (m).
        travel: f64,
    },
    /// More steps than [`PusherSettings::max_steps`].
    StepBudget {
        /// Finger travel reached (m).
        travel: f64,
    },
}

impl std::fmt::Display for QuasiStaticError {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        match self {
            Self::Outline(e) => write!(f, "{e}"),
            Self::Input(why) => write!(f, "reference pusher: {why}"),
            Self::NoMode { travel } => {
                write!(
                    f,
                    "reference pusher: no consistent contact mode at travel {travel} m"
                )
            }
            Self::StepBudget { travel } => {
                write!(
                    f,
                    "reference pusher: step budget spent at travel {travel} m"
                )
            }
        }
    }
}

impl std::error::Error for QuasiStaticError {}

impl From<OutlineError> for QuasiStaticError {
    fn from(e: OutlineError) -> Self {
        Self::Outline(e)
    }
}

/// A finger starting or ending contact.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct ContactChange {
    /// Finger travel (m).
    pub travel: f64,
    /// The finger's index.
    pub finger: usize,
    /// Contact made (`true`) or broken.
    pub made: bool,
}

/// One sample of a push.
#[derive(Debug, Clone, PartialEq)]
pub struct PushSample {
    /// Finger travel (m).
    pub travel: f64,
    /// The part's pose.
    pub pose: Pose2,
    /// The force of each finger on the part over the step that starts here (world, N).
    pub forces: Vec<V2>,
}

/// The reference's account of one push.
#[derive(Debug, Clone, PartialEq)]
pub struct ReferencePush {
    /// The part's pose at the end.
    pub final_pose: Pose2,
    /// Contacts made and broken, in order.
    pub changes: Vec<ContactChange>,
    /// Which fingers touch at the end.
    pub touching_at_end: Vec<bool>,
    /// Every finger touches at the end and none let go after all had touched (§3.1.2).
    pub complete: bool,
    /// The largest gap (m) that a finger opened after all had touched (0 if none let go).
    pub max_lift: f64,
    /// The trajectory (one sample per step).
    pub samples: Vec<PushSample>,
    /// Largest normal force of a finger (N).
    pub peak_normal_force: f64,
    /// Integration steps.
    pub steps: usize,
    /// Times the fingers moved on with the part at rest because no mode could move it
    /// (facet boundaries of sampled curves): by 1e-9 of the part's size, doubling while it
    /// stays stuck, at most 1e-4 of it.
    pub nudges: usize,
    /// Times no mode held its signs and the least violating one (by less than 1e-6) moved
    /// the part (a finger touching with zero force and zero gap rate).
    pub ties: usize,
}

/// The reference quasi-static pusher of one part on its support with given fingers.
#[derive(Debug, Clone)]
pub struct ReferencePusher {
    outline: Outline,
    power: Power,
    cloud_points: usize,
    fingers: Fingers,
    settings: PusherSettings,
    scale: f64,
    mu_g: f64,
    width: f64,
    touch: f64,
    curved: bool,
}

/// Finger travel (m) below which a step counts as no progress, relative to the scale.
const NO_PROGRESS: f64 = 1e-13;
/// A finger touches when its gap is below this, relative to the scale (RK4 keeps touching
/// fingers on straight facets within ~1e-9 of it, the drift correction pulling them back),
/// plus twice the gap a step's slip over a sampled curve's facets can open
/// (`max_slip × turn per facet`).
const TOUCH: f64 = 1e-7;
/// A finger that carried the part over the last step still touches within this gap
/// (relative to the scale).
const KEEP: f64 = 1e-5;
/// Sign margins (forces relative to the weight, speeds to the finger's) a mode may miss by
/// rounding when it is chosen (and within a step on a polygon before the step is cut
/// there); by how much the least violating mode may miss when none holds; and, on sampled
/// curves, how far a sign may go wrong within a step (a contact lets go at most 1e-6 of the
/// weight late: the facets' normals flip a grazing contact's signs back and forth at that
/// level — near a rest the driving forces are as small, so a polygon keeps the tight bound).
const SIGN: f64 = 1e-9;
const TIE: f64 = 1e-6;
/// The nudge (relative to the scale) and how many a push may take.
const NUDGE: f64 = 1e-9;
const MAX_NUDGES: usize = 2000;
/// A touching point finger this close to a corner (relative) is at the corner.
const AT_CORNER: f64 = 1e-6;

impl ReferencePusher {
    /// A reference for `part` with support friction `mu` and gravity `g` (they scale the
    /// reported forces only: quasi-static motion does not depend on them).
    pub fn new(
        part: &Part,
        mu: f64,
        g: f64,
        fingers: Fingers,
        pressure: Pressure,
        settings: PusherSettings,
    ) -> Result<Self, QuasiStaticError> {
        let ok = |v: f64| v.is_finite() && v >= 0.0;
        if !(settings.max_step > 0.0 && settings.max_step <= 5e-3) {
            return Err(QuasiStaticError::Input(format!(
                "max_step must be in (0, 5e-3] m, got {}",
                settings.max_step
            )));
        }
        if !(ok(fingers.friction) && ok(mu * g) && settings.cells > 0) {
            return Err(QuasiStaticError::Input(format!(
                "finger friction {} and μg {} must be finite and ≥ 0",
                fingers.friction,
                mu * g
            )));
        }
        let outline = Outline::new(part, fingers.radius)?;
        let cloud = if fingers.radius > 0.0 {
            CellCloud::clipped(
                part,
                &Outline::new(part, 0.0)?,
                settings.cells,
                settings.depth,
            )
        } else {
            CellCloud::clipped(part, &outline, settings.cells, settings.depth)
        };
        let scale = outline.radius();
        let points: Vec<(f64, f64)> = cloud
            .points
            .iter()
            .map(|p| (p.x + cloud.com.x, p.y + cloud.com.y))
            .collect();
        let area: f64 = cloud.areas.iter().sum();
        let weights: Vec<f64> = match pressure {
            Pressure::Weight => cloud.masses.clone(),
            Pressure::Uniform => cloud.areas.iter().map(|a| a / area * cloud.mass).collect(),
        };
        let power = Power::new(&points, &weights, &cloud.spreads, scale);
        let width = outline.min_width();
        let facet_turn = (0..outline.len())
            .filter(|&k| !outline.is_corner(k))
            .map(|k| {
                let (a, b) = (outline.normal(k + outline.len() - 1), outline.normal(k));
                (a.x * b.y - a.y * b.x).abs()
            })
            .fold(0.0, f64::max);
        let touch = TOUCH * scale.min(width) + 2.0 * settings.max_slip * facet_turn;
        Ok(Self {
            curved: facet_turn > 0.0,
            touch,
            outline,
            power,
            cloud_points: points.len(),
            fingers,
            settings,
            scale,
            mu_g: mu * g,
            width,
        })
    }

    /// The outline the fingers meet.
    pub fn outline(&self) -> &Outline {
        &self.outline
    }

    /// Whether the outline samples a curve (arcs, ellipses, disks, or a grown finger): rests
    /// are then resolved to about a facet (≈ 1e-4 rad, `tests/tests/fence_reference.rs`).
    pub fn curved(&self) -> bool {
        self.curved
    }

    /// Number of cells in the cloud.
    pub fn cloud_points(&self) -> usize {
        self.cloud_points
    }

    /// One push of the virtual fence: fingers `A₁` at the agent frame's origin and `A₂` at
    /// `(x_a2, y_a2)` in it move `distance` along its +Y.
    pub fn fence_push(
        &self,
        part_pose: Pose2,
        agent_pose: &Pose2,
        spacing: (f64, f64),
        distance: f64,
    ) -> Result<ReferencePush, QuasiStaticError> {
        let dir = agent_pose.rotate(Vector2::new(0.0, 1.0));
        let fingers = [
            agent_pose.position(),
            agent_pose.transform_point(Vector2::new(spacing.0, spacing.1)),
        ];
        self.push(part_pose, &fingers, dir, distance)
    }

    /// Pushes along a polyline: the fingers keep their offsets `fingers` (world, from the
    /// path's origin) while the origin runs through `waypoints` (world), one straight push
    /// per segment.
    pub fn push_path(
        &self,
        part_pose: Pose2,
        fingers: &[V2],
        waypoints: &[V2],
    ) -> Result<Vec<ReferencePush>, QuasiStaticError> {
        let mut pose = part_pose;
        let mut out = Vec::new();
        for w in waypoints.windows(2) {
            let d = w[1] - w[0];
            let at: Vec<V2> = fingers.iter().map(|f| w[0] + f).collect();
            let run = self.push(pose, &at, d / d.norm(), d.norm())?;
            pose = run.final_pose;
            out.push(run);
        }
        Ok(out)
    }

    /// One straight push: the fingers start at `fingers` (world) and move `distance` along
    /// the unit direction `dir`; the part starts at `part_pose`.
    pub fn push(
        &self,
        part_pose: Pose2,
        fingers: &[V2],
        dir: V2,
        distance: f64,
    ) -> Result<ReferencePush, QuasiStaticError> {
        let finite = [
            part_pose.x,
            part_pose.y,
            part_pose.theta,
            dir.x,
            dir.y,
            distance,
        ]
        .iter()
        .all(|v| v.is_finite())
            && fingers.iter().all(|f| f.x.is_finite() && f.y.is_finite());
        if !finite || distance < 0.0 || (dir.norm() - 1.0).abs() > 1e-9 || fingers.is_empty() {
            return Err(QuasiStaticError::Input(
                "finite pose, fingers and distance ≥ 0, a unit direction".into(),
            ));
        }
        let l = self.scale;
        let nf = fingers.len();
        let mut run = ReferencePush {
            final_pose: part_pose,
            changes: Vec::new(),
            touching_at_end: vec![false; nf],
            complete: false,
            max_lift: 0.0,
            samples: Vec::new(),
            peak_normal_force: 0.0,
            steps: 0,
            nudges: 0,
            ties: 0,
        };
        let mut pose = part_pose;
        let mut s = 0.0;
        let mut was = vec![false; nf];
        let mut all_since = false;
        let mut broke = false;
        let mut guess = V3::zeros();
        let mut h_next = self.settings.max_step;
        let mut last: Option<(Vec<Option<Feature>>, Vec<Mode>)> = None;
        // Fingers whose mode carried the part over the last step: they stay in contact
        // until a mode lets them go (drift is pulled back by the Baumgarte term).
        let mut carrying = vec![false; nf];
        let mut stuck = 0i32;
        loop {
            let state = self.classify(&pose, fingers, dir, s, &carrying);
            for (c, st) in carrying.iter_mut().zip(&state) {
                *c &= st.0;
            }
            for i in 0..nf {
                if state[i].0 != was[i] {
                    run.changes.push(ContactChange {
                        travel: s,
                        finger: i,
                        made: state[i].0,
                    });
                    if !state[i].0 && all_since {
                        broke = true;
                    }
                }
                was[i] = state[i].0;
            }
            if all_since {
                for (i, f) in fingers.iter().enumerate() {
                    if !was[i] {
                        let c = pose.inverse_transform_point(f + dir * s);
                        run.max_lift = run.max_lift.max(self.outline.nearest(c).distance);
                    }
                }
            }
            all_since |= was.iter().all(|t| *t);
            if s >= distance {
                break;
            }
            run.steps += 1;
            if run.steps > self.settings.max_steps {
                return Err(QuasiStaticError::StepBudget { travel: s });
            }
            if was.iter().all(|t| !t) {
                // Nothing touches: the part rests until the first finger reaches it.
                let ub = pose.inverse_rotate(dir);
                let hit = (0..nf)
                    .filter_map(|i| {
                        let c = pose.inverse_transform_point(fingers[i] + dir * s);
                        self.outline.cast(c, ub, distance - s)
                    })
                    .fold(None, |a: Option<f64>, h| Some(a.map_or(h, |a| a.min(h))));
                run.samples.push(PushSample {
                    travel: s,
                    pose,
                    forces: vec![V2::zeros(); nf],
                });
                s = hit.map_or(distance, |h| s + h);
                continue;
            }
            let features: Vec<Option<Feature>> = state.iter().map(|t| t.1).collect();
            // Frictionless fingers on runs: the problem is convex, so modes whose signs hold
            // are its unique minimum; the last step's modes, if they still hold, need no
            // search.
            let convex = self.fingers.friction == 0.0
                && features
                    .iter()
                    .flatten()
                    .all(|f| matches!(f, Feature::Run(_)));
            let kept = last
                .as_ref()
                .filter(|(f, _)| convex && *f == features)
                .and_then(|(_, modes)| {
                    let contacts = self.contacts(&pose, fingers, dir, s, &features, modes);
                    let (solved, margin, forces) = self.solve(&contacts, &guess)?;
                    (margin >= -SIGN).then(|| (modes.clone(), solved, forces, margin))
                });
            let mut candidates = match kept {
                Some(c) => vec![c],
                None => {
                    let all = self.solved_modes(&pose, fingers, dir, s, &features, &guess);
                    let held: Vec<_> = all.iter().filter(|c| c.3 >= -SIGN).cloned().collect();
                    if held.is_empty() {
                        // A degenerate contact (a finger touching with zero force and zero
                        // gap rate): every mode misses a sign by rounding; the least
                        // violating one, if it misses by less than `TIE`, moves the part.
                        let best = all.into_iter().max_by(|a, b| a.3.total_cmp(&b.3));
                        match best {
                            Some(c) if c.3 >= -TIE => {
                                run.ties += 1;
                                vec![c]
                            }
                            _ => return Err(QuasiStaticError::NoMode { travel: s }),
                        }
                    } else {
                        held
                    }
                }
            };
            candidates.sort_by(|a, b| a.1.power.total_cmp(&b.1.power));
            let mut moved = false;
            for (modes, solved, forces, margin) in &candidates {
                let base = if self.curved { TIE } else { SIGN };
                let slack = base + 2.0 * (-margin).max(0.0);
                if let Some((next, travel)) = self.step(
                    &pose,
                    fingers,
                    dir,
                    s,
                    distance,
                    &features,
                    modes,
                    solved,
                    &mut h_next,
                    slack,
                ) {
                    if travel - s > NO_PROGRESS * l || travel >= distance {
                        run.samples.push(PushSample {
                            travel: s,
                            pose,
                            forces: self
                                .world_forces(&pose, fingers, dir, s, &features, modes, solved),
                        });
                        let progress = travel - s;
                        pose = next;
                        s = travel;
                        guess = solved.xi;
                        last = Some((features.clone(), modes.clone()));
                        let mut m = modes.iter();
                        for (i, f) in features.iter().enumerate() {
                            carrying[i] = f.is_some() && m.next() != Some(&Mode::Separate);
                        }
                        run.peak_normal_force = forces
                            .iter()
                            .fold(run.peak_normal_force, |a, f| a.max(f * self.mu_g));
                        moved = true;
                        if progress > 1e-6 * self.width.min(l) {
                            stuck = 0;
                        }
                        break;
                    }
                }
            }
            if !moved {
                // A facet boundary of a sampled curve where the normal's jump flips every
                // mode at once: the fingers move on with the part at rest, by 1e-9 of the
                // part's size, doubling while the part stays stuck (at most 1e-4 of it).
                run.nudges += 1;
                if run.nudges > MAX_NUDGES {
                    return Err(QuasiStaticError::NoMode { travel: s });
                }
                let fine = self.width.min(l);
                s = (s + (NUDGE * fine * 2f64.powi(stuck)).min(1e-4 * fine)).min(distance);
                stuck += 1;
            }
        }
        run.samples.push(PushSample {
            travel: s,
            pose,
            forces: vec![V2::zeros(); nf],
        });
        run.final_pose = pose;
        run.touching_at_end = was.clone();
        run.complete = was.iter().all(|t| *t) && !broke;
        Ok(run)
    }

    /// For each finger at travel `s`: whether it touches, and where.
    fn classify(
        &self,
        pose: &Pose2,
        fingers: &[V2],
        dir: V2,
        s: f64,
        carrying: &[bool],
    ) -> Vec<(bool, Option<Feature>)> {
        // Distances are judged against the part's smaller size (a sliver's width).
        let fine = self.scale.min(self.width);
        fingers
            .iter()
            .zip(carrying)
            .map(|(f, carries)| {
                let c = pose.inverse_transform_point(f + dir * s);
                let near = self.outline.nearest(c);
                let tol = if *carries { KEEP * fine } else { self.touch };
                if near.distance > tol {
                    return (false, None);
                }
                let k = near.facet;
                let corner = [k, k + 1].into_iter().find(|&v| {
                    self.outline.is_corner(v)
                        && (c - self.outline.vertex(v)).norm() <= AT_CORNER * fine
                });
                let feature = match corner {
                    Some(v) => Feature::Corner(v % self.outline.len()),
                    None => Feature::Run(self.outline.run_of(k)),
                };
                (true, Some(feature))
            })
            .collect()
    }

    /// The contacts of the touching fingers in `modes` at `(pose, s)`.
    fn contacts(
        &self,
        pose: &Pose2,
        fingers: &[V2],
        dir: V2,
        s: f64,
        features: &[Option<Feature>],
        modes: &[Mode],
    ) -> Vec<Contact> {
        let u = pose.inverse_rotate(dir);
        let mut out = Vec::new();
        let mut m = modes.iter();
        for (f, feat) in fingers.iter().zip(features) {
            if let Some(feature) = feat {
                out.push(Contact {
                    c: pose.inverse_transform_point(f + dir * s),
                    u,
                    feature: *feature,
                    mode: *m.next().expect("one mode per touching finger"),
                });
            }
        }
        out
    }

    /// Every combination of modes of the touching fingers at `(pose, s)` that solves, with
    /// its solution, normal forces (per unit μg) and sign margin.
    #[allow(clippy::type_complexity)]
    fn solved_modes(
        &self,
        pose: &Pose2,
        fingers: &[V2],
        dir: V2,
        s: f64,
        features: &[Option<Feature>],
        guess: &V3,
    ) -> Vec<(Vec<Mode>, Solved, Vec<f64>, f64)> {
        let mu = self.fingers.friction;
        let options: Vec<Vec<Mode>> = features
            .iter()
            .flatten()
            .map(|f| Mode::options(f, mu))
            .collect();
        let u = pose.inverse_rotate(dir);
        let start = if guess.norm() > 0.0 {
            *guess
        } else {
            V3::new(u.x, u.y, 0.0)
        };
        let mut out = Vec::new();
        let total: usize = options.iter().map(|o| o.len()).product();
        for code in 0..total {
            let mut rest = code;
            let modes: Vec<Mode> = options
                .iter()
                .map(|o| {
                    let m = o[rest % o.len()];
                    rest /= o.len();
                    m
                })
                .collect();
            let contacts = self.contacts(pose, fingers, dir, s, features, &modes);
            if let Some((solved, margin, forces)) = self.solve(&contacts, &start) {
                out.push((modes, solved, forces, margin));
            }
        }
        out
    }

    /// Solves the contacts' modes; returns the solution (with the statically indeterminate
    /// multipliers of two sticking contacts chosen to maximise the margin), the sign margin
    /// and the normal forces per unit μg.
    fn solve(&self, contacts: &[Contact], guess: &V3) -> Option<(Solved, f64, Vec<f64>)> {
        let (l, mu, w) = (self.scale, self.fingers.friction, self.power.total());
        let asm = assemble(&self.outline, contacts, l, mu);
        let mut solved = asm.system.solve(&self.power, guess)?;
        let margin_of = |lam: &[f64]| asm.margin(contacts, &solved.xi, lam, l, mu, w);
        if let Some(z) = solved.null.clone() {
            // λ + t z all balance: take the t of the largest margin (a scan, then golden
            // section around the best sample).
            let span = 10.0 * (1.0 + solved.lambda.iter().map(|v| v.abs()).fold(0.0, f64::max));
            let at = |t: f64| -> Vec<f64> {
                solved
                    .lambda
                    .iter()
                    .zip(&z)
                    .map(|(a, b)| a + t * b)
                    .collect()
            };
            let n = 400;
            let (mut best, mut bm) = (0.0, f64::NEG_INFINITY);
            for i in 0..=n {
                let t = span * (2.0 * i as f64 / n as f64 - 1.0);
                let m = margin_of(&at(t));
                if m > bm {
                    (best, bm) = (t, m);
                }
            }
            let (mut a, mut b) = (best - span / n as f64 * 2.0, best + span / n as f64 * 2.0);
            let gr = 0.5 * (5f64.sqrt() - 1.0);
            for _ in 0..60 {
                let (c, d) = (b - gr * (b - a), a + gr * (b - a));
                if margin_of(&at(c)) > margin_of(&at(d)) {
                    b = d;
                } else {
                    a = c;
                }
            }
            let t = 0.5 * (a + b);
            solved.lambda = at(if margin_of(&at(t)) >= bm { t } else { best });
        }
        let margin = margin_of(&solved.lambda);
        let forces = asm.normal_forces(contacts, &solved.lambda);
        Some((solved, margin, forces))
    }

    /// The force of each finger on the part (world, N) in `modes` solved as `solved`.
    #[allow(clippy::too_many_arguments)]
    fn world_forces(
        &self,
        pose: &Pose2,
        fingers: &[V2],
        dir: V2,
        s: f64,
        features: &[Option<Feature>],
        modes: &[Mode],
        solved: &Solved,
    ) -> Vec<V2> {
        let contacts = self.contacts(pose, fingers, dir, s, features, modes);
        let asm = assemble(&self.outline, &contacts, self.scale, self.fingers.friction);
        let mut body = asm
            .forces(&contacts, &solved.lambda, self.fingers.friction)
            .into_iter();
        features
            .iter()
            .map(|f| match f {
                Some(_) => pose.rotate(body.next().expect("a force")) * self.mu_g,
                None => V2::zeros(),
            })
            .collect()
    }

    /// The world pose rate (per unit travel) of the mode at `(pose, s)`, and the solution.
    #[allow(clippy::too_many_arguments)]
    fn rate(
        &self,
        pose: &Pose2,
        fingers: &[V2],
        dir: V2,
        s: f64,
        features: &[Option<Feature>],
        modes: &[Mode],
        guess: &V3,
    ) -> Option<(V3, Solved)> {
        let contacts = self.contacts(pose, fingers, dir, s, features, modes);
        let asm = assemble(&self.outline, &contacts, self.scale, self.fingers.friction);
        let solved = asm.system.solve(&self.power, guess)?;
        let v = pose.rotate(Vector2::new(solved.xi.x, solved.xi.y));
        Some((V3::new(v.x, v.y, solved.xi.z / self.scale), solved))
    }

    /// Events of a step: the smallest of the normalised conditions that must stay ≥ 0 —
    /// untouched fingers outside the outline, the mode's signs, fingers on their runs.
    #[allow(clippy::too_many_arguments)]
    fn event(
        &self,
        pose: &Pose2,
        fingers: &[V2],
        dir: V2,
        s: f64,
        features: &[Option<Feature>],
        modes: &[Mode],
        guess: &V3,
        slack: f64,
    ) -> Option<f64> {
        let l = self.scale;
        let mut worst = f64::INFINITY;
        let mut m = modes.iter();
        for (f, feat) in fingers.iter().zip(features) {
            let c = pose.inverse_transform_point(f + dir * s);
            match feat {
                None => worst = worst.min(self.outline.nearest(c).distance / l),
                Some(feature) => {
                    let mode = m.next().expect("a mode");
                    if *mode == Mode::Separate {
                        worst = worst.min((self.outline.nearest(c).distance + self.touch) / l);
                    }
                    if let (Feature::Run(run), false) = (feature, *mode == Mode::Separate) {
                        worst = worst.min(self.outline.run_margin(c, *run) / l + 1e-9);
                    }
                }
            }
        }
        let contacts = self.contacts(pose, fingers, dir, s, features, modes);
        let (_, margin, _) = self.solve(&contacts, guess)?;
        Some(worst.min(margin + slack))
    }

    /// One RK4 step of the mode from `(pose, s)`, cut back to the first event. Returns the
    /// new pose and travel.
    #[allow(clippy::too_many_arguments)]
    fn step(
        &self,
        pose: &Pose2,
        fingers: &[V2],
        dir: V2,
        s: f64,
        distance: f64,
        features: &[Option<Feature>],
        modes: &[Mode],
        solved: &Solved,
        h_next: &mut f64,
        slack: f64,
    ) -> Option<(Pose2, f64)> {
        let set = &self.settings;
        let l = self.scale;
        let contacts = self.contacts(pose, fingers, dir, s, features, modes);
        let asm = assemble(&self.outline, &contacts, l, self.fingers.friction);
        let slip = asm.slip(&contacts, &solved.xi, l);
        let omega = solved.xi.z.abs() / l;
        let mut h = set.max_step.min(distance - s).min(*h_next);
        if omega * h > set.max_turn {
            h = set.max_turn / omega;
        }
        if self.curved && slip * h > set.max_slip {
            h = set.max_slip / slip;
        }
        // An untouched finger may not jump across the part within a step.
        let speed = 1.0 + solved.xi.xy().norm() + omega * (l + 2.0 * self.outline.radius());
        for (f, feat) in fingers.iter().zip(features) {
            if feat.is_none() {
                let c = pose.inverse_transform_point(f + dir * s);
                let gap = self.outline.nearest(c).distance;
                h = h.min(gap.max(0.5 * self.width) / speed);
            }
        }
        let xi0 = solved.xi;
        let scaled = |k: &V3| V3::new(k.x, k.y, k.z * l);
        // RK4 over the fraction `f` of a step `h`, with the relative change of the twist
        // between its first and last stage.
        let advance = |h: f64, f: f64| -> Option<(Pose2, f64)> {
            let dt = h * f;
            let add = |q: &Pose2, k: &V3, c: f64| {
                Pose2::new(q.x + c * k.x, q.y + c * k.y, q.theta + c * k.z)
            };
            let (k1, s1) = self.rate(pose, fingers, dir, s, features, modes, &xi0)?;
            let (k2, s2) = self.rate(
                &add(pose, &k1, dt / 2.0),
                fingers,
                dir,
                s + dt / 2.0,
                features,
                modes,
                &s1.xi,
            )?;
            let (k3, s3) = self.rate(
                &add(pose, &k2, dt / 2.0),
                fingers,
                dir,
                s + dt / 2.0,
                features,
                modes,
                &s2.xi,
            )?;
            let (k4, _) = self.rate(
                &add(pose, &k3, dt),
                fingers,
                dir,
                s + dt,
                features,
                modes,
                &s3.xi,
            )?;
            let mut change = (scaled(&k4) - scaled(&k1)).norm() / scaled(&k1).norm().max(0.1);
            // Near a rest the spin is a small part of the twist that relaxes over lengths
            // far shorter than the step: RK4 would overshoot it. On a polygon its own
            // relative change is bounded too, while the step turns the part by more than
            // 1e-9 rad (below that the spin is rounding noise). Not on a sampled curve:
            // there the spin jumps sign from facet to facet (a disk under a finger turns
            // by ±1e-3 rad per metre), and bounding it halved the steps to nothing.
            if !self.curved && k1.z.abs() * dt > 1e-9 {
                change = change.max(0.1 * (k4.z - k1.z).abs() / k1.z.abs());
            }
            Some((
                add(pose, &(k1 + k2 * 2.0 + k3 * 2.0 + k4), dt / 6.0),
                change,
            ))
        };
        // Halve the step until the twist changes little over it.
        let mut first = None;
        for _ in 0..40 {
            match advance(h, 1.0) {
                Some((q, change)) if change <= set.max_change || h <= 1e-9 * l => {
                    first = Some(q);
                    break;
                }
                Some(_) => h *= 0.5,
                None => break,
            }
        }
        *h_next = (2.0 * h).min(set.max_step);
        let value = |f: f64| -> Option<(Pose2, f64)> {
            let q = if f == 1.0 { first? } else { advance(h, f)?.0 };
            let e = self.event(&q, fingers, dir, s + h * f, features, modes, &xi0, slack)?;
            Some((q, e))
        };
        let full = value(1.0);
        if let Some((q, e)) = full {
            if e >= 0.0 {
                return Some((q, s + h));
            }
        }
        // Cut back: regula falsi (Illinois) on the fraction; a failed solve counts as an
        // event.
        let (mut lo, mut hi) = (0.0, 1.0);
        let (mut flo, mut fhi) = (1e-9, full.map_or(-1.0, |v| v.1));
        let mut best = (*pose, 0.0);
        for it in 0..80 {
            let mid = if it % 4 == 3 || !(flo > fhi) {
                0.5 * (lo + hi)
            } else {
                (lo * fhi - hi * flo) / (fhi - flo)
            };
            let mid = mid.clamp(lo + 1e-3 * (hi - lo), hi - 1e-3 * (hi - lo));
            match value(mid) {
                Some((q, e)) if e >= 0.0 => {
                    lo = mid;
                    flo = e;
                    best = (q, mid);
                    fhi *= 0.5;
                }
                other => {
                    hi = mid;
                    fhi = other.map_or(-1.0, |v| v.1);
                    flo *= 0.5;
                }
            }
            if (hi - lo) * h <= NO_PROGRESS * l || (best.1 > 0.0 && flo < 1e-12) {
                break;
            }
        }
        Some((best.0, s + h * best.1))
    }
}
