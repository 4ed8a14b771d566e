//! Single-finger-first virtual-fence pushes (issue 19): plans that use them, judged by the
//! crate's referee (the quasi-static pusher on the exact limit surface, integrating the
//! motion push by push, not the planner's M_n tables), against the planner with two-point
//! starts only (`SingleFingerSettings::enabled = false`, the planner before issue 19).
//!
//! - **The thesis's goals** (§3.6, spacing (0.06, 0)): C_g1 in no more than the thesis's
//!   3 + 2 pushes, C_g2 in no more than its 1 + 4 + 2, both with less total push distance
//!   than the two-point planner; each plan replayed push by push from its start with only
//!   each push's agent pose, spacing and distance reaches the goal within 1 mm and 0.01 rad
//!   in the referee, every push ending with both fingers touching.
//! - **Random tasks** (goals in [−0.5, 0.5]² × [−π, π) from the origin): the same checks and
//!   the savings in pushes and distance against the two-point planner (median and p95).
//!   `GRASPLESS_HEAVY=1` (`cargo xtask proptest`) runs 1000 tasks and writes the summary to
//!   `target/fence-single-finger.json`; otherwise 4.

use graspless_core_types::{angle::wrap_pi, Pose2};
use graspless_geometry::{FingerSpacing, Part};
use graspless_quasistatic_push::virtual_fence::{
    FencePlan, FencePlanner, FenceRequest, FenceSettings, FenceStatus, FirstContact, PushKind,
    SingleFingerSettings, SupportModel,
};
use std::f64::consts::PI;

const MU: f64 = 0.3;
const G: f64 = 9.8;
/// The goal tolerance of every replay (the crate's bar).
const GOAL_POSITION: f64 = 1e-3;
const GOAL_ANGLE: f64 = 1e-2;

fn triangle() -> Part {
    Part::polygon(&[[0.0, 0.0], [0.05, 0.0], [0.0, 0.1]], 1.0).unwrap()
}

fn planner(single_finger: bool) -> FencePlanner {
    let settings = FenceSettings {
        spacing: Some(FingerSpacing::new(0.06, 0.0).unwrap()),
        single_finger: SingleFingerSettings {
            enabled: single_finger,
            ..SingleFingerSettings::default()
        },
        ..FenceSettings::default()
    };
    FencePlanner::new(triangle(), SupportModel::new(MU, G).unwrap(), settings).unwrap()
}

fn miss(f: &Pose2, g: &Pose2) -> (f64, f64) {
    (
        (f.position() - g.position()).norm(),
        wrap_pi(f.theta - g.theta).abs(),
    )
}

/// Replays `plan` push by push from its start in the crate's referee: every push must be
/// complete and end with both fingers touching, and the last must reach the goal. Returns
/// the distance from the goal (m, rad).
fn replay(p: &FencePlanner, plan: &FencePlan, what: &str) -> (f64, f64) {
    assert_eq!(plan.status, FenceStatus::Planned, "{what}");
    let run = p
        .referee()
        .execute(plan.start, &plan.spacing, &plan.pushes)
        .unwrap();
    for (k, r) in run.pushes.iter().enumerate() {
        assert!(r.complete, "{what}: referee push {k}: {:?}", r.events);
        assert!(r.both_touching_at_end, "{what}: push {k} ends off a finger");
    }
    let (e, a) = miss(&run.final_pose, &plan.goal);
    assert!(
        e < GOAL_POSITION && a < GOAL_ANGLE,
        "{what}: the referee ends {e:.2e} m, {a:.2e} rad from the goal"
    );
    (e, a)
}

