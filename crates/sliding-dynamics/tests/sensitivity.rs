//! Forward sensitivities of the final pose (issue 17): they agree with internal numerical
//! differentiation on the thesis's parts and on a support of two platforms whose boundary the
//! slide crosses; the planner converges on them in few slides (counted by kind), and a warm
//! start from a plan on another μ costs one slide on one platform.

use graspless_core_types::{Pose2, Twist2, Wrench2};
use graspless_geometry::{MassProperties, Part};
use graspless_sliding_dynamics::{
    PlanRequest, PlanStatus, PlannerSettings, ReleasePlanner, SlideSimulator, SlidingBody,
    SlidingError, SupportModel, WarmStart, FRICTION_NODES, FRICTION_RANGE,
};
use graspless_thesis_data::ch4 as thesis;

/// The part without its load's Jacobians: the simulator differentiates internally.
struct Internal<'a>(&'a Part);

impl SlidingBody for Internal<'_> {
    fn mass_properties(&self) -> MassProperties {
        self.0.mass_properties()
    }
    fn support_load(&self, pose: &Pose2, twist: &Twist2, support: &SupportModel) -> Wrench2 {
        self.0.support_load(pose, twist, support)
    }
    fn radial_moment(&self) -> f64 {
        self.0.radial_moment()
    }
    fn load_piece(&self, pose: &Pose2, cor: [f64; 2], support: &SupportModel) -> Option<u64> {
        self.0.load_piece(pose, cor, support)
    }
    fn second_moments(&self) -> [f64; 3] {
        self.0.second_moments()
    }
}

fn support() -> SupportModel {
    SupportModel::new(thesis::MU, thesis::G).unwrap()
}

/// Largest |a − b| over the Jacobian, relative to its largest entry.
fn compare(part: &Part, support: &SupportModel, start: &Pose2, v: &Twist2) -> f64 {
    let fs = SlideSimulator::new(part, support.clone()).unwrap();
    assert!(fs.has_forward_sensitivities());
    let body = Internal(part);
    let ind = SlideSimulator::new(&body, support.clone()).unwrap();
    assert!(!ind.has_forward_sensitivities());
    let a = fs.final_pose_sensitivity(start, v, 1e-7).unwrap();
    let b = ind.final_pose_sensitivity(start, v, 1e-7).unwrap();
    // The slide itself is the plain slide, to the bit.
    assert_eq!(a.final_pose, fs.final_pose(start, v).unwrap().0);
    assert_eq!(a.final_pose, b.final_pose);
    let big = b
        .jacobian
        .iter()
        .flatten()
        .fold(0.0f64, |m, x| m.max(x.abs()));
    let diff = (0..3)
        .flat_map(|i| (0..3).map(move |j| (i, j)))
        .map(|(i, j)| (a.jacobian[i][j] - b.jacobian[i][j]).abs())
        .fold(0.0, f64::max);
    diff / big
}

#[test]
fn forward_sensitivities_agree_with_internal_differentiation() {
    for row in thesis::table_4_1() {
        let part = thesis::part(&row.part).unwrap().unwrap();
        let v = Twist2::new(row.planned[0], row.planned[1], row.planned[2]);
        let d = compare(&part, &support(), &Pose2::IDENTITY, &v);
        assert!(d < 1e-5, "{}: {d:e}", row.part);
    }
}

#[test]
fn forward_sensitivities_across_a_boundary_line() {
    let part = thesis::part("rectangle").unwrap().unwrap();
    // The second platform beyond x = 0.15 (line from (0.15, 1) to (0.15, −1): left is +x),
    // 30 % rougher: the slide of about 0.25 m crosses it while spinning.
    let two = support()
        .with_second_platform([[0.15, 1.0], [0.15, -1.0]], 0.143)
        .unwrap();
    let v = Twist2::new(0.8, 0.2, 3.0);
    let slide = SlideSimulator::new(&part, two.clone())
        .unwrap()
        .simulate(&Pose2::IDENTITY, &v)
        .unwrap();
    assert!(slide.final_pose.x > 0.2, "{:?}", slide.final_pose);
    let d = compare(&part, &two, &Pose2::IDENTITY, &v);
    assert!(d < 1e-4, "{d:e}");
    // The planner reaches a goal beyond the line on this support (where another release
    // stopped), checked by simulation.
    let goal = SlideSimulator::new(&part, two.clone())
        .unwrap()
        .final_pose(&Pose2::IDENTITY, &Twist2::new(0.75, 0.25, 2.5))
        .unwrap()
        .0;
    assert!(goal.x > 0.2, "{goal:?}");
    let plan = ReleasePlanner::new(&part, two.clone(), PlannerSettings::default())
        .unwrap()
        .plan(&PlanRequest::from_origin(goal))
        .unwrap();
    assert_eq!(plan.status, PlanStatus::Converged, "{plan:?}");
    let (p, _) = SlideSimulator::new(&part, two)
        .unwrap()
        .final_pose(&Pose2::IDENTITY, &plan.release_velocity)
        .unwrap();
    assert!(p.distance(&goal) < 1e-8 && (p.theta - goal.theta).abs() < 1e-8);
}

