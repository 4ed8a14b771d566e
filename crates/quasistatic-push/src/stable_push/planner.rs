//! The time-optimal planner (§2.3, generalised to any r, ω, v as sketched in §2.3.4).
//!
//! # The closed forms
//!
//! Express the goal in the start frame, `(x, y, θ)`, and let `Φ = θ mod 2π`. Every R
//! motion keeps the COR fixed, so the displacement of an R motion from heading `a` to `b` is
//! `r (e(b) − e(a))` with `e(φ) = (cos φ, sin φ)`, and a P motion of length `ℓ` at heading
//! `ψ` moves by `ℓ h(ψ)` with `h(ψ) = (−sin ψ, cos ψ)`. What the P motions must cover is
//! therefore the vector between the two CORs,
//!
//! `D = COR₂ − COR₁ = (x − r cos θ + r, y − r sin θ)`.
//!
//! - **RPR** (Theorem 2.4, eq. (2.43) with ERRATA 1): turn to the heading of `D`,
//!   `ᾱ = atan2(−D_x, D_y) mod 2π`; push `|D|`; turn `(Φ − ᾱ) mod 2π`. Time
//!   `(ᾱ + (Φ − ᾱ) mod 2π)/ω + |D|/v`. It always exists; its forms R, P, RP, PR appear when
//!   a segment has zero length.
//! - **PRP** (Theorem 2.5, eqs. (2.44)–(2.45) with ERRATA 2, 4): push `ℓ₁` at the start
//!   heading, turn `Φ`, push `ℓ₂` at the goal heading, with `ℓ₁ h(0) + ℓ₂ h(Φ) = D`:
//!   `ℓ₂ = −D_x / sin Φ`, `ℓ₁ = D_y − ℓ₂ cos Φ`. It exists when both are non-negative (this
//!   is the thesis's `y_cl ≥ 0` / `y_cu ≥ 0` and `x_f ≶ −1 + cos θ_f` at r = 1); at `Φ = π`
//!   it degenerates to PR or RP (case (d)) and at `Φ = 0` to P (case (c)).
//!
//! The fastest of the two is returned. That nothing longer is faster (Theorem 2.2, which the
//! thesis claims for general r, ω, v without proof) is checked numerically by the
//! brute-force search in `tests/tests/stable_push_optimality.rs`.

use super::{
    Motion, PushPrimitives, Segment, Sequence, StablePushError, StablePushRequest,
    StablePushSettings, SwitchedTrajectory,
};
use graspless_core_types::{angle::wrap_two_pi, GoalError, Pose2};
use serde::{Deserialize, Serialize};
use std::f64::consts::TAU;
use std::fmt;

/// Angles within this of 0 or 2π (rad) are treated as 0: a goal orientation 1e-12 rad short
/// of a full turn is reached without the full turn.
pub const ANGLE_TOLERANCE: f64 = 1e-12;

/// Lengths below this fraction of `r + |goal − start|` are treated as zero.
pub const RELATIVE_LENGTH_TOLERANCE: f64 = 1e-12;

/// The two three-segment candidate families (§2.3.3).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, Serialize, Deserialize)]
pub enum Family {
    /// Rotate–push–rotate (Theorem 2.4, eq. (2.43)).
    #[serde(rename = "RPR")]
    Rpr,
    /// Push–rotate–push (Theorem 2.5, eqs. (2.44)–(2.49)).
    #[serde(rename = "PRP")]
    Prp,
}

impl Family {
    /// The family's three motions.
    pub fn motions(self) -> [Motion; 3] {
        match self {
            Family::Rpr => [Motion::R, Motion::P, Motion::R],
            Family::Prp => [Motion::P, Motion::R, Motion::P],
        }
    }

    /// `"RPR"` or `"PRP"`.
    pub fn name(self) -> &'static str {
        match self {
            Family::Rpr => "RPR",
            Family::Prp => "PRP",
        }
    }
}

impl fmt::Display for Family {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.write_str(self.name())
    }
}

/// One candidate trajectory of a family, with its segment durations and total time.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct Candidate {
    /// RPR or PRP.
    pub family: Family,
    /// The motions actually used (zero-length segments dropped: `"PR"`, `"R"`, ...).
    pub sequence: Sequence,
    /// Durations of the family's three segments in order (s), zero for dropped ones.
    pub durations: [f64; 3],
    /// Rotation (rad, R) or push length (m, P) of each of the three segments.
    pub amounts: [f64; 3],
    /// Total time (s).
    pub total_time: f64,
}