/// §3.6: C_g1 and C_g2 with single-finger-first pushes: no more pushes than the thesis,
/// less push distance than the two-point planner, reached in the referee.
#[test]
fn thesis_goals_take_no_more_pushes_than_the_thesis() {
    let (new, old) = (planner(true), planner(false));
    let th = 171f64.to_radians();
    for (name, goal, thesis_pushes) in [
        ("C_g1", Pose2::new(-0.2, 0.25, th), 5),
        ("C_g2", Pose2::new(-0.15, 0.0, th), 7),
    ] {
        let req = FenceRequest::new(Pose2::IDENTITY, goal);
        let plan = new.plan(&req).unwrap();
        let before = old.plan(&req).unwrap();
        let ends = replay(&new, &plan, name);
        eprintln!(
            "{name}: {} pushes, {:.4} m (two-point: {}, {:.4} m); ends {ends:?}",
            plan.pushes.len(),
            plan.total_push_distance,
            before.pushes.len(),
            before.total_push_distance
        );
        assert!(plan.pushes.len() <= thesis_pushes, "{name}: {plan:#?}");
        assert!(plan.total_push_distance < before.total_push_distance);
        // The plan uses pushes begun by one finger (the point of the issue).
        assert!(plan
            .pushes
            .iter()
            .any(|q| q.kind == PushKind::NonEquilibrium
                && new.edge().first_contact_kind(q.reorientation) != FirstContact::TwoPoint));
    }
}

/// A deterministic uniform sampler (xorshift64*).
struct Uniform(u64);

impl Uniform {
    fn next(&mut self, lo: f64, hi: f64) -> f64 {
        self.0 ^= self.0 >> 12;
        self.0 ^= self.0 << 25;
        self.0 ^= self.0 >> 27;
        let u = (self.0.wrapping_mul(0x2545_F491_4F6C_DD1D) >> 11) as f64 / (1u64 << 53) as f64;
        lo + (hi - lo) * u
    }
}

/// The value at quantile `q` of `v` (sorted here; nearest rank).
fn quantile(v: &mut [f64], q: f64) -> f64 {
    v.sort_by(f64::total_cmp);
    let k = ((q * v.len() as f64).ceil() as usize).clamp(1, v.len()) - 1;
    v[k]
}

/// Random goals: every plan reaches its goal in the referee; the savings
/// against the two-point planner (pushes, distance) are reported, and the new planner is
/// never worse on the median.
#[test]
fn random_tasks_against_the_two_point_planner() {
    let heavy = std::env::var("GRASPLESS_HEAVY").is_ok_and(|v| v == "1");
    let tasks = if heavy { 1000 } else { 4 };
    let (new, old) = (planner(true), planner(false));
    let mut rng = Uniform(0x9E37_79B9_7F4A_7C15);
    let (mut d_pushes, mut d_dist, mut rel_dist) = (Vec::new(), Vec::new(), Vec::new());
    let mut worst = (0.0f64, 0.0f64);
    for k in 0..tasks {
        let goal = Pose2::new(rng.next(-0.5, 0.5), rng.next(-0.5, 0.5), rng.next(-PI, PI));
        let req = FenceRequest::new(Pose2::IDENTITY, goal);
        let plan = new.plan(&req).unwrap();
        let before = old.plan(&req).unwrap();
        assert_eq!(before.status, FenceStatus::Planned);
        let ends = replay(&new, &plan, &format!("task {k}: {goal:?}"));
        worst = (worst.0.max(ends.0), worst.1.max(ends.1));
        d_pushes.push(before.pushes.len() as f64 - plan.pushes.len() as f64);
        d_dist.push(before.total_push_distance - plan.total_push_distance);
        rel_dist.push(1.0 - plan.total_push_distance / before.total_push_distance);
    }
    let summary = serde_json::json!({
        "tasks": tasks,
        "pushes_saved": {
            "median": quantile(&mut d_pushes.clone(), 0.5),
            "p95": quantile(&mut d_pushes.clone(), 0.95),
            "mean": d_pushes.iter().sum::<f64>() / tasks as f64,
            "min": quantile(&mut d_pushes.clone(), 0.0),
        },
        "distance_saved_m": {
            "median": quantile(&mut d_dist.clone(), 0.5),
            "p95": quantile(&mut d_dist.clone(), 0.95),
            "min": quantile(&mut d_dist.clone(), 0.0),
        },
        "distance_saved_fraction": {
            "median": quantile(&mut rel_dist.clone(), 0.5),
            "p95": quantile(&mut rel_dist.clone(), 0.95),
            "min": quantile(&mut rel_dist.clone(), 0.0),
        },
        "worst_goal_error_m_rad": [worst.0, worst.1],
    });
    eprintln!("{summary:#}");
    if heavy {
        let out = std::path::Path::new(env!("CARGO_MANIFEST_DIR"))
            .join("../../target/fence-single-finger.json");
        std::fs::write(&out, format!("{summary:#}\n")).unwrap();
    }
    assert!(quantile(&mut d_pushes, 0.5) >= 0.0);
    assert!(quantile(&mut d_dist, 0.5) > 0.0);
}

