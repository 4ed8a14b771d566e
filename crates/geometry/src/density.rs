//! Density (and pressure) fields over a part: uniform, step and linear ("slope").
//!
//! A field is piecewise linear: the part is cut into convex [`Region`]s on each of which the
//! field is `a + b · p`. A step field cuts the part along its step line into two regions.

use crate::boundary::Boundary;
use crate::GeometryError;
use graspless_core_types::{ensure_finite, Positive};
use nalgebra::Vector2;
use serde::{Deserialize, Serialize};

/// A scalar field over the plane (file coordinates): areal density in kg/m², thickness in m,
/// or pressure in Pa, depending on use.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum ScalarField {
    /// The same value everywhere.
    Uniform(f64),
    /// `below` where `normal · p < offset`, `above` elsewhere (the thesis's "step" part).
    Step {
        /// Normal of the step line.
        normal: [f64; 2],
        /// Offset of the step line along `normal`.
        offset: f64,
        /// Value on the side `normal · p < offset`.
        below: f64,
        /// Value on the other side.
        above: f64,
    },
    /// `at_origin + gradient · p` (the thesis's "slope" part).
    Linear {
        /// Value at the file origin.
        at_origin: f64,
        /// Gradient (per metre).
        gradient: [f64; 2],
    },
}

impl ScalarField {
    /// The same field multiplied by `k` (e.g. thickness × volumetric density).
    pub fn scaled(&self, k: f64) -> Self {
        match *self {
            ScalarField::Uniform(v) => ScalarField::Uniform(v * k),
            ScalarField::Step {
                normal,
                offset,
                below,
                above,
            } => ScalarField::Step {
                normal,
                offset,
                below: below * k,
                above: above * k,
            },
            ScalarField::Linear {
                at_origin,
                gradient,
            } => ScalarField::Linear {
                at_origin: at_origin * k,
                gradient: [gradient[0] * k, gradient[1] * k],
            },
        }
    }

    /// The value at `p`.
    pub fn value(&self, p: Vector2<f64>) -> f64 {
        match *self {
            ScalarField::Uniform(v) => v,
            ScalarField::Step {
                normal,
                offset,
                below,
                above,
            } => {
                if normal[0] * p.x + normal[1] * p.y < offset {
                    below
                } else {
                    above
                }
            }
            ScalarField::Linear {
                at_origin,
                gradient,
            } => at_origin + gradient[0] * p.x + gradient[1] * p.y,
        }
    }

    fn check_finite(&self) -> Result<(), GeometryError> {
        let vals: Vec<f64> = match *self {
            ScalarField::Uniform(v) => vec![v],
            ScalarField::Step {
                normal,
                offset,
                below,
                above,
            } => vec![normal[0], normal[1], offset, below, above],
            ScalarField::Linear {
                at_origin,
                gradient,
            } => vec![at_origin, gradient[0], gradient[1]],
        };
        for v in vals {
            ensure_finite("density field", v)?;
        }
        Ok(())
    }

    /// Cuts `boundary` into regions of linear density, checking that the field is positive
    /// over the whole part.
    pub fn regions(&self, boundary: &Boundary) -> Result<Vec<Region>, GeometryError> {
        self.check_finite()?;
        let regions = match *self {
            ScalarField::Uniform(v) => vec![Region::new(boundary.clone(), v, Vector2::zeros())],
            ScalarField::Linear {
                at_origin,
                gradient,
            } => vec![Region::new(
                boundary.clone(),
                at_origin,
                Vector2::from(gradient),
            )],
            ScalarField::Step {
                normal,
                offset,
                below,
                above,
            } => {
                let n = Vector2::from(normal);
                let len = Positive::named("step normal length", n.norm())?.get();
                let (n, d) = (n / len, offset / len);
                let mut out = Vec::new();
                if let Some(b) = boundary.clip(n, d) {
                    out.push(Region::new(b, below, Vector2::zeros()));
                }
                if let Some(b) = boundary.clip(-n, -d) {
                    out.push(Region::new(b, above, Vector2::zeros()));
                }
                if out.is_empty() {
                    return Err(GeometryError::Degenerate);
                }
                out
            }
        };
        for r in &regions {
            r.check_positive()?;
        }
        Ok(regions)
    }
}

