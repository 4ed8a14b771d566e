//! A tour of the fence thrower (§4.3.2): plan the Table 4.1 triangle's release, set up the
//! thrower by (4.67)–(4.69), swing it under the simulated PD loop and print where it lands.

use graspless_core_types::Pose2;
use graspless_geometry::SupportModel;
use graspless_hw_agents::backend::Backend;
use graspless_hw_agents::thrower::{FenceThrower, FenceThrowerAgent, PdLoop, ThrowerSimulator};
use graspless_thesis_data::ch4 as thesis;

fn main() -> Result<(), Box<dyn std::error::Error>> {
    let part = thesis::part("triangle").ok_or("no triangle")??;
    let support = SupportModel::new(thesis::MU, thesis::G)?;
    let goal = Pose2::from(thesis::table_4_1_row("triangle").ok_or("no row")?.goal);
    let agent = FenceThrowerAgent::new(
        FenceThrower::default(),
        PdLoop::default(),
        part.clone(),
        support.clone(),
    )?;
    let plan = agent.plan(&Pose2::IDENTITY, &goal, std::f64::consts::FRAC_PI_2)?;
    let s = &plan.setup;
    println!(
        "ω = {:.3} rad/s, l = {:.4} m, L = {:.4} m, θ₂ (4.69) = {:.2}°, fence at release {:.2}°",
        s.omega,
        s.lever,
        s.stopper,
        s.thesis_release_angle.to_degrees(),
        s.fence_angle.to_degrees()
    );
    let mut sim = ThrowerSimulator::new(FenceThrower::default(), PdLoop::default(), part, support)?;
    let run = sim.execute(&plan.stream)?;
    println!(
        "released after {:.3} s, stopped {:.2} mm and {:.2} mrad from the goal",
        run.release_time,
        1e3 * run.position_error,
        1e3 * run.orientation_error
    );
    println!("{}", plan.stream.to_json()?);
    Ok(())
}
