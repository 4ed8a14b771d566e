//! `cargo xtask sliding-bench`: robustness of the release-velocity planners (thesis ch. 4).
//!
//! For each of the six parts, `goals` goals are made by simulating random release velocities
//! drawn uniformly from the box [½ P, 3⁄2 P] around the part's Table 4.1 planned velocity P
//! (a fixed seed, so runs are repeatable). Every method plans each goal from the default
//! initial guess (never from the true velocity). A success is a converged plan whose pose at
//! rest, by simulation, is within 1e-6 m and 1e-6 rad of the goal. The table reports the
//! success rate and the median and 95th-percentile iterations and wall-clock time per part
//! and method, and is written to `sliding_bench.md` / `sliding_bench.json` under `out`.

use crate::DynResult;
use graspless_core_types::{Pose2, Twist2};
use graspless_geometry::Part;
use graspless_sliding_dynamics::{
    thesis, Method, PlanRequest, PlannerSettings, ReleasePlanner, SlideSimulator, SupportModel,
};
use serde::Serialize;
use std::fmt::Write as _;
use std::path::Path;
use std::time::Instant;

/// A small deterministic generator (xorshift64*), so the benchmark needs no extra crate.
struct Rng(u64);

impl Rng {
    fn uniform(&mut self) -> f64 {
        self.0 ^= self.0 >> 12;
        self.0 ^= self.0 << 25;
        self.0 ^= self.0 >> 27;
        let x = self.0.wrapping_mul(0x2545_F491_4F6C_DD1D);
        (x >> 11) as f64 / (1u64 << 53) as f64
    }
}

/// One row of the table.
#[derive(Debug, Serialize)]
struct Row {
    part: String,
    method: String,
    goals: usize,
    successes: usize,
    success_rate: f64,
    median_iterations: usize,
    p95_iterations: usize,
    max_iterations: usize,
    median_time_ms: f64,
    p95_time_ms: f64,
    median_simulations: usize,
}

fn percentile<T: Copy + PartialOrd>(sorted: &[T], q: f64) -> T {
    let i = ((sorted.len() as f64 - 1.0) * q).round() as usize;
    sorted[i.min(sorted.len() - 1)]
}

/// Runs the benchmark over `goals` random goals per part and writes its table under `out`.
pub fn run(goals: usize, out: &Path) -> DynResult<()> {
    if goals == 0 {
        return Err("--goals must be at least 1".into());
    }
    std::fs::create_dir_all(out)?;
    let support = SupportModel::new(thesis::MU, thesis::G)?;
    let mut rows = Vec::new();
    let mut rng = Rng(0x9E37_79B9_7F4A_7C15);
    for name in thesis::PART_NAMES {
        let part = Part::from_file(crate::figures::data_path(&format!("parts/{name}.json")))?;
        let row41 = thesis::table_4_1(name).ok_or("no Table 4.1 row")?;
        let sim = SlideSimulator::new(&part, support.clone())?;
        let mut targets = Vec::with_capacity(goals);
        for _ in 0..goals {
            let v = Twist2::new(
                row41.planned[0] * (0.5 + rng.uniform()),
                row41.planned[1] * (0.5 + rng.uniform()),
                row41.planned[2] * (0.5 + rng.uniform()),
            );
            targets.push(sim.final_pose(&Pose2::IDENTITY, &v)?.0);
        }
        for method in Method::ALL {
            let settings = PlannerSettings {
                record_history: false,
                ..PlannerSettings::with_method(method)
            };
            let planner = ReleasePlanner::new(&part, support.clone(), settings)?;
            let mut iterations = Vec::with_capacity(goals);
            let mut times = Vec::with_capacity(goals);
            let mut sims = Vec::with_capacity(goals);
            let mut successes = 0;
            for goal in &targets {
                let t0 = Instant::now();
                let plan = planner.plan(&PlanRequest::from_origin(*goal))?;
                times.push(t0.elapsed().as_secs_f64() * 1e3);
                iterations.push(plan.iterations);
                sims.push(plan.simulations);
                if plan.converged() && plan.position_error() <= 1e-6 && plan.angle_error() <= 1e-6 {
                    successes += 1;
                }
            }
            iterations.sort_unstable();
            sims.sort_unstable();
            times.sort_by(f64::total_cmp);
            let row = Row {
                part: name.to_string(),
                method: method.name().to_string(),
                goals,
                successes,
                success_rate: successes as f64 / goals as f64,
                median_iterations: percentile(&iterations, 0.5),
                p95_iterations: percentile(&iterations, 0.95),
                max_iterations: *iterations.last().unwrap_or(&0),
                median_time_ms: percentile(&times, 0.5),
                p95_time_ms: percentile(&times, 0.95),
                median_simulations: percentile(&sims, 0.5),
            };
            println!(
                "{:>10} {:>15}: {:>6.2} % success, iterations median {} / p95 {} / max {}, time median {:.2} / p95 {:.2} ms",
                row.part,
                row.method,
                100.0 * row.success_rate,
                row.median_iterations,
                row.p95_iterations,
                row.max_iterations,
                row.median_time_ms,
                row.p95_time_ms
            );
            rows.push(row);
        }
    }
    let mut md = format!(
        "# Sliding benchmark\n\nRegenerated by `cargo xtask sliding-bench --goals {goals}`: per part, {goals} goals \
         from random release velocities in [½P, 3⁄2P] around Table 4.1's P, planned from the default guess. \
         Success = converged and at rest within 1e-6 m / 1e-6 rad of the goal (checked by simulation).\n\n\
         | part | method | success | iterations median | p95 | max | time median (ms) | p95 (ms) | simulations median |\n\
         |---|---|---|---|---|---|---|---|---|\n"
    );
    for r in &rows {
        let _ = writeln!(
            md,
            "| {} | {} | {:.1} % | {} | {} | {} | {:.2} | {:.2} | {} |",
            r.part,
            r.method,
            100.0 * r.success_rate,
            r.median_iterations,
            r.p95_iterations,
            r.max_iterations,
            r.median_time_ms,
            r.p95_time_ms,
            r.median_simulations
        );
    }
    std::fs::write(out.join("sliding_bench.md"), md)?;
    std::fs::write(
        out.join("sliding_bench.json"),
        serde_json::to_string_pretty(&rows)?,
    )?;
    println!("wrote {}", out.join("sliding_bench.md").display());
    Ok(())
}