/// How a stable-push plan ended.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum StablePushStatus {
    /// The time-optimal plan, reaching the goal within [`GOAL_TOLERANCE`] (relative to the
    /// task's scale) and [`ANGLE_TOLERANCE`]-scale orientation error.
    Optimal,
    /// The closed form's exact flow misses the goal by more than that (rounding at poses
    /// so large that `f64` cannot resolve the task): the plan is the best found.
    Approximate,
}

/// Goal-position tolerance of [`StablePushStatus::Optimal`], relative to
/// `r + |goal − start|`; the orientation tolerance is this in radians.
pub const GOAL_TOLERANCE: f64 = 1e-9;

/// A time-optimal stable-push plan: which primitive to run when (§2.3.3).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct StablePushPlan {
    /// Whether the plan is optimal and reaches the goal.
    pub status: StablePushStatus,
    /// Goal pose of the part.
    pub goal: Pose2,
    /// The optimal sequence (`"PRP"`; `""` when the goal is the start).
    pub sequence: Sequence,
    /// The family the optimum belongs to (`None` for the empty plan).
    pub family: Option<Family>,
    /// The plan as a trajectory of the switched system: start, primitives and segments
    /// (each with motion, duration and start/end poses).
    pub trajectory: SwitchedTrajectory,
    /// Total time t₃ (s).
    pub total_time: f64,
    /// The pose the segments end at (θ unwrapped: the start's plus the total turn).
    pub final_pose: Pose2,
    /// Distance of `final_pose` from `goal` (orientation modulo 2π).
    pub goal_error: GoalError,
    /// Every candidate that exists, with its time (RPR first, then PRP if it exists).
    pub candidates: Vec<Candidate>,
}

impl StablePushPlan {
    /// Start pose of the part.
    pub fn start(&self) -> Pose2 {
        self.trajectory.start
    }

    /// The primitives planned for.
    pub fn primitives(&self) -> &PushPrimitives {
        &self.trajectory.primitives
    }

    /// The segments in order.
    pub fn segments(&self) -> &[Segment] {
        &self.trajectory.segments
    }

    /// The switching times t₁, t₂ (s; one fewer than the segments).
    pub fn switching_times(&self) -> Vec<f64> {
        self.trajectory.switching_times()
    }

    /// The part's pose at each switching time.
    pub fn switch_poses(&self) -> Vec<Pose2> {
        self.trajectory.switch_poses()
    }

    /// The pose at time `t` (clamped to `[0, total_time]`; NaN gives the start).
    pub fn pose_at(&self, t: f64) -> Pose2 {
        self.trajectory.pose_at(t)
    }

    /// The motion running at time `t` (`None` outside the plan).
    pub fn motion_at(&self, t: f64) -> Option<Motion> {
        self.trajectory.motion_at(t)
    }

    /// `n + 1` evenly spaced `(t, pose)` samples from 0 to the total time (`n ≥ 1`).
    pub fn sample(&self, n: usize) -> Vec<(f64, Pose2)> {
        self.trajectory.sample(n)
    }

    /// The candidate of `family`, if it exists.
    pub fn candidate(&self, family: Family) -> Option<&Candidate> {
        self.candidates.iter().find(|c| c.family == family)
    }
}

/// The goal in the start frame and the tolerances derived from it.
struct Relative {
    /// Φ = relative θ mod 2π, snapped to 0 within [`ANGLE_TOLERANCE`] of 2π.
    phi: f64,
    /// `D = COR₂ − COR₁` in the start frame.
    dx: f64,
    dy: f64,
    /// |D|.
    d: f64,
    /// Zero-length threshold (m).
    eps_len: f64,
}

fn snap_angle(a: f64) -> f64 {
    let a = wrap_two_pi(a);
    if (ANGLE_TOLERANCE..=TAU - ANGLE_TOLERANCE).contains(&a) {
        a
    } else {
        0.0
    }
}

