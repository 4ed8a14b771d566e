//! # graspless — the Python package
//!
//! The extension module `graspless._graspless`, built by maturin from this crate and
//! re-exported by the pure-Python package `graspless` (python/graspless). Every function
//! calls the workspace's crates (nothing is re-implemented); every result keeps the crate's
//! typed result and answers `to_dict()` in the command line's JSON form
//! ([`graspless_cli::answers`]). Long work runs without the GIL; errors map to the
//! `graspless.Error` hierarchy with the command line's messages (see `errors`).
//!
//! Build and install: `pip install ./python` (or `maturin develop -m python/Cargo.toml`).
//! See `docs/python.md`.

mod bench;
mod control;
mod convert;
mod errors;
mod fence;
mod part;
mod push;
mod slide;
mod stable_push;
mod svg;
mod transfer;
mod types;

use pyo3::prelude::*;

/// The extension module.
#[pymodule]
fn _graspless(m: &Bound<'_, PyModule>) -> PyResult<()> {
    m.add("__version__", env!("CARGO_PKG_VERSION"))?;
    m.add_class::<types::PyPose>()?;
    m.add_class::<types::PyTwist>()?;
    m.add_class::<types::PyWrench>()?;
    m.add_class::<types::PyGoalError>()?;
    m.add_class::<part::PyPart>()?;
    m.add_class::<part::PySupport>()?;
    m.add_class::<part::SupportLoad>()?;
    m.add_class::<slide::SlidePlan>()?;
    m.add_class::<slide::SlideResult>()?;
    m.add_class::<stable_push::PyStablePushPlan>()?;
    m.add_class::<fence::PyFencePlan>()?;
    m.add_class::<push::PushResult>()?;
    m.add_class::<control::ControlRun>()?;
    m.add_class::<transfer::TransferResult>()?;
    m.add("SLIDE_COLUMNS", slide::SLIDE_COLUMNS)?;
    m.add("STABLE_PUSH_COLUMNS", stable_push::STABLE_PUSH_COLUMNS)?;
    m.add("FENCE_COLUMNS", fence::FENCE_COLUMNS)?;
    m.add("PUSH_COLUMNS", push::PUSH_COLUMNS)?;
    m.add("PUSH_MODES", push::PUSH_MODES)?;
    m.add("CONTROL_COLUMNS", control::CONTROL_COLUMNS)?;
    m.add("TRANSFER_COLUMNS", transfer::TRANSFER_COLUMNS)?;
    m.add("MONTE_CARLO_COLUMNS", transfer::MONTE_CARLO_COLUMNS)?;
    m.add("SCENARIOS", graspless_cooperative_control::SCENARIOS)?;
    m.add("HISTORY_COLUMNS", slide::HISTORY_COLUMNS)?;
    m.add("DEFAULT_GRAVITY", graspless_geometry::DEFAULT_GRAVITY)?;
    m.add("MAX_OUTLINE_SAMPLES", part::MAX_OUTLINE_SAMPLES)?;
    m.add(
        "MAX_TRAJECTORY_SAMPLES",
        stable_push::MAX_TRAJECTORY_SAMPLES,
    )?;
    m.add_function(wrap_pyfunction!(slide::plan_slide, m)?)?;
    m.add_function(wrap_pyfunction!(slide::simulate_slide, m)?)?;
    m.add_function(wrap_pyfunction!(support_load, m)?)?;
    m.add_function(wrap_pyfunction!(stable_push::plan_stable_push, m)?)?;
    m.add_function(wrap_pyfunction!(fence::plan_fence_push, m)?)?;
    m.add_function(wrap_pyfunction!(push::push, m)?)?;
    m.add_function(wrap_pyfunction!(control::run_push_control, m)?)?;
    m.add_function(wrap_pyfunction!(transfer::run_transfer, m)?)?;
    m.add_function(wrap_pyfunction!(bench::_rust_plan_slide_times, m)?)?;
    Ok(())
}

/// The support's Coulomb friction on `part` moving with `twist` `(vx, vy, omega)` (centre
/// of mass velocity in the part's frame, m/s, and spin, rad/s): force (part frame, N),
/// torque about the centre of mass (N·m) and dissipated power (W), eqs. (4.13)–(4.17).
/// `mu` / `gravity` replace the part's support's (`graspless support-load`).
#[pyfunction]
#[pyo3(signature = (part, twist, *, mu=None, gravity=None, support=None))]
fn support_load(
    py: Python<'_>,
    part: &Bound<'_, part::PyPart>,
    twist: &Bound<'_, PyAny>,
    mu: Option<f64>,
    gravity: Option<f64>,
    support: Option<&Bound<'_, PyAny>>,
) -> PyResult<part::SupportLoad> {
    part::support_load_of(py, part::part_of(part), twist, mu, gravity, support)
}
