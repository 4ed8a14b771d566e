//! The quasi-static pusher: `push` (one round finger along a polyline pushing a part on the
//! exact limit surface of its support pressure) and its result `PushResult`.

use crate::convert::{finite, json_to_py, points, pose_or_origin, table};
use crate::errors::{err, input, without_gil};
use crate::part::PyPart;
use crate::svg::Picture;
use crate::types::PyPose;
use graspless_cli::answers::{push_answer, quasi_static_support};
use graspless_geometry::Part;
use graspless_quasistatic_push::pusher::{
    ContactMode, ExactLimitSurface, Finger, PushError, PushSettings, PushSimulator, PushTrajectory,
    Pusher,
};
use nalgebra::Vector2;
use numpy::PyArray2;
use pyo3::prelude::*;
use std::sync::Arc;

/// Columns of a push trajectory: the finger's travel, the part's pose, the finger's contact
/// mode (an index into `PUSH_MODES`) and its contact force on the part (world axes, N).
pub const PUSH_COLUMNS: [&str; 7] = ["travel", "x", "y", "theta", "mode", "fx", "fy"];

/// The contact modes, in the order of their codes in a push trajectory's `mode` column.
pub const PUSH_MODES: [&str; 4] = ["separate", "stick", "slide_left", "slide_right"];

fn mode_code(m: ContactMode) -> f64 {
    match m {
        ContactMode::Separate => 0.0,
        ContactMode::Stick => 1.0,
        ContactMode::SlideLeft => 2.0,
        ContactMode::SlideRight => 3.0,
    }
}

/// A simulated push (`push`): `final_pose`, `first_contact` (finger travel at the first
/// contact, m, or None), `travel` (the path's length), `steps`, `events` (contacts made and
/// broken) and `trajectory`, an `(n, 7)` array (`PUSH_COLUMNS`) with one row per step.
#[pyclass(frozen, module = "graspless", name = "PushResult")]
pub struct PushResult {
    run: PushTrajectory,
    path: Vec<[f64; 2]>,
    travel: f64,
    part: Arc<Part>,
    answer: serde_json::Value,
    trajectory: Py<PyArray2<f64>>,
}

#[pymethods]
impl PushResult {
    /// The part's pose before the push.
    #[getter]
    fn start_pose(&self) -> PyPose {
        self.run.start_pose.into()
    }

    /// The part's pose after it.
    #[getter]
    fn final_pose(&self) -> PyPose {
        self.run.final_pose.into()
    }

    /// Finger travel at the first contact (m), None when the finger never touched.
    #[getter]
    fn first_contact(&self) -> Option<f64> {
        self.run.first_contact
    }

    /// Length of the finger's path (m).
    #[getter]
    fn travel(&self) -> f64 {
        self.travel
    }

    /// Integration steps.
    #[getter]
    fn steps(&self) -> usize {
        self.run.steps
    }

    /// Contacts made and broken: dicts `{travel, finger, made}`.
    #[getter]
    fn events<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyAny>> {
        json_to_py(py, &serde_json::to_value(&self.run.events).map_err(err)?)
    }

    /// One row per step: an `(n, 7)` read-only array (`PUSH_COLUMNS`).
    #[getter]
    fn trajectory(&self, py: Python<'_>) -> Py<PyArray2<f64>> {
        self.trajectory.clone_ref(py)
    }

    /// The command line's `graspless push` answer.
    fn to_dict<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyAny>> {
        json_to_py(py, &self.answer)
    }

    fn __repr__(&self) -> String {
        let p = self.run.final_pose;
        format!(
            "PushResult(final_pose=Pose(x={:.6}, y={:.6}, theta={:.6}), first_contact={}, steps={})",
            p.x,
            p.y,
            p.theta,
            self.run
                .first_contact
                .map_or("None".to_string(), |t| format!("{t:.6}")),
            self.run.steps
        )
    }

    /// The part before and after, its path, and the finger's path (dashed).
    fn _repr_svg_(&self) -> String {
        let mut pic = Picture::new();
        pic.part(&self.part, &self.run.start_pose, "#7f7f7f", "#d9d9d9", 0.4);
        let path: Vec<[f64; 2]> = self
            .run
            .samples
            .iter()
            .map(|s| [s.pose.x, s.pose.y])
            .collect();
        pic.path(&path, "#c55a11", false);
        pic.path(&self.path, "#404040", true);
        pic.part(&self.part, &self.run.final_pose, "#1f4e79", "#9dc3e6", 0.5);
        pic.finish("quasi-static push")
    }
}

/// Pushes `part` (its centre of mass at `start`, default the origin) with one round finger
/// of `finger_radius` (m, 0 a point) and friction `finger_friction` with the part, whose
/// centre moves along the polyline `path` `[[x, y], ...]` (world frame, m; 2 to 10 000
/// points): the quasi-static pusher on the exact limit surface of the part's support
/// pressure (Mason's minimum-power principle; `graspless push`). The support's μ does not
/// matter. Raises `PushError` for a bad path or finger, or a push beyond the step ceiling.
/// Runs without the GIL.
#[pyfunction]
#[pyo3(signature = (part, path, *, finger_radius=0.0, finger_friction=0.0, start=None))]
pub fn push(
    py: Python<'_>,
    part: &Bound<'_, PyPart>,
    path: &Bound<'_, PyAny>,
    finger_radius: f64,
    finger_friction: f64,
    start: Option<&Bound<'_, PyAny>>,
) -> PyResult<PushResult> {
    let part = crate::part::part_of(part);
    let pts = points(path, "path")?;
    if pts.len() < 2 {
        return Err(input(format!(
            "path takes at least two points (x, y), got {}",
            pts.len()
        )));
    }
    if pts.len() > Pusher::MAX_PATH_POINTS {
        return Err(input(format!(
            "path takes at most {} points, got {}",
            Pusher::MAX_PATH_POINTS,
            pts.len()
        )));
    }
    let start = pose_or_origin(start, "start")?;
    let (radius, friction) = (
        finite("finger_radius", finger_radius)?,
        finite("finger_friction", finger_friction)?,
    );
    let p = part.clone();
    let polyline: Vec<Vector2<f64>> = pts.iter().map(|q| Vector2::new(q[0], q[1])).collect();
    let (run, travel, answer, rows) = without_gil(py, move || {
        let finger = Finger::new(radius, friction)?;
        let pusher = Pusher::single(finger, polyline)?;
        let support = quasi_static_support(&p)?;
        let surface = ExactLimitSurface::new(&p, &support).map_err(PushError::from)?;
        let sim = PushSimulator::new((*p).clone(), surface, PushSettings::default())?;
        let run = sim.simulate(start, &pusher)?;
        let answer = push_answer(&run, &pusher)?;
        let mut rows = Vec::with_capacity(run.samples.len() * PUSH_COLUMNS.len());
        for s in &run.samples {
            let mode = s.modes.first().copied().unwrap_or(ContactMode::Separate);
            let f = s.forces.first().copied().unwrap_or_else(Vector2::zeros);
            rows.extend_from_slice(&[
                s.travel,
                s.pose.x,
                s.pose.y,
                s.pose.theta,
                mode_code(mode),
                f.x,
                f.y,
            ]);
        }
        Ok((run, pusher.length(), answer, rows))
    })?;
    let trajectory = table(py, PUSH_COLUMNS.len(), rows)?.unbind();
    Ok(PushResult {
        run,
        path: pts,
        travel,
        part,
        answer,
        trajectory,
    })
}
