//! `graspless.Part` (a validated convex part: from a file, a dict, vertices, a disk, an
//! ellipse or boundary samples; its mass properties, outline and support load) and
//! `graspless.Support` (the one support model: μ, gravity, optional pressure).

use crate::convert::{finite, json_to_py, opt_finite, points, py_to_json_text, table, twist};
use crate::errors::{err, raise, without_gil};
use crate::svg::Picture;
use crate::types::{PyTwist, PyWrench};
use graspless_cli::answers::{load_part, part_answer, support_for};
use graspless_geometry::{FingerSpacing, Part, PartSpec, SupportModel, DEFAULT_GRAVITY};
use nalgebra::Vector2;
use numpy::PyArray2;
use pyo3::prelude::*;
use std::path::PathBuf;
use std::sync::Arc;

/// The most boundary samples `Part.outline` gives (`graspless.MAX_OUTLINE_SAMPLES`).
pub const MAX_OUTLINE_SAMPLES: usize = 100_000;

/// A validated convex part with its density field. Its body frame has the part file's axes
/// and its origin at the centre of mass: a pose `(x, y, theta)` places it in the world.
///
/// Build one with `Part.from_file(path)`, `Part.from_dict(d)` (the part-file form),
/// `Part.from_vertices(vertices, areal_density=1.0)`, `Part.disk(radius)`,
/// `Part.ellipse(a, b)` or `Part.from_samples(points)`. Attributes: `mass` (kg), `com`
/// (centre of mass in the file's frame, m), `inertia` (kg·m² about the centre of mass),
/// `radius` (m), `name`, `support` (the file's `Support` or None).
#[pyclass(frozen, module = "graspless", name = "Part")]
#[derive(Debug, Clone)]
pub struct PyPart {
    pub inner: Arc<Part>,
}

/// The part a Python argument holds.
pub fn part_of(obj: &Bound<'_, PyPart>) -> Arc<Part> {
    obj.get().inner.clone()
}

fn spec_from_json(value: serde_json::Value) -> PyResult<Part> {
    let spec: PartSpec = serde_json::from_value(value)
        .map_err(|e| raise("GeometryError", format!("invalid part: {e}")))?;
    Part::from_spec(&spec).map_err(|e| raise("GeometryError", format!("invalid part: {e}")))
}

/// The density keywords every constructor takes.
struct Density {
    areal_density: Option<f64>,
    volumetric_density: Option<f64>,
    thickness: Option<f64>,
}

/// A part from the shape fields in `obj` and the keywords every constructor takes (as
/// part-file fields: the file's validation applies).
fn build(
    mut obj: serde_json::Map<String, serde_json::Value>,
    density: Density,
    support: Option<&Bound<'_, PyAny>>,
    name: Option<String>,
) -> PyResult<PyPart> {
    use serde_json::Value;
    let Density {
        areal_density,
        volumetric_density,
        thickness,
    } = density;
    match (areal_density, volumetric_density, thickness) {
        (None, None, None) => {
            obj.insert("areal_density".into(), Value::from(1.0));
        }
        (rho, rho_v, t) => {
            if let Some(r) = rho {
                obj.insert(
                    "areal_density".into(),
                    Value::from(finite("areal_density", r)?),
                );
            }
            if let Some(r) = rho_v {
                obj.insert(
                    "volumetric_density".into(),
                    Value::from(finite("volumetric_density", r)?),
                );
            }
            if let Some(t) = t {
                obj.insert("thickness".into(), Value::from(finite("thickness", t)?));
            }
        }
    }
    if let Some(s) = support {
        let model = support_arg(s)?;
        obj.insert(
            "support".into(),
            serde_json::to_value(&model).map_err(|e| raise("Error", e.to_string()))?,
        );
    }
    if let Some(n) = name {
        obj.insert("name".into(), Value::from(n));
    }
    Ok(PyPart {
        inner: Arc::new(spec_from_json(obj.into())?),
    })
}

