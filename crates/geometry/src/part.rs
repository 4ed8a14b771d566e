//! A part: a validated convex outline with a density field, its mass properties, and the
//! support friction it meets when it moves.

use crate::boundary::Boundary;
use crate::density::{Region, ScalarField};
use crate::error::JsonError;
use crate::mass::{integrate_regions, mass_properties, MassProperties};
use crate::shape::{ArcEdge, Shape};
use crate::support::SupportModel;
use crate::GeometryError;
use graspless_core_types::Positive;
use nalgebra::Vector2;
use serde::{Deserialize, Serialize};

/// A plate's thickness (m) or a part's areal density (kg/m²): a constant, or a step or
/// linear field (file coordinates), written as `{"step": {...}}` or `{"linear": {...}}`
/// like a [`ScalarField`].
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(untagged)]
pub enum Thickness {
    /// Uniform thickness (m).
    Constant(f64),
    /// A thickness field (m).
    Profile(ScalarField),
}

/// The part file's JSON form (see `docs/data-formats.md`). Exactly one of `polygon`,
/// `disk`, `ellipse`, `samples`; either `areal_density` or `volumetric_density` with
/// `thickness`.
#[derive(Debug, Clone, PartialEq, Default, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct PartSpec {
    /// Free-form name.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub name: Option<String>,
    /// Free-form description.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub description: Option<String>,
    /// Convex polygon vertices.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub polygon: Option<Vec<[f64; 2]>>,
    /// Polygon edges replaced by circular arcs.
    #[serde(default, skip_serializing_if = "Vec::is_empty")]
    pub arcs: Vec<ArcEdge>,
    /// A disk.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub disk: Option<DiskSpec>,
    /// An ellipse.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub ellipse: Option<EllipseSpec>,
    /// Samples of a convex closed curve.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub samples: Option<Vec<[f64; 2]>>,
    /// Areal density (kg/m²): a number, or a step or linear field.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub areal_density: Option<Thickness>,
    /// Volumetric density (kg/m³), with `thickness`.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub volumetric_density: Option<f64>,
    /// Thickness (m): a number or a profile.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub thickness: Option<Thickness>,
    /// The support the part rests on (the workspace's one support form,
    /// `{"mu": .., "gravity": .., "pressure": ..}`), for commands that need one.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub support: Option<SupportModel>,
}

/// A disk in a part file.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct DiskSpec {
    /// Radius (m).
    pub radius: f64,
    /// Centre (default origin).
    #[serde(default)]
    pub center: [f64; 2],
}

/// An ellipse in a part file.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct EllipseSpec {
    /// Semi-axis a (m).
    pub a: f64,
    /// Semi-axis b (m).
    pub b: f64,
    /// Centre (default origin).
    #[serde(default)]
    pub center: [f64; 2],
    /// Rotation (rad).
    #[serde(default)]
    pub rotation: f64,
}

impl PartSpec {
    /// The spec of a shape with an areal density field.
    pub fn from_shape(shape: &Shape, density: &ScalarField) -> Self {
        let mut spec = PartSpec {
            areal_density: Some(match *density {
                ScalarField::Uniform(v) => Thickness::Constant(v),
                f => Thickness::Profile(f),
            }),
            ..PartSpec::default()
        };
        match shape {
            Shape::Polygon { vertices, arcs } => {
                spec.polygon = Some(vertices.clone());
                spec.arcs = arcs.clone();
            }
            Shape::Disk { radius, center } => {
                spec.disk = Some(DiskSpec {
                    radius: *radius,
                    center: *center,
                })
            }
            Shape::Ellipse {
                a,
                b,
                center,
                rotation,
            } => {
                spec.ellipse = Some(EllipseSpec {
                    a: *a,
                    b: *b,
                    center: *center,
                    rotation: *rotation,
                })
            }
            Shape::Samples { points } => spec.samples = Some(points.clone()),
        }
        spec
    }

