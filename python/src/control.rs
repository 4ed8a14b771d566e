//! Cooperative dynamic pushing (thesis ch. 5–6): `run_push_control` runs a scenario's closed
//! loop (tracking law, force distribution, plant) and returns a `ControlRun`.

use crate::convert::{answer_attr, answer_dir, json_to_py, py_to_json_text, table};
use crate::errors::{input, raise, without_gil};
use crate::svg::Picture;
use graspless_cli::answers::{push_control_answer, with_gamma};
use graspless_cli::CliError;
use graspless_cooperative_control::{ClosedLoopRun, ClosedLoopStatus, Scenario, SCENARIOS};
use graspless_core_types::Pose2;
use graspless_geometry::Part;
use numpy::PyArray2;
use pyo3::prelude::*;
use pyo3::types::PyDict;
use std::path::PathBuf;

/// Columns of a closed-loop run's samples: time, the part's pose and velocity, the desired
/// pose, and the generalized force ū (world frame, about the centre of mass).
pub const CONTROL_COLUMNS: [&str; 13] = [
    "time", "x", "y", "theta", "vx", "vy", "omega", "x_d", "y_d", "theta_d", "fx", "fy", "torque",
];

/// A closed-loop run of a cooperative-pushing scenario. Every field of the command line's
/// summary is an attribute (`scenario`, `status`, `rate`, `duration`, `ticks`,
/// `spectral_radius`, `lowest_stable_rate`, `max_position_error`, `final_position_error`,
/// `max_orientation_error`, `final_orientation_error`, `max_normal_force`,
/// `peak_normal_force`, `min_normal_force`, `max_generalized_force`, `max_cone_violation`,
/// `max_wrench_violation`, `saturated_ticks`, `limited_ticks`, `least_violation_ticks`,
/// `kept_pushing`, `mean_force_change`, `max_force_change`, `tracking_cost`, `final_pose`,
/// `final_velocity`, and `gamma` for H∞).
/// `samples` is an `(n, 13)` array (`CONTROL_COLUMNS`) of the recorded ticks and `forces` an
/// `(n, 2k)` array of the k agents' contact forces `(normal, tangential)` (N).
#[pyclass(frozen, module = "graspless", name = "ControlRun")]
pub struct ControlRun {
    status: ClosedLoopStatus,
    answer: serde_json::Value,
    /// The scenario's part (for the picture; `None` if its spec does not build).
    part: Option<Part>,
    /// The recorded poses and desired poses (for the picture).
    poses: Vec<(Pose2, Pose2)>,
    samples: Py<PyArray2<f64>>,
    forces: Py<PyArray2<f64>>,
}

#[pymethods]
impl ControlRun {
    /// Whether the closed loop tracked the trajectory (`"tracked"`, or `"saturated"`: within
    /// tolerance with some ticks limited).
    #[getter]
    fn tracked(&self) -> bool {
        matches!(
            self.status,
            ClosedLoopStatus::Tracked | ClosedLoopStatus::Saturated
        )
    }

    /// The recorded ticks: an `(n, 13)` read-only array (`CONTROL_COLUMNS`).
    #[getter]
    fn samples(&self, py: Python<'_>) -> Py<PyArray2<f64>> {
        self.samples.clone_ref(py)
    }

    /// The agents' contact forces at the recorded ticks: `(n, 2k)`, `(F_1^n, F_1^t, ...)`.
    #[getter]
    fn forces(&self, py: Python<'_>) -> Py<PyArray2<f64>> {
        self.forces.clone_ref(py)
    }

    /// The command line's `graspless push-control` answer (without samples).
    fn to_dict<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyAny>> {
        json_to_py(py, &self.answer)
    }

    /// The part at the first and last recorded ticks, the path of its centre of mass
    /// (orange) and the desired path (dashed).
    fn _repr_svg_(&self) -> String {
        let mut pic = Picture::new();
        let (first, last) = (self.poses.first(), self.poses.last());
        if let (Some(part), Some((start, _))) = (&self.part, first) {
            pic.part(part, start, "#7f7f7f", "#d9d9d9", 0.4);
        }
        let desired: Vec<[f64; 2]> = self.poses.iter().map(|(_, d)| [d.x, d.y]).collect();
        let actual: Vec<[f64; 2]> = self.poses.iter().map(|(p, _)| [p.x, p.y]).collect();
        pic.path(&desired, "#404040", true);
        pic.path(&actual, "#c55a11", false);
        if let (Some(part), Some((end, _))) = (&self.part, last) {
            pic.part(part, end, "#1f4e79", "#9dc3e6", 0.5);
        }
        let status = self.answer.get("status").and_then(|s| s.as_str());
        pic.finish(&format!("push control: {}", status.unwrap_or("?")))
    }

    fn __getattr__<'py>(&self, py: Python<'py>, name: &str) -> PyResult<Bound<'py, PyAny>> {
        answer_attr(py, &self.answer, "ControlRun", name)
    }

    fn __dir__(&self) -> Vec<String> {
        answer_dir(&self.answer, &["tracked", "samples", "forces", "to_dict"])
    }

    fn __repr__(&self) -> String {
        let get = |k: &str| self.answer.get(k).cloned().unwrap_or_default();
        format!(
            "ControlRun(scenario={}, status={}, rate={}, final_position_error={})",
            get("scenario"),
            get("status"),
            get("rate"),
            get("final_position_error")
        )
    }
}