/// A support: a `Support`, a dict in the support form, or a number (μ, default gravity).
pub fn support_arg(obj: &Bound<'_, PyAny>) -> PyResult<SupportModel> {
    if let Ok(s) = obj.cast::<PySupport>() {
        return Ok(s.get().inner.clone());
    }
    if let Ok(mu) = obj.extract::<f64>() {
        return SupportModel::new(finite("support", mu)?, DEFAULT_GRAVITY)
            .map_err(|e| raise("GeometryError", format!("support: {e}")));
    }
    let text = py_to_json_text(obj, "support")?;
    serde_json::from_str::<SupportModel>(&text)
        .map_err(|e| raise("GeometryError", format!("support: {e}")))
}

/// The support a command uses: the part's, with `mu` / `gravity` replacing its friction and
/// gravity (as the command line's `--mu` / `--g`); `support` overrides the part's.
pub fn resolve_support(
    part: &Part,
    support: Option<&Bound<'_, PyAny>>,
    mu: Option<f64>,
    gravity: Option<f64>,
) -> PyResult<SupportModel> {
    let mu = opt_finite("mu", mu)?;
    let gravity = opt_finite("gravity", gravity)?;
    match support {
        Some(s) => {
            let base = support_arg(s)?;
            let part = part.clone().with_support(base);
            support_for(&part, mu, gravity).map_err(crate::errors::to_py)
        }
        None => support_for(part, mu, gravity).map_err(crate::errors::to_py),
    }
}

#[pymethods]
impl PyPart {
    /// Reads a part file (JSON, `docs/data-formats.md`). Raises `FileError` when it cannot
    /// be read and `GeometryError` when it describes no valid part (the command line's
    /// messages).
    #[staticmethod]
    fn from_file(path: PathBuf) -> PyResult<Self> {
        let part = load_part(&path.to_string_lossy()).map_err(crate::errors::to_py)?;
        Ok(Self {
            inner: Arc::new(part),
        })
    }

    /// A part from a dict in the part-file form (`{"polygon": [[x, y], ...],
    /// "areal_density": 1.0, "support": {"mu": 0.3}}`, see `docs/data-formats.md`).
    #[staticmethod]
    fn from_dict(d: &Bound<'_, PyAny>) -> PyResult<Self> {
        let text = py_to_json_text(d, "part")?;
        let value: serde_json::Value = serde_json::from_str(&text)
            .map_err(|e| raise("GeometryError", format!("invalid part: {e}")))?;
        Ok(Self {
            inner: Arc::new(spec_from_json(value)?),
        })
    }

    /// A part from JSON text in the part-file form.
    #[staticmethod]
    fn from_json(text: &str) -> PyResult<Self> {
        let part = Part::from_json_str(text)
            .map_err(|e| raise("GeometryError", format!("invalid part: {e}")))?;
        Ok(Self {
            inner: Arc::new(part),
        })
    }

    /// A convex polygon: `vertices` `[[x, y], ...]` (or an `(n, 2)` array, file frame, m),
    /// with `areal_density` (kg/m², default 1) or `volumetric_density` (kg/m³) and
    /// `thickness` (m); `arcs` replaces edges by circular arcs (`[{"edge": i, "radius": r}]`);
    /// `support` is a `Support`, a support dict or μ.
    #[staticmethod]
    #[pyo3(signature = (vertices, areal_density=None, *, volumetric_density=None, thickness=None, arcs=None, support=None, name=None))]
    #[allow(clippy::too_many_arguments)]
    fn from_vertices(
        vertices: &Bound<'_, PyAny>,
        areal_density: Option<f64>,
        volumetric_density: Option<f64>,
        thickness: Option<f64>,
        arcs: Option<&Bound<'_, PyAny>>,
        support: Option<&Bound<'_, PyAny>>,
        name: Option<String>,
    ) -> PyResult<Self> {
        let pts = points(vertices, "vertices")?;
        let mut obj = serde_json::Map::new();
        obj.insert("polygon".into(), serde_json::json!(pts));
        if let Some(a) = arcs {
            let text = py_to_json_text(a, "arcs")?;
            let v: serde_json::Value = serde_json::from_str(&text)
                .map_err(|e| raise("GeometryError", format!("invalid part: arcs: {e}")))?;
            obj.insert("arcs".into(), v);
        }
        build(
            obj,
            Density {
                areal_density,
                volumetric_density,
                thickness,
            },
            support,
            name,
        )
    }

