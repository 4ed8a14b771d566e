//! `graspless simulate-slide` and `graspless slide` (thesis ch. 4).
//!
//! Both read a part file; `--mu` and `--g` override its `support` (see `crate::args`).
//! Velocities are the centre of mass's in the world frame (m/s) and the spin (rad/s); poses
//! are `{x, y, theta}` of the centre of mass. See `docs/sliding.md`.

use crate::answer::answer;
use crate::args::{parse_twist, GoalFlag, PartFlag, StartFlag, SupportFlags};
use crate::error::CliError;
use graspless_core_types::Pose2;
use graspless_geometry::SupportModel;
use graspless_sliding_dynamics::{
    GoalOrientation, Method, PlanRequest, PlanStatus, PlannerSettings, ReleasePlan, ReleasePlanner,
    Slide, SlideSimulator,
};
use serde::Serialize;

/// Arguments of `graspless simulate-slide`.
#[derive(Debug, clap::Args)]
pub struct SimulateArgs {
    #[command(flatten)]
    pub part: PartFlag,
    /// Release velocity VX,VY,W (world frame, m/s and rad/s).
    #[arg(long, allow_hyphen_values = true)]
    pub velocity: String,
    #[command(flatten)]
    pub start: StartFlag,
    #[command(flatten)]
    pub support: SupportFlags,
}

/// Arguments of `graspless slide`.
#[derive(Debug, clap::Args)]
pub struct SlideArgs {
    #[command(flatten)]
    pub part: PartFlag,
    #[command(flatten)]
    pub goal: GoalFlag,
    #[command(flatten)]
    pub start: StartFlag,
    /// Planning method: trust-region (default), basic-shooting, broyden, line-search.
    #[arg(long)]
    pub method: Option<String>,
    /// Initial guess VX,VY,W.
    #[arg(long, allow_hyphen_values = true)]
    pub guess: Option<String>,
    #[command(flatten)]
    pub support: SupportFlags,
    /// Take the goal orientation modulo 2π (plan both turning directions, return the one
    /// with the least release energy) instead of exactly.
    #[arg(long)]
    pub modulo_2pi: bool,
}

/// The largest turn (rad) from the start orientation to an exact goal orientation that
/// `slide` plans for: the shooting's work grows with the turn (a 1000 rad goal takes up to
/// ~3 s of one core, a 1e5 rad one ~20 s). Larger turns are refused
/// ([`CliError::TooMuchWork`]); `--modulo-2pi` reduces any goal orientation below it.
pub const SLIDE_MAX_TURN: f64 = 1000.0;

/// The answer of `simulate-slide`: the crate's `Slide` and the support it slid on.
#[derive(Debug, Serialize)]
struct SimulateAnswer<'a> {
    #[serde(flatten)]
    slide: &'a Slide,
    support: &'a SupportModel,
}

/// Runs `simulate-slide`: the slide from release to rest.
pub fn run_simulate(args: &SimulateArgs) -> Result<serde_json::Value, CliError> {
    let part = args.part.load()?;
    let velocity = parse_twist("--velocity", &args.velocity)?;
    let start = args.start.pose()?;
    let support = args.support.model(&part)?;
    let sim = SlideSimulator::new(&part, support.clone())?;
    let slide = sim.simulate(&start, &velocity)?;
    simulate_answer(&slide, &support)
}

/// The answer of `simulate-slide`: the slide and the support it slid on.
pub fn simulate_answer(
    slide: &Slide,
    support: &SupportModel,
) -> Result<serde_json::Value, CliError> {
    answer(&SimulateAnswer { slide, support })
}

/// The answer of `slide`: the crate's `ReleasePlan`, its start and the support.
#[derive(Debug, Serialize)]
struct SlideAnswer<'a> {
    start: Pose2,
    #[serde(flatten)]
    plan: &'a ReleasePlan,
    support: &'a SupportModel,
}

/// Runs `slide`: plans the release velocity to the goal and simulates it.
pub fn run_slide(args: &SlideArgs) -> Result<serde_json::Value, CliError> {
    let part = args.part.load()?;
    let goal = args.goal.pose()?;
    let start = args.start.pose()?;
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
    let turn = (goal.theta - start.theta).abs();
    if !args.modulo_2pi && turn > SLIDE_MAX_TURN {
        return Err(CliError::too_much(
            "--goal: the turn from the start orientation (rad; --modulo-2pi reduces it)",
            turn,
            SLIDE_MAX_TURN,
        ));
    }
    let support = args.support.model(&part)?;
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
    let planner = ReleasePlanner::new(&part, support.clone(), settings)?;
    let request = PlanRequest {
        start,
        goal,
        initial_guess: guess,
    };
    let plan = planner.plan(&request)?;
    let status = plan.status;
    let (iterations, err) = (plan.iterations, plan.goal_error);
    let output = slide_answer(start, &plan, &support)?;
    if status != PlanStatus::Converged {
        return Err(CliError::NotReached {
            message: format!(
                "slide did not reach the goal: status {status:?} after {iterations} iterations, {:.3e} m and {:.3e} rad from it",
                err.position, err.orientation
            ),
            output,
        });
    }
    Ok(output)
}

/// The answer of `slide`: the plan from `start` and the support it was planned on.
pub fn slide_answer(
    start: Pose2,
    plan: &ReleasePlan,
    support: &SupportModel,
) -> Result<serde_json::Value, CliError> {
    answer(&SlideAnswer {
        start,
        plan,
        support,
    })
}
