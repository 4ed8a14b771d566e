//! `graspless simulate-slide` and `graspless slide` (thesis ch. 4).
//!
//! Both read a part file; `--mu` overrides its `friction` and `--g` the default 9.8 m/s².
//! Velocities are the centre of mass's in the world frame (m/s) and the spin (rad/s); poses
//! are `[x, y, θ]` of the centre of mass. See `docs/sliding.md`.

use crate::args::{load_part, parse_pose, parse_pose_or_identity, parse_twist};
use crate::commands::part::friction_and_gravity;
use crate::error::CliError;
use graspless_core_types::{Pose2, Twist2};
use graspless_sliding_dynamics::{
    GoalOrientation, Method, PlanRequest, PlanStatus, PlannerSettings, ReleasePlanner,
    SlideSimulator, SupportModel,
};
use serde_json::json;

/// Arguments of `graspless simulate-slide`.
#[derive(Debug, clap::Args)]
pub struct SimulateArgs {
    /// Part file (JSON).
    #[arg(long)]
    pub part: String,
    /// Release velocity VX,VY,W (world frame, m/s and rad/s).
    #[arg(long, allow_hyphen_values = true)]
    pub velocity: String,
    /// Start pose X,Y,TH (default 0,0,0).
    #[arg(long, allow_hyphen_values = true)]
    pub start: Option<String>,
    /// SupportModel friction coefficient (overrides the part's `friction`).
    #[arg(long, allow_hyphen_values = true)]
    pub mu: Option<String>,
    /// Gravity (m/s², default 9.8).
    #[arg(long, allow_hyphen_values = true)]
    pub g: Option<String>,
}

/// Arguments of `graspless slide`.
#[derive(Debug, clap::Args)]
pub struct SlideArgs {
    /// Part file (JSON).
    #[arg(long)]
    pub part: String,
    /// Goal pose X,Y,TH.
    #[arg(long, allow_hyphen_values = true)]
    pub goal: String,
    /// Start pose X,Y,TH (default 0,0,0).
    #[arg(long, allow_hyphen_values = true)]
    pub start: Option<String>,
    /// Planning method: trust-region (default), basic-shooting, broyden, line-search.
    #[arg(long)]
    pub method: Option<String>,
    /// Initial guess VX,VY,W.
    #[arg(long, allow_hyphen_values = true)]
    pub guess: Option<String>,
    /// SupportModel friction coefficient (overrides the part's `friction`).
    #[arg(long, allow_hyphen_values = true)]
    pub mu: Option<String>,
    /// Gravity (m/s², default 9.8).
    #[arg(long, allow_hyphen_values = true)]
    pub g: Option<String>,
    /// Take the goal orientation modulo 2π (plan both turning directions, return the one
    /// with the least release energy) instead of exactly.
    #[arg(long)]
    pub modulo_2pi: bool,
}

fn pose(p: &Pose2) -> [f64; 3] {
    [p.x, p.y, p.theta]
}

fn twist(t: &Twist2) -> [f64; 3] {
    [t.vx, t.vy, t.omega]
}

fn method_error(e: graspless_sliding_dynamics::SlidingError) -> CliError {
    CliError::Method(e.to_string())
}

/// Runs `simulate-slide`: the slide from release to rest.
pub fn run_simulate(args: &SimulateArgs) -> Result<serde_json::Value, CliError> {
    let part = load_part(&args.part)?;
    let velocity = parse_twist("--velocity", &args.velocity)?;
    let start = parse_pose_or_identity("--start", args.start.as_deref())?;
    let (mu, g) = friction_and_gravity(&part, args.mu.as_deref(), args.g.as_deref())?;
    let support = SupportModel::new(mu, g).map_err(|e| method_error(e.into()))?;
    let sim = SlideSimulator::new(&part, support).map_err(method_error)?;
    let slide = sim.simulate(&start, &velocity).map_err(method_error)?;
    let fm = &slide.final_motion;
    let trajectory: Vec<_> = slide
        .trajectory
        .iter()
        .map(|s| {
            json!({
                "time": s.time,
                "pose": pose(&s.pose),
                "velocity": twist(&s.velocity),
                "kinetic_energy": s.kinetic_energy,
            })
        })
        .collect();
    Ok(json!({
        "start": pose(&start),
        "release_velocity": twist(&velocity),
        "final_pose": pose(&slide.final_pose),
        "travel_time": slide.travel_time,
        "final_motion": {
            "kind": fm.kind,
            "direction": twist(&fm.direction),
            "centre_of_rotation": fm.centre_of_rotation,
            "speed_ratio": fm.speed_ratio,
        },
        "mu": mu,
        "g": g,
        "steps": slide.stats.steps,
        "trajectory": trajectory,
    }))
}

/// Runs `slide`: plans the release velocity to the goal and simulates it.
pub fn run_slide(args: &SlideArgs) -> Result<serde_json::Value, CliError> {
    let part = load_part(&args.part)?;
    let goal = parse_pose("--goal", &args.goal)?;
    let start = parse_pose_or_identity("--start", args.start.as_deref())?;
    let guess = args
        .guess
        .as_deref()
        .map(|s| parse_twist("--guess", s))
        .transpose()?;
    let method: Method = match &args.method {
        Some(m) => m
            .parse()
            .map_err(|e| CliError::Usage(format!("--method: {e}")))?,
        None => Method::default(),
    };
    let (mu, g) = friction_and_gravity(&part, args.mu.as_deref(), args.g.as_deref())?;
    let support = SupportModel::new(mu, g).map_err(|e| method_error(e.into()))?;
    let settings = PlannerSettings {
        method,
        orientation: if args.modulo_2pi {
            GoalOrientation::Modulo2Pi
        } else {
            GoalOrientation::Exact
        },
        record_history: false,
        ..PlannerSettings::default()
    };
    let planner = ReleasePlanner::new(&part, support, settings).map_err(method_error)?;
    let request = PlanRequest {
        start,
        goal,
        initial_guess: guess,
    };
    let plan = planner.plan(&request).map_err(method_error)?;
    let output = json!({
        "status": plan.status,
        "method": plan.method,
        "release_velocity": twist(&plan.release_velocity),
        "travel_time": plan.travel_time,
        "final_pose": pose(&plan.final_pose),
        "residual": plan.residual,
        "iterations": plan.iterations,
        "simulations": plan.simulations,
        "initial_guess": twist(&plan.initial_guess),
        "start": pose(&start),
        "goal": pose(&plan.goal),
        "shooting_residual": plan.shooting_residual,
        "solve_time": plan.solve_time,
        "mu": mu,
        "g": g,
    });
    if plan.status != PlanStatus::Converged {
        return Err(CliError::NotReached {
            message: format!(
                "slide did not reach the goal: status {:?} after {} iterations, residual [{:.3e}, {:.3e}, {:.3e}]",
                plan.status, plan.iterations, plan.residual[0], plan.residual[1], plan.residual[2]
            ),
            output,
        });
    }
    Ok(output)
}
