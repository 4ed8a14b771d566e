//! Python values to the crates' types and back: poses, twists and points from tuples,
//! sequences, numpy arrays, dicts or the package's own classes; JSON answers to Python
//! objects; sample tables to read-only numpy arrays without per-element copies.

use crate::errors::input;
use crate::types::{PyPose, PyTwist};
use graspless_core_types::{Pose2, Twist2};
use numpy::ndarray::Array2;
use numpy::{IntoPyArray, PyArray2};
use pyo3::prelude::*;
use pyo3::types::{PyDict, PyString};

/// `n` finite numbers from a sequence (tuple, list, 1-D numpy array).
pub fn numbers<const N: usize>(obj: &Bound<'_, PyAny>, what: &str) -> PyResult<[f64; N]> {
    if obj.is_instance_of::<PyString>() {
        return Err(input(format!("{what} takes {N} numbers, got a string")));
    }
    let values: Vec<f64> = obj
        .extract()
        .map_err(|_| input(format!("{what} takes a sequence of {N} numbers")))?;
    if values.len() != N {
        return Err(input(format!(
            "{what} takes {N} numbers, got {}",
            values.len()
        )));
    }
    let mut out = [0.0; N];
    for (o, v) in out.iter_mut().zip(values) {
        finite(what, v)?;
        *o = v;
    }
    Ok(out)
}

/// Refuses a non-finite number, as the command line does.
pub fn finite(what: &str, v: f64) -> PyResult<f64> {
    if v.is_finite() {
        Ok(v)
    } else {
        Err(input(format!("{what}: {v} is not finite")))
    }
}

/// An optional finite number.
pub fn opt_finite(what: &str, v: Option<f64>) -> PyResult<Option<f64>> {
    v.map(|v| finite(what, v)).transpose()
}

fn dict_numbers<const N: usize>(
    d: &Bound<'_, PyDict>,
    keys: [&str; N],
    what: &str,
) -> PyResult<[f64; N]> {
    let mut out = [0.0; N];
    for (o, k) in out.iter_mut().zip(keys) {
        let v = d
            .get_item(k)?
            .ok_or_else(|| input(format!("{what}: missing {k:?} (takes {keys:?})")))?;
        let v: f64 = v
            .extract()
            .map_err(|_| input(format!("{what}: {k:?} is not a number")))?;
        *o = finite(what, v)?;
    }
    Ok(out)
}

/// A pose: a `graspless.Pose`, a dict `{x, y, theta}` or three numbers `(x, y, θ)`.
pub fn pose(obj: &Bound<'_, PyAny>, what: &str) -> PyResult<Pose2> {
    if let Ok(p) = obj.cast::<PyPose>() {
        let p = p.get();
        return Ok(Pose2::new(
            finite(what, p.x)?,
            finite(what, p.y)?,
            finite(what, p.theta)?,
        ));
    }
    let [x, y, theta] = match obj.cast::<PyDict>() {
        Ok(d) => dict_numbers(d, ["x", "y", "theta"], what)?,
        Err(_) => numbers::<3>(obj, what)?,
    };
    Ok(Pose2::new(x, y, theta))
}

/// An optional pose, the origin when `None`.
pub fn pose_or_origin(obj: Option<&Bound<'_, PyAny>>, what: &str) -> PyResult<Pose2> {
    obj.map_or(Ok(Pose2::IDENTITY), |o| pose(o, what))
}

/// A twist: a `graspless.Twist`, a dict `{vx, vy, omega}` or three numbers, whose speed
/// `|(vx, vy)|` is finite too.
pub fn twist(obj: &Bound<'_, PyAny>, what: &str) -> PyResult<Twist2> {
    let [vx, vy, omega] = if let Ok(t) = obj.cast::<PyTwist>() {
        let t = t.get();
        [t.vx, t.vy, t.omega]
    } else {
        match obj.cast::<PyDict>() {
            Ok(d) => dict_numbers(d, ["vx", "vy", "omega"], what)?,
            Err(_) => numbers::<3>(obj, what)?,
        }
    };
    for v in [vx, vy, omega] {
        finite(what, v)?;
    }
    if !vx.hypot(vy).is_finite() {
        return Err(input(format!("{what}: the speed |(vx, vy)| overflows f64")));
    }
    Ok(Twist2::new(vx, vy, omega))
}

/// Points `[[x, y], ...]`: a sequence of pairs or an `(n, 2)` array, each finite.
pub fn points(obj: &Bound<'_, PyAny>, what: &str) -> PyResult<Vec<[f64; 2]>> {
    if obj.is_instance_of::<PyString>() {
        return Err(input(format!("{what} takes [[x, y], ...], got a string")));
    }
    let rows: Vec<Bound<'_, PyAny>> = obj
        .try_iter()
        .map_err(|_| input(format!("{what} takes a sequence of (x, y) points")))?
        .collect::<PyResult<_>>()?;
    rows.iter()
        .enumerate()
        .map(|(i, r)| numbers::<2>(r, &format!("{what}[{i}]")))
        .collect()
}

