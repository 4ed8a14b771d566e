//! Free sliding and release-velocity planning (thesis ch. 4): `plan_slide`,
//! `simulate_slide`, and their results `SlidePlan` and `Slide`.

use crate::convert::{json_to_py, pose, pose_or_origin, table, twist};
use crate::errors::{err, input, without_gil};
use crate::part::{resolve_support, PyPart, PySupport};
use crate::svg::Picture;
use crate::types::{PyGoalError, PyPose, PyTwist};
use graspless_cli::answers::{simulate_answer, slide_answer};
use graspless_core_types::{Pose2, Twist2};
use graspless_geometry::{Part, SupportModel};
use graspless_sliding_dynamics::{
    GoalOrientation, Method, PlanRequest, PlannerSettings, ReleasePlan, ReleasePlanner,
    SimulationSettings, Slide, SlideSimulator,
};
use numpy::{PyArray2, PyArrayMethods};
use pyo3::prelude::*;
use pyo3::sync::PyOnceLock;
use std::sync::Arc;

/// Columns of a slide trajectory.
pub const SLIDE_COLUMNS: [&str; 8] = [
    "time",
    "x",
    "y",
    "theta",
    "vx",
    "vy",
    "omega",
    "kinetic_energy",
];

/// Columns of a plan's iteration history.
pub const HISTORY_COLUMNS: [&str; 9] = [
    "iteration",
    "vx",
    "vy",
    "omega",
    "travel_time",
    "x",
    "y",
    "theta",
    "residual",
];

/// The snake-case name serde gives a unit enum (`"converged"`).
pub fn serde_name<T: serde::Serialize>(v: &T) -> String {
    match serde_json::to_value(v) {
        Ok(serde_json::Value::String(s)) => s,
        Ok(other) => other.to_string(),
        Err(_) => String::new(),
    }
}

/// A slide's samples as an `(n, 8)` table (see `SLIDE_COLUMNS`).
fn slide_table<'py>(py: Python<'py>, slide: &Slide) -> PyResult<Bound<'py, PyArray2<f64>>> {
    let mut data = Vec::with_capacity(slide.trajectory.len() * SLIDE_COLUMNS.len());
    for s in &slide.trajectory {
        data.extend_from_slice(&[
            s.time,
            s.pose.x,
            s.pose.y,
            s.pose.theta,
            s.velocity.vx,
            s.velocity.vy,
            s.velocity.omega,
            s.kinetic_energy,
        ]);
    }
    table(py, SLIDE_COLUMNS.len(), data)
}

fn simulate(
    part: &Part,
    support: &SupportModel,
    settings: SimulationSettings,
    start: &Pose2,
    velocity: &Twist2,
) -> Result<Slide, graspless_cli::CliError> {
    let sim = SlideSimulator::new(part, support.clone())?.with_settings(settings)?;
    Ok(sim.simulate(start, velocity)?)
}

fn picture(
    part: &Part,
    start: &Pose2,
    path: &[[f64; 2]],
    end: &Pose2,
    goal: Option<&Pose2>,
    title: &str,
) -> String {
    let mut pic = Picture::new();
    pic.part(part, start, "#7f7f7f", "#d9d9d9", 0.4);
    if let Some(g) = goal {
        pic.part(part, g, "#548235", "none", 0.0);
    }
    pic.path(path, "#c55a11", false);
    pic.part(part, end, "#1f4e79", "#9dc3e6", 0.5);
    pic.finish(title)
}

/// A release-velocity plan (thesis ch. 4): the velocity to give the part at `start` so that
/// it slides freely to rest at `goal`. `status` is `"converged"`, `"max_iterations"`,
/// `"diverged"` or `"goal_unreachable"`; `final_pose` is where the simulator brings the
/// plan's release velocity to rest. `trajectory` is that slide, simulated when first
/// asked for: an `(n, 8)` array with columns `SLIDE_COLUMNS` (time, x, y, theta, vx, vy,
/// omega, kinetic energy).
#[pyclass(frozen, module = "graspless", name = "SlidePlan")]
pub struct SlidePlan {
    plan: ReleasePlan,
    start: Pose2,
    part: Arc<Part>,
    support: SupportModel,
    simulation: SimulationSettings,
    answer: serde_json::Value,
    trajectory: PyOnceLock<Py<PyArray2<f64>>>,
}

#[pymethods]
impl SlidePlan {
    /// `"converged"`, `"max_iterations"`, `"diverged"` or `"goal_unreachable"`.
    #[getter]
    fn status(&self) -> String {
        serde_name(&self.plan.status)
    }

