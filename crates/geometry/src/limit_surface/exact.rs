//! The exact limit surface: the friction integral of the support's pressure.

use super::{LimitSurface, LimitSurfaceError};
use crate::density::Region;
use crate::support::friction_wrench;
use crate::{Part, SupportModel};
use graspless_core_types::{FrictionCoefficient, Twist2, Wrench2};

/// The friction integral (4.13)–(4.14) itself: [`SupportModel::load`] of a part on its
/// support, or the integral of a given pressure made of convex regions with linear fields.
#[derive(Debug, Clone)]
pub struct ExactLimitSurface {
    source: Source,
    scale: f64,
    limit: f64,
}

#[derive(Debug, Clone)]
enum Source {
    Support(Box<(Part, SupportModel)>),
    Regions { regions: Vec<Region>, mu: f64 },
}

impl ExactLimitSurface {
    /// The limit surface of `part` on `support` ([`SupportModel::load`]).
    pub fn new(part: &Part, support: &SupportModel) -> Result<Self, LimitSurfaceError> {
        let support = support.clone();
        let limit = support
            .load(part, &Twist2::new(1.0, 0.0, 0.0))
            .force()
            .norm();
        Self::checked(
            Source::Support(Box::new((part.clone(), support))),
            part.radius(),
            limit,
        )
    }

    /// The limit surface of a pressure `regions` (normal load per area, Pa, on convex regions
    /// in the part's body frame: centre of mass at the origin) with friction coefficient
    /// `mu`, for a part of radius `part.radius()`. Every region's field must be finite and
    /// positive over it. (The regions need not cover the part: a pressure concentrated on
    /// a sub-region is the integral over it.)
    pub fn from_regions(
        part: &Part,
        regions: Vec<Region>,
        mu: f64,
    ) -> Result<Self, LimitSurfaceError> {
        let mu = FrictionCoefficient::new(mu)
            .map_err(crate::GeometryError::from)?
            .get();
        if regions.is_empty() {
            return Err(LimitSurfaceError::Degenerate("no pressure region"));
        }
        for r in &regions {
            r.check_positive()?;
        }
        let scale = part.radius();
        let limit = (friction_wrench(&regions, &Twist2::new(1.0, 0.0, 0.0), scale) * mu)
            .force()
            .norm();
        Self::checked(Source::Regions { regions, mu }, scale, limit)
    }

    fn checked(source: Source, scale: f64, limit: f64) -> Result<Self, LimitSurfaceError> {
        if !(limit.is_finite() && limit > 0.0) {
            return Err(LimitSurfaceError::Degenerate(
                "the friction limit is not finite and positive",
            ));
        }
        Ok(Self {
            source,
            scale,
            limit,
        })
    }
}

impl LimitSurface for ExactLimitSurface {
    fn load(&self, body_twist: &Twist2) -> Wrench2 {
        match &self.source {
            Source::Support(b) => b.1.load(&b.0, body_twist),
            Source::Regions { regions, mu } => {
                friction_wrench(regions, body_twist, self.scale) * *mu
            }
        }
    }

    fn length_scale(&self) -> f64 {
        self.scale
    }

    fn force_limit(&self) -> f64 {
        self.limit
    }
}
