//! The whole transfer of Fig. 1.2 (accelerate with cooperative pushers, release, slide;
//! Monte Carlo under friction error): `run_transfer` and `TransferResult`.

use crate::convert::{answer_attr, answer_dir, json_to_py, py_to_json_text, table};
use crate::errors::{input, without_gil};
use crate::svg::Picture;
use graspless_cli::answers::transfer_answer;
use graspless_cli::CliError;
use graspless_core_types::Pose2;
use graspless_geometry::Part;
use graspless_sliding_dynamics::SlideSimulator;
use graspless_transfer::{
    LoadedTask, MonteCarlo, TransferError, TransferPlanner, TransferStatus, TransferTask,
};
use numpy::PyArray2;
use pyo3::prelude::*;
use pyo3::types::PyDict;
use std::path::{Path, PathBuf};
use std::sync::Arc;

/// Columns of a transfer trajectory: time, pose, velocity and the phase (0 the planned
/// acceleration, 1 the slide simulated from the state the pushers delivered).
pub const TRANSFER_COLUMNS: [&str; 8] = ["time", "x", "y", "theta", "vx", "vy", "omega", "phase"];

/// Columns of a Monte Carlo's runs: the true support friction, the pose at rest, its errors,
/// and the state the acceleration stage delivered at release.
pub const MONTE_CARLO_COLUMNS: [&str; 12] = [
    "friction",
    "x",
    "y",
    "theta",
    "position_error",
    "orientation_error",
    "delivered_x",
    "delivered_y",
    "delivered_theta",
    "delivered_vx",
    "delivered_vy",
    "delivered_omega",
];

/// A planned and run transfer. Every field of the command line's `graspless run` answer is
/// an attribute (`status`, `release_pose`, `release_velocity`, `delivered_pose`,
/// `delivered_velocity`, `release_distance`, `release_orientation`, `acceleration_time`,
/// `final_pose`, `goal`, `position_error`, `orientation_error`, `peak_force`,
/// `pusher_peak_forces`, `max_force`, `planned_net_force`, `planned_net_torque`,
/// `slide_length`, `controller`, `acceleration_stage`, `thesis_choice`, `candidates`,
/// `feedback` (`"none"`, `"identify"` or `"identify+tilt"`), with feedback the identified
/// `mu` (`{estimate, sigma, frames, history}`, with `"identify+tilt"` also `platform2`), the
/// release `correction` and the `sensed_run` (else `None`), `stages` (each `{name,
/// duration, end_pose}`: accelerate, release, slide and with `"identify+tilt"` tilt), with
/// `"identify+tilt"` the `stage3` summary (else `None`), and with Monte Carlo runs `monte_carlo` and `thesis_monte_carlo`, each `{runs,
/// friction_error, seed, feedback, position_error, orientation_error, share_within}` with
/// `{median, p95, max}` spreads). `trajectory` is an `(n, 8)` array
/// (`TRANSFER_COLUMNS`); `monte_carlo_runs` / `thesis_monte_carlo_runs` the runs, `(r, 12)`
/// (`MONTE_CARLO_COLUMNS`).
#[pyclass(frozen, module = "graspless", name = "TransferResult")]
pub struct TransferResult {
    status: TransferStatus,
    answer: serde_json::Value,
    part: Arc<Part>,
    start: Pose2,
    goal: Pose2,
    release: Pose2,
    trajectory: Py<PyArray2<f64>>,
    monte_carlo_runs: Py<PyArray2<f64>>,
    thesis_monte_carlo_runs: Py<PyArray2<f64>>,
}

fn runs_table(m: Option<&MonteCarlo>) -> Vec<f64> {
    let mut data = Vec::new();
    for r in m.map(|m| m.samples.as_slice()).unwrap_or_default() {
        let d = &r.delivered;
        data.extend_from_slice(&[
            r.friction,
            r.final_pose.x,
            r.final_pose.y,
            r.final_pose.theta,
            r.position_error,
            r.orientation_error,
            d.pose.x,
            d.pose.y,
            d.pose.theta,
            d.velocity.vx,
            d.velocity.vy,
            d.velocity.omega,
        ]);
    }
    data
}

#[pymethods]
impl TransferResult {
    /// Whether the nominal run reached the goal (1 mm, 0.01 rad).
    #[getter]
    fn reached(&self) -> bool {
        self.status == TransferStatus::Reached
    }

    /// The planned acceleration and the slide from what the pushers delivered: an
    /// `(n, 8)` read-only array (`TRANSFER_COLUMNS`).
    #[getter]
    fn trajectory(&self, py: Python<'_>) -> Py<PyArray2<f64>> {
        self.trajectory.clone_ref(py)
    }

    /// Our release choice's Monte Carlo runs, `(runs, 12)` (`MONTE_CARLO_COLUMNS`; empty
    /// without runs).
    #[getter]
    fn monte_carlo_runs(&self, py: Python<'_>) -> Py<PyArray2<f64>> {
        self.monte_carlo_runs.clone_ref(py)
    }

    /// The thesis's release choice's Monte Carlo runs, as `monte_carlo_runs`.
    #[getter]
    fn thesis_monte_carlo_runs(&self, py: Python<'_>) -> Py<PyArray2<f64>> {
        self.thesis_monte_carlo_runs.clone_ref(py)
    }

    /// The command line's `graspless run` answer.
    fn to_dict<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyAny>> {
        json_to_py(py, &self.answer)
    }

