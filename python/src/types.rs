//! The workspace's vocabulary as small immutable Python classes: `Pose` `(x, y, theta)`,
//! `Twist` `(vx, vy, omega)`, `Wrench` `(fx, fy, torque)` and `GoalError`. Each unpacks like
//! a tuple (`x, y, th = plan.final_pose`), converts with `numpy.asarray`, and has `to_dict()`
//! in the command line's JSON form.

use graspless_core_types::{GoalError, Pose2, Twist2, Wrench2};
use pyo3::prelude::*;
use pyo3::types::{PyDict, PyIterator, PyTuple};

macro_rules! triple {
    ($(#[$doc:meta])* $rust:ident, $py:literal, $lib:ty,
     $a:ident = $da:literal, $b:ident = $db:literal, $c:ident = $dc:literal) => {
        $(#[$doc])*
        #[pyclass(frozen, eq, sequence, module = "graspless", name = $py)]
        #[derive(Debug, Clone, PartialEq)]
        pub struct $rust {
            #[doc = $da]
            #[pyo3(get)]
            pub $a: f64,
            #[doc = $db]
            #[pyo3(get)]
            pub $b: f64,
            #[doc = $dc]
            #[pyo3(get)]
            pub $c: f64,
        }

        #[pymethods]
        impl $rust {
            #[new]
            fn new($a: f64, $b: f64, $c: f64) -> Self {
                Self { $a, $b, $c }
            }

            fn __repr__(&self) -> String {
                format!(
                    concat!($py, "(", stringify!($a), "={:?}, ", stringify!($b), "={:?}, ",
                        stringify!($c), "={:?})"),
                    self.$a, self.$b, self.$c
                )
            }

            fn __len__(&self) -> usize {
                3
            }

            fn __getitem__(&self, i: isize) -> PyResult<f64> {
                let i = if i < 0 { i + 3 } else { i };
                match i {
                    0 => Ok(self.$a),
                    1 => Ok(self.$b),
                    2 => Ok(self.$c),
                    _ => Err(pyo3::exceptions::PyIndexError::new_err("index out of range")),
                }
            }

            fn __iter__<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyIterator>> {
                PyTuple::new(py, [self.$a, self.$b, self.$c])?.try_iter()
            }

            fn __hash__(&self) -> u64 {
                use std::hash::{Hash, Hasher};
                let mut h = std::collections::hash_map::DefaultHasher::new();
                for v in [self.$a, self.$b, self.$c] {
                    v.to_bits().hash(&mut h);
                }
                h.finish()
            }

            /// The command line's JSON form.
            fn to_dict<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyDict>> {
                let d = PyDict::new(py);
                d.set_item(stringify!($a), self.$a)?;
                d.set_item(stringify!($b), self.$b)?;
                d.set_item(stringify!($c), self.$c)?;
                Ok(d)
            }
        }
    };
}

triple!(
    /// A planar pose: the part's centre of mass `(x, y)` (m, world frame) and `theta`, the
    /// turn of the part's own axes from the world's (rad, CCW positive).
    PyPose, "Pose", Pose2,
    x = "The centre of mass's x (m, world frame).",
    y = "The centre of mass's y (m, world frame).",
    theta = "The turn of the part's axes from the world's (rad, CCW positive)."
);
triple!(
    /// A planar twist: the velocity `(vx, vy)` (m/s) of the centre of mass and the spin
    /// `omega` (rad/s, CCW positive).
    PyTwist, "Twist", Twist2,
    vx = "The centre of mass's velocity along x (m/s).",
    vy = "The centre of mass's velocity along y (m/s).",
    omega = "The spin (rad/s, CCW positive)."
);
triple!(
    /// A planar wrench: the force `(fx, fy)` (N) and the `torque` (N·m) about the centre
    /// of mass.
    PyWrench, "Wrench", Wrench2,
    fx = "The force along x (N).",
    fy = "The force along y (N).",
    torque = "The torque about the centre of mass (N·m, CCW positive)."
);

impl From<Pose2> for PyPose {
    fn from(p: Pose2) -> Self {
        Self {
            x: p.x,
            y: p.y,
            theta: p.theta,
        }
    }
}

impl From<Twist2> for PyTwist {
    fn from(t: Twist2) -> Self {
        Self {
            vx: t.vx,
            vy: t.vy,
            omega: t.omega,
        }
    }
}

impl From<Wrench2> for PyWrench {
    fn from(w: Wrench2) -> Self {
        Self {
            fx: w.fx,
            fy: w.fy,
            torque: w.torque,
        }
    }
}

/// How far a plan ends from its goal.
#[pyclass(frozen, module = "graspless", name = "GoalError")]
#[derive(Debug, Clone)]
pub struct PyGoalError {
    /// Distance between the reached and goal positions (m).
    #[pyo3(get)]
    pub position: f64,
    /// Orientation difference (rad, ≥ 0; wrapped to [0, π] when `modulo_turn`).
    #[pyo3(get)]
    pub orientation: f64,
    /// Whether orientations were compared modulo 2π.
    #[pyo3(get)]
    pub modulo_turn: bool,
}

impl From<GoalError> for PyGoalError {
    fn from(e: GoalError) -> Self {
        Self {
            position: e.position,
            orientation: e.orientation,
            modulo_turn: e.modulo_turn,
        }
    }
}

#[pymethods]
impl PyGoalError {
    fn __repr__(&self) -> String {
        format!(
            "GoalError(position={:?}, orientation={:?}, modulo_turn={})",
            self.position,
            self.orientation,
            if self.modulo_turn { "True" } else { "False" }
        )
    }

    /// Whether the error is within `position` (m) and `orientation` (rad).
    fn within(&self, position: f64, orientation: f64) -> bool {
        self.position <= position && self.orientation <= orientation
    }

    /// The command line's JSON form.
    fn to_dict<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyDict>> {
        let d = PyDict::new(py);
        d.set_item("position", self.position)?;
        d.set_item("orientation", self.orientation)?;
        d.set_item("modulo_turn", self.modulo_turn)?;
        Ok(d)
    }
}
