//! Stable-push plans judged by forward integration (thesis ch. 2, eq. (2.52)).
//!
//! The referee is a fixed-step RK4 integrator of the two vector fields written out here
//! (eq. (2.52) with ERRATA 5: `X₁ = (−rω sin θ, rω cos θ, ω)`, `X₂ = v (−sin θ, cos θ, 0)`),
//! not the planner's closed forms: each returned segment is integrated for exactly its
//! duration, and the end must be the goal within 1e-9 (θ modulo 2π).
//!
//! Also pinned here: the thesis's §2.4 cases with ERRATA 1–4 (11.712 s PRP and 17.078 s RPR
//! for (5, 0, 3π/2); RPR only for (5, 5, π/2) and (−2.3, −2.7, 7π/4)), typed errors and the
//! absence of panics on any input. Cases: `PROPTEST_CASES` (default 64).

use graspless_core_types::strategies::cases;
use graspless_core_types::{angle::wrap_pi, strategies, Pose2};
use graspless_quasistatic_push::stable_push::{
    plan, plan_family, Family, Motion, PushPrimitives, StablePushError, StablePushPlan,
    StablePushStatus,
};
use proptest::prelude::*;
use std::f64::consts::PI;

const GOAL_TOL: f64 = 1e-9;

/// `q̇` of eq. (2.52) (ERRATA 5) for the switching signal of `motion`.
fn field(m: Motion, r: f64, w: f64, v: f64, q: [f64; 3]) -> [f64; 3] {
    let (s, c) = q[2].sin_cos();
    match m {
        Motion::R => [-r * w * s, r * w * c, w],
        Motion::P => [-v * s, v * c, 0.0],
    }
}

/// RK4 with steps of at most 1e-3 rad of turn (or 1e-3 of the duration), integrating
/// exactly `duration`.
fn rk4(m: Motion, prims: &PushPrimitives, q0: [f64; 3], duration: f64) -> [f64; 3] {
    let (r, w, v) = (prims.radius, prims.omega, prims.speed);
    let n = ((w * duration / 1e-3).ceil() as usize).clamp(1000, 50_000);
    let h = duration / n as f64;
    let mut q = q0;
    // Compensated (Kahan) accumulation of the steps: over tens of thousands of steps the
    // rounding of a plain sum would otherwise dominate the 1e-9 check on long plans.
    let mut comp = [0.0f64; 3];
    let add =
        |q: [f64; 3], k: [f64; 3], s: f64| [q[0] + s * k[0], q[1] + s * k[1], q[2] + s * k[2]];
    for _ in 0..n {
        let k1 = field(m, r, w, v, q);
        let k2 = field(m, r, w, v, add(q, k1, h / 2.0));
        let k3 = field(m, r, w, v, add(q, k2, h / 2.0));
        let k4 = field(m, r, w, v, add(q, k3, h));
        for i in 0..3 {
            let y = h / 6.0 * (k1[i] + 2.0 * k2[i] + 2.0 * k3[i] + k4[i]) - comp[i];
            let t = q[i] + y;
            comp[i] = (t - q[i]) - y;
            q[i] = t;
        }
    }
    q
}

/// Integrates the plan's segments from its start; returns the pose after each segment.
fn integrate(p: &StablePushPlan) -> Vec<[f64; 3]> {
    let mut q = p.start().to_array();
    p.segments()
        .iter()
        .map(|s| {
            q = rk4(s.motion, p.primitives(), q, s.duration);
            q
        })
        .collect()
}

fn assert_reaches(p: &StablePushPlan, goal: &Pose2) {
    assert_reaches_within(p, goal, GOAL_TOL);
}

/// The distance the pusher travels along the plan (m).
fn path_length(p: &StablePushPlan) -> f64 {
    let prims = p.primitives();
    p.segments()
        .iter()
        .map(|s| match s.motion {
            Motion::P => s.duration * prims.speed,
            Motion::R => s.duration * prims.omega * prims.radius,
        })
        .sum()
}

/// Position miss of the integrated plan (m).
fn integrated_miss(p: &StablePushPlan, goal: &Pose2) -> f64 {
    let ends = integrate(p);
    let q = ends.last().copied().unwrap_or(p.start().to_array());
    (q[0] - goal.x).hypot(q[1] - goal.y)
}

