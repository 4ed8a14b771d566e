//! The virtual-fence planner (§3.4–3.5).
//!
//! The part's motion is the switched system (3.27): equilibrium pushes (3.28) translate it
//! along `v_k = (−sin θ_a, cos θ_a)` with θ_a = θ − θ_o, non-equilibrium pushes (3.29) turn it
//! by `θ_n ∈ [θ₋, θ₊]` and move it by (3.25). A plan solves (3.30). With finger friction
//! the plan's non-equilibrium pushes move the part as the referee's push of each θ_n does
//! (the search still ranks candidates by (3.25)): see `docs/virtual-fence.md`.
//!
//! **Cost.** The total finger travel (approach clearance included) plus
//! [`FenceSettings::setup_cost`] per push. For a fixed list of reorientations the optimal
//! equilibrium pushes follow from Theorem 3.4 ([`position::optimal_equilibrium_pushes`]); the
//! list is chosen by the bounded search of `search` (see there for the bounds).
//! [`FencePlanner::thesis_plan`] runs the thesis's procedure (orientation first with the
//! fewest pushes, (3.35)–(3.37), then Theorem 3.4) for comparison.

pub mod capture;
pub mod position;
pub mod precompute;
pub(crate) mod search;

use super::model::{equilibrium_direction, VirtualEdge};
use super::plan::{FencePlan, FencePush, FenceRequest, FenceStatus, MinPushSource, SequenceKind};
use super::{error::finite_pose, FenceError, FenceReferee, FenceSettings, SupportModel};
use graspless_core_types::{
    angle::{wrap_pi, wrap_two_pi},
    Pose2,
};
use graspless_geometry::{FingerSpacing, Part};
use nalgebra::Vector2;
use search::Usable;

/// Plans virtual-fence pushes for one part, support and spacing.
#[derive(Debug, Clone)]
pub struct FencePlanner {
    part: Part,
    settings: FenceSettings,
    spacing: FingerSpacing,
    edges: Vec<VirtualEdge>,
    referee: FenceReferee,
}

/// The referee's push of one reorientation θ_n from the planner's start placement, in the
/// push's agent frame: where the part starts and where it ends after the finger travel.
#[derive(Debug, Clone, Copy)]
struct Settled {
    theta_n: f64,
    start: Pose2,
    end: Pose2,
}

impl Settled {
    /// The part's position change in the agent frame (replaces (3.25)).
    fn displacement(&self) -> Vector2<f64> {
        self.end.position() - self.start.position()
    }

    /// The part's turn (≈ θ_n, within the settle tolerance).
    fn turn(&self) -> f64 {
        wrap_pi(self.end.theta - self.start.theta)
    }
}

/// A candidate evaluated: its angles, equilibrium pushes per slot and cost.
struct Evaluated {
    angles: Vec<f64>,
    eq: Vec<(usize, f64)>,
    cost: f64,
}

impl FencePlanner {
    /// Precomputes the equilibria, basins θ± and M_n (by the referee) for the settings'
    /// spacing or the library's choice ([`precompute::spacing_candidates`], best first, the
    /// next tried while the referee leaves less than [`FenceSettings::min_usable_turn`] of
    /// usable reorientation). The planner uses the equilibrium with the largest
    /// `min(θ₊, −θ₋)`.
    pub fn new(
        part: Part,
        support: SupportModel,
        settings: FenceSettings,
    ) -> Result<Self, FenceError> {
        let settings = settings.validate()?;
        let referee = FenceReferee::new(part.clone(), support, settings.referee)?;
        let candidates = match settings.spacing {
            Some(s) => vec![s],
            None => precompute::spacing_candidates(&part)?,
        };
        let mut first_error = None;
        for spacing in candidates {
            match Self::precompute(&part, &referee, &spacing, &settings) {
                Ok(edges) => {
                    return Ok(Self {
                        part,
                        settings,
                        spacing,
                        edges,
                        referee,
                    })
                }
                // This spacing cannot serve: the next candidate may.
                Err(
                    e @ (FenceError::NoEquilibrium { .. }
                    | FenceError::CannotCapture { .. }
                    | FenceError::MinimumPush { .. }),
                ) => {
                    first_error.get_or_insert(e);
                }
                Err(e) => return Err(e),
            }
        }
        // The best candidate's reason is the one to report.
        Err(first_error.unwrap_or(FenceError::NoEquilibrium {
            x_a2: 0.0,
            y_a2: 0.0,
        }))
    }

