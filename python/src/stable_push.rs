//! Time-optimal two-mode (R/P) stable pushing (thesis ch. 2): `plan_stable_push` and
//! `StablePushPlan`.

use crate::convert::{finite, json_to_py, pose, pose_or_origin, table};
use crate::errors::{err, without_gil};
use crate::slide::serde_name;
use crate::svg::Picture;
use crate::types::{PyGoalError, PyPose};
use graspless_cli::answers::answer;
use graspless_quasistatic_push::stable_push::{
    PushPrimitives, StablePushPlan, StablePushPlanner, StablePushRequest, StablePushSettings,
    StablePushStatus,
};
use numpy::PyArray2;
use pyo3::prelude::*;

/// The most trajectory rows `plan_stable_push` samples (`graspless.MAX_TRAJECTORY_SAMPLES`).
pub const MAX_TRAJECTORY_SAMPLES: usize = 1_000_000;

/// Columns of a stable-push trajectory.
pub const STABLE_PUSH_COLUMNS: [&str; 4] = ["time", "x", "y", "theta"];

/// A time-optimal stable-push plan (thesis ch. 2): R motions turn the part CCW on a circle
/// of `radius` at `omega`, P motions push it straight at `speed`. `status` is `"optimal"`
/// (or `"approximate"` when f64 cannot resolve the task); `sequence` e.g. `"PRP"`;
/// `trajectory` an `(n, 4)` array `(time, x, y, theta)` sampled evenly over the plan.
#[pyclass(frozen, module = "graspless", name = "StablePushPlan")]
pub struct PyStablePushPlan {
    plan: StablePushPlan,
    answer: serde_json::Value,
    trajectory: Py<PyArray2<f64>>,
}

#[pymethods]
impl PyStablePushPlan {
    /// `"optimal"` or `"approximate"`.
    #[getter]
    fn status(&self) -> String {
        serde_name(&self.plan.status)
    }

    /// Whether the plan is the exact optimum (it reaches the goal within 1e-9).
    #[getter]
    fn optimal(&self) -> bool {
        self.plan.status == StablePushStatus::Optimal
    }

    /// The motions in order, e.g. `"PRP"` (`""` for the empty plan).
    #[getter]
    fn sequence(&self) -> String {
        self.plan.sequence.to_string()
    }