fn assert_reaches_within(p: &StablePushPlan, goal: &Pose2, tol: f64) {
    let ends = integrate(p);
    let q = ends.last().copied().unwrap_or(p.start().to_array());
    let (dx, dy) = (q[0] - goal.x, q[1] - goal.y);
    let pos = dx.hypot(dy);
    let ang = wrap_pi(q[2] - goal.theta).abs();
    assert!(
        pos < tol && ang < tol,
        "integrated end {q:?} misses goal {goal:?} by {pos:e} m, {ang:e} rad; plan {}",
        p.sequence
    );
    // The reported switch poses are where the integrator is at the switching times.
    for (sw, e) in p.switch_poses().iter().zip(&ends) {
        assert!((sw.x - e[0]).hypot(sw.y - e[1]) < tol);
        assert!(wrap_pi(sw.theta - e[2]).abs() < tol);
    }
}

fn primitives() -> impl Strategy<Value = PushPrimitives> {
    (0.1f64..3.0, 0.2f64..5.0, 0.1f64..5.0)
        .prop_map(|(r, w, v)| PushPrimitives::new(r, w, v).expect("positive"))
}

fn unit(goal: Pose2) -> StablePushPlan {
    plan(&Pose2::IDENTITY, &goal, &PushPrimitives::UNIT).expect("valid input")
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(cases(128)))]

    /// The RK4 referee ends at the goal for random starts, goals and primitives.
    #[test]
    fn integrated_plan_reaches_goal(
        start in strategies::pose(10.0),
        goal in strategies::pose(10.0),
        prims in primitives(),
    ) {
        let p = plan(&start, &goal, &prims).expect("valid input");
        assert_reaches(&p, &goal);
        // Bookkeeping: switching times are the segment ends, durations sum to the total,
        // the optimum is the fastest candidate, and the sampler agrees with the segments.
        let ends: Vec<f64> = p.segments().iter().map(|s| s.end_time()).collect();
        prop_assert_eq!(&p.switching_times()[..], &ends[..ends.len().saturating_sub(1)]);
        let sum: f64 = p.segments().iter().map(|s| s.duration).sum();
        prop_assert!((sum - p.total_time).abs() <= 1e-12 * (1.0 + sum));
        for c in &p.candidates {
            prop_assert!(p.total_time <= c.total_time * (1.0 + 1e-12));
        }
        prop_assert_eq!(p.sequence.len(), p.segments().len());
        prop_assert!(p.segments().iter().all(|s| s.duration > 0.0));
        prop_assert!(p.segments().windows(2).all(|w| w[0].motion != w[1].motion));
        prop_assert!(p.pose_at(p.total_time).distance(&p.final_pose) < 1e-12);
    }

    /// Goals at the degenerate turns (Φ = 0, π, 2π and a hair off them) and on the edge of
    /// the PRP region (Theorem 2.5) are planned and reached under RK4, from any start and
    /// with any primitives.
    #[test]
    fn degenerate_goals_are_reached(
        start in strategies::pose(5.0),
        prims in primitives(),
        rel in (0.1f64..3.0).prop_flat_map(|r| strategies::stable_push_goal(r, 5.0).prop_map(move |g| (r, g))),
    ) {
        let (r, g) = rel;
        let prims = PushPrimitives::new(r, prims.omega, prims.speed).expect("positive");
        let goal = start.compose(&g);
        // The optimum reaches the goal to 1e-9 of the task's scale, a hair off a half turn
        // too. A candidate's pushes can be absurdly long there (a PRP near θ_f = π pushes
        // ~2r/|θ_f − π| out and back: 1.6e11 m for a turn of π + 1.2e-12), which f64 lands
        // only to rounding of that length: each candidate is checked to its own path, and
        // must report the miss it has.
        let scale = (r + start.distance(&goal)).max(1.0);
        let p = plan(&start, &goal, &prims).expect("valid input");
        prop_assert_eq!(p.status, StablePushStatus::Optimal);
        assert_reaches_within(&p, &goal, GOAL_TOL * scale);
        for family in [Family::Rpr, Family::Prp] {
            if let Some(c) = plan_family(&start, &goal, &prims, family).expect("valid") {
                let path = path_length(&c);
                assert_reaches_within(&c, &goal, GOAL_TOL * scale + 1e-15 * path);
                // The candidate's own account of its miss agrees with the integration (to the
                // integration's rounding over the path).
                let miss = integrated_miss(&c, &goal);
                prop_assert!(
                    (miss - c.goal_error.position).abs() <= GOAL_TOL * scale + 1e-15 * path,
                    "integrated miss {miss:e}, reported {:e}", c.goal_error.position
                );
                prop_assert!(p.total_time <= c.total_time * (1.0 + 1e-12));
            }
        }
    }

    /// Each existing candidate, not only the fastest, reaches the goal under RK4.
    #[test]
    fn every_candidate_reaches_goal(
        start in strategies::pose(5.0),
        goal in strategies::pose(5.0),
        prims in primitives(),
    ) {
        for family in [Family::Rpr, Family::Prp] {
            if let Some(p) = plan_family(&start, &goal, &prims, family).expect("valid") {
                assert_reaches(&p, &goal);
            }
        }
    }

    /// No input makes the planner panic; non-finite poses and non-positive primitives are
    /// typed errors, and any plan returned is finite.
    #[test]
    fn no_panics(v in proptest::collection::vec(strategies::any_f64(), 9)) {
        let start = Pose2::new(v[0], v[1], v[2]);
        let goal = Pose2::new(v[3], v[4], v[5]);
        let prims = PushPrimitives { radius: v[6], omega: v[7], speed: v[8] };
        match plan(&start, &goal, &prims) {
            Ok(p) => {
                prop_assert!(p.total_time.is_finite());
                let _ = p.pose_at(v[0]);
            }
            Err(e) => {
                let bad_pose = v[..6].iter().any(|x| !x.is_finite());
                let bad_prims = v[6..].iter().any(|x| !(x.is_finite() && *x > 0.0));
                match e {
                    StablePushError::Start(_) | StablePushError::Goal(_) => prop_assert!(bad_pose),
                    StablePushError::Primitives(_) => prop_assert!(bad_prims && !bad_pose),
                    StablePushError::Overflow(_) => prop_assert!(!bad_pose && !bad_prims),
                    other => prop_assert!(false, "unexpected {other:?}"),
                }
            }
        }
    }
}

