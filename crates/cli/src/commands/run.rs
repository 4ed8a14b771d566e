//! `graspless run TASK.json`: the whole transfer of Fig. 1.2 from a task file (see
//! `docs/data-formats.md`, "Transfer task files", and `docs/agents.md`).
//!
//! Prints the chosen release, its velocity, the state the acceleration stage delivered (by
//! default the pushers tracking the trajectory on the plant), the final pose of the nominal
//! run and its errors, the largest normal force of one pusher in the tracked run, and with
//! `runs` the Monte Carlo spread (through the same stage) for our release choice and for the
//! thesis's, with the share of runs within 1 mm and 0.01 rad (`share_within`). With
//! `"feedback": "identify"` the nominal run uses noise-free sensors, and a second run on the
//! nominal support with the stated sensor noise (`sensed_run`) gives the identified `mu`
//! (estimate, standard deviation, camera frames, and the estimate at every frame: `history`
//! of `{t, mu, sigma}`) and the release `correction`. With `"feedback": "identify+tilt"`
//! (and `platform2`) the slide is stage 3, steered by the second platform's tilt: `mu`
//! gains `platform2` (μ₂ identified on the way) and `stage3` summarises the sensed run's
//! tilt feedback (status, errors, peak tilt and rate). Every answer lists `stages`
//! (`accelerate`, `release`, `slide`, and `tilt` with stage 3: name, duration, end pose).
//! A task no release within reach can serve
//! exits 2; a nominal
//! run that misses the goal (1 mm, 0.01 rad) prints its answer and exits 1.

use crate::error::CliError;
use graspless_transfer::{
    MonteCarlo, TransferOutcome, TransferPlanner, TransferRequest, TransferStatus, TransferTask,
};
use serde_json::json;

/// Arguments of `graspless run`.
#[derive(Debug, clap::Args)]
pub struct Args {
    /// Task file (JSON).
    pub task: String,
}

fn spread(m: &MonteCarlo) -> serde_json::Value {
    json!({
        "runs": m.runs,
        "friction_error": m.friction_error,
        "seed": m.seed,
        "feedback": m.feedback.name(),
        "position_error": m.position_error,
        "orientation_error": m.orientation_error,
        "share_within": m.share_within,
    })
}

/// The nominal run's stages: `accelerate` (the tracked push to the release), `release` (an
/// instant: the delivered pose), `slide` (to rest, or with stage 3 to the footprint's first
/// touch of the second platform) and `tilt` (stage 3, when present: to rest under the tilt
/// feedback), each `{name, duration, end_pose}`.
fn stages(out: &TransferOutcome) -> serde_json::Value {
    let run = &out.nominal;
    let delivered = run.delivered.pose;
    let mut v = vec![
        json!({"name": "accelerate", "duration": out.chosen.trajectory.duration, "end_pose": &delivered}),
        json!({"name": "release", "duration": 0.0, "end_pose": &delivered}),
    ];
    match &run.stage3 {
        Some(s) => {
            let (t, pose) = s
                .entry
                .map_or((s.duration, s.final_pose), |e| (e.t, e.pose));
            v.push(json!({"name": "slide", "duration": t, "end_pose": &pose}));
            v.push(json!({"name": "tilt", "duration": s.duration - t, "end_pose": &s.final_pose}));
        }
        None => v.push(
            json!({"name": "slide", "duration": run.slide_time, "end_pose": &run.final_pose}),
        ),
    }
    serde_json::Value::Array(v)
}

/// Runs `run`.
pub fn run(args: &Args) -> Result<serde_json::Value, CliError> {
    let loaded = TransferTask::load(&args.task)?;
    let request = &loaded.request;
    let out = TransferPlanner::new(loaded.settings.clone())?.plan(request)?;
    let v = transfer_answer(request, &out)?;
    if out.status == TransferStatus::Missed {
        return Err(CliError::NotReached {
            message: format!(
                "the nominal transfer stopped {:.3e} m and {:.3e} rad from the goal",
                out.nominal.position_error, out.nominal.orientation_error
            ),
            output: v,
        });
    }
    Ok(v)
}

/// The answer of `run`: the transfer `out` planned and run for `request`.
pub fn transfer_answer(
    request: &TransferRequest,
    out: &TransferOutcome,
) -> Result<serde_json::Value, CliError> {
    let goal = request.goal;
    // Every number printed below comes from `out`: refuse a non-finite one up front.
    crate::answer::answer(out)?;
    let sensed = out.sensed.as_ref();
    let mut v = json!({
        "status": out.status,
        "controller": request.controller,
        "acceleration_stage": request.stage,
        "release_pose": &out.chosen.release_pose,
        "release_velocity": &out.chosen.release_velocity(),
        "delivered_pose": &out.nominal.delivered.pose,
        "delivered_velocity": &out.nominal.delivered.velocity,
        "release_distance": out.chosen.distance,
        "release_orientation": out.chosen.orientation,
        "acceleration_time": out.chosen.trajectory.duration,
        "final_pose": &out.nominal.final_pose,
        "goal": &goal,
        "position_error": out.nominal.position_error,
        "orientation_error": out.nominal.orientation_error,
        "peak_force": out.nominal.delivered.peak_force,
        "pusher_peak_forces": &out.nominal.delivered.pusher_peak_forces,
        "max_force": request.pushers.max_force,
        "planned_net_force": out.chosen.peak_force,
        "planned_net_torque": out.chosen.peak_torque,
        "slide_length": out.chosen.slide_length,
        "thesis_choice": out.thesis.as_ref().map(|t| json!({
            "release_pose": &t.release_pose,
            "release_velocity": &t.release_velocity(),
            "release_distance": t.distance,
        })),
        "candidates": out.candidates,
        "feedback": out.feedback.name(),
        "stages": stages(out),
        "mu": sensed.and_then(|r| r.identification.as_ref()).map(|i| json!({
            "estimate": i.mu,
            "sigma": i.sigma,
            "frames": i.frames,
            "history": &i.history,
            "platform2": sensed.and_then(|r| r.stage3.as_ref()).map(|s| json!({
                "estimate": s.identification.mu,
                "sigma": s.identification.sigma,
                "frames": s.identification.frames,
                "history": &s.identification.history,
            })),
        })),
        "stage3": sensed.and_then(|r| r.stage3.as_ref()).map(|s| json!({
            "status": s.status,
            "final_pose": &s.final_pose,
            "position_error": s.position_error,
            "orientation_error": s.orientation_error,
            "peak_tilt": s.peak_tilt,
            "peak_tilt_rate": s.peak_rate,
        })),
        "correction": sensed.and_then(|r| r.correction),
        "sensed_run": sensed.map(|r| json!({
            "final_pose": &r.final_pose,
            "position_error": r.position_error,
            "orientation_error": r.orientation_error,
        })),
    });
    if let Some(m) = &out.monte_carlo {
        v["monte_carlo"] = spread(m);
    }
    if let Some(m) = &out.thesis_monte_carlo {
        v["thesis_monte_carlo"] = spread(m);
    }
    Ok(v)
}