    /// The family the plan belongs to (`"RPR"` or `"PRP"`), or None for the empty plan.
    #[getter]
    fn family(&self) -> Option<&'static str> {
        self.plan.family.map(|f| f.name())
    }

    /// Total time (s).
    #[getter]
    fn total_time(&self) -> f64 {
        self.plan.total_time
    }

    /// Where the plan ends.
    #[getter]
    fn final_pose(&self) -> PyPose {
        self.plan.final_pose.into()
    }

    /// The goal asked for.
    #[getter]
    fn goal(&self) -> PyPose {
        self.plan.goal.into()
    }

    /// The start pose.
    #[getter]
    fn start(&self) -> PyPose {
        self.plan.start().into()
    }

    /// The final pose against the goal.
    #[getter]
    fn goal_error(&self) -> PyGoalError {
        self.plan.goal_error.into()
    }

    /// Times (s) at which the motion switches.
    #[getter]
    fn switching_times(&self) -> Vec<f64> {
        self.plan.switching_times()
    }

    /// The segments: dicts `{motion, duration, start_time, start, end, rotation, travel}`.
    #[getter]
    fn segments<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyAny>> {
        json_to_py(
            py,
            &serde_json::to_value(self.plan.segments()).map_err(err)?,
        )
    }

    /// Every RPR/PRP candidate that reaches the goal: dicts `{family, sequence, durations,
    /// amounts, total_time}`.
    #[getter]
    fn candidates<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyAny>> {
        json_to_py(
            py,
            &serde_json::to_value(&self.plan.candidates).map_err(err)?,
        )
    }

    /// The evenly sampled poses: an `(n, 4)` read-only array `(time, x, y, theta)`.
    #[getter]
    fn trajectory(&self, py: Python<'_>) -> Py<PyArray2<f64>> {
        self.trajectory.clone_ref(py)
    }

    /// The pose at time `t` (s), clamped to the plan.
    fn pose_at(&self, t: f64) -> PyResult<PyPose> {
        Ok(self.plan.pose_at(finite("t", t)?).into())
    }

    /// The motion (`"R"` or `"P"`) running at time `t`, None outside the plan.
    fn motion_at(&self, t: f64) -> Option<String> {
        self.plan.motion_at(t).map(|m| m.letter().to_string())
    }

    /// The command line's `graspless stable-push` answer.
    fn to_dict<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyAny>> {
        json_to_py(py, &self.answer)
    }

    fn __repr__(&self) -> String {
        format!(
            "StablePushPlan(status={:?}, sequence={:?}, total_time={:.6})",
            self.status(),
            self.sequence(),
            self.plan.total_time
        )
    }

    /// The path of the part's centre of mass, the switches marked.
    fn _repr_svg_(&self) -> String {
        let path: Vec<[f64; 2]> = self
            .plan
            .sample(400)
            .iter()
            .map(|(_, p)| [p.x, p.y])
            .collect();
        let mut pic = Picture::new();
        pic.path(&path, "#c55a11", false);
        for p in self.plan.switch_poses() {
            pic.marker([p.x, p.y], "#1f4e79");
        }
        let (s, g) = (self.plan.start(), self.plan.goal);
        pic.marker([s.x, s.y], "#7f7f7f");
        pic.marker([g.x, g.y], "#548235");
        pic.finish(&format!(
            "stable push {}  T = {:.3} s",
            self.sequence(),
            self.plan.total_time
        ))
    }
}

/// Plans the time-optimal stable push from `start` (default the origin) to `goal` (thesis
/// ch. 2, `graspless stable-push`): an R motion turns the part CCW on a circle of `radius`
/// (m) at `omega` (rad/s), a P motion pushes it straight at `speed` (m/s); the optimum is
/// an RPR or PRP sequence or one of their degenerate forms (Theorem 2.2). `samples` sets
/// the trajectory's resolution (1 to 1 000 000, `MAX_TRAJECTORY_SAMPLES`: 0 raises
/// `InputError`, more `TooMuchWorkError`). Raises `StablePushError` for non-finite poses or
/// non-positive primitives.
#[pyfunction]
#[pyo3(signature = (goal, start=None, *, radius=1.0, omega=1.0, speed=1.0, samples=200))]
pub fn plan_stable_push(
    py: Python<'_>,
    goal: &Bound<'_, PyAny>,
    start: Option<&Bound<'_, PyAny>>,
    radius: f64,
    omega: f64,
    speed: f64,
    samples: usize,
) -> PyResult<PyStablePushPlan> {
    let goal = pose(goal, "goal")?;
    let start = pose_or_origin(start, "start")?;
    if samples == 0 {
        return Err(crate::errors::input("samples: must be at least 1, got 0"));
    }
    if samples > MAX_TRAJECTORY_SAMPLES {
        return Err(crate::errors::too_much(
            "samples (trajectory rows)",
            samples as f64,
            MAX_TRAJECTORY_SAMPLES as f64,
        ));
    }
    let (plan, answer, rows) = without_gil(py, move || {
        let primitives = PushPrimitives::new(radius, omega, speed)?;
        let plan = StablePushPlanner::new(StablePushSettings::new(primitives))?
            .plan(&StablePushRequest::new(start, goal))?;
        let answer = answer(&plan)?;
        let rows: Vec<f64> = plan
            .sample(samples)
            .iter()
            .flat_map(|(t, p)| [*t, p.x, p.y, p.theta])
            .collect();
        Ok((plan, answer, rows))
    })?;
    let trajectory = table(py, STABLE_PUSH_COLUMNS.len(), rows)?.unbind();
    Ok(PyStablePushPlan {
        plan,
        answer,
        trajectory,
    })
}
