//! `graspless push`: a part pushed by one round finger along a polyline, simulated by the
//! quasi-static pusher (the exact limit surface of the part's support pressure).

use crate::answer::answer;
use crate::args::{
    load_part, parse_number, parse_pose_or_identity, parse_vec, quasi_static_support,
};
use crate::error::CliError;
use graspless_core_types::Pose2;
use graspless_quasistatic_push::pusher::{
    ContactEvent, ContactMode, ExactLimitSurface, Finger, PushSettings, PushSimulator, Pusher,
};
use nalgebra::Vector2;
use serde::Serialize;

/// Arguments of `graspless push`.
#[derive(Debug, clap::Args)]
pub struct Args {
    /// Part file (JSON). Its `friction` is not needed: quasi-static motion does not depend
    /// on the support's μ (it scales every force alike), so none is asked for.
    #[arg(long)]
    pub part: String,
    /// The finger centre's path X0,Y0:X1,Y1[:X2,Y2...] (m, world), at least two points,
    /// at most 10 000.
    #[arg(long, allow_hyphen_values = true)]
    pub pusher: String,
    /// Finger radius (m, ≥ 0; default 0, a point finger).
    #[arg(long, allow_hyphen_values = true)]
    pub finger_radius: Option<String>,
    /// Finger–part friction μ_f (≥ 0; default 0, frictionless).
    #[arg(long, allow_hyphen_values = true)]
    pub finger_friction: Option<String>,
    /// Start pose X,Y,TH of the part's centre of mass (default 0,0,0).
    #[arg(long, allow_hyphen_values = true)]
    pub start: Option<String>,
}

/// One sample of the trajectory.
#[derive(Debug, Serialize)]
struct Sample {
    travel: f64,
    pose: Pose2,
    modes: Vec<ContactMode>,
}

/// The answer of `push`.
#[derive(Debug, Serialize)]
struct PushAnswer {
    start_pose: Pose2,
    final_pose: Pose2,
    first_contact: Option<f64>,
    travel: f64,
    trajectory: Vec<Sample>,
    events: Vec<ContactEvent>,
    steps: usize,
}

/// Parses `X0,Y0:X1,Y1[:...]`.
fn parse_path(s: &str) -> Result<Vec<Vector2<f64>>, CliError> {
    let pts: Vec<&str> = s.split(':').collect();
    if pts.len() < 2 {
        return Err(CliError::Usage(format!(
            "--pusher takes at least two points X0,Y0:X1,Y1, got {s:?}"
        )));
    }
    if pts.len() > Pusher::MAX_PATH_POINTS {
        return Err(CliError::Usage(format!(
            "--pusher takes at most {} points, got {}",
            Pusher::MAX_PATH_POINTS,
            pts.len()
        )));
    }
    pts.iter()
        .map(|p| parse_vec::<2>("--pusher", p).map(Vector2::from))
        .collect()
}

/// Runs the command: `final_pose`, the trajectory (`travel`, `pose` and each finger's mode
/// `separate` / `stick` / `slide_left` / `slide_right` after every step), the contact
/// `events`, `first_contact` and the step count.
pub fn run(args: &Args) -> Result<serde_json::Value, CliError> {
    let part = load_part(&args.part)?;
    let path = parse_path(&args.pusher)?;
    let start = parse_pose_or_identity("--start", args.start.as_deref())?;
    let number = |what: &str, s: &Option<String>| -> Result<f64, CliError> {
        s.as_deref().map_or(Ok(0.0), |s| parse_number(what, s))
    };
    let finger = Finger::new(
        number("--finger-radius", &args.finger_radius)?,
        number("--finger-friction", &args.finger_friction)?,
    )?;
    let pusher = Pusher::single(finger, path)?;
    let support = quasi_static_support(&part)?;
    let surface = ExactLimitSurface::new(&part, &support)
        .map_err(graspless_quasistatic_push::pusher::PushError::from)?;
    let sim = PushSimulator::new(part, surface, PushSettings::default())?;
    let run = sim.simulate(start, &pusher)?;
    answer(&PushAnswer {
        start_pose: run.start_pose,
        final_pose: run.final_pose,
        first_contact: run.first_contact,
        travel: pusher.length(),
        trajectory: run
            .samples
            .into_iter()
            .map(|s| Sample {
                travel: s.travel,
                pose: s.pose,
                modes: s.modes,
            })
            .collect(),
        events: run.events,
        steps: run.steps,
    })
}

#[cfg(test)]
mod tests {
    use super::*;

    fn args(pusher: &str) -> Args {
        Args {
            part: concat!(
                env!("CARGO_MANIFEST_DIR"),
                "/../../docs/data/parts/ch3_triangle.json"
            )
            .into(),
            pusher: pusher.into(),
            finger_radius: None,
            finger_friction: None,
            start: None,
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