    /// Basins and M_n for one spacing; an error if the referee leaves less than
    /// [`FenceSettings::min_usable_turn`] of usable reorientation on both sides.
    fn precompute(
        part: &Part,
        referee: &FenceReferee,
        spacing: &FingerSpacing,
        settings: &FenceSettings,
    ) -> Result<Vec<VirtualEdge>, FenceError> {
        let spacing = *spacing;
        let mut edges = precompute::basins(part, &spacing);
        if edges.is_empty() {
            // Tell apart "no two-point contact at all" from "no minimum".
            let any_contact = (0..64).any(|k| {
                graspless_geometry::contact::contact_at(part.boundary(), k as f64 / 64.0, &spacing)
                    .is_some()
            });
            return Err(if any_contact {
                FenceError::NoEquilibrium {
                    x_a2: spacing.x_a2,
                    y_a2: spacing.y_a2,
                }
            } else {
                FenceError::CannotCapture {
                    x_a2: spacing.x_a2,
                    y_a2: spacing.y_a2,
                    reason:
                        "the fingers are farther apart than the part is wide (no two-point contact)",
                }
            });
        }
        // M_n for the best edge (the planner's); others keep their basins only.
        precompute::fill_min_push(&mut edges[0], referee, &spacing, settings)?;
        let e = &edges[0];
        let turn = e.min_push_ccw.max_angle().max(e.min_push_cw.max_angle());
        if turn <= 0.0 {
            return Err(FenceError::CannotCapture {
                x_a2: spacing.x_a2,
                y_a2: spacing.y_a2,
                reason: "no non-equilibrium push settles at the equilibrium in the referee",
            });
        }
        if turn < settings.min_usable_turn {
            return Err(FenceError::CannotCapture {
                x_a2: spacing.x_a2,
                y_a2: spacing.y_a2,
                reason: "the usable basin is narrower than min_usable_turn on both sides",
            });
        }
        Ok(edges)
    }

    /// The spacing used.
    pub fn spacing(&self) -> FingerSpacing {
        self.spacing
    }

    /// The virtual edge the plans use.
    pub fn edge(&self) -> &VirtualEdge {
        &self.edges[0]
    }

    /// Every equilibrium at the spacing with its basin (the first is the planner's).
    pub fn edges(&self) -> &[VirtualEdge] {
        &self.edges
    }

    /// The settings.
    pub fn settings(&self) -> &FenceSettings {
        &self.settings
    }

    /// The part.
    pub fn part(&self) -> &Part {
        &self.part
    }

    /// The referee the planner computed M_n with.
    pub fn referee(&self) -> &FenceReferee {
        &self.referee
    }

    fn usable(&self) -> Usable {
        let (lo, hi) = self.edge().usable();
        Usable { ccw: hi, cw: -lo }
    }

    /// Finger travel of a non-equilibrium push of `theta_n` beyond the clearance.
    fn travel(&self, theta_n: f64) -> f64 {
        self.settings.min_push_factor * self.edge().min_push(theta_n)
    }

    /// Evaluates a list of reorientations: Theorem 3.4's equilibrium pushes and the cost.
    fn evaluate(&self, start: &Pose2, goal: &Pose2, angles: &[f64]) -> Option<Evaluated> {
        self.evaluate_with(start, goal, angles, false, &[])
    }

    /// The referee's push of each distinct reorientation of `angles` from its exact start
    /// placement, when the fingers have friction: there the settled part does not sit where
    /// (3.25) puts it (it slides less along the pushed edge), so the plan takes each
    /// non-equilibrium push's motion from the referee. Frictionless fingers: none (the net
    /// motion (3.25) is the settled push's).
    fn settled_pushes(&self, angles: &[f64]) -> Result<Vec<Settled>, FenceError> {
        let mut out: Vec<Settled> = Vec::new();
        if self.settings.referee.finger_friction <= 0.0 {
            return Ok(out);
        }
        let c = self.settings.approach_clearance;
        for &a in angles {
            if out.iter().any(|s| s.theta_n == a) {
                continue;
            }
            let start = self
                .edge()
                .start_pose(a, c, Some((&self.part, &self.spacing)));
            let run =
                self.referee
                    .push(start, &Pose2::IDENTITY, &self.spacing, c + self.travel(a))?;
            out.push(Settled {
                theta_n: a,
                start,
                end: run.final_pose,
            });
        }
        Ok(out)
    }