    fn __getattr__<'py>(&self, py: Python<'py>, name: &str) -> PyResult<Bound<'py, PyAny>> {
        answer_attr(py, &self.answer, "TransferResult", name)
    }

    fn __dir__(&self) -> Vec<String> {
        answer_dir(
            &self.answer,
            &[
                "reached",
                "trajectory",
                "monte_carlo_runs",
                "thesis_monte_carlo_runs",
                "to_dict",
            ],
        )
    }

    fn __repr__(&self) -> String {
        let get = |k: &str| self.answer.get(k).cloned().unwrap_or_default();
        format!(
            "TransferResult(status={}, position_error={}, orientation_error={}, release_distance={})",
            get("status"),
            get("position_error"),
            get("orientation_error"),
            get("release_distance")
        )
    }

    /// The part at the start, at release and at rest, the goal, and its path.
    fn _repr_svg_(&self, py: Python<'_>) -> String {
        use numpy::PyArrayMethods;
        let t = self.trajectory.bind(py).readonly();
        let a = t.as_array();
        let mut accel = Vec::new();
        let mut slide = Vec::new();
        let mut last = self.start;
        for r in a.rows() {
            let p = [r[1], r[2]];
            if r[7] == 0.0 {
                accel.push(p)
            } else {
                slide.push(p)
            }
            last = Pose2::new(r[1], r[2], r[3]);
        }
        let mut pic = Picture::new();
        pic.part(&self.part, &self.start, "#7f7f7f", "#d9d9d9", 0.4);
        pic.part(&self.part, &self.goal, "#548235", "none", 0.0);
        pic.path(&accel, "#7030a0", false);
        pic.part(&self.part, &self.release, "#7030a0", "none", 0.0);
        pic.path(&slide, "#c55a11", false);
        pic.part(&self.part, &last, "#1f4e79", "#9dc3e6", 0.5);
        let status = self
            .answer
            .get("status")
            .and_then(|s| s.as_str())
            .unwrap_or("");
        pic.finish(&format!("transfer: {status}"))
    }
}

/// The task a Python argument holds: a task file (str or path) or a dict in its form
/// (relative part paths from `base_dir`, default the working directory).
fn load(task: &Bound<'_, PyAny>, base_dir: Option<PathBuf>) -> PyResult<LoadedTask> {
    let to_py = |e: TransferError| crate::errors::to_py(CliError::from(e));
    if task.cast::<PyDict>().is_ok() {
        let text = py_to_json_text(task, "task")?;
        let parsed: TransferTask = serde_json::from_str(&text).map_err(|source| {
            to_py(TransferError::TaskFile {
                path: "<dict>".into(),
                source,
            })
        })?;
        let dir = base_dir.unwrap_or_else(|| PathBuf::from("."));
        return parsed.resolve(&dir).map_err(to_py);
    }
    let path: PathBuf = task
        .extract()
        .map_err(|_| input("task takes a task file path or a dict in the task-file form"))?;
    TransferTask::load(Path::new(&path)).map_err(to_py)
}

/// Plans and runs the whole transfer of Fig. 1.2 (`graspless run`) from a task: a task file
/// (str or path; `docs/data-formats.md`, "Transfer task files") or a dict in that form
/// (relative part paths from `base_dir`, default the working directory). The release is
/// chosen among candidates within the pushers' reach, the pushers track the acceleration on
/// the plant (or hand over the ideal release), the part slides to rest; with `runs` the
/// Monte Carlo under friction error runs too (in parallel). Returns a `TransferResult`
/// (check `reached`); raises `TransferError` when no release within reach is feasible.
/// Runs without the GIL.
#[pyfunction]
#[pyo3(signature = (task, *, base_dir=None))]
pub fn run_transfer(
    py: Python<'_>,
    task: &Bound<'_, PyAny>,
    base_dir: Option<PathBuf>,
) -> PyResult<TransferResult> {
    let loaded = load(task, base_dir)?;
    let part = Arc::new(loaded.request.part.clone());
    let (start, goal) = (loaded.request.start, loaded.request.goal);
    let (status, answer, traj, mc, thesis_mc, release) = without_gil(py, move || {
        let request = &loaded.request;
        let out = TransferPlanner::new(loaded.settings.clone())?.plan(request)?;
        let answer = transfer_answer(request, &out)?;
        let mut traj = Vec::new();
        let accel = &out.chosen.trajectory;
        for (t, d) in accel.sample(200) {
            let (p, v) = (d.pose, d.velocity);
            traj.extend_from_slice(&[t, p.x, p.y, p.theta, v.vx, v.vy, v.omega, 0.0]);
        }
        let delivered = &out.nominal.delivered;
        let slide = SlideSimulator::new(&request.part, request.support.clone())?
            .simulate(&delivered.pose, &delivered.velocity)?;
        for s in &slide.trajectory {
            let (p, v) = (s.pose, s.velocity);
            traj.extend_from_slice(&[
                accel.duration + s.time,
                p.x,
                p.y,
                p.theta,
                v.vx,
                v.vy,
                v.omega,
                1.0,
            ]);
        }
        Ok((
            out.status,
            answer,
            traj,
            runs_table(out.monte_carlo.as_ref()),
            runs_table(out.thesis_monte_carlo.as_ref()),
            out.chosen.release_pose,
        ))
    })?;
    Ok(TransferResult {
        status,
        start,
        goal,
        release,
        answer,
        part,
        trajectory: table(py, TRANSFER_COLUMNS.len(), traj)?.unbind(),
        monte_carlo_runs: table(py, MONTE_CARLO_COLUMNS.len(), mc)?.unbind(),
        thesis_monte_carlo_runs: table(py, MONTE_CARLO_COLUMNS.len(), thesis_mc)?.unbind(),
    })
}