    /// Whether the pose at rest is within the tolerances of the goal.
    #[getter]
    fn converged(&self) -> bool {
        self.plan.converged()
    }

    /// The method's name (`"trust-region"`, `"basic-shooting"`, `"broyden"`, `"line-search"`).
    #[getter]
    fn method(&self) -> &'static str {
        self.plan.method.name()
    }

    /// The release velocity: centre-of-mass velocity (world frame, m/s) and spin (rad/s).
    #[getter]
    fn release_velocity(&self) -> PyTwist {
        self.plan.release_velocity.into()
    }

    /// Time from release to rest (s).
    #[getter]
    fn travel_time(&self) -> f64 {
        self.plan.travel_time
    }

    /// The pose at rest, simulated from the release velocity.
    #[getter]
    fn final_pose(&self) -> PyPose {
        self.plan.final_pose.into()
    }

    /// The pose at rest against the goal.
    #[getter]
    fn goal_error(&self) -> PyGoalError {
        self.plan.goal_error.into()
    }

    /// The goal asked for.
    #[getter]
    fn goal(&self) -> PyPose {
        self.plan.goal.into()
    }

    /// The release pose.
    #[getter]
    fn start(&self) -> PyPose {
        self.start.into()
    }

    /// Iterations used.
    #[getter]
    fn iterations(&self) -> usize {
        self.plan.iterations
    }

    /// Slides simulated.
    #[getter]
    fn simulations(&self) -> usize {
        self.plan.simulations
    }

    /// The slides the plan took, by kind: a dict `{"slides", "sensitivity_slides", "loose"}`
    /// (plain slides, slides with the final pose's Jacobian, and how many of either ran at a
    /// looser tolerance than the planner's own); `simulations` is the first two summed.
    /// The command line's `work`.
    #[getter]
    fn work<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyAny>> {
        json_to_py(py, &self.answer["work"])
    }

    /// The final pose's Jacobian `∂(x, y, theta)_f / ∂(vx, vy, omega)` at the release
    /// velocity as the solver last knew it: a read-only `(3, 3)` array (row i: final pose
    /// component i), or `None` for the thesis's methods, which do not form it. The command
    /// line's `jacobian`.
    #[getter]
    fn jacobian<'py>(&self, py: Python<'py>) -> PyResult<Option<Bound<'py, PyArray2<f64>>>> {
        self.plan
            .jacobian
            .map(|j| table(py, 3, j.iter().flatten().copied().collect()))
            .transpose()
    }

    /// The initial guess the solver started from.
    #[getter]
    fn initial_guess(&self) -> PyTwist {
        self.plan.initial_guess.into()
    }

    /// Wall time of the solve (s).
    #[getter]
    fn solve_time(&self) -> f64 {
        self.plan.solve_time
    }

    /// The support the plan was made on.
    #[getter]
    fn support(&self) -> PySupport {
        PySupport {
            inner: self.support.clone(),
        }
    }

    /// The iterates (with `record_history=True`): an `(k, 9)` array with columns
    /// `HISTORY_COLUMNS`.
    #[getter]
    fn history<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyArray2<f64>>> {
        let mut data = Vec::with_capacity(self.plan.history.len() * HISTORY_COLUMNS.len());
        for h in &self.plan.history {
            data.extend_from_slice(&[
                h.iteration as f64,
                h.release_velocity.vx,
                h.release_velocity.vy,
                h.release_velocity.omega,
                h.travel_time,
                h.pose.x,
                h.pose.y,
                h.pose.theta,
                h.residual,
            ]);
        }
        table(py, HISTORY_COLUMNS.len(), data)
    }

    /// The slide of the release velocity from `start` to rest (see the class docs).
    #[getter]
    fn trajectory<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyArray2<f64>>> {
        let array = self.trajectory.get_or_try_init(py, || {
            self.simulate(py)
                .and_then(|s| Ok(slide_table(py, &s.slide)?.unbind()))
        })?;
        Ok(array.bind(py).clone())
    }

    /// The slide of the plan's release velocity, simulated from `start` to rest.
    fn simulate(&self, py: Python<'_>) -> PyResult<SlideResult> {
        let (part, support, settings) = (self.part.clone(), self.support.clone(), self.simulation);
        let (start, v) = (self.start, self.plan.release_velocity);
        let slide = without_gil(py, move || simulate(&part, &support, settings, &start, &v))?;
        SlideResult::new(slide, self.part.clone(), self.support.clone())
    }

    /// The command line's `graspless slide` answer.
    fn to_dict<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyAny>> {
        json_to_py(py, &self.answer)
    }

    fn __repr__(&self) -> String {
        let v = self.plan.release_velocity;
        format!(
            "SlidePlan(status={:?}, release_velocity=Twist(vx={:.6}, vy={:.6}, omega={:.6}), travel_time={:.4}, goal_error={:.2e} m)",
            self.status(),
            v.vx,
            v.vy,
            v.omega,
            self.plan.travel_time,
            self.plan.goal_error.position
        )
    }

    /// The part at release (grey), its slide (orange) and at rest (blue), the goal (green).
    fn _repr_svg_(&self, py: Python<'_>) -> PyResult<String> {
        let t = self.trajectory(py)?;
        let t = t.readonly();
        let a = t.as_array();
        let path: Vec<[f64; 2]> = a.rows().into_iter().map(|r| [r[1], r[2]]).collect();
        Ok(picture(
            &self.part,
            &self.start,
            &path,
            &self.plan.final_pose,
            Some(&self.plan.goal),
            &format!("slide plan: {}", self.status()),
        ))
    }
}