fn relative(start: &Pose2, goal: &Pose2, p: &PushPrimitives) -> Result<Relative, StablePushError> {
    let rel = start.relative(goal);
    let (s, c) = rel.theta.sin_cos();
    let r = p.radius;
    let dx = rel.x - r * c + r;
    let dy = rel.y - r * s;
    let out = Relative {
        phi: snap_angle(rel.theta),
        dx,
        dy,
        d: dx.hypot(dy),
        eps_len: RELATIVE_LENGTH_TOLERANCE * (r + rel.x.hypot(rel.y)),
    };
    if out.d.is_finite() && out.eps_len.is_finite() && out.phi.is_finite() {
        Ok(out)
    } else {
        Err(StablePushError::Overflow("goal relative to start"))
    }
}

fn candidate(family: Family, amounts: [f64; 3], rel: &Relative, p: &PushPrimitives) -> Candidate {
    let motions = family.motions();
    let mut durations = [0.0; 3];
    let mut sequence = Sequence::EMPTY;
    let mut total = 0.0;
    for i in 0..3 {
        let eps = match motions[i] {
            Motion::R => ANGLE_TOLERANCE,
            Motion::P => rel.eps_len,
        };
        if amounts[i] > eps {
            durations[i] = p.duration_of(motions[i], amounts[i]);
            total += durations[i];
            sequence.push(motions[i]);
        }
    }
    Candidate {
        family,
        sequence,
        durations,
        amounts,
        total_time: total,
    }
}

/// The RPR candidate: eq. (2.43) with ERRATA 1, scaled by r, ω, v. Always exists.
fn rpr(rel: &Relative, p: &PushPrimitives) -> Candidate {
    if rel.d <= rel.eps_len {
        // Both circles coincide: a single R motion (Theorem 2.4's remark).
        return candidate(Family::Rpr, [rel.phi, 0.0, 0.0], rel, p);
    }
    let alpha = snap_angle((-rel.dx).atan2(rel.dy));
    let last = snap_angle(rel.phi - alpha);
    candidate(Family::Rpr, [alpha, rel.d, last], rel, p)
}

/// The PRP candidate: eqs. (2.44)–(2.49) with ERRATA 2, 4, scaled by r, ω, v; `None` when
/// the goal is outside the PRP-reachable region (Theorem 2.5).
fn prp(rel: &Relative, p: &PushPrimitives) -> Option<Candidate> {
    let phi = rel.phi;
    if phi == 0.0 {
        // Case (c): only a straight push, which is the RPR candidate's P form.
        return None;
    }
    let (s, c) = phi.sin_cos();
    let (l1, l2) = if s.abs() > 1e-12 {
        let l2 = -rel.dx / s;
        (rel.dy - l2 * c, l2)
    } else {
        // Case (d), Φ = π: the pushes are antiparallel; feasible only on the line x = −2r.
        if rel.dx.abs() > rel.eps_len {
            return None;
        }
        if rel.dy >= 0.0 {
            (rel.dy, 0.0)
        } else {
            (0.0, -rel.dy)
        }
    };
    let tol = rel.eps_len;
    if !(l1 >= -tol && l2 >= -tol) {
        return None;
    }
    Some(candidate(
        Family::Prp,
        [l1.max(0.0), phi, l2.max(0.0)],
        rel,
        p,
    ))
}

fn build(
    start: &Pose2,
    goal: &Pose2,
    p: &PushPrimitives,
    chosen: Option<&Candidate>,
    candidates: Vec<Candidate>,
) -> Result<StablePushPlan, StablePushError> {
    // The chosen family's segments of non-zero duration (at most three: no allocation).
    let mut motions = [(Motion::P, 0.0); 3];
    let mut count = 0;
    if let Some(c) = chosen {
        for (motion, duration) in c.family.motions().into_iter().zip(c.durations) {
            if duration > 0.0 {
                motions[count] = (motion, duration);
                count += 1;
            }
        }
    }
    let motions = &motions[..count];
    if motions.iter().any(|(_, d)| !d.is_finite()) {
        return Err(StablePushError::Overflow("total time"));
    }
    // `plan` and `plan_family` validated the start and the primitives.
    let trajectory = SwitchedTrajectory::from_valid(*start, *p, motions)?;
    let final_pose = trajectory.final_pose();
    let total_time = trajectory.total_time();
    if !total_time.is_finite() {
        return Err(StablePushError::Overflow("total time"));
    }
    if final_pose.validate().is_err() {
        return Err(StablePushError::Overflow("final pose"));
    }
    let goal_error = GoalError::modulo_turn(&final_pose, goal);
    if !goal_error.is_finite() {
        return Err(StablePushError::Overflow("goal error"));
    }
    let scale = p.radius + start.distance(goal);
    let status = if goal_error.within(GOAL_TOLERANCE * scale, GOAL_TOLERANCE) {
        StablePushStatus::Optimal
    } else {
        StablePushStatus::Approximate
    };
    Ok(StablePushPlan {
        status,
        goal: *goal,
        sequence: chosen.map_or(Sequence::EMPTY, |c| c.sequence),
        family: chosen.filter(|c| !c.sequence.is_empty()).map(|c| c.family),
        trajectory,
        total_time,
        final_pose,
        goal_error,
        candidates,
    })
}