    /// The shape this spec describes.
    pub fn shape(&self) -> Result<Shape, GeometryError> {
        let count = [
            self.polygon.is_some(),
            self.disk.is_some(),
            self.ellipse.is_some(),
            self.samples.is_some(),
        ]
        .iter()
        .filter(|b| **b)
        .count();
        if count != 1 {
            return Err(GeometryError::Format(format!(
                "give exactly one of polygon, disk, ellipse, samples (got {count})"
            )));
        }
        if !self.arcs.is_empty() && self.polygon.is_none() {
            return Err(GeometryError::Format("arcs need a polygon".into()));
        }
        Ok(if let Some(v) = &self.polygon {
            Shape::Polygon {
                vertices: v.clone(),
                arcs: self.arcs.clone(),
            }
        } else if let Some(d) = self.disk {
            Shape::Disk {
                radius: d.radius,
                center: d.center,
            }
        } else if let Some(e) = self.ellipse {
            Shape::Ellipse {
                a: e.a,
                b: e.b,
                center: e.center,
                rotation: e.rotation,
            }
        } else {
            Shape::Samples {
                points: self.samples.clone().unwrap_or_default(),
            }
        })
    }

    /// The areal density field (kg/m²) this spec describes.
    pub fn density(&self) -> Result<ScalarField, GeometryError> {
        match (self.areal_density, self.volumetric_density, self.thickness) {
            (Some(Thickness::Constant(rho)), None, None) => Ok(ScalarField::Uniform(
                Positive::named("areal_density", rho)?.get(),
            )),
            (Some(Thickness::Profile(field)), None, None) => Ok(field),
            (None, Some(rho_v), Some(t)) => {
                let rho_v = Positive::named("volumetric_density", rho_v)?.get();
                let field = match t {
                    Thickness::Constant(t) => {
                        ScalarField::Uniform(Positive::named("thickness", t)?.get())
                    }
                    Thickness::Profile(f) => f,
                };
                Ok(field.scaled(rho_v))
            }
            _ => Err(GeometryError::Format(
                "give either areal_density, or volumetric_density with thickness".into(),
            )),
        }
    }
}

/// A validated convex part with a density field.
///
/// Its *body frame* has the axes of the part file's coordinates and its origin at the
/// centre of mass: a pose `(x, y, θ)` of the part places this frame in the world. Every
/// query below except [`Part::com`] and [`Part::file_boundary`] is in the body frame.
///
/// Serialised as its [`PartSpec`] (the part file form); deserialisation validates it.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(try_from = "PartSpec", into = "PartSpec")]
pub struct Part {
    spec: PartSpec,
    shape: Shape,
    density: ScalarField,
    support: Option<SupportModel>,
    file_boundary: Boundary,
    boundary: Boundary,
    regions: Vec<Region>,
    mass: MassProperties,
    radius: f64,
}

impl Part {
    /// Validates `shape` and `density` (areal density, kg/m², file coordinates).
    pub fn new(shape: Shape, density: ScalarField) -> Result<Self, GeometryError> {
        let file_boundary = shape.boundary()?;
        let file_regions = density.regions(&file_boundary)?;
        let mass = mass_properties(&file_regions);
        if !(mass.mass > 0.0 && mass.mass.is_finite() && mass.inertia > 0.0) {
            return Err(GeometryError::Degenerate);
        }
        let boundary = file_boundary.translated(-mass.com);
        let regions: Vec<Region> = file_regions.iter().map(|r| r.recentred(mass.com)).collect();
        let radius = boundary
            .outline(256)
            .iter()
            .map(|p| p.norm())
            .fold(0.0, f64::max);
        Ok(Self {
            spec: PartSpec::from_shape(&shape, &density),
            shape,
            density,
            support: None,
            file_boundary,
            boundary,
            regions,
            mass,
            radius,
        })
    }

    /// A convex polygon with uniform areal density `rho` (kg/m²).
    pub fn polygon(vertices: &[[f64; 2]], rho: f64) -> Result<Self, GeometryError> {
        Self::new(
            Shape::Polygon {
                vertices: vertices.to_vec(),
                arcs: Vec::new(),
            },
            ScalarField::Uniform(Positive::named("areal density", rho)?.get()),
        )
    }

    /// A disk of radius `r` centred at the file origin with uniform areal density `rho`.
    pub fn disk(r: f64, rho: f64) -> Result<Self, GeometryError> {
        Self::new(
            Shape::Disk {
                radius: r,
                center: [0.0, 0.0],
            },
            ScalarField::Uniform(Positive::named("areal density", rho)?.get()),
        )
    }

    /// Builds a part from its file form.
    pub fn from_spec(spec: &PartSpec) -> Result<Self, GeometryError> {
        let mut part = Self::new(spec.shape()?, spec.density()?)?;
        part.support = spec.support.clone();
        part.spec = spec.clone();
        Ok(part)
    }