    /// [`Self::evaluate`] with interpolated (fast) or exact start placements, and the
    /// referee's motion for the reorientations in `settled`.
    fn evaluate_with(
        &self,
        start: &Pose2,
        goal: &Pose2,
        angles: &[f64],
        exact: bool,
        settled: &[Settled],
    ) -> Option<Evaluated> {
        let ex = exact.then_some((&self.part, &self.spacing));
        let e = self.edge();
        let th_o = e.theta_o();
        let c = self.settings.approach_clearance;
        let setup = self.settings.setup_cost;
        let mut th = start.theta;
        let mut pos = start.position();
        let mut dirs = Vec::with_capacity(angles.len() + 1);
        let mut cost = 0.0;
        // Candidates repeat a few angles many times: each angle's travel and local
        // displacement once (the exact placement is the costly part of a plan).
        let mut seen: Vec<(f64, f64, Vector2<f64>, f64)> = Vec::with_capacity(4);
        for &a in angles {
            dirs.push(equilibrium_direction(th, th_o));
            let (travel, d, turn) = match seen.iter().find(|s| s.0 == a) {
                Some(&(_, t, d, turn)) => (t, d, turn),
                None => {
                    let t = self.travel(a);
                    let (d, turn) = match settled.iter().find(|s| s.theta_n == a) {
                        Some(s) => (s.displacement(), s.turn()),
                        None => (e.local_displacement(a, t, c, ex), a),
                    };
                    seen.push((a, t, d, turn));
                    (t, d, turn)
                }
            };
            let tha = th - th_o + a; // (3.17)
            let (s, co) = tha.sin_cos();
            pos += Vector2::new(co * d.x - s * d.y, s * d.x + co * d.y); // (3.25)
            th += turn;
            cost += c + travel + setup;
        }
        dirs.push(equilibrium_direction(th, th_o));
        let b = goal.position() - pos; // (3.48)
        let eq = position::optimal_equilibrium_pushes(&dirs, b)?;
        let eq: Vec<(usize, f64)> = eq.into_iter().filter(|p| p.1 > 1e-12).collect();
        cost += eq.iter().map(|p| c + p.1 + setup).sum::<f64>();
        Some(Evaluated {
            angles: angles.to_vec(),
            eq,
            cost,
        })
    }

    fn delta(start: &Pose2, goal: &Pose2) -> f64 {
        let d = wrap_two_pi(goal.theta - start.theta);
        if d > std::f64::consts::TAU - 1e-12 {
            0.0
        } else {
            d
        }
    }

    /// The optimal plan for the cost within the search bounds.
    pub fn plan(&self, request: &FenceRequest) -> Result<FencePlan, FenceError> {
        let (start, goal) = (request.start, request.goal);
        finite_pose("start", &start)?;
        finite_pose("goal", &goal)?;
        let s = &self.settings.search;
        let u = self.usable();
        let cands = search::search_candidates(
            Self::delta(&start, &goal),
            u,
            s.extra_pushes,
            s.max_reversals,
            s.angle_grid,
        );
        let mut best: Option<Evaluated> = None;
        for a in &cands {
            if let Some(ev) = self.evaluate(&start, &goal, a) {
                if best.as_ref().is_none_or(|b| ev.cost < b.cost) {
                    best = Some(ev);
                }
            }
        }
        if let Some(b) = &best {
            let (angles, _) = search::refine(&b.angles, u, s.refine_sweeps, |a| {
                self.evaluate(&start, &goal, a).map(|e| e.cost)
            });
            if let Some(r) = self.evaluate(&start, &goal, &angles) {
                if r.cost < b.cost {
                    best = Some(r);
                }
            }
        }
        self.build(start, goal, best)
    }

    /// The thesis's procedure (§3.5.4, Fig. 3.12): the cheapest feasible of the CCW, CW,
    /// CW-CCW and CCW-CW sequences with the fewest pushes (3.35)–(3.37), the reversal push at
    /// its largest angle, and Theorem 3.4's equilibrium pushes.
    pub fn thesis_plan(&self, request: &FenceRequest) -> Result<FencePlan, FenceError> {
        let (start, goal) = (request.start, request.goal);
        finite_pose("start", &start)?;
        finite_pose("goal", &goal)?;
        let cands = search::thesis_candidates(Self::delta(&start, &goal), self.usable());
        let best = cands
            .iter()
            .filter_map(|a| self.evaluate(&start, &goal, a))
            .min_by(|a, b| a.cost.total_cmp(&b.cost));
        self.build(start, goal, best)
    }