/// A JSON value as a Python object (dicts, lists, floats, ints, strings, bools, `None`).
pub fn json_to_py<'py>(py: Python<'py>, v: &serde_json::Value) -> PyResult<Bound<'py, PyAny>> {
    use pyo3::types::PyList;
    use serde_json::Value;
    Ok(match v {
        Value::Null => py.None().into_bound(py),
        Value::Bool(b) => b.into_pyobject(py)?.to_owned().into_any(),
        Value::Number(n) => {
            if let Some(i) = n.as_i64() {
                i.into_pyobject(py)?.into_any()
            } else if let Some(u) = n.as_u64() {
                u.into_pyobject(py)?.into_any()
            } else {
                n.as_f64().unwrap_or(f64::NAN).into_pyobject(py)?.into_any()
            }
        }
        Value::String(s) => s.into_pyobject(py)?.into_any(),
        Value::Array(items) => {
            let list = PyList::empty(py);
            for item in items {
                list.append(json_to_py(py, item)?)?;
            }
            list.into_any()
        }
        Value::Object(map) => {
            let d = PyDict::new(py);
            for (k, item) in map {
                d.set_item(k, json_to_py(py, item)?)?;
            }
            d.into_any()
        }
    })
}

/// A Python dict (or any JSON-able object) as JSON text, through Python's `json` module
/// (`allow_nan=False`: a NaN or infinity is refused here, named).
pub fn py_to_json_text(obj: &Bound<'_, PyAny>, what: &str) -> PyResult<String> {
    let py = obj.py();
    let json = py.import("json")?;
    let kwargs = PyDict::new(py);
    kwargs.set_item("allow_nan", false)?;
    json.call_method("dumps", (obj,), Some(&kwargs))
        .and_then(|s| s.extract::<String>())
        .map_err(|e| input(format!("{what} is not JSON data: {e}")))
}

/// A table of `rows × columns` numbers (row-major) as a read-only numpy array; the vector's
/// buffer becomes the array's (no element is copied).
pub fn table<'py>(
    py: Python<'py>,
    columns: usize,
    data: Vec<f64>,
) -> PyResult<Bound<'py, PyArray2<f64>>> {
    let rows = data.len().checked_div(columns).unwrap_or(0);
    let array = Array2::from_shape_vec((rows, columns), data)
        .map_err(|e| input(format!("internal table shape: {e}")))?;
    let out = array.into_pyarray(py);
    out.getattr("flags")?.setattr("writeable", false)?;
    Ok(out)
}

/// Like [`json_to_py`], with the vocabulary typed: an object of exactly `{x, y, theta}`
/// becomes a `Pose`, `{vx, vy, omega}` a `Twist`, `{fx, fy, torque}` a `Wrench` (for
/// attribute access on results; `to_dict()` stays plain JSON).
pub fn json_to_py_typed<'py>(
    py: Python<'py>,
    v: &serde_json::Value,
) -> PyResult<Bound<'py, PyAny>> {
    use crate::types::PyWrench;
    use pyo3::types::PyList;
    use serde_json::Value;
    match v {
        Value::Object(map) => {
            let num = |k: &str| map.get(k).and_then(Value::as_f64);
            if map.len() == 3 {
                if let (Some(x), Some(y), Some(theta)) = (num("x"), num("y"), num("theta")) {
                    return Ok(Bound::new(py, PyPose::from(Pose2::new(x, y, theta)))?.into_any());
                }
                if let (Some(a), Some(b), Some(c)) = (num("vx"), num("vy"), num("omega")) {
                    return Ok(Bound::new(py, PyTwist::from(Twist2::new(a, b, c)))?.into_any());
                }
                if let (Some(a), Some(b), Some(c)) = (num("fx"), num("fy"), num("torque")) {
                    return Ok(Bound::new(
                        py,
                        PyWrench {
                            fx: a,
                            fy: b,
                            torque: c,
                        },
                    )?
                    .into_any());
                }
            }
            let d = PyDict::new(py);
            for (k, item) in map {
                d.set_item(k, json_to_py_typed(py, item)?)?;
            }
            Ok(d.into_any())
        }
        Value::Array(items) => {
            let list = PyList::empty(py);
            for item in items {
                list.append(json_to_py_typed(py, item)?)?;
            }
            Ok(list.into_any())
        }
        other => json_to_py(py, other),
    }
}

/// The attribute `name` of a result whose fields are the keys of its JSON answer.
pub fn answer_attr<'py>(
    py: Python<'py>,
    answer: &serde_json::Value,
    kind: &str,
    name: &str,
) -> PyResult<Bound<'py, PyAny>> {
    match answer.get(name) {
        Some(v) => json_to_py_typed(py, v),
        None => Err(pyo3::exceptions::PyAttributeError::new_err(format!(
            "'{kind}' object has no attribute '{name}'"
        ))),
    }
}

/// The attribute names of a result whose fields are the keys of its JSON answer, with
/// `extra` (its own methods and properties).
pub fn answer_dir(answer: &serde_json::Value, extra: &[&str]) -> Vec<String> {
    let mut names: Vec<String> = answer
        .as_object()
        .map(|m| m.keys().cloned().collect())
        .unwrap_or_default();
    names.extend(extra.iter().map(|s| s.to_string()));
    names.sort();
    names.dedup();
    names
}