/// The basin (§3.6): θ₊ and θ₋ are what the referee confirms, well beyond the branch of
/// two-point starts on the CCW side; every push of the usable range, placed by its family
/// and pushed `min_push_factor · M_n`, settles at θ_o in the referee with both fingers on
/// the part and lands where the net motion (3.17)–(3.26) says; and the pushes at the
/// usable edges still settle with the first contact moved 1 mm either way across the push
/// (the margin).
#[test]
fn basin_is_confirmed_by_the_referee_with_a_margin() {
    let p = planner(true);
    let e = p.edge();
    let s = p.settings();
    let (lo, hi) = e.usable();
    eprintln!(
        "θ₊ {:.2}° θ₋ {:.2}° (branch {:.2}°, {:.2}°), usable [{:.2}°, {:.2}°]",
        e.theta_plus.to_degrees(),
        e.theta_minus.to_degrees(),
        e.branch_plus.to_degrees(),
        e.branch_minus.to_degrees(),
        lo.to_degrees(),
        hi.to_degrees()
    );
    assert!(e.theta_plus > e.branch_plus + 0.3, "{}", e.theta_plus);
    assert!(e.theta_minus <= e.branch_minus);
    assert!(
        hi <= e.theta_plus - s.basin_margin + 1e-9 && lo >= e.theta_minus + s.basin_margin - 1e-9
    );
    let sp = p.referee().part().clone();
    let spacing = FingerSpacing::new(0.06, 0.0).unwrap();
    let push_of = |theta_n: f64| {
        e.push_from(
            &Pose2::IDENTITY,
            theta_n,
            s.min_push_factor * e.min_push(theta_n),
            s.approach_clearance,
            Some((&sp, &spacing)),
        )
    };
    for k in 1..=12 {
        for theta_n in [hi * k as f64 / 12.0, lo * k as f64 / 12.0] {
            let q = push_of(theta_n);
            let run = p
                .referee()
                .push(Pose2::IDENTITY, &q.agent_pose, &spacing, q.distance)
                .unwrap();
            let (de, da) = miss(&run.final_pose, &q.part_pose_after);
            assert!(
                run.complete && de < 1e-4 && da < s.settle_tolerance.max(1e-3),
                "θ_n = {theta_n}: {de:.2e} m, {da:.2e} rad, {:?}",
                run.events
            );
        }
    }
    for theta_n in [hi, lo] {
        let q = push_of(theta_n);
        for shift in [-1e-3, 1e-3] {
            let agent = q.agent_pose.compose(&Pose2::new(shift, 0.0, 0.0));
            let run = p
                .referee()
                .push(Pose2::IDENTITY, &agent, &spacing, q.distance + 0.05)
                .unwrap();
            let da = wrap_pi(run.final_pose.theta - q.part_pose_after.theta).abs();
            eprintln!(
                "θ_n = {:.2}°, shift {shift}: {da:.2e} rad",
                theta_n.to_degrees()
            );
            assert!(
                run.complete && da < 1e-2,
                "θ_n = {theta_n}, shift {shift}: {da:.2e} rad"
            );
        }
    }
}