    /// The plan for a given list of reorientations (signed, rad) with Theorem 3.4's
    /// equilibrium pushes; `Infeasible` if the goal is outside their reachable cone.
    pub fn plan_with_angles(
        &self,
        request: &FenceRequest,
        angles: &[f64],
    ) -> Result<FencePlan, FenceError> {
        let (start, goal) = (request.start, request.goal);
        finite_pose("start", &start)?;
        finite_pose("goal", &goal)?;
        let u = self.usable();
        for &a in angles {
            if !a.is_finite()
                || a == 0.0
                || (a > 0.0 && a > u.ccw + 1e-12)
                || (a < 0.0 && -a > u.cw + 1e-12)
            {
                return Err(FenceError::setting(
                    "angles",
                    format!(
                        "reorientation {a} outside the usable basin [-{}, {}]",
                        u.cw, u.ccw
                    ),
                ));
            }
        }
        self.build(start, goal, self.evaluate(&start, &goal, angles))
    }

    /// The equilibrium-push directions of the slots of a list of reorientations from `start`
    /// (`v_0 … v_J`, eq. (3.40)) and the reachable cone's origin (3.41).
    pub fn reachable_cone(
        &self,
        start: &Pose2,
        angles: &[f64],
    ) -> (Vec<Vector2<f64>>, Vector2<f64>) {
        let e = self.edge();
        let (th_o, c) = (e.theta_o(), self.settings.approach_clearance);
        let mut pose = *start;
        let mut dirs = Vec::new();
        for &a in angles {
            dirs.push(equilibrium_direction(pose.theta, th_o));
            pose = e
                .push_from(
                    &pose,
                    a,
                    self.travel(a),
                    c,
                    Some((&self.part, &self.spacing)),
                )
                .part_pose_after;
        }
        dirs.push(equilibrium_direction(pose.theta, th_o));
        (dirs, pose.position())
    }

    fn build(
        &self,
        start: Pose2,
        goal: Pose2,
        ev: Option<Evaluated>,
    ) -> Result<FencePlan, FenceError> {
        let e = self.edge();
        let c = self.settings.approach_clearance;
        // The search used interpolated placements and (3.25): redo the equilibrium pushes
        // with the exact ones and, with finger friction, the referee's motion (same
        // reorientations).
        let settled = match &ev {
            Some(ev) => self.settled_pushes(&ev.angles)?,
            None => Vec::new(),
        };
        let ev = ev.and_then(|ev| self.evaluate_with(&start, &goal, &ev.angles, true, &settled));
        let ex = Some((&self.part, &self.spacing));
        let Some(ev) = ev else {
            return Ok(FencePlan {
                status: FenceStatus::Infeasible,
                spacing: self.spacing,
                pushes: Vec::new(),
                total_push_distance: 0.0,
                planned_final_pose: start,
                cost: f64::INFINITY,
                sequence: SequenceKind::None,
                min_push_source: MinPushSource::Referee,
                start,
                goal,
            });
        };
        let mut pose = start;
        let mut pushes: Vec<FencePush> = Vec::new();
        for slot in 0..=ev.angles.len() {
            for &(k, m) in &ev.eq {
                if k == slot {
                    let p = e.push_from(&pose, 0.0, m, c, ex);
                    pose = p.part_pose_after;
                    pushes.push(p);
                }
            }
            if let Some(&a) = ev.angles.get(slot) {
                let p = match settled.iter().find(|s| s.theta_n == a) {
                    Some(s) => VirtualEdge::push_between(
                        &pose,
                        a,
                        s.turn(),
                        c + self.travel(a),
                        &s.start,
                        &s.end,
                    ),
                    None => e.push_from(&pose, a, self.travel(a), c, ex),
                };
                pose = p.part_pose_after;
                pushes.push(p);
            }
        }
        let has_ccw = ev.angles.iter().any(|&a| a > 0.0);
        let has_cw = ev.angles.iter().any(|&a| a < 0.0);
        let sequence = match (has_ccw, has_cw) {
            (false, false) => SequenceKind::None,
            (true, false) => SequenceKind::Ccw,
            (false, true) => SequenceKind::Cw,
            (true, true) => {
                if ev.angles[0] < 0.0 {
                    SequenceKind::CwCcw
                } else {
                    SequenceKind::CcwCw
                }
            }
        };
        Ok(FencePlan {
            status: FenceStatus::Planned,
            spacing: self.spacing,
            total_push_distance: pushes.iter().map(|p| p.distance).sum(),
            cost: ev.cost,
            pushes,
            planned_final_pose: pose,
            sequence,
            min_push_source: MinPushSource::Referee,
            start,
            goal,
        })
    }
}
