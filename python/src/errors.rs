//! Rust errors to Python exceptions: each crate's typed error (as the command line labels it,
//! [`CliError`]) maps to one class of `graspless._errors`, with the message the command line
//! prints after `graspless:`; work beyond a documented ceiling, whichever crate refused it,
//! is `graspless.TooMuchWorkError`. Panics become `graspless.InternalError`, never a crash.

use graspless_cli::CliError;
use pyo3::exceptions::PyRuntimeError;
use pyo3::prelude::*;
use pyo3::sync::PyOnceLock;
use pyo3::types::PyModule;
use std::panic::{catch_unwind, AssertUnwindSafe};

static ERRORS: PyOnceLock<Py<PyModule>> = PyOnceLock::new();

/// The exception class `name` of `graspless._errors`.
fn class<'py>(py: Python<'py>, name: &str) -> PyResult<Bound<'py, PyAny>> {
    let module =
        ERRORS.get_or_try_init(py, || py.import("graspless._errors").map(|m| m.unbind()))?;
    module.bind(py).getattr(name)
}

/// A `graspless.<name>` exception with `message`.
pub fn raise(name: &str, message: impl Into<String>) -> PyErr {
    let message = one_line(&message.into());
    Python::attach(|py| match class(py, name) {
        Ok(cls) => match cls.call1((message.clone(),)) {
            Ok(e) => PyErr::from_value(e),
            Err(e) => e,
        },
        Err(_) => PyRuntimeError::new_err(message),
    })
}

/// Work beyond the binding's documented `ceiling` for `what` (`graspless.TooMuchWorkError`,
/// the command line's [`CliError::TooMuchWork`]).
pub fn too_much(what: &str, value: f64, ceiling: f64) -> PyErr {
    to_py(CliError::TooMuchWork {
        what: what.to_string(),
        value: Some(value),
        ceiling,
    })
}

/// A refused argument (`graspless.InputError`).
pub fn input(message: impl Into<String>) -> PyErr {
    raise("InputError", message)
}

/// Whitespace collapsed to single spaces: the command line's one-line messages.
fn one_line(s: &str) -> String {
    s.split_whitespace().collect::<Vec<_>>().join(" ")
}

/// The class of a command-line error: by the crate it comes from, a geometric refusal inside
/// a method crate's error as `GeometryError`.
fn class_name(e: &CliError) -> &'static str {
    use graspless_quasistatic_push::pusher::PushError;
    use graspless_quasistatic_push::stable_push::StablePushError;
    use graspless_quasistatic_push::virtual_fence::FenceError;
    use graspless_sliding_dynamics::SlidingError;
    use graspless_transfer::TransferError;
    match e {
        CliError::Usage(_) => "InputError",
        CliError::TooMuchWork { .. } => "TooMuchWorkError",
        CliError::Io { .. } => "FileError",
        CliError::Part { .. } | CliError::Argument { .. } => "GeometryError",
        CliError::StablePush(StablePushError::Geometry(_))
        | CliError::Fence(FenceError::Geometry(_))
        | CliError::Push(PushError::Geometry(_))
        | CliError::Sliding(SlidingError::Geometry(_))
        | CliError::Transfer(TransferError::Geometry(_)) => "GeometryError",
        CliError::Transfer(TransferError::Io { .. }) => "FileError",
        CliError::StablePush(_) => "StablePushError",
        CliError::Fence(_) => "FenceError",
        CliError::Push(_) => "PushError",
        CliError::Control(_) | CliError::ScenarioFile { .. } => "ControlError",
        CliError::Transfer(_) => "TransferError",
        CliError::Sliding(_) => "SlidingError",
        CliError::NonFinite { .. } => "OutOfRangeError",
        CliError::Serialise(_) | CliError::NotReached { .. } => "Error",
    }
}

/// The Python exception of a command-line error.
pub fn to_py(e: CliError) -> PyErr {
    raise(class_name(&e), e.to_string())
}

/// Anything the command line would report, as its Python exception.
pub fn err<E: Into<CliError>>(e: E) -> PyErr {
    to_py(e.into())
}

/// Runs `work` without the GIL (other Python threads run meanwhile); a panic inside becomes
/// `graspless.InternalError`.
pub fn without_gil<T, F>(py: Python<'_>, work: F) -> PyResult<T>
where
    F: Send + FnOnce() -> Result<T, CliError>,
    T: Send,
{
    let outcome = py.detach(|| catch_unwind(AssertUnwindSafe(work)));
    match outcome {
        Ok(Ok(v)) => Ok(v),
        Ok(Err(e)) => Err(to_py(e)),
        Err(panic) => {
            let what = panic
                .downcast_ref::<&str>()
                .map(|s| s.to_string())
                .or_else(|| panic.downcast_ref::<String>().cloned())
                .unwrap_or_else(|| "unknown panic".into());
            Err(raise(
                "InternalError",
                format!("internal error (a bug, please report it): {what}"),
            ))
        }
    }
}
