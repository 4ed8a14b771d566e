//! `graspless push`: a part pushed by one round finger along a polyline, simulated by the
//! quasi-static pusher (the exact limit surface of the part's support pressure).

use crate::answer::answer;
use crate::args::{parse_vec, quasi_static_support, FingerFlags, PartFlag, StartFlag};
use crate::error::CliError;
use graspless_core_types::Pose2;
use graspless_quasistatic_push::pusher::{
    ContactEvent, ContactMode, ExactLimitSurface, Finger, PushSettings, PushSimulator,
    PushTrajectory, Pusher,
};
use nalgebra::Vector2;
use serde::Serialize;

/// Arguments of `graspless push`.
#[derive(Debug, clap::Args)]
///
/// The part file needs no `support`: quasi-static motion does not depend on the support's μ
/// (it scales every force alike), so none is asked for.
pub struct Args {
    #[command(flatten)]
    pub part: PartFlag,
    /// The finger centre's path X0,Y0:X1,Y1[:X2,Y2...] (m, world), at least two points,
    /// at most 10 000.
    #[arg(long, allow_hyphen_values = true)]
    pub pusher: String,
    #[command(flatten)]
    pub finger: FingerFlags,
    #[command(flatten)]
    pub start: StartFlag,
}

/// One sample of the trajectory.
#[derive(Debug, Serialize)]
struct Sample<'a> {
    travel: f64,
    pose: Pose2,
    modes: &'a [ContactMode],
}

/// The answer of `push`.
#[derive(Debug, Serialize)]
struct PushAnswer<'a> {
    start_pose: Pose2,
    final_pose: Pose2,
    first_contact: Option<f64>,
    travel: f64,
    trajectory: Vec<Sample<'a>>,
    events: &'a [ContactEvent],
    steps: usize,
}

/// The most integration steps `push` takes (the library's budget is 10× larger): with the
/// default 2.5 mm steps, 50 m of finger travel, at most a few seconds of one core. A push
/// that needs more is refused (`push: the push needs more than 20000 integration steps`).
pub const PUSH_MAX_STEPS: usize = 20_000;

/// Parses `X0,Y0:X1,Y1[:...]`.
fn parse_path(s: &str) -> Result<Vec<Vector2<f64>>, CliError> {
    let pts: Vec<&str> = s.split(':').collect();
    if pts.len() < 2 {
        return Err(CliError::Usage(format!(
            "--pusher takes at least two points X0,Y0:X1,Y1, got {s:?}"
        )));
    }
    if pts.len() > Pusher::MAX_PATH_POINTS {
        return Err(CliError::too_much(
            "--pusher path points",
            pts.len() as f64,
            Pusher::MAX_PATH_POINTS as f64,
        ));
    }
    pts.iter()
        .map(|p| parse_vec::<2>("--pusher", p).map(Vector2::from))
        .collect()
}

/// Runs the command: `final_pose`, the trajectory (`travel`, `pose` and each finger's mode
/// `separate` / `stick` / `slide_left` / `slide_right` after every step), the contact
/// `events`, `first_contact` and the step count.
pub fn run(args: &Args) -> Result<serde_json::Value, CliError> {
    let part = args.part.load()?;
    let path = parse_path(&args.pusher)?;
    let start = args.start.pose()?;
    let finger = Finger::new(args.finger.radius()?, args.finger.friction()?)?;
    let pusher = Pusher::single(finger, path)?;
    let support = quasi_static_support(&part)?;
    let surface = ExactLimitSurface::new(&part, &support)
        .map_err(graspless_quasistatic_push::pusher::PushError::from)?;
    let settings = PushSettings {
        max_steps: PUSH_MAX_STEPS,
        ..PushSettings::default()
    };
    let sim = PushSimulator::new(part, surface, settings)?;
    let run = sim.simulate(start, &pusher)?;
    push_answer(&run, &pusher)
}

/// The answer of `push`: the simulated `run` of `pusher`.
pub fn push_answer(run: &PushTrajectory, pusher: &Pusher) -> Result<serde_json::Value, CliError> {
    answer(&PushAnswer {
        start_pose: run.start_pose,
        final_pose: run.final_pose,
        first_contact: run.first_contact,
        travel: pusher.length(),
        trajectory: run
            .samples
            .iter()
            .map(|s| Sample {
                travel: s.travel,
                pose: s.pose,
                modes: &s.modes,
            })
            .collect(),
        events: &run.events,
        steps: run.steps,
    })
}

#[cfg(test)]
mod tests {
    use super::*;

    fn args(pusher: &str) -> Args {
        Args {
            part: PartFlag {
                part: concat!(
                    env!("CARGO_MANIFEST_DIR"),
                    "/../../docs/data/parts/ch3_triangle.json"
                )
                .into(),
            },
            pusher: pusher.into(),
            finger: FingerFlags::default(),
            start: StartFlag { start: None },
        }
    }

    #[test]
    fn paths_are_parsed_and_refused() {
        assert_eq!(parse_path("0,0:1,-2").unwrap().len(), 2);
        assert!(parse_path("0,0").is_err());
        assert!(parse_path("0,0:1").is_err());
        assert!(parse_path("0,0:nan,1").is_err());
        assert!(run(&args("0,0:x,1")).is_err());
    }
}
