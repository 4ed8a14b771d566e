//! What pushes: round fingers at fixed offsets in a rigid agent frame that translates along
//! a polyline (one finger on a path is a frame with one finger at its origin).

use super::PushError;
use nalgebra::Vector2;
use serde::{Deserialize, Serialize};

/// A round finger: its radius and its Coulomb friction with the part.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct Finger {
    /// Radius (m, ≥ 0; 0 is a point finger, modelled as a disk of
    /// [`Finger::POINT_RADIUS`] so that its normal is defined at the part's corners).
    pub radius: f64,
    /// Finger–part friction coefficient μ_f (≥ 0; 0 is frictionless).
    pub friction: f64,
}

impl Finger {
    /// The radius (m) a point finger is given internally.
    pub const POINT_RADIUS: f64 = 1e-7;

    /// A finger of `radius` (m, finite, ≥ 0) and `friction` (finite, ≥ 0).
    pub fn new(radius: f64, friction: f64) -> Result<Self, PushError> {
        Self { radius, friction }.validate()
    }

    /// Checks the radius and friction; returns the checked copy.
    pub fn validate(&self) -> Result<Self, PushError> {
        for (name, v) in [
            ("finger radius", self.radius),
            ("finger friction", self.friction),
        ] {
            if !(v.is_finite() && v >= 0.0) {
                return Err(PushError::setting(
                    name,
                    format!("must be finite and ≥ 0, got {v}"),
                ));
            }
        }
        Ok(*self)
    }

    /// The radius used for contact geometry (m).
    pub fn effective_radius(&self) -> f64 {
        self.radius.max(Self::POINT_RADIUS)
    }
}

/// Fingers at fixed world-axis offsets from an agent frame origin that moves along a
/// polyline at unit speed (travel `s` = arc length along the polyline): finger `i` is at
/// `path(s) + offsets[i]`. The fence's two fingers are one such frame; a single pusher is a
/// frame with one finger at offset zero.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct Pusher {
    fingers: Vec<(Vector2<f64>, Finger)>,
    path: Vec<Vector2<f64>>,
}

impl Pusher {
    /// Most fingers of one pusher (the mode search tries `3^k` combinations per contact
    /// set of `k` touching fingers).
    pub const MAX_FINGERS: usize = 4;
    /// Most points of one path.
    pub const MAX_PATH_POINTS: usize = 10_000;

    /// Fingers at `offsets` (world axes, m) from a frame origin moving along the polyline
    /// `path` (world, m; at least one point, each finite; repeated points are dropped).
    pub fn new(
        fingers: Vec<(Vector2<f64>, Finger)>,
        path: Vec<Vector2<f64>>,
    ) -> Result<Self, PushError> {
        if fingers.is_empty() {
            return Err(PushError::setting(
                "fingers",
                "a pusher needs a finger".into(),
            ));
        }
        if fingers.len() > Self::MAX_FINGERS {
            return Err(PushError::Ceiling {
                what: "fingers",
                max: Self::MAX_FINGERS,
                got: fingers.len(),
            });
        }
        if path.len() > Self::MAX_PATH_POINTS {
            return Err(PushError::Ceiling {
                what: "path points",
                max: Self::MAX_PATH_POINTS,
                got: path.len(),
            });
        }
        for (o, f) in &fingers {
            f.validate()?;
            if !o.iter().all(|v| v.is_finite()) {
                return Err(PushError::setting(
                    "finger offset",
                    format!("must be finite, got ({}, {})", o.x, o.y),
                ));
            }
        }
        let mut clean: Vec<Vector2<f64>> = Vec::with_capacity(path.len());
        for p in path {
            if !p.iter().all(|v| v.is_finite()) {
                return Err(PushError::setting(
                    "path",
                    format!("points must be finite, got ({}, {})", p.x, p.y),
                ));
            }
            if clean.last() != Some(&p) {
                clean.push(p);
            }
        }
        if clean.is_empty() {
            return Err(PushError::setting(
                "path",
                "needs at least one point".into(),
            ));
        }
        Ok(Self {
            fingers,
            path: clean,
        })
    }

    /// One finger whose centre follows the polyline `path`.
    pub fn single(finger: Finger, path: Vec<Vector2<f64>>) -> Result<Self, PushError> {
        Self::new(vec![(Vector2::zeros(), finger)], path)
    }

    /// The fingers and their offsets.
    pub fn fingers(&self) -> &[(Vector2<f64>, Finger)] {
        &self.fingers
    }

    /// The frame origin's path.
    pub fn path(&self) -> &[Vector2<f64>] {
        &self.path
    }

    /// The total travel (m).
    pub fn length(&self) -> f64 {
        self.path.windows(2).map(|w| (w[1] - w[0]).norm()).sum()
    }
}