fn sample_tables(run: &ClosedLoopRun) -> (Vec<f64>, usize, Vec<f64>) {
    let k = run.samples.first().map_or(0, |s| s.forces.forces.len());
    let mut rows = Vec::with_capacity(run.samples.len() * CONTROL_COLUMNS.len());
    let mut forces = Vec::with_capacity(run.samples.len() * k);
    for s in &run.samples {
        let d = &s.desired.pose;
        let u = &s.generalized_force;
        rows.extend_from_slice(&[
            s.t,
            s.pose.x,
            s.pose.y,
            s.pose.theta,
            s.velocity.vx,
            s.velocity.vy,
            s.velocity.omega,
            d.x,
            d.y,
            d.theta,
            u.fx,
            u.fy,
            u.torque,
        ]);
        let mut f = s.forces.forces.clone();
        f.resize(k, f64::NAN);
        forces.extend_from_slice(&f);
    }
    (rows, k, forces)
}

/// The scenario a Python argument names: a thesis scenario name, a scenario file (str or
/// path) or a dict in the scenario-file form.
fn scenario_arg(obj: &Bound<'_, PyAny>, gamma: Option<f64>) -> PyResult<Scenario> {
    let to_py = crate::errors::to_py;
    if obj.cast::<PyDict>().is_ok() {
        let text = py_to_json_text(obj, "scenario")?;
        let s = Scenario::from_json_str(&text).map_err(|e| to_py(e.into()))?;
        return match gamma {
            Some(g) => with_gamma(s, g).map_err(to_py),
            None => Ok(s),
        };
    }
    let name: Option<String> = obj.extract().ok();
    if let Some(n) = &name {
        if SCENARIOS.contains(&n.as_str()) || !(n.ends_with(".json") || n.contains('/')) {
            return Scenario::thesis(n, gamma).map_err(|e| to_py(e.into()));
        }
    }
    let path: PathBuf = obj
        .extract()
        .map_err(|_| input("scenario takes a thesis scenario name, a file path or a dict"))?;
    let shown = path.display().to_string();
    let text = std::fs::read_to_string(&path).map_err(|source| {
        to_py(CliError::Io {
            path: format!("scenario file {shown}"),
            source,
        })
    })?;
    let s = Scenario::from_json_str(&text).map_err(|source| {
        to_py(
            CliError::ScenarioFile {
                path: shown.clone(),
                source,
            }
            .ceilings_typed(),
        )
    })?;
    match gamma {
        Some(g) => with_gamma(s, g).map_err(to_py),
        None => Ok(s),
    }
}

/// Runs the cooperative-pushing closed loop of thesis ch. 5–6 (`graspless push-control`):
/// `scenario` is a thesis scenario (`"ch5-two-agent"`, `"ch5-three-agent"`,
/// `"ch6-three-agent"`, `"ch6-two-agent"`), a scenario file or a dict in its form. `gamma`
/// replaces an H∞ design's attenuation level, `rate` the control rate (Hz), `seed` the
/// disturbance's; `samples=False` records no ticks. Returns a `ControlRun` whatever its
/// status (check `tracked`); raises `ControlError` for a refused scenario or a rate that
/// cannot hold the design. Runs without the GIL.
#[pyfunction]
#[pyo3(signature = (scenario, *, gamma=None, rate=None, seed=None, samples=true))]
pub fn run_push_control(
    py: Python<'_>,
    scenario: &Bound<'_, PyAny>,
    gamma: Option<f64>,
    rate: Option<f64>,
    seed: Option<u64>,
    samples: bool,
) -> PyResult<ControlRun> {
    let gamma = crate::convert::opt_finite("gamma", gamma)?;
    let rate = crate::convert::opt_finite("rate", rate)?;
    let mut scenario = scenario_arg(scenario, gamma)?;
    if let Some(r) = rate {
        scenario.settings.rate = Some(r);
    }
    if let Some(s) = seed {
        scenario.settings.seed = s;
    }
    if !samples {
        scenario.settings.record_every = 0;
    }
    let (status, answer, tables, part, poses) = without_gil(py, move || {
        let built = scenario.build()?;
        let run = built.run()?;
        let answer = push_control_answer(&scenario, &built, &run, false)?;
        let part = Part::from_spec(&scenario.part).ok();
        let poses = run
            .samples
            .iter()
            .map(|s| (s.pose, s.desired.pose))
            .collect();
        Ok((run.status, answer, sample_tables(&run), part, poses))
    })?;
    let (rows, k, forces) = tables;
    if k == 0 && !forces.is_empty() {
        return Err(raise("Error", "inconsistent force samples"));
    }
    Ok(ControlRun {
        status,
        answer,
        part,
        poses,
        samples: table(py, CONTROL_COLUMNS.len(), rows)?.unbind(),
        forces: table(py, k.max(1), forces)?.unbind(),
    })
}
