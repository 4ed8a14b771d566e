//! The overhead measurement's baseline: the ch. 4 planner called from Rust in the same
//! binary, so that `python/bench/overhead.py` compares like with like (same build, same
//! machine state). Not a test: a timed script reads it.

use crate::convert::{pose, pose_or_origin};
use crate::errors::without_gil;
use crate::part::{resolve_support, PyPart};
use crate::slide::planner_settings;
use graspless_sliding_dynamics::{PlanRequest, ReleasePlanner};
use pyo3::prelude::*;
use std::time::Instant;

/// Seconds per call of exactly the Rust work `plan_slide(part, goal, start)` does (planner
/// construction and plan, default settings), over `repeats` calls; the list of each call's
/// time. Private: for `python/bench/overhead.py`.
#[pyfunction]
#[pyo3(signature = (part, goal, start=None, repeats=100))]
pub fn _rust_plan_slide_times(
    py: Python<'_>,
    part: &Bound<'_, PyPart>,
    goal: &Bound<'_, PyAny>,
    start: Option<&Bound<'_, PyAny>>,
    repeats: usize,
) -> PyResult<Vec<f64>> {
    let part = crate::part::part_of(part);
    let goal = pose(goal, "goal")?;
    let start = pose_or_origin(start, "start")?;
    let support = resolve_support(&part, None, None, None)?;
    let settings = planner_settings("trust-region", false, 300, 1e-9, 1e-9, false)?;
    let request = PlanRequest {
        start,
        goal,
        initial_guess: None,
    };
    without_gil(py, move || {
        let mut times = Vec::with_capacity(repeats);
        for _ in 0..repeats.max(1) {
            let t0 = Instant::now();
            let plan = ReleasePlanner::new(&*part, support.clone(), settings)?.plan(&request)?;
            times.push(t0.elapsed().as_secs_f64());
            std::hint::black_box(plan);
        }
        Ok(times)
    })
}
