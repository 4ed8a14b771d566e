//! `graspless fence-push`: a virtual-fence two-finger push plan (thesis ch. 3), replayed in
//! the quasi-static referee.

use crate::answer::answer;
use crate::args::{parse_vec, quasi_static_support, FingerFlags, GoalFlag, PartFlag, StartFlag};
use crate::error::CliError;
use graspless_core_types::{GoalError, Pose2};
use graspless_geometry::FingerSpacing;
use graspless_quasistatic_push::virtual_fence::{
    FencePlan, FencePlanner, FenceRequest, FenceSettings, FenceStatus, RefereeRun, RefereeSettings,
};
use serde::Serialize;

/// Arguments of `graspless fence-push`. No support μ: the quasi-static motion (and so the
/// plan and the referee's replay) does not depend on it.
#[derive(Debug, clap::Args)]
pub struct Args {
    #[command(flatten)]
    pub part: PartFlag,
    #[command(flatten)]
    pub goal: GoalFlag,
    #[command(flatten)]
    pub start: StartFlag,
    /// Finger spacing XA2,YA2 (m); default: the library's choice.
    #[arg(long, allow_hyphen_values = true)]
    pub spacing: Option<String>,
    #[command(flatten)]
    pub finger: FingerFlags,
}

/// The equilibrium the plan pushes on.
#[derive(Debug, Serialize)]
struct EquilibriumAnswer {
    theta_o: f64,
    x_e: f64,
    y_e: f64,
    theta_plus: f64,
    theta_minus: f64,
    usable: (f64, f64),
}

/// The answer of `fence-push`: the crate's `FencePlan` and the referee's replay of it.
#[derive(Debug, Serialize)]
struct FenceAnswer<'a> {
    #[serde(flatten)]
    plan: &'a FencePlan,
    /// Where the referee leaves the part.
    final_pose: Pose2,
    /// The referee's final pose against the goal (orientation modulo 2π).
    goal_error: GoalError,
    equilibrium: EquilibriumAnswer,
    all_pushes_complete: bool,
}

/// The largest finger radius (m) `fence-push` plans with: the planner's referee pushes (the
/// minimum push distances, the capture scan over spacings) grow costly with the finger, from
/// ~3 s of one loaded core at 2 cm to ~13 s at 1 m on the ch. 3 triangle; larger radii are
/// refused ([`CliError::TooMuchWork`]).
pub const FENCE_MAX_FINGER_RADIUS: f64 = 0.05;

/// How far (m) from the goal position the referee may end a plan that counts as reached.
pub const FENCE_POSITION_TOLERANCE: f64 = 1e-3;
/// How far (rad, modulo 2π) from the goal orientation the referee may end a reached plan.
pub const FENCE_ORIENTATION_TOLERANCE: f64 = 1e-2;

/// Runs the command: `status`, `spacing`, `sequence`, `pushes` (each `{kind, direction,
/// distance, reorientation, agent_pose, part_pose_after}`), `total_push_distance`, `cost`,
/// `planned_final_pose`, `final_pose` (the referee's), `goal_error`, `equilibrium`,
/// `min_push_source`. A plan whose referee run misses the goal by more than 1 mm or
/// 0.01 rad, or an infeasible plan, exits 1 with the answer printed.
pub fn run(args: &Args) -> Result<serde_json::Value, CliError> {
    let part = args.part.load()?;
    let goal = args.goal.pose()?;
    let start = args.start.pose()?;
    let spacing = match &args.spacing {
        Some(s) => {
            let [x, y] = parse_vec::<2>("--spacing", s)?;
            Some(
                FingerSpacing::new(x, y).map_err(|source| CliError::Argument {
                    flag: "--spacing",
                    source,
                })?,
            )
        }
        None => None,
    };
    let finger_radius = args.finger.radius()?;
    if finger_radius > FENCE_MAX_FINGER_RADIUS {
        return Err(CliError::too_much(
            "--finger-radius (m)",
            finger_radius,
            FENCE_MAX_FINGER_RADIUS,
        ));
    }
    let settings = FenceSettings {
        spacing,
        referee: RefereeSettings {
            finger_friction: args.finger.friction()?,
            finger_radius,
            ..RefereeSettings::default()
        },
        ..FenceSettings::default()
    };
    let support = quasi_static_support(&part)?;
    let planner = FencePlanner::new(part, support, settings)?;
    let plan = planner.plan(&FenceRequest::new(start, goal))?;
    let run = planner
        .referee()
        .execute(start, &plan.spacing, &plan.pushes)?;
    let goal_error = GoalError::modulo_turn(&run.final_pose, &goal);
    let (position_error, orientation_error) = (goal_error.position, goal_error.orientation);
    let status = plan.status;
    let out = fence_answer(&planner, &plan, &run, &goal)?;
    if status == FenceStatus::Infeasible {
        return Err(CliError::NotReached {
            output: out,
            message: "no push sequence within the search bounds reaches the goal".into(),
        });
    }
    if position_error > FENCE_POSITION_TOLERANCE || orientation_error > FENCE_ORIENTATION_TOLERANCE
    {
        return Err(CliError::NotReached {
            output: out,
            message: format!(
                "the referee ends {position_error:.2e} m, {orientation_error:.2e} rad from the goal"
            ),
        });
    }
    Ok(out)
}

/// The answer of `fence-push`: `planner`'s `plan` and the referee's replay `run` of it
/// against `goal` (orientation modulo 2π).
pub fn fence_answer(
    planner: &FencePlanner,
    plan: &FencePlan,
    run: &RefereeRun,
    goal: &Pose2,
) -> Result<serde_json::Value, CliError> {
    let e = planner.edge();
    answer(&FenceAnswer {
        plan,
        final_pose: run.final_pose,
        goal_error: GoalError::modulo_turn(&run.final_pose, goal),
        equilibrium: EquilibriumAnswer {
            theta_o: e.theta_o(),
            x_e: e.pose.x,
            y_e: e.pose.y,
            theta_plus: e.theta_plus,
            theta_minus: e.theta_minus,
            usable: e.usable(),
        },
        all_pushes_complete: run.pushes.iter().all(|p| p.complete),
    })
}

#[cfg(test)]
mod tests {
    use super::*;

    fn args(goal: &str) -> Args {
        Args {
            part: PartFlag {
                part: concat!(
                    env!("CARGO_MANIFEST_DIR"),
                    "/../../docs/data/parts/ch3_triangle.json"
                )
                .into(),
            },
            goal: GoalFlag { goal: goal.into() },
            start: StartFlag { start: None },
            spacing: Some("0.06,0".into()),
            finger: FingerFlags::default(),
        }
    }

    #[test]
    fn thesis_goal_one() {
        let v = run(&args("-0.2,0.25,2.9845130209103035")).unwrap();
        assert_eq!(v["status"], "planned");
        let p = &v["pushes"][0];
        for k in [
            "kind",
            "direction",
            "distance",
            "reorientation",
            "agent_pose",
            "part_pose_after",
        ] {
            assert!(!p[k].is_null(), "{k}");
        }
        assert!(p["agent_pose"]["theta"].as_f64().is_some());
        assert!(v["final_pose"]["x"].as_f64().is_some());
        assert!(v["goal_error"]["position"].as_f64().unwrap() < 1e-3);
    }

    #[test]
    fn refuses_bad_input() {
        let mut a = args("1,1,nan");
        assert!(run(&a).is_err());
        a.goal.goal = "0,0,0".into();
        a.spacing = Some("-1,0".into());
        assert!(matches!(run(&a), Err(CliError::Argument { .. })));
    }
}