    /// A disk of `radius` (m) centred at `center` (file frame).
    #[staticmethod]
    #[pyo3(signature = (radius, areal_density=None, *, center=(0.0, 0.0), volumetric_density=None, thickness=None, support=None, name=None))]
    #[allow(clippy::too_many_arguments)]
    fn disk(
        radius: f64,
        areal_density: Option<f64>,
        center: (f64, f64),
        volumetric_density: Option<f64>,
        thickness: Option<f64>,
        support: Option<&Bound<'_, PyAny>>,
        name: Option<String>,
    ) -> PyResult<Self> {
        let mut obj = serde_json::Map::new();
        obj.insert(
            "disk".into(),
            serde_json::json!({"radius": finite("radius", radius)?,
                "center": [finite("center", center.0)?, finite("center", center.1)?]}),
        );
        build(
            obj,
            Density {
                areal_density,
                volumetric_density,
                thickness,
            },
            support,
            name,
        )
    }

    /// An ellipse of semi-axes `a`, `b` (m), turned by `rotation` (rad) about `center`.
    #[staticmethod]
    #[pyo3(signature = (a, b, areal_density=None, *, center=(0.0, 0.0), rotation=0.0, volumetric_density=None, thickness=None, support=None, name=None))]
    #[allow(clippy::too_many_arguments)]
    fn ellipse(
        a: f64,
        b: f64,
        areal_density: Option<f64>,
        center: (f64, f64),
        rotation: f64,
        volumetric_density: Option<f64>,
        thickness: Option<f64>,
        support: Option<&Bound<'_, PyAny>>,
        name: Option<String>,
    ) -> PyResult<Self> {
        let mut obj = serde_json::Map::new();
        obj.insert(
            "ellipse".into(),
            serde_json::json!({"a": finite("a", a)?, "b": finite("b", b)?,
                "center": [finite("center", center.0)?, finite("center", center.1)?],
                "rotation": finite("rotation", rotation)?}),
        );
        build(
            obj,
            Density {
                areal_density,
                volumetric_density,
                thickness,
            },
            support,
            name,
        )
    }

    /// A part bounded by samples `[[x, y], ...]` of a convex closed curve.
    #[staticmethod]
    #[pyo3(signature = (samples, areal_density=None, *, volumetric_density=None, thickness=None, support=None, name=None))]
    fn from_samples(
        samples: &Bound<'_, PyAny>,
        areal_density: Option<f64>,
        volumetric_density: Option<f64>,
        thickness: Option<f64>,
        support: Option<&Bound<'_, PyAny>>,
        name: Option<String>,
    ) -> PyResult<Self> {
        let pts = points(samples, "samples")?;
        let mut obj = serde_json::Map::new();
        obj.insert("samples".into(), serde_json::json!(pts));
        build(
            obj,
            Density {
                areal_density,
                volumetric_density,
                thickness,
            },
            support,
            name,
        )
    }

    /// The same part resting on `support` (a `Support`, a support dict or μ).
    fn with_support(&self, support: &Bound<'_, PyAny>) -> PyResult<Self> {
        let s = support_arg(support)?;
        Ok(Self {
            inner: Arc::new((*self.inner).clone().with_support(s)),
        })
    }

    /// Mass (kg).
    #[getter]
    fn mass(&self) -> f64 {
        self.inner.mass()
    }

    /// Centre of mass `(x, y)` in the part file's frame (m).
    #[getter]
    fn com(&self) -> (f64, f64) {
        let c = self.inner.com();
        (c.x, c.y)
    }

    /// Moment of inertia about the centre of mass (kg·m²).
    #[getter]
    fn inertia(&self) -> f64 {
        self.inner.inertia()
    }

    /// Largest distance from the centre of mass to the boundary (m).
    #[getter]
    fn radius(&self) -> f64 {
        self.inner.radius()
    }

    /// The part file's `name`, if any.
    #[getter]
    fn name(&self) -> Option<String> {
        self.inner.spec().name.clone()
    }

    /// The support from the part file (or `with_support`), if any.
    #[getter]
    fn support(&self) -> Option<PySupport> {
        self.inner.support().map(|s| PySupport { inner: s.clone() })
    }

