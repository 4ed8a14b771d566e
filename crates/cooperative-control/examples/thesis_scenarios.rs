//! Runs the thesis's four scenarios (§5.3, §6.3) and prints one summary line each.
//!
//! `cargo run --release -p graspless-cooperative-control --example thesis_scenarios`
//! (`-- --write DIR` writes the four scenarios as JSON files instead).

use graspless_cooperative_control::{Scenario, SCENARIOS};

fn main() -> Result<(), Box<dyn std::error::Error>> {
    let args: Vec<String> = std::env::args().collect();
    if let Some(dir) = args
        .iter()
        .position(|a| a == "--write")
        .and_then(|i| args.get(i + 1))
    {
        for name in SCENARIOS {
            let text = serde_json::to_string_pretty(&Scenario::thesis(name, None)?)?;
            std::fs::write(
                std::path::Path::new(dir).join(format!("{name}.json")),
                text + "\n",
            )?;
        }
        return Ok(());
    }
    for name in SCENARIOS {
        let mut scenario = Scenario::thesis(name, None)?;
        scenario.settings.record_every = 100;
        let built = scenario.build()?;
        let start = std::time::Instant::now();
        let run = built.run()?;
        println!(
            "{name:16} {:?} rate {} Hz ticks {} max err {:.4} m final err {:.2e} m peak Fn {:.1} N cone viol {:.1e} ({:.2} s)",
            run.status,
            run.rate,
            run.ticks,
            run.max_position_error,
            run.final_position_error,
            run.max_normal_force,
            run.max_cone_violation,
            start.elapsed().as_secs_f64()
        );
        assert!(run.final_position_error < 0.05, "{name} did not track");
    }
    Ok(())
}