fn validate(start: &Pose2, goal: &Pose2) -> Result<(), StablePushError> {
    start.validate().map_err(StablePushError::Start)?;
    goal.validate().map_err(StablePushError::Goal)?;
    Ok(())
}

/// The time-optimal stable-push planner (§2.3.3): `StablePushPlanner::new(settings)?`
/// then [`StablePushPlanner::plan`] for each request.
///
/// ```
/// use graspless_quasistatic_push::stable_push::{
///     PushPrimitives, StablePushPlanner, StablePushRequest, StablePushSettings,
/// };
/// use graspless_core_types::Pose2;
/// use std::f64::consts::PI;
/// let planner = StablePushPlanner::new(StablePushSettings::default())?;
/// // §2.4, first example (with ERRATA 3).
/// let p = planner.plan(&StablePushRequest::new(Pose2::IDENTITY, Pose2::new(5.0, 0.0, 1.5 * PI)))?;
/// assert_eq!(p.sequence.to_string(), "PRP");
/// assert!((p.total_time - (7.0 + 1.5 * PI)).abs() < 1e-12);
/// assert!(p.goal_error.position < 1e-12);
/// assert!(StablePushPlanner::new(StablePushSettings {
///     primitives: PushPrimitives { radius: -1.0, ..PushPrimitives::UNIT },
/// })
/// .is_err());
/// # Ok::<(), graspless_quasistatic_push::stable_push::StablePushError>(())
/// ```
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct StablePushPlanner {
    settings: StablePushSettings,
}

impl StablePushPlanner {
    /// A planner with validated settings.
    pub fn new(settings: StablePushSettings) -> Result<Self, StablePushError> {
        Ok(Self {
            settings: settings.validate()?,
        })
    }

    /// The settings.
    pub fn settings(&self) -> &StablePushSettings {
        &self.settings
    }

    /// The time-optimal plan for `request`: computes the RPR and PRP candidates in closed
    /// form and returns the faster.
    ///
    /// A goal equal to the start (θ modulo 2π) gives the empty plan. Errors only for
    /// non-finite poses or a plan that overflows `f64`.
    pub fn plan(&self, request: &StablePushRequest) -> Result<StablePushPlan, StablePushError> {
        let (start, goal, primitives) = (&request.start, &request.goal, &self.settings.primitives);
        validate(start, goal)?;
        let rel = relative(start, goal, primitives)?;
        let r = rpr(&rel, primitives);
        let mut candidates = Vec::with_capacity(2);
        candidates.push(r);
        let mut best = 0;
        if let Some(q) = prp(&rel, primitives) {
            if q.total_time < r.total_time {
                best = 1;
            }
            candidates.push(q);
        }
        let chosen = candidates[best];
        if chosen.sequence.is_empty() {
            // Goal equal to the start: the empty plan, and no candidates to compare.
            return build(start, goal, primitives, None, Vec::new());
        }
        build(start, goal, primitives, Some(&chosen), candidates)
    }

    /// The best plan within one `family` (for drawing a non-optimal candidate, as Fig. 2.6
    /// does), or `None` when that family cannot reach the goal.
    pub fn plan_family(
        &self,
        request: &StablePushRequest,
        family: Family,
    ) -> Result<Option<StablePushPlan>, StablePushError> {
        let (start, goal, primitives) = (&request.start, &request.goal, &self.settings.primitives);
        validate(start, goal)?;
        let rel = relative(start, goal, primitives)?;
        let c = match family {
            Family::Rpr => Some(rpr(&rel, primitives)),
            Family::Prp => prp(&rel, primitives),
        };
        c.map(|c| build(start, goal, primitives, Some(&c), vec![c]))
            .transpose()
    }
}