    /// `n` boundary samples plus every corner in the body frame (origin at the centre of
    /// mass), as an `(m, 2)` array (m). `n` from 3 to 100 000 (`MAX_OUTLINE_SAMPLES`): fewer
    /// raise `InputError`, more `TooMuchWorkError`.
    #[pyo3(signature = (n=256))]
    fn outline<'py>(&self, py: Python<'py>, n: usize) -> PyResult<Bound<'py, PyArray2<f64>>> {
        if n < 3 {
            return Err(crate::errors::input(format!(
                "outline: n must be at least 3, got {n}"
            )));
        }
        if n > MAX_OUTLINE_SAMPLES {
            return Err(crate::errors::too_much(
                "outline: n (boundary samples)",
                n as f64,
                MAX_OUTLINE_SAMPLES as f64,
            ));
        }
        let data: Vec<f64> = self
            .inner
            .outline(n)
            .iter()
            .flat_map(|p| [p.x, p.y])
            .collect();
        table(py, 2, data)
    }

    /// Whether the body-frame point `(x, y)` lies in the part (boundary included).
    fn contains(&self, point: (f64, f64)) -> bool {
        self.inner.contains(Vector2::new(point.0, point.1))
    }

    /// The command line's `graspless part` answer: `mass`, `com`, `inertia`, `support`, and
    /// with `spacing` `(x_a2, y_a2)` (m, finger A₂ relative to A₁) the two-finger
    /// `equilibria` (thesis §3.2).
    #[pyo3(signature = (spacing=None))]
    fn properties<'py>(
        &self,
        py: Python<'py>,
        spacing: Option<&Bound<'_, PyAny>>,
    ) -> PyResult<Bound<'py, PyAny>> {
        let spacing = spacing.map(spacing_arg).transpose()?;
        let part = self.inner.clone();
        let v = without_gil(py, move || part_answer(&part, spacing))?;
        json_to_py(py, &v)
    }

    /// The support's Coulomb friction on the part moving with `twist` `(vx, vy, omega)`
    /// (centre-of-mass velocity in the part's frame, m/s, and spin, rad/s): the force and
    /// torque about the centre of mass (part frame) and the dissipated power. `mu` and
    /// `gravity` replace the part's support's (eqs. (4.13)–(4.17)).
    #[pyo3(signature = (twist, *, mu=None, gravity=None, support=None))]
    fn support_load(
        &self,
        py: Python<'_>,
        twist: &Bound<'_, PyAny>,
        mu: Option<f64>,
        gravity: Option<f64>,
        support: Option<&Bound<'_, PyAny>>,
    ) -> PyResult<SupportLoad> {
        support_load_of(py, self.inner.clone(), twist, mu, gravity, support)
    }

    /// The part-file form (a dict that `Part.from_dict` reads back).
    fn to_dict<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyAny>> {
        let v = serde_json::to_value(self.inner.spec()).map_err(err)?;
        json_to_py(py, &v)
    }

    fn __repr__(&self) -> String {
        format!(
            "Part(name={:?}, mass={:.6e}, inertia={:.6e}, radius={:.4})",
            self.inner.spec().name.as_deref().unwrap_or(""),
            self.inner.mass(),
            self.inner.inertia(),
            self.inner.radius()
        )
    }

    /// The outline in the body frame (a notebook picture).
    fn _repr_svg_(&self) -> String {
        let mut pic = Picture::new();
        pic.part(
            &self.inner,
            &graspless_core_types::Pose2::IDENTITY,
            "#1f4e79",
            "#9dc3e6",
            0.5,
        );
        pic.marker([0.0, 0.0], "#c00000");
        pic.finish(&format!(
            "{}  m = {:.4} kg",
            self.inner.spec().name.as_deref().unwrap_or("part"),
            self.inner.mass()
        ))
    }
}

/// A finger spacing `(x_a2, y_a2)`.
pub fn spacing_arg(obj: &Bound<'_, PyAny>) -> PyResult<FingerSpacing> {
    let [x, y] = crate::convert::numbers::<2>(obj, "spacing")?;
    FingerSpacing::new(x, y).map_err(|e| raise("GeometryError", format!("spacing: {e}")))
}