/// §2.4, first example, with ERRATA 3: PRP = P 1.0, R 3π/2, P 6.0 → 11.712 s (thesis 11.71);
/// RPR from the corrected eq. (2.43) → 17.078 s (thesis prints 17.05).
#[test]
fn thesis_first_example_5_0_3pi2() {
    let goal = Pose2::new(5.0, 0.0, 1.5 * PI);
    let p = unit(goal);
    assert_eq!(p.sequence, "PRP");
    assert_eq!(p.family, Some(Family::Prp));
    let d: Vec<f64> = p.segments().iter().map(|s| s.duration).collect();
    assert!((d[0] - 1.0).abs() < 1e-12 && (d[1] - 1.5 * PI).abs() < 1e-12);
    assert!((d[2] - 6.0).abs() < 1e-12);
    assert!((p.total_time - 11.712).abs() < 5e-4, "{}", p.total_time);
    assert!((p.total_time - 11.71).abs() < 5e-3, "thesis 11.71");
    // The R segment turns 3π/2 (the thesis's "π/2" is ERRATA 3).
    assert!((p.segments()[1].rotation - 1.5 * PI).abs() < 1e-12);
    let rpr = p.candidate(Family::Rpr).expect("RPR always exists");
    assert_eq!(rpr.sequence, "RPR");
    assert!((rpr.total_time - 17.078).abs() < 5e-4, "{}", rpr.total_time);
    // RPR: ᾱ = atan2(−6, 1) mod 2π, push √37, last turn (3π/2 − ᾱ) mod 2π (ERRATA 1).
    let alpha = (-6.0f64).atan2(1.0) + 2.0 * PI;
    assert!((rpr.amounts[0] - alpha).abs() < 1e-12);
    assert!((rpr.amounts[1] - 37f64.sqrt()).abs() < 1e-12);
    assert!((rpr.amounts[2] - (1.5 * PI - alpha + 2.0 * PI)).abs() < 1e-12);
    assert_eq!(p.switching_times().len(), 2);
    assert!((p.switching_times()[0] - 1.0).abs() < 1e-12);
    assert!((p.switching_times()[1] - (1.0 + 1.5 * PI)).abs() < 1e-12);
    assert!(p.switch_poses()[0].distance(&Pose2::new(0.0, 1.0, 0.0)) < 1e-12);
    assert_reaches(&p, &goal);
    let rpr_plan = plan_family(&Pose2::IDENTITY, &goal, &PushPrimitives::UNIT, Family::Rpr)
        .unwrap()
        .unwrap();
    assert_reaches(&rpr_plan, &goal);
}

/// §2.4, second example: (5, 5, π/2) has no PRP; the optimum is RPR.
#[test]
fn thesis_second_example_5_5_pi2() {
    let goal = Pose2::new(5.0, 5.0, PI / 2.0);
    let p = unit(goal);
    assert_eq!(p.sequence, "RPR");
    assert_eq!(p.candidates.len(), 1);
    assert!(p.candidate(Family::Prp).is_none());
    assert!(
        plan_family(&Pose2::IDENTITY, &goal, &PushPrimitives::UNIT, Family::Prp)
            .unwrap()
            .is_none()
    );
    assert_reaches(&p, &goal);
}