/// A simulated free slide from release to rest (`simulate_slide`, or `SlidePlan.simulate`).
/// `trajectory` is an `(n, 8)` array with columns `SLIDE_COLUMNS`.
#[pyclass(frozen, module = "graspless", name = "Slide")]
pub struct SlideResult {
    slide: Slide,
    part: Arc<Part>,
    support: SupportModel,
    answer: serde_json::Value,
    trajectory: Py<PyArray2<f64>>,
}

impl SlideResult {
    fn new(slide: Slide, part: Arc<Part>, support: SupportModel) -> PyResult<Self> {
        let answer = simulate_answer(&slide, &support).map_err(crate::errors::to_py)?;
        let trajectory = Python::attach(|py| slide_table(py, &slide).map(Bound::unbind))?;
        Ok(Self {
            slide,
            part,
            support,
            answer,
            trajectory,
        })
    }
}

#[pymethods]
impl SlideResult {
    /// The release pose.
    #[getter]
    fn start(&self) -> PyPose {
        self.slide.start.into()
    }

    /// The release velocity (world frame).
    #[getter]
    fn release_velocity(&self) -> PyTwist {
        self.slide.release_velocity.into()
    }

    /// The pose at rest (θ counts turns).
    #[getter]
    fn final_pose(&self) -> PyPose {
        self.slide.final_pose.into()
    }

    /// Time from release to rest (s).
    #[getter]
    fn travel_time(&self) -> f64 {
        self.slide.travel_time
    }

    /// The limiting motion at the stop: `{kind, direction, centre_of_rotation, speed_ratio}`.
    #[getter]
    fn final_motion<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyAny>> {
        json_to_py(
            py,
            &serde_json::to_value(self.slide.final_motion).map_err(err)?,
        )
    }

    /// Integration work counters `{steps, rejected_steps, load_evaluations}`.
    #[getter]
    fn stats<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyAny>> {
        json_to_py(py, &serde_json::to_value(self.slide.stats).map_err(err)?)
    }

    /// The support the part slid on.
    #[getter]
    fn support(&self) -> PySupport {
        PySupport {
            inner: self.support.clone(),
        }
    }

    /// The samples: an `(n, 8)` read-only array (`SLIDE_COLUMNS`).
    #[getter]
    fn trajectory(&self, py: Python<'_>) -> Py<PyArray2<f64>> {
        self.trajectory.clone_ref(py)
    }

    /// The command line's `graspless simulate-slide` answer.
    fn to_dict<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyAny>> {
        json_to_py(py, &self.answer)
    }

    fn __repr__(&self) -> String {
        let p = self.slide.final_pose;
        format!(
            "Slide(final_pose=Pose(x={:.6}, y={:.6}, theta={:.6}), travel_time={:.4}, samples={})",
            p.x,
            p.y,
            p.theta,
            self.slide.travel_time,
            self.slide.trajectory.len()
        )
    }

    /// The part at release, its path and at rest.
    fn _repr_svg_(&self) -> String {
        let path: Vec<[f64; 2]> = self
            .slide
            .trajectory
            .iter()
            .map(|s| [s.pose.x, s.pose.y])
            .collect();
        picture(
            &self.part,
            &self.slide.start,
            &path,
            &self.slide.final_pose,
            None,
            "free slide",
        )
    }
}