/// The planner's work on the thesis parts, by kind of slide (`PlanWork`), each asserted as
/// an upper bound at what the planner reaches: a loose sensitivity slide at the guess, a
/// second one at the first trial (at the planner's 1e-10: from the point-model guess, within
/// 0.2 mm and 1.3e-2 rad of the goal, the step after it finishes on all six), and a plain
/// slide for the chord step (the verification reuses it). With the fast-translation guess
/// (a few mm off) the curved part took a fourth, plain slide and the triangle's first trial
/// ran loose (1e-9). In instructions (example `plan_cost`, callgrind, release build) a plan
/// costs 2.58 (triangle), 2.55, 2.68, 2.44 (curved), 2.50 and 2.52 plain slides at the
/// Table 4.1 velocity. Switching off the chord rule (the trial before the goal takes its own
/// sensitivity slide) fails here: three sensitivity slides and no plain one; so does the
/// guess's Jacobian at the planner's tolerance (no loose slide), a first trial at 1e-10 that
/// rounding makes count as loose (five divisions of 1e-5 by ten), and a loose Jacobian taken
/// for exact (`LOOSE_JACOBIAN` 0: on the two drawn goals the chord rule takes the first
/// trial for the last, three plain slides and one sensitivity).
#[test]
fn slides_per_plan_by_kind() {
    // (part, plain slides, sensitivity slides, loose ones) at most.
    let bounds = [
        ("triangle", 1, 2, 1),
        ("rectangle", 1, 2, 1),
        ("pentagon", 1, 2, 1),
        ("curved", 1, 2, 1),
        ("step", 1, 2, 1),
        ("slope", 1, 2, 1),
    ];
    // Two goals of the robustness draw (`plan_cost triangle random 12`, the 9th and the
    // 12th), where the guess lands within 1e-3 rad and a first trial on the loose Jacobian
    // taken for exact would be a plain slide (three plain slides and a sensitivity one).
    let drawn = [
        [0.17645509271447263, 0.08618717578116651, 0.9138501256279061],
        [0.2571473559170384, 0.10195606089282576, 1.0984461649992456],
    ];
    let goals = bounds
        .iter()
        .map(|&(name, plain, sensitivity, loose)| {
            let goal = thesis::table_4_1_row(name).unwrap().goal;
            (name, goal, plain, sensitivity, loose)
        })
        .chain(drawn.map(|goal| ("triangle", goal, 1, 2, 1)));
    for (name, goal, plain, sensitivity, loose) in goals {
        let part = thesis::part(name).unwrap().unwrap();
        let goal = Pose2::from(goal);
        let plan = ReleasePlanner::new(&part, support(), PlannerSettings::default())
            .unwrap()
            .plan(&PlanRequest::from_origin(goal))
            .unwrap();
        assert_eq!(plan.status, PlanStatus::Converged, "{name}");
        let w = plan.work;
        assert!(
            w.slides <= plain && w.sensitivity_slides <= sensitivity && w.loose <= loose,
            "{name}: {w:?}"
        );
        // The last shot is a plain slide at the planner's tolerance (the chord rule), the
        // first a loose sensitivity.
        assert!(w.slides >= 1 && w.loose >= 1, "{name}: {w:?}");
        assert_eq!(plan.simulations, w.total());
    }
}