/// §2.4, experiment: (−2.3, −2.7, 7π/4) has no PRP; the optimum is RPR.
#[test]
fn thesis_experiment() {
    let goal = Pose2::new(-2.3, -2.7, 1.75 * PI);
    let p = unit(goal);
    assert_eq!(p.sequence, "RPR");
    assert_eq!(p.candidates.len(), 1);
    assert_reaches(&p, &goal);
    // Scaled by the robot's r = 15 cm (and ω = 1 rad/s, v = 0.15 m/s), the plan is the
    // same sequence with the same times.
    let prims = PushPrimitives::new(0.15, 1.0, 0.15).unwrap();
    let goal_m = Pose2::new(-2.3 * 0.15, -2.7 * 0.15, 1.75 * PI);
    let q = plan(&Pose2::IDENTITY, &goal_m, &prims).unwrap();
    assert_eq!(q.sequence, "RPR");
    assert!((q.total_time - p.total_time).abs() < 1e-12);
    assert_reaches(&q, &goal_m);
}

/// Theorem 2.5 (a)/(b) as printed (r = 1, start at the origin) decides when PRP exists, and
/// its first push is the circle centre of eqs. (2.41)–(2.42): y_cl = y_D − tan(θ_f/2) for
/// θ_f ∈ (0, π), y_cu = y_D + tan(π − θ_f/2) for θ_f ∈ (π, 2π) (ERRATA 4); the last push is
/// the square root of ERRATA 2.
#[test]
fn prp_region_is_theorem_2_5() {
    let mut seen = (0, 0);
    for i in 0..41 {
        for j in 0..41 {
            for k in 1..24 {
                let (x, y) = (-6.0 + 0.3 * i as f64, -6.0 + 0.3 * j as f64);
                let th = 2.0 * PI * k as f64 / 24.0;
                if (th - PI).abs() < 1e-9 {
                    continue;
                }
                let y_d = y + th.cos() / th.sin() * x;
                let (centre, reachable) = if th < PI {
                    let y_cl = y_d - (th / 2.0).tan();
                    (y_cl, y_cl >= 0.0 && x <= -1.0 + th.cos())
                } else {
                    let y_cu = y_d + (PI - th / 2.0).tan();
                    (y_cu, y_cu >= 0.0 && x >= -1.0 + th.cos())
                };
                let p = unit(Pose2::new(x, y, th));
                let prp = p.candidate(Family::Prp);
                // Skip goals on the region's boundary (within rounding).
                let margin = centre.abs().min((x + 1.0 - th.cos()).abs());
                if margin < 1e-9 {
                    continue;
                }
                assert_eq!(prp.is_some(), reachable, "goal ({x}, {y}, {th})");
                if let Some(c) = prp {
                    seen.0 += 1;
                    assert!((c.amounts[0] - centre).abs() < 1e-9);
                    let last = (x - th.cos() + 1.0).hypot(y - centre - th.sin());
                    assert!((c.amounts[2] - last).abs() < 1e-9);
                } else {
                    seen.1 += 1;
                }
            }
        }
    }
    assert!(seen.0 > 1000 && seen.1 > 1000, "{seen:?}");
}

/// Theorem 2.5's cases (c) and (d) and the other degenerate forms, in a general start frame.
#[test]
fn degenerate_forms_from_a_general_start() {
    let start = Pose2::new(2.0, -1.0, 0.7);
    let prims = PushPrimitives::new(0.5, 2.0, 3.0).unwrap();
    let at = |g: Pose2| start.compose(&g);
    let cases = [
        (Pose2::new(0.0, 2.0, 0.0), "P"),
        (Pose2::new(-0.5, 0.5, PI / 2.0), "R"),
        (Pose2::new(-1.0, 1.0, PI), "PR"),
        (Pose2::new(-1.0, -1.0, PI), "RP"),
        (Pose2::new(-0.5, 2.5, PI / 2.0), "PR"),
    ];
    for (g, seq) in cases {
        let goal = at(g);
        let p = plan(&start, &goal, &prims).unwrap();
        assert_eq!(p.sequence, seq, "goal {g:?}");
        assert_reaches(&p, &goal);
    }
    let e = plan(&start, &start, &prims).unwrap();
    assert!(e.sequence.is_empty() && e.segments().is_empty() && e.candidates.is_empty());
    assert_eq!(e.total_time, 0.0);
    assert_eq!(e.pose_at(3.0), start);
}

