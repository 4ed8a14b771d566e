//! Two-finger virtual-fence pushing (thesis ch. 3): `plan_fence_push` plans and replays the
//! plan push by push in the quasi-static referee; `FencePlan` holds both.

use crate::convert::{finite, json_to_py, pose, pose_or_origin, table};
use crate::errors::{err, without_gil};
use crate::part::{spacing_arg, PyPart};
use crate::slide::serde_name;
use crate::svg::Picture;
use crate::types::{PyGoalError, PyPose};
use graspless_cli::answers::{
    fence_answer, quasi_static_support, FENCE_ORIENTATION_TOLERANCE, FENCE_POSITION_TOLERANCE,
};
use graspless_core_types::{GoalError, Pose2};
use graspless_geometry::Part;
use graspless_quasistatic_push::virtual_fence::{
    FencePlan, FencePlanner, FenceRequest, FenceSettings, FenceStatus, RefereeRun, RefereeSettings,
};
use nalgebra::Vector2;
use numpy::PyArray2;
use pyo3::prelude::*;
use std::sync::Arc;

/// Columns of a fence replay: the push's index, the fingers' travel in it, the part's
/// pose, and the two fingers' centres (world frame).
pub const FENCE_COLUMNS: [&str; 9] = [
    "push", "travel", "x", "y", "theta", "a1_x", "a1_y", "a2_x", "a2_y",
];

/// A virtual-fence plan (thesis ch. 3) and the quasi-static referee's replay of it.
/// `status` is `"planned"` or `"infeasible"`; `pushes` lists each push (`kind`,
/// `direction`, `distance`, `reorientation`, `agent_pose`, `part_pose_after`); `final_pose`
/// is where the referee leaves the part and `reached` whether that is within 1 mm and
/// 0.01 rad of the goal. `trajectory` is the replay: an `(n, 9)` array (`FENCE_COLUMNS`).
#[pyclass(frozen, module = "graspless", name = "FencePlan")]
pub struct PyFencePlan {
    plan: FencePlan,
    run: RefereeRun,
    goal_error: GoalError,
    part: Arc<Part>,
    answer: serde_json::Value,
    trajectory: Py<PyArray2<f64>>,
}

fn replay_table(plan: &FencePlan, run: &RefereeRun) -> Vec<f64> {
    let (xa, ya) = (plan.spacing.x_a2, plan.spacing.y_a2);
    let mut data = Vec::new();
    for (i, (push, r)) in plan.pushes.iter().zip(&run.pushes).enumerate() {
        let a = &push.agent_pose;
        for s in &r.samples {
            let a1 = a.transform_point(Vector2::new(0.0, s.travel));
            let a2 = a.transform_point(Vector2::new(xa, ya + s.travel));
            data.extend_from_slice(&[
                i as f64,
                s.travel,
                s.pose.x,
                s.pose.y,
                s.pose.theta,
                a1.x,
                a1.y,
                a2.x,
                a2.y,
            ]);
        }
    }
    data
}

#[pymethods]
impl PyFencePlan {
    /// `"planned"` or `"infeasible"`.
    #[getter]
    fn status(&self) -> String {
        serde_name(&self.plan.status)
    }

    /// Whether the referee ends within 1 mm and 0.01 rad of the goal (a feasible plan).
    #[getter]
    fn reached(&self) -> bool {
        self.plan.status == FenceStatus::Planned
            && self.goal_error.position <= FENCE_POSITION_TOLERANCE
            && self.goal_error.orientation <= FENCE_ORIENTATION_TOLERANCE
    }

    /// The finger spacing `(x_a2, y_a2)` (m).
    #[getter]
    fn spacing(&self) -> (f64, f64) {
        (self.plan.spacing.x_a2, self.plan.spacing.y_a2)
    }

    /// `"ccw"`, `"cw"`, `"cw_ccw"`, `"ccw_cw"` or `"none"`.
    #[getter]
    fn sequence(&self) -> String {
        serde_name(&self.plan.sequence)
    }

    /// The pushes: dicts `{kind, direction, distance, reorientation, agent_pose,
    /// part_pose_after}`.
    #[getter]
    fn pushes<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyAny>> {
        json_to_py(py, &serde_json::to_value(&self.plan.pushes).map_err(err)?)
    }

    /// Total finger travel of the pushes (m).
    #[getter]
    fn total_push_distance(&self) -> f64 {
        self.plan.total_push_distance
    }

    /// The planner's cost (travel + 0.05 m per push).
    #[getter]
    fn cost(&self) -> f64 {
        self.plan.cost
    }

    /// The planner's own final pose.
    #[getter]
    fn planned_final_pose(&self) -> PyPose {
        self.plan.planned_final_pose.into()
    }

    /// Where the referee leaves the part.
    #[getter]
    fn final_pose(&self) -> PyPose {
        self.run.final_pose.into()
    }

