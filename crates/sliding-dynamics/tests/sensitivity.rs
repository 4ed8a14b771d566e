//! Forward sensitivities of the final pose (issue 17): they agree with internal numerical
//! differentiation on the thesis's parts and on a support of two platforms whose boundary the
//! slide crosses; the planner converges on them in few slides, and a warm start from a
//! plan on another μ costs one slide.

use graspless_core_types::{Pose2, Twist2, Wrench2};
use graspless_geometry::{MassProperties, Part};
use graspless_sliding_dynamics::{
    PlanRequest, PlanStatus, PlannerSettings, ReleasePlanner, SlideSimulator, SlidingBody,
    SupportModel,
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

/// The planner's work on the thesis parts: a loose Jacobian at the guess, one at the
/// planner's tolerance, one or two plain slides (the verification reuses the last); a warm
/// start from the plan on another μ — on one platform the slide of μ' is the slide of μ with
/// the speed scaled by √(μ'/μ) — is one slide.
#[test]
fn few_slides_per_plan_and_one_for_a_warm_start() {
    for row in thesis::table_4_1() {
        let part = thesis::part(&row.part).unwrap().unwrap();
        let goal = Pose2::from(row.goal);
        let plan = ReleasePlanner::new(&part, support(), PlannerSettings::default())
            .unwrap()
            .plan(&PlanRequest::from_origin(goal))
            .unwrap();
        assert_eq!(plan.status, PlanStatus::Converged, "{}", row.part);
        assert!(plan.simulations <= 4, "{}: {}", row.part, plan.simulations);
        let ratio: f64 = 1.07;
        let other = support().with_mu(thesis::MU * ratio).unwrap();
        let v = plan.release_velocity;
        let c = ratio.sqrt();
        let warm = ReleasePlanner::new(&part, other, PlannerSettings::default())
            .unwrap()
            .plan(&PlanRequest::from_origin(goal).with_guess(Twist2::new(
                c * v.vx,
                c * v.vy,
                c * v.omega,
            )))
            .unwrap();
        assert_eq!(warm.status, PlanStatus::Converged, "{}", row.part);
        assert_eq!(warm.simulations, 1, "{}", row.part);
    }
}
