//! Sliding on random parts from geometry's strategies (polygons with slivers and
//! near-collinear vertices, ellipses, arc edges, step and slope densities, 1 mm to 1 m): the
//! slide stops in finite time with monotone energy, translation obeys v²/(2μg), and plans
//! are confirmed by simulation (and by the reference slider in `sliding_reference.rs`).
//! `PROPTEST_CASES` raises the case count (`cargo xtask proptest`).

use graspless_core_types::strategies::cases;
use graspless_core_types::{strategies, Pose2, Twist2};
use graspless_geometry::strategies::{part, part_of_size};
use graspless_geometry::{Part, ScalarField, Shape};
use graspless_sliding_dynamics::{
    PlanRequest, PlanStatus, PlannerSettings, ReleasePlanner, SlideSimulator, SupportModel,
};
use proptest::prelude::*;

proptest! {
    #![proptest_config(ProptestConfig { cases: cases(32), ..ProptestConfig::default() })]

    #[test]
    fn random_parts_slide_and_stop(
        part in part(),
        mu in strategies::friction(),
        v in strategies::twist(1.0, 30.0),
        start in strategies::pose(1.0),
    ) {
        let support = SupportModel::new(mu, 9.8).unwrap();
        let sim = SlideSimulator::new(&part, support.clone()).unwrap();
        let s = sim.simulate(&start, &v).unwrap();
        prop_assert!(s.travel_time.is_finite() && s.travel_time >= 0.0);
        // No step-size collapse (which costs orders of magnitude, not a factor): the step
        // count grows only with the turns to resolve (about 50 steps a revolution). Found at
        // 1000 cases: a thin triangle spun at 30 rad/s with μ = 0.05 turns 7 revolutions in
        // 423 steps, which a flat cap of 400 refused; found in CI: a 0.27 m × 6.6 mm ellipse
        // takes 495 steps for one revolution (its friction load turns sharply near the
        // stop), which 300 + 80 per revolution refused. Both seeds are kept.
        let revolutions = (s.final_pose.theta - start.theta).abs() / std::f64::consts::TAU;
        prop_assert!((s.stats.steps as f64) < 1000.0 + 80.0 * revolutions,
            "{} steps for {:.1} revolutions", s.stats.steps, revolutions);
        for w in s.trajectory.windows(2) {
            prop_assert!(w[1].kinetic_energy <= w[0].kinetic_energy * (1.0 + 1e-12));
        }
        // Speed bound: the friction force is at most μmg, so |Δp| ≥ ... and t ≥ |v|/(μg)·…;
        // a translation alone gives the exact law.
        let speed = v.vx.hypot(v.vy);
        if speed > 0.0 {
            let t = sim.simulate(&start, &Twist2::new(v.vx, v.vy, 0.0)).unwrap();
            let d = t.final_pose.distance(&start);
            prop_assert!((d - speed * speed / (2.0 * mu * 9.8)).abs() < 1e-8 * d.max(1e-12));
        }
    }

    /// Random polygons on supports down to μ = 0.05, released near-pure translating,
    /// near-pure spinning or both: every goal a slide made is planned (goals near the start
    /// included: a small slide is a goal like any other).
    #[test]
    fn random_parts_plans_are_confirmed(
        part in graspless_geometry::strategies::polygon_part(0.05),
        mu in strategies::friction(),
        v in strategies::release_twist(0.8, 8.0),
    ) {
        let support = SupportModel::new(mu, 9.8).unwrap();
        let sim = SlideSimulator::new(&part, support.clone()).unwrap();
        let goal = sim.simulate(&Pose2::IDENTITY, &v).unwrap().final_pose;
        let planner = ReleasePlanner::new(&part, support, PlannerSettings::default()).unwrap();
        let plan = planner.plan(&PlanRequest::from_origin(goal)).unwrap();
        prop_assert_eq!(plan.status, PlanStatus::Converged);
        let check = sim.simulate(&Pose2::IDENTITY, &plan.release_velocity).unwrap();
        prop_assert!(check.final_pose.distance(&goal) < 1e-6);
        prop_assert!((check.final_pose.theta - goal.theta).abs() < 1e-6);
    }
}

proptest! {
    #![proptest_config(ProptestConfig { cases: cases(24), ..ProptestConfig::default() })]

    /// Hard parts (ellipses, arcs, densities, slivers; 1 cm to 30 cm) on supports down to
    /// μ = 0.05, released near-pure translating, near-pure spinning or both: a goal made by
    /// a simulation is reachable, so the plan converges and is confirmed by simulation.
    #[test]
    fn hard_parts_plans_are_confirmed(
        part in part_of_size(0.01, 0.3),
        mu in strategies::friction(),
        v in strategies::release_twist(0.8, 8.0),
    ) {
        let support = SupportModel::new(mu, 9.8).unwrap();
        let sim = SlideSimulator::new(&part, support.clone()).unwrap();
        let goal = sim.simulate(&Pose2::IDENTITY, &v).unwrap().final_pose;
        let planner = ReleasePlanner::new(&part, support, PlannerSettings::default()).unwrap();
        let plan = planner.plan(&PlanRequest::from_origin(goal)).unwrap();
        prop_assert_eq!(plan.status, PlanStatus::Converged, "{:?} from {:?}: {:?}", part.spec(), v, plan);
        let check = sim.simulate(&Pose2::IDENTITY, &plan.release_velocity).unwrap();
        prop_assert!(check.final_pose.distance(&goal) < 1e-6);
        prop_assert!((check.final_pose.theta - goal.theta).abs() < 1e-6);
    }
}

/// Found by the hard-part strategies: a thin ellipse (a = 12.1 cm, b = 4.8 mm, turned
/// 3.94 rad) slid with (−0.564, −0.413, 5.56) at μ = 0.2 rests at a goal the default
/// planner, from its default guess, declares `GoalUnreachable`. The goal is reachable by
/// construction. The fix belongs in sliding-dynamics/src (planner robustness): its slides
/// at the planner's tolerance leave a noise floor of a few 1e-9 rad, so the default guess
/// stalls there, is stopped after two disappointing exact steps, and the retry on tighter
/// slides converges (shrinking the trust radius away and restarting from the next guess
/// cost 25 slides). This is the one copy of the ellipse (sliding-dynamics had a unit test of
/// its own on the same data).
#[test]
fn thin_ellipse_goal_is_planned() {
    let part = Part::new(
        Shape::Ellipse {
            a: 0.1213865217131675,
            b: 0.0047682343686106425,
            center: [-0.000550498572171822, -0.003885735858436969],
            rotation: 3.936862645666814,
        },
        ScalarField::Uniform(1.0),
    )
    .unwrap();
    let support = SupportModel::new(0.2, 9.8).unwrap();
    let sim = SlideSimulator::new(&part, support.clone()).unwrap();
    let v = Twist2::new(-0.5640792897610121, -0.4131062120679567, 5.562411031971602);
    let goal = sim.simulate(&Pose2::IDENTITY, &v).unwrap().final_pose;
    let planner = ReleasePlanner::new(&part, support, PlannerSettings::default()).unwrap();
    let plan = planner.plan(&PlanRequest::from_origin(goal)).unwrap();
    assert_eq!(plan.status, PlanStatus::Converged, "{plan:?}");
    assert!(plan.simulations <= 14, "{:?}", plan.work);
}
