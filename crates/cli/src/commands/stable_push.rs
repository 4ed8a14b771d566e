//! `graspless stable-push`: the time-optimal R/P plan (thesis ch. 2).

use crate::answer::answer;
use crate::args::{parse_number, GoalFlag, StartFlag};
use crate::error::CliError;
use graspless_quasistatic_push::stable_push::{plan, PushPrimitives, StablePushStatus};

/// Arguments of `graspless stable-push`.
#[derive(Debug, clap::Args)]
pub struct Args {
    #[command(flatten)]
    pub goal: GoalFlag,
    #[command(flatten)]
    pub start: StartFlag,
    /// Radius r of the R motion (m, default 1).
    #[arg(long, allow_hyphen_values = true)]
    pub radius: Option<String>,
    /// Angular speed ω of the R motion (rad/s, default 1).
    #[arg(long, allow_hyphen_values = true)]
    pub omega: Option<String>,
    /// Speed v of the P motion (m/s, default 1).
    #[arg(long, allow_hyphen_values = true)]
    pub speed: Option<String>,
}

/// Runs the command: the crate's `StablePushPlan` as JSON (see `docs/cli.md`).
pub fn run(args: &Args) -> Result<serde_json::Value, CliError> {
    let goal = args.goal.pose()?;
    let start = args.start.pose()?;
    let number = |what: &str, s: &Option<String>| -> Result<f64, CliError> {
        s.as_deref().map_or(Ok(1.0), |s| parse_number(what, s))
    };
    let primitives = PushPrimitives::new(
        number("--radius", &args.radius)?,
        number("--omega", &args.omega)?,
        number("--speed", &args.speed)?,
    )?;
    let p = plan(&start, &goal, &primitives)?;
    let output = answer(&p)?;
    if p.status != StablePushStatus::Optimal {
        return Err(CliError::NotReached {
            message: format!(
                "the plan misses the goal by {:.3e} m and {:.3e} rad (f64 cannot resolve this task)",
                p.goal_error.position, p.goal_error.orientation
            ),
            output,
        });
    }
    Ok(output)
}

#[cfg(test)]
mod tests {
    use super::*;

    fn args(goal: &str) -> Args {
        Args {
            goal: GoalFlag { goal: goal.into() },
            start: StartFlag { start: None },
            radius: None,
            omega: None,
            speed: None,
        }
    }

    #[test]
    fn thesis_first_example() {
        let v = run(&args("5,0,4.71238898038469")).unwrap();
        assert_eq!(v["sequence"], "PRP");
        assert_eq!(v["status"], "optimal");
        assert_eq!(v["trajectory"]["segments"][1]["motion"], "R");
        assert!((v["total_time"].as_f64().unwrap() - 11.712).abs() < 1e-3);
        assert_eq!(v["candidates"][0]["sequence"], "RPR");
        assert!(v["final_pose"]["x"].as_f64().is_some());
    }

    #[test]
    fn refuses_bad_primitives() {
        let mut a = args("1,1,1");
        a.radius = Some("-1".into());
        assert!(matches!(run(&a), Err(CliError::StablePush(_))));
        a.radius = Some("x".into());
        assert!(matches!(run(&a), Err(CliError::Usage(_))));
    }

    #[test]
    fn huge_goal_is_an_error_not_null() {
        assert!(run(&args("1e300,0,1")).is_err());
    }
}