/// The support's friction load on a moving part (what `graspless support-load` prints).
#[pyclass(frozen, module = "graspless", name = "SupportLoad")]
pub struct SupportLoad {
    /// The twist asked for (part frame).
    #[pyo3(get)]
    twist: Py<PyTwist>,
    /// Force (part frame, N) and torque about the centre of mass (N·m).
    #[pyo3(get)]
    wrench: Py<PyWrench>,
    /// Dissipated power (W, ≥ 0).
    #[pyo3(get)]
    power: f64,
    /// The support used.
    #[pyo3(get)]
    support: Py<PySupport>,
    answer: serde_json::Value,
}

#[pymethods]
impl SupportLoad {
    /// The command line's JSON form.
    fn to_dict<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyAny>> {
        json_to_py(py, &self.answer)
    }

    fn __repr__(&self, py: Python<'_>) -> String {
        let w = self.wrench.get();
        let _ = py;
        format!(
            "SupportLoad(fx={:.6e}, fy={:.6e}, torque={:.6e}, power={:.6e})",
            w.fx, w.fy, w.torque, self.power
        )
    }
}

/// `graspless.support_load(part, twist, ...)`.
pub fn support_load_of(
    py: Python<'_>,
    part: Arc<Part>,
    twist_obj: &Bound<'_, PyAny>,
    mu: Option<f64>,
    gravity: Option<f64>,
    support: Option<&Bound<'_, PyAny>>,
) -> PyResult<SupportLoad> {
    let t = twist(twist_obj, "twist")?;
    let model = resolve_support(&part, support, mu, gravity)?;
    let m = model.clone();
    let (wrench, power, answer) = without_gil(py, move || {
        let answer = graspless_cli::answers::support_load_answer(&part, m.clone(), t)?;
        Ok((m.load(&part, &t), m.power(&part, &t), answer))
    })?;
    Ok(SupportLoad {
        twist: Py::new(py, PyTwist::from(t))?,
        wrench: Py::new(py, PyWrench::from(wrench))?,
        power,
        support: Py::new(py, PySupport { inner: model })?,
        answer,
    })
}

/// The support a part rests on: Coulomb friction `mu`, `gravity` (m/s², default 9.8) and
/// optionally a pressure distribution (from a dict in the support form, see
/// `docs/data-formats.md`).
#[pyclass(frozen, module = "graspless", name = "Support")]
#[derive(Debug, Clone)]
pub struct PySupport {
    pub inner: SupportModel,
}

#[pymethods]
impl PySupport {
    /// Uniform support under the part's weight: friction `mu` (> 0) and `gravity` (> 0).
    #[new]
    #[pyo3(signature = (mu, gravity=DEFAULT_GRAVITY))]
    fn new(mu: f64, gravity: f64) -> PyResult<Self> {
        SupportModel::new(mu, gravity)
            .map(|inner| Self { inner })
            .map_err(|e| raise("GeometryError", format!("support: {e}")))
    }

    /// A support from its dict form (`{"mu": 0.3, "gravity": 9.8, "pressure": ...}`).
    #[staticmethod]
    fn from_dict(d: &Bound<'_, PyAny>) -> PyResult<Self> {
        if d.extract::<f64>().is_ok() {
            return Err(crate::errors::input("Support.from_dict takes a dict"));
        }
        support_arg(d).map(|inner| Self { inner })
    }

    /// Friction coefficient μ.
    #[getter]
    fn mu(&self) -> f64 {
        self.inner.mu()
    }

    /// Gravity (m/s²).
    #[getter]
    fn gravity(&self) -> f64 {
        self.inner.gravity()
    }

    /// The same support with friction `mu`.
    fn with_mu(&self, mu: f64) -> PyResult<Self> {
        self.inner
            .with_mu(mu)
            .map(|inner| Self { inner })
            .map_err(|e| raise("GeometryError", format!("support: {e}")))
    }

    /// The dict form.
    fn to_dict<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyAny>> {
        let v = serde_json::to_value(&self.inner).map_err(err)?;
        json_to_py(py, &v)
    }

    fn __repr__(&self) -> String {
        format!(
            "Support(mu={:?}, gravity={:?}{})",
            self.inner.mu(),
            self.inner.gravity(),
            if self.inner.pressure().is_some() {
                ", pressure=..."
            } else {
                ""
            }
        )
    }
}