    /// The referee's final pose against the goal (orientation modulo 2π).
    #[getter]
    fn goal_error(&self) -> PyGoalError {
        self.goal_error.into()
    }

    /// The goal asked for.
    #[getter]
    fn goal(&self) -> PyPose {
        self.plan.goal.into()
    }

    /// The start pose.
    #[getter]
    fn start(&self) -> PyPose {
        self.plan.start.into()
    }

    /// Whether every push was complete in the referee (both fingers kept touching once both
    /// touched, §3.1.2).
    #[getter]
    fn all_pushes_complete(&self) -> bool {
        self.run.pushes.iter().all(|p| p.complete)
    }

    /// The referee's replay: an `(n, 9)` read-only array (`FENCE_COLUMNS`).
    #[getter]
    fn trajectory(&self, py: Python<'_>) -> Py<PyArray2<f64>> {
        self.trajectory.clone_ref(py)
    }

    /// The command line's `graspless fence-push` answer.
    fn to_dict<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyAny>> {
        json_to_py(py, &self.answer)
    }

    fn __repr__(&self) -> String {
        format!(
            "FencePlan(status={:?}, sequence={:?}, pushes={}, reached={}, goal_error={:.2e} m)",
            self.status(),
            self.sequence(),
            self.plan.pushes.len(),
            if self.reached() { "True" } else { "False" },
            self.goal_error.position
        )
    }

    /// The part at the start, after each push, at the goal; the part's path in the referee.
    fn _repr_svg_(&self) -> String {
        let mut pic = Picture::new();
        pic.part(&self.part, &self.plan.start, "#7f7f7f", "#d9d9d9", 0.4);
        pic.part(&self.part, &self.plan.goal, "#548235", "none", 0.0);
        let mut path = vec![[self.plan.start.x, self.plan.start.y]];
        for r in &self.run.pushes {
            path.extend(r.samples.iter().map(|s| [s.pose.x, s.pose.y]));
            pic.part(&self.part, &r.final_pose, "#1f4e79", "#9dc3e6", 0.25);
        }
        pic.path(&path, "#c55a11", false);
        pic.finish(&format!(
            "fence plan {} ({} pushes)",
            self.sequence(),
            self.plan.pushes.len()
        ))
    }
}

/// Plans the two-finger virtual-fence pushes that bring `part` from `start` (default the
/// origin) to `goal` (thesis ch. 3, `graspless fence-push`) and replays them push by push in
/// the quasi-static referee (which never uses the planner's formulas). `spacing`
/// `(x_a2, y_a2)` places finger A₂ relative to A₁ (m; default the library's choice);
/// `finger_friction` and `finger_radius` describe the fingers (default frictionless
/// points). The support's μ does not matter (quasi-static); its pressure, from the part,
/// does. Returns a `FencePlan` (check `reached`); raises `FenceError` / `GeometryError` for
/// refused input. Runs without the GIL.
#[pyfunction]
#[pyo3(signature = (part, goal, start=None, *, spacing=None, finger_friction=0.0, finger_radius=0.0))]
pub fn plan_fence_push(
    py: Python<'_>,
    part: &Bound<'_, PyPart>,
    goal: &Bound<'_, PyAny>,
    start: Option<&Bound<'_, PyAny>>,
    spacing: Option<&Bound<'_, PyAny>>,
    finger_friction: f64,
    finger_radius: f64,
) -> PyResult<PyFencePlan> {
    let part = crate::part::part_of(part);
    let goal = pose(goal, "goal")?;
    let start: Pose2 = pose_or_origin(start, "start")?;
    let spacing = spacing.map(spacing_arg).transpose()?;
    let settings = FenceSettings {
        spacing,
        referee: RefereeSettings {
            finger_friction: finite("finger_friction", finger_friction)?,
            finger_radius: finite("finger_radius", finger_radius)?,
            ..RefereeSettings::default()
        },
        ..FenceSettings::default()
    };
    let p = part.clone();
    let (plan, run, answer, rows) = without_gil(py, move || {
        let support = quasi_static_support(&p)?;
        let planner = FencePlanner::new((*p).clone(), support, settings)?;
        let plan = planner.plan(&FenceRequest::new(start, goal))?;
        let run = planner
            .referee()
            .execute(start, &plan.spacing, &plan.pushes)?;
        let answer = fence_answer(&planner, &plan, &run, &goal)?;
        let rows = replay_table(&plan, &run);
        Ok((plan, run, answer, rows))
    })?;
    let goal_error = GoalError::modulo_turn(&run.final_pose, &goal);
    let trajectory = table(py, FENCE_COLUMNS.len(), rows)?.unbind();
    Ok(PyFencePlan {
        plan,
        run,
        goal_error,
        part,
        answer,
        trajectory,
    })
}