/// The referee is sharp: a plan with one duration off by 1e-7 s misses the goal.
#[test]
fn referee_rejects_a_perturbed_plan() {
    let goal = Pose2::new(5.0, 5.0, PI / 2.0);
    let mut p = unit(goal);
    p.trajectory.segments[1].duration += 1e-7;
    let q = integrate(&p).last().copied().unwrap();
    assert!((q[0] - goal.x).hypot(q[1] - goal.y) > 10.0 * GOAL_TOL);
}

#[test]
fn typed_errors() {
    let g = Pose2::new(1.0, 1.0, 1.0);
    let u = PushPrimitives::UNIT;
    assert!(matches!(
        plan(&Pose2::new(f64::NAN, 0.0, 0.0), &g, &u),
        Err(StablePushError::Start(_))
    ));
    assert!(matches!(
        plan(&Pose2::IDENTITY, &Pose2::new(0.0, f64::INFINITY, 0.0), &u),
        Err(StablePushError::Goal(_))
    ));
    for (r, w, v) in [(0.0, 1.0, 1.0), (1.0, -1.0, 1.0), (1.0, 1.0, f64::NAN)] {
        let p = PushPrimitives {
            radius: r,
            omega: w,
            speed: v,
        };
        assert!(matches!(
            plan(&Pose2::IDENTITY, &g, &p),
            Err(StablePushError::Primitives(_))
        ));
    }
    let tiny = PushPrimitives {
        radius: 1.0,
        omega: 1.0,
        speed: 1e-320,
    };
    assert!(matches!(
        plan(&Pose2::IDENTITY, &Pose2::new(0.0, 1e10, 0.0), &tiny),
        Err(StablePushError::Overflow(_))
    ));
}

#[test]
fn plan_serde_round_trip() {
    let p = unit(Pose2::new(5.0, 0.0, 1.5 * PI));
    let json = serde_json::to_value(&p).unwrap();
    assert_eq!(json["sequence"], "PRP");
    assert_eq!(json["trajectory"]["segments"][0]["motion"], "P");
    assert_eq!(json["status"], "optimal");
    assert_eq!(json["candidates"][1]["family"], "PRP");
    let back: StablePushPlan = serde_json::from_value(json).unwrap();
    assert_eq!(back.sequence, p.sequence);
    assert!((back.total_time - p.total_time).abs() < 1e-12);
}

/// Regression (found by `cargo xtask proptest` at 1000 cases): a PRP candidate whose turn is
/// within 1.4e-3 rad of π has a push of hundreds of metres; the RK4 referee's plain step
/// sum then missed the goal by 3e-9 m from its own rounding. The referee now sums with
/// compensation, and the candidate reaches the goal within 1e-9.
#[test]
fn near_half_turn_prp_candidate_reaches_goal() {
    let start = Pose2::new(0.0, 0.0, -1.887271879539305);
    let goal = Pose2::new(0.0, -4.181377399018729, 1.2557624386472994);
    let prims = PushPrimitives::new(0.1, 0.2, 0.1).unwrap();
    let p = plan_family(&start, &goal, &prims, Family::Prp)
        .unwrap()
        .expect("PRP exists");
    assert_reaches(&p, &goal);
}

/// Found by `degenerate_goals_are_reached` (its first seed in the regressions file): a goal
/// turned a hair (1.7e-8 rad) short of a half turn, straight behind the start. The optimal
/// RPR reaches it to 1e-9. The PRP candidate exists but is absurd: its pushes are
/// `l₂ = −D_x / sin Φ ≈ 1.2e8 m` long, so f64 cannot land it within 1e-9 m of a goal 2 m
/// away (it misses by 2.9e-8 m, 1e-16 of its path). The planner must say so: the candidate
/// is `Approximate`, reports its own miss, and the integrated miss is within rounding of its
/// path length.
#[test]
fn goal_a_hair_short_of_a_half_turn() {
    let start = Pose2::new(0.0, 0.0, -3.0269305833122977);
    let prims = PushPrimitives::new(0.1, 0.2, 0.1).unwrap();
    let goal = start.compose(&Pose2::new(-2.211009623334834, 0.0, 3.141592636118915));
    let best = plan(&start, &goal, &prims).unwrap();
    assert_eq!(best.status, StablePushStatus::Optimal);
    assert_reaches(&best, &goal);
    let p = plan_family(&start, &goal, &prims, Family::Prp)
        .unwrap()
        .expect("a PRP candidate");
    let path = path_length(&p);
    assert!(path > 1e7, "path {path}");
    assert_reaches_within(&p, &goal, 1e-15 * path);
    assert_eq!(p.status, StablePushStatus::Approximate);
    assert!(p.goal_error.position > GOAL_TOL * (prims.radius + start.distance(&goal)));
}