/// A convex region with a linear field `a + b · p` on it.
///
/// A region used more than once (a part's own regions, a pressure's) keeps the nodes of its
/// smooth friction rule after the second use (see `support::on_part`): they depend only on
/// the boundary and the field, which the cache checks on every use, so a changed field is
/// never served stale nodes.
#[derive(Clone, Serialize, Deserialize)]
pub struct Region {
    /// The region's boundary.
    pub boundary: Boundary,
    /// Field value at the origin of the coordinates.
    pub a: f64,
    /// Field gradient.
    pub b: Vector2<f64>,
    /// The smooth friction rule's nodes, built on the second use.
    #[serde(skip)]
    fan: FanCache,
}

impl PartialEq for Region {
    /// The boundary and the field (the node cache is not part of the value).
    fn eq(&self, o: &Self) -> bool {
        self.boundary == o.boundary && self.a == o.a && self.b == o.b
    }
}

impl std::fmt::Debug for Region {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.debug_struct("Region")
            .field("boundary", &self.boundary)
            .field("a", &self.a)
            .field("b", &self.b)
            .finish()
    }
}

/// The nodes `pᵢ` and weights `wᵢ` (the field folded in) of a fan rule over a region:
/// `∫ g ρ dA ≈ Σ wᵢ g(pᵢ)`, in the order the rule visits them.
#[derive(Debug, Default)]
pub(crate) struct FanNodes {
    /// The nodes `(x, y)`.
    pub(crate) points: Vec<Vector2<f64>>,
    /// Their weights (field included).
    pub(crate) weights: Vec<f64>,
    /// Their weights without the field (the rule's own; `weights = geometric · field`, in
    /// that order): what a region with the same boundary and another field can use.
    pub(crate) geometric: Vec<f64>,
}

/// What a [`Region`] keeps of its smooth friction rule: the nodes and the region they were
/// built for (boundary pieces and field), and how often the rule was asked for.
#[derive(Default)]
struct FanCache {
    uses: std::sync::atomic::AtomicU32,
    nodes: std::sync::OnceLock<std::sync::Arc<(Region0, FanNodes)>>,
    /// The nodes of the region this one was made from with another field
    /// ([`Region::with_field`]): their points and geometric weights serve while the boundary
    /// is the same.
    borrowed: Option<std::sync::Arc<(Region0, FanNodes)>>,
    /// On the first region of a slice: the slice's second moments ([`kept_moments`]).
    moments: std::sync::OnceLock<std::sync::Arc<(Vec<Region0>, [f64; 6])>>,
}

/// The values a [`FanNodes`] was built from.
#[derive(PartialEq)]
struct Region0 {
    pieces: Vec<crate::boundary::Piece>,
    a: f64,
    b: Vector2<f64>,
}

impl Region0 {
    fn of(r: &Region) -> Self {
        Self {
            pieces: r.boundary.pieces().to_vec(),
            a: r.a,
            b: r.b,
        }
    }

    /// Whether `r` is still the region this was taken of.
    fn is(&self, r: &Region) -> bool {
        self.a == r.a && self.b == r.b && self.pieces.as_slice() == r.boundary.pieces()
    }
}

/// The moments `compute` gives for `regions`, kept on the first region after its first use
/// (for a part's own regions, whose moments every step of a slide on the moving platform
/// asks for): the same numbers, bit for bit, and computed afresh when any region of the
/// slice changed since. `compute` must depend on the regions' boundaries and fields only.
pub(crate) fn kept_moments(
    regions: &[Region],
    compute: impl Fn(&[Region]) -> [f64; 6],
) -> [f64; 6] {
    let Some(first) = regions.first() else {
        return compute(regions);
    };
    let kept = first.fan.moments.get_or_init(|| {
        std::sync::Arc::new((regions.iter().map(Region0::of).collect(), compute(regions)))
    });
    let same = kept.0.len() == regions.len() && kept.0.iter().zip(regions).all(|(k, r)| k.is(r));
    if same {
        kept.1
    } else {
        compute(regions)
    }
}