/// [`StablePushPlanner::plan`] from `start` to `goal` with `primitives` (a thin wrapper).
///
/// ```
/// use graspless_quasistatic_push::stable_push::{plan, PushPrimitives};
/// use graspless_core_types::Pose2;
/// let p = plan(&Pose2::IDENTITY, &Pose2::new(0.0, 3.0, 0.0), &PushPrimitives::UNIT)?;
/// assert_eq!(p.sequence.to_string(), "P");
/// # Ok::<(), graspless_quasistatic_push::stable_push::StablePushError>(())
/// ```
pub fn plan(
    start: &Pose2,
    goal: &Pose2,
    primitives: &PushPrimitives,
) -> Result<StablePushPlan, StablePushError> {
    // The poses are checked first, as before the planner had settings.
    validate(start, goal)?;
    StablePushPlanner::new(StablePushSettings::new(*primitives))?
        .plan(&StablePushRequest::new(*start, *goal))
}

/// [`StablePushPlanner::plan_family`] (a thin wrapper).
pub fn plan_family(
    start: &Pose2,
    goal: &Pose2,
    primitives: &PushPrimitives,
    family: Family,
) -> Result<Option<StablePushPlan>, StablePushError> {
    validate(start, goal)?;
    StablePushPlanner::new(StablePushSettings::new(*primitives))?
        .plan_family(&StablePushRequest::new(*start, *goal), family)
}

#[cfg(test)]
mod tests {
    use super::*;
    use std::f64::consts::PI;

    fn unit(goal: Pose2) -> StablePushPlan {
        plan(&Pose2::IDENTITY, &goal, &PushPrimitives::UNIT).unwrap()
    }

    #[test]
    fn thesis_first_example() {
        let p = unit(Pose2::new(5.0, 0.0, 1.5 * PI));
        assert_eq!(p.sequence, "PRP");
        let prp = p.candidate(Family::Prp).unwrap();
        assert!((prp.amounts[0] - 1.0).abs() < 1e-12);
        assert!((prp.amounts[1] - 1.5 * PI).abs() < 1e-12);
        assert!((prp.amounts[2] - 6.0).abs() < 1e-12);
        let rpr = p.candidate(Family::Rpr).unwrap();
        assert!((rpr.total_time - 17.078).abs() < 5e-4, "{}", rpr.total_time);
        assert!(p.goal_error.position < 1e-12 && p.goal_error.orientation < 1e-12);
        assert_eq!(p.switching_times().len(), 2);
        assert_eq!(p.status, StablePushStatus::Optimal);
    }

    #[test]
    fn degenerate_forms() {
        // Pure P, pure R, PR, RP.
        assert_eq!(unit(Pose2::new(0.0, 3.0, 0.0)).sequence, "P");
        let r = unit(Pose2::new(-1.0, 1.0, PI / 2.0));
        assert_eq!(r.sequence, "R");
        assert!((r.total_time - PI / 2.0).abs() < 1e-12);
        // Case (d): θ = π, x = −2.
        assert_eq!(unit(Pose2::new(-2.0, 1.5, PI)).sequence, "PR");
        assert_eq!(unit(Pose2::new(-2.0, -1.5, PI)).sequence, "RP");
        assert_eq!(unit(Pose2::new(-2.0, 0.0, PI)).sequence, "R");
        // Empty plan.
        let e = unit(Pose2::IDENTITY);
        assert!(e.sequence.is_empty() && e.segments().is_empty() && e.total_time == 0.0);
        let e = plan(
            &Pose2::new(1.0, 2.0, 0.5),
            &Pose2::new(1.0, 2.0, 0.5 + TAU),
            &PushPrimitives::UNIT,
        )
        .unwrap();
        assert!(e.sequence.is_empty());
    }

    #[test]
    fn sequence_serde() {
        let s: Sequence = "PRP".parse().unwrap();
        assert_eq!(serde_json::to_string(&s).unwrap(), "\"PRP\"");
        let back: Sequence = serde_json::from_str("\"RP\"").unwrap();
        assert_eq!(back, "RP");
        assert!(serde_json::from_str::<Sequence>("\"RPRP\"").is_err());
        assert!("X".parse::<Sequence>().is_err());
    }
}