    /// The part's file form.
    pub fn spec(&self) -> &PartSpec {
        &self.spec
    }

    /// Parses a part file (JSON).
    pub fn from_json_str(text: &str) -> Result<Self, GeometryError> {
        let spec: PartSpec = serde_json::from_str(text).map_err(JsonError::from)?;
        Self::from_spec(&spec)
    }

    /// Reads a part file; its errors name the file ([`GeometryError::Io`],
    /// [`GeometryError::PartFile`]).
    pub fn from_file(path: impl AsRef<std::path::Path>) -> Result<Self, GeometryError> {
        let path = path.as_ref();
        let text = std::fs::read_to_string(path).map_err(|e| GeometryError::Io {
            path: path.display().to_string(),
            source: e.into(),
        })?;
        Self::from_json_str(&text).map_err(|e| GeometryError::PartFile {
            path: path.display().to_string(),
            source: Box::new(e),
        })
    }

    /// The same part resting on `support` (written to its file form too).
    pub fn with_support(mut self, support: SupportModel) -> Self {
        self.spec.support = Some(support.clone());
        self.support = Some(support);
        self
    }

    /// The support from the part file, if given.
    pub fn support(&self) -> Option<&SupportModel> {
        self.support.as_ref()
    }

    /// The outline as given.
    pub fn shape(&self) -> &Shape {
        &self.shape
    }

    /// The areal density field as given (file coordinates, kg/m²).
    pub fn density(&self) -> &ScalarField {
        &self.density
    }

    /// Mass properties (centre of mass in file coordinates).
    pub fn mass_properties(&self) -> MassProperties {
        self.mass
    }

    /// Mass (kg).
    pub fn mass(&self) -> f64 {
        self.mass.mass
    }

    /// Moment of inertia about the centre of mass (kg·m²).
    pub fn inertia(&self) -> f64 {
        self.mass.inertia
    }

    /// Centre of mass in the part file's coordinates.
    pub fn com(&self) -> Vector2<f64> {
        self.mass.com
    }

    /// Largest distance from the centre of mass to the boundary (m).
    pub fn radius(&self) -> f64 {
        self.radius
    }

    /// The boundary in the body frame (origin at the centre of mass).
    pub fn boundary(&self) -> &Boundary {
        &self.boundary
    }

    /// The boundary in file coordinates.
    pub fn file_boundary(&self) -> &Boundary {
        &self.file_boundary
    }

    /// The density regions in the body frame.
    pub fn regions(&self) -> &[Region] {
        &self.regions
    }

    /// Boundary points in the body frame for drawing: `n` samples plus every corner.
    pub fn outline(&self, n: usize) -> Vec<Vector2<f64>> {
        self.boundary.outline(n)
    }

    /// Whether a body-frame point lies in the part (boundary included): on the inner side
    /// of every straight piece, and for every arc inside its ellipse or on the inner side of
    /// its chord.
    pub fn contains(&self, p: Vector2<f64>) -> bool {
        self.boundary.contains(p, 1e-12 * self.radius * self.radius)
    }

    /// The areal density at a body-frame point (kg/m²).
    pub fn density_at(&self, p: Vector2<f64>) -> f64 {
        self.density.value(p + self.mass.com)
    }

    /// ∫ f(p) ρ(p) dA over the part, `p` in the body frame (appendix A quadrature).
    pub fn integrate(&self, f: impl FnMut(Vector2<f64>) -> f64) -> f64 {
        integrate_regions(&self.regions, f)
    }

    /// ∫ f(p) dA over the part (area measure, no density), `p` in the body frame.
    pub fn integrate_area(&self, f: impl FnMut(Vector2<f64>) -> f64) -> f64 {
        let unit: Vec<Region> = self
            .regions
            .iter()
            .map(|r| Region::new(r.boundary.clone(), 1.0, Vector2::zeros()))
            .collect();
        integrate_regions(&unit, f)
    }
}

impl TryFrom<PartSpec> for Part {
    type Error = GeometryError;
    fn try_from(spec: PartSpec) -> Result<Self, Self::Error> {
        Part::from_spec(&spec)
    }
}

impl From<Part> for PartSpec {
    fn from(p: Part) -> Self {
        p.spec
    }
}