impl Clone for FanCache {
    fn clone(&self) -> Self {
        Self {
            uses: std::sync::atomic::AtomicU32::new(
                self.uses.load(std::sync::atomic::Ordering::Relaxed),
            ),
            nodes: self.nodes.clone(),
            borrowed: self.borrowed.clone(),
            moments: self.moments.clone(),
        }
    }
}

impl Region {
    /// A region with field `a + b · p`.
    pub fn new(boundary: Boundary, a: f64, b: Vector2<f64>) -> Self {
        Self {
            boundary,
            a,
            b,
            fan: FanCache::default(),
        }
    }

    /// The nodes `build` makes for this region, kept from the second call on: `None` on the
    /// first call (a cut region used once evaluates its rule directly and pays no copy) and
    /// when the region changed since the nodes were built. `build` must depend on the boundary
    /// and the field only, and evaluate the rule exactly as the caller does without nodes.
    pub(crate) fn kept_fan_nodes(
        &self,
        build: impl FnOnce(&Region) -> FanNodes,
    ) -> Option<&FanNodes> {
        use std::sync::atomic::Ordering;
        let kept = match self.fan.nodes.get() {
            Some(kept) => kept,
            None => {
                if self.fan.uses.fetch_add(1, Ordering::Relaxed) == 0 {
                    return None;
                }
                self.fan
                    .nodes
                    .get_or_init(|| std::sync::Arc::new((Region0::of(self), build(self))))
            }
        };
        kept.0.is(self).then_some(&kept.1)
    }

    /// The same boundary with the field `a + b · p`: a fresh region that uses this one's
    /// node points and geometric weights ([`Region::borrowed_fan_nodes`]), kept here now
    /// (`build` as for [`Region::kept_fan_nodes`]) unless kept already.
    pub(crate) fn with_field(
        &self,
        a: f64,
        b: Vector2<f64>,
        build: impl FnOnce(&Region) -> FanNodes,
    ) -> Self {
        let kept = self
            .fan
            .nodes
            .get_or_init(|| std::sync::Arc::new((Region0::of(self), build(self))));
        let mut r = Self::new(self.boundary.clone(), a, b);
        if kept.0.is(self) {
            r.fan.borrowed = Some(kept.clone());
        }
        r
    }

    /// The node points and geometric weights of the region this one was made from with
    /// another field ([`Region::with_field`]), if it kept them and the boundary is still
    /// theirs.
    pub(crate) fn borrowed_fan_nodes(&self) -> Option<&FanNodes> {
        let b = self.fan.borrowed.as_ref()?;
        (b.0.pieces.as_slice() == self.boundary.pieces()).then_some(&b.1)
    }

    /// The field at `p`.
    pub fn value(&self, p: Vector2<f64>) -> f64 {
        self.a + self.b.dot(&p)
    }

    /// The smallest value of the field over the region (at its support point along −b).
    pub fn min_value(&self) -> f64 {
        if self.b == Vector2::zeros() {
            self.a
        } else {
            let (_, p) = self.boundary.support(-self.b);
            self.value(p)
        }
    }

    /// Checks that the field is finite and positive over the whole region.
    pub fn check_positive(&self) -> Result<(), GeometryError> {
        ensure_finite("field value", self.a)?;
        ensure_finite("field gradient", self.b.x)?;
        ensure_finite("field gradient", self.b.y)?;
        let min = self.min_value();
        if min.partial_cmp(&0.0) != Some(std::cmp::Ordering::Greater) {
            return Err(GeometryError::NonPositiveDensity { min });
        }
        Ok(())
    }

    /// The same region with coordinates shifted so that the point `origin` becomes 0.
    pub fn recentred(&self, origin: Vector2<f64>) -> Self {
        Self::new(
            self.boundary.translated(-origin),
            self.a + self.b.dot(&origin),
            self.b,
        )
    }
}
