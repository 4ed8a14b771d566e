//! Free sliding and release-velocity planning (thesis ch. 4):
//! `cargo run -p graspless-sliding-dynamics --example slide_and_plan`.

use graspless_core_types::{Pose2, Twist2};
use graspless_geometry::Part;
use graspless_sliding_dynamics::{
    PlanRequest, PlannerSettings, ReleasePlanner, SlideSimulator, SupportModel,
};

fn main() -> Result<(), Box<dyn std::error::Error>> {
    // An aluminium plate 8 cm × 5 cm × 1 cm (27 kg/m²) on a support with μ = 0.11.
    let part = Part::from_json_str(
        r#"{"polygon": [[0,0],[0.08,0],[0.08,0.05],[0,0.05]], "areal_density": 27.0}"#,
    )?;
    let support = SupportModel::new(0.11, 9.8)?;
    let sim = SlideSimulator::new(&part, support.clone())?;

    // Throw it at 0.6 m/s along x and 0.35 m/s along y, spinning at 4 rad/s.
    let release = Twist2::new(0.6, 0.35, 4.0);
    let slide = sim.simulate(&Pose2::IDENTITY, &release)?;
    let rest = slide.final_pose;
    println!("released at {release:?}");
    println!(
        "comes to rest after {:.3} s at x = {:.4} m, y = {:.4} m, θ = {:.4} rad ({:?} at the end)",
        slide.travel_time, rest.x, rest.y, rest.theta, slide.final_motion.kind
    );

    // Plan: the release velocity that lands the plate at a goal pose.
    let goal = Pose2::new(0.25, 0.12, 1.5);
    let planner = ReleasePlanner::new(&part, support, PlannerSettings::default())?;
    let plan = planner.plan(&PlanRequest::from_origin(goal))?;
    let v = plan.release_velocity;
    println!(
        "to reach {goal:?}: release at ({:.4} m/s, {:.4} m/s, {:.4} rad/s) — {:?} in {} iterations",
        v.vx, v.vy, v.omega, plan.status, plan.iterations
    );
    // Checked by simulation.
    let check = sim.simulate(&Pose2::IDENTITY, &v)?;
    println!(
        "simulated: rests {:.1e} m and {:.1e} rad from the goal",
        (check.final_pose.position() - goal.position()).norm(),
        (check.final_pose.theta - goal.theta).abs()
    );
    Ok(())
}