/// The planner settings `plan_slide` builds from its keywords.
#[allow(clippy::too_many_arguments)]
pub fn planner_settings(
    method: &str,
    modulo_2pi: bool,
    max_iterations: usize,
    position_tolerance: f64,
    angle_tolerance: f64,
    record_history: bool,
) -> PyResult<PlannerSettings> {
    let method: Method = method
        .parse()
        .map_err(|e: graspless_sliding_dynamics::SlidingError| input(format!("method: {e}")))?;
    Ok(PlannerSettings {
        method,
        orientation: if modulo_2pi {
            GoalOrientation::Modulo2Pi
        } else {
            GoalOrientation::Exact
        },
        max_iterations,
        position_tolerance,
        angle_tolerance,
        record_history,
        ..PlannerSettings::default()
    })
}

/// Plans the release velocity that slides `part` from `start` (default the origin) to rest
/// at `goal` (thesis ch. 4, `graspless slide`).
///
/// `goal` and `start` are poses `(x, y, theta)` of the centre of mass (m, m, rad; a tuple,
/// a `Pose` or a dict). `method` is `"trust-region"` (ours, default), `"basic-shooting"`
/// (Alg. 1), `"broyden"` (Alg. 2) or `"line-search"` (Alg. 3); `guess` an initial release
/// velocity; `modulo_2pi` reaches the goal orientation on its cheapest 2π branch. The
/// support is the part's, or `support`, with `mu` / `gravity` replacing its friction and
/// gravity. Returns a `SlidePlan` whatever its `status`; raises `SlidingError` (or
/// `GeometryError`, `InputError`) for refused input. Runs without the GIL.
#[pyfunction]
#[pyo3(signature = (part, goal, start=None, *, method="trust-region", guess=None, mu=None, gravity=None, support=None, modulo_2pi=false, max_iterations=300, position_tolerance=1e-9, angle_tolerance=1e-9, record_history=false))]
#[allow(clippy::too_many_arguments)]
pub fn plan_slide(
    py: Python<'_>,
    part: &Bound<'_, PyPart>,
    goal: &Bound<'_, PyAny>,
    start: Option<&Bound<'_, PyAny>>,
    method: &str,
    guess: Option<&Bound<'_, PyAny>>,
    mu: Option<f64>,
    gravity: Option<f64>,
    support: Option<&Bound<'_, PyAny>>,
    modulo_2pi: bool,
    max_iterations: usize,
    position_tolerance: f64,
    angle_tolerance: f64,
    record_history: bool,
) -> PyResult<SlidePlan> {
    let part = crate::part::part_of(part);
    let goal = pose(goal, "goal")?;
    let start = pose_or_origin(start, "start")?;
    let guess = guess.map(|g| twist(g, "guess")).transpose()?;
    let support = resolve_support(&part, support, mu, gravity)?;
    let settings = planner_settings(
        method,
        modulo_2pi,
        max_iterations,
        position_tolerance,
        angle_tolerance,
        record_history,
    )?;
    let request = PlanRequest {
        start,
        goal,
        initial_guess: guess,
    };
    let (p, s) = (part.clone(), support.clone());
    let (plan, answer) = without_gil(py, move || {
        let plan = ReleasePlanner::new(&*p, s.clone(), settings)?.plan(&request)?;
        let answer = slide_answer(start, &plan, &s)?;
        Ok((plan, answer))
    })?;
    Ok(SlidePlan {
        plan,
        start,
        part,
        support,
        simulation: settings.simulation,
        answer,
        trajectory: PyOnceLock::new(),
    })
}

/// Simulates `part` released at `start` (default the origin) with `velocity`
/// `(vx, vy, omega)` (centre-of-mass velocity in the world frame, m/s, and spin, rad/s)
/// sliding freely to rest on its support (eqs. (4.18)–(4.19), `graspless simulate-slide`).
/// `mu` / `gravity` / `support` as in `plan_slide`. Runs without the GIL.
#[pyfunction]
#[pyo3(signature = (part, velocity, start=None, *, mu=None, gravity=None, support=None))]
pub fn simulate_slide(
    py: Python<'_>,
    part: &Bound<'_, PyPart>,
    velocity: &Bound<'_, PyAny>,
    start: Option<&Bound<'_, PyAny>>,
    mu: Option<f64>,
    gravity: Option<f64>,
    support: Option<&Bound<'_, PyAny>>,
) -> PyResult<SlideResult> {
    let part = crate::part::part_of(part);
    let velocity = twist(velocity, "velocity")?;
    let start = pose_or_origin(start, "start")?;
    let support = resolve_support(&part, support, mu, gravity)?;
    let (p, s) = (part.clone(), support.clone());
    let slide = without_gil(py, move || {
        simulate(&p, &s, SimulationSettings::default(), &start, &velocity)
    })?;
    SlideResult::new(slide, part, support)
}