/// A warm start from the plan on another μ: on one platform the slide of μ' is the slide of
/// μ with every speed scaled by √(μ'/μ), so `replan`'s first shot is the answer (one plain
/// slide, and `warm_start` takes none). On two platforms (boundary at 0.6 of the goal's x,
/// both at the thesis's μ) with only the first one's μ changed, that shot misses by
/// 7–11e-2 rad; `warm_start` tabulates the release over the change of ln(μ₂/μ₁) (offline,
/// before the loop) and the re-plan shoots the interpolated velocity, then one Newton step on
/// the interpolated Jacobian: at most two plain slides and no sensitivity slide (issue 17 §2:
/// ≤ 2), on the six thesis parts at μ₁ × {0.9, 0.95, 1.05, 1.1}, each plan checked by
/// simulation within 1e-8. A table with one node moved (its velocity kept) takes more.
#[test]
fn warm_start_replans_on_a_changed_mu() {
    let heavy = std::env::var_os("GRASPLESS_HEAVY").is_some();
    let mut worst_miss = 0.0f64;
    for name in thesis::PART_NAMES {
        let part = thesis::part(name).unwrap().unwrap();
        let goal = Pose2::from(thesis::table_4_1_row(name).unwrap().goal);
        let xb = 0.6 * goal.x;
        let two = support()
            .with_second_platform([[xb, 1.0], [xb, -1.0]], thesis::MU)
            .unwrap();
        let settings = PlannerSettings {
            record_history: true,
            ..PlannerSettings::default()
        };
        for (platforms, nominal) in [(1, support()), (2, two)] {
            let planner = ReleasePlanner::new(&part, nominal.clone(), settings).unwrap();
            let plan = planner.plan(&PlanRequest::from_origin(goal)).unwrap();
            assert!(plan.jacobian.is_some(), "{name}");
            let (warm, prep) = planner.warm_start(&Pose2::IDENTITY, &plan).unwrap();
            let nodes = warm.friction_nodes.len();
            if platforms == 1 {
                assert_eq!(prep.total(), 0, "{name}");
                assert!(warm.friction_sensitivity.is_none() && nodes == 0, "{name}");
            } else {
                assert!(warm.friction_sensitivity.is_some(), "{name}");
                assert_eq!(nodes, FRICTION_NODES, "{name}: {prep:?}");
                eprintln!("{name}: offline {prep:?} for {nodes} nodes");
            }
            // The serde form round-trips and an old one (no nodes) still reads.
            let json = serde_json::to_value(&warm).unwrap();
            assert_eq!(
                serde_json::from_value::<WarmStart>(json.clone()).unwrap(),
                warm
            );
            let mut old = json;
            old.as_object_mut().unwrap().remove("friction_nodes");
            let old: WarmStart = serde_json::from_value(old).unwrap();
            assert!(old.friction_nodes.is_empty());
            let ratios: &[f64] = if heavy {
                &[0.8, 0.85, 0.9, 0.95, 0.98, 1.02, 1.05, 1.1, 1.15, 1.2]
            } else {
                &[0.9, 0.95, 1.05, 1.1]
            };
            for &ratio in ratios {
                let other = nominal.with_mu(thesis::MU * ratio).unwrap();
                let re = ReleasePlanner::new(&part, other.clone(), settings)
                    .unwrap()
                    .replan(&PlanRequest::from_origin(goal), &warm)
                    .unwrap();
                let what = format!("{name} on {platforms} platform(s), mu x{ratio}");
                assert_eq!(re.status, PlanStatus::Converged, "{what}");
                let (p, _) = SlideSimulator::new(&part, other)
                    .unwrap()
                    .final_pose(&Pose2::IDENTITY, &re.release_velocity)
                    .unwrap();
                assert!(
                    p.distance(&goal) < 1e-8 && (p.theta - goal.theta).abs() < 1e-8,
                    "{what}: {p:?}"
                );
                let w = re.work;
                if platforms == 1 {
                    assert_eq!((w.slides, w.sensitivity_slides), (1, 0), "{what}");
                } else {
                    let miss = re.history[0].residual;
                    worst_miss = worst_miss.max(miss);
                    eprintln!("{what}: {w:?}, first shot misses by {miss:.1e}");
                    assert!(w.slides <= 2 && w.sensitivity_slides == 0, "{what}: {w:?}");
                }
            }
            if platforms == 2 && name == "curved" {
                // Mutation: the node next to the middle moved to the middle's neighbour on
                // the other side (its velocity kept): the interpolant is off, more slides.
                let mut bad = warm.clone();
                let mid = FRICTION_NODES / 2;
                bad.friction_nodes[mid + 1].ratio_change *= 0.5;
                let other = nominal.with_mu(thesis::MU * 0.95).unwrap();
                let re = ReleasePlanner::new(&part, other, settings)
                    .unwrap()
                    .replan(&PlanRequest::from_origin(goal), &bad)
                    .unwrap();
                assert!(re.work.total() > 2, "{:?}", re.work);
            }
        }
    }
    eprintln!(
        "worst first-shot miss {worst_miss:.1e} with {FRICTION_NODES} nodes over ±{FRICTION_RANGE}"
    );
    // A warm start that is not finite is a typed error.
    let part = thesis::part("triangle").unwrap().unwrap();
    let planner = ReleasePlanner::new(&part, support(), PlannerSettings::default()).unwrap();
    let plan = planner
        .plan(&PlanRequest::from_origin(Pose2::new(0.1, 0.05, 0.5)))
        .unwrap();
    let mut bad = WarmStart::new(&plan, &support());
    bad.jacobian = Some([[f64::NAN; 3]; 3]);
    assert!(matches!(
        planner.replan(&PlanRequest::from_origin(Pose2::new(0.1, 0.05, 0.5)), &bad),
        Err(SlidingError::InvalidSetting { .. })
    ));
    let mut bad = WarmStart::new(&plan, &support());
    bad.friction_sensitivity = Some([0.0, f64::INFINITY, 0.0]);
    assert!(matches!(
        planner.replan(&PlanRequest::from_origin(Pose2::new(0.1, 0.05, 0.5)), &bad),
        Err(SlidingError::InvalidSetting { .. })
    ));
    assert!(planner
        .warm_start(&Pose2::new(f64::NAN, 0.0, 0.0), &plan)
        .is_err());
}
