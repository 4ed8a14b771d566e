//! The geometry crate's error type.

use graspless_core_types::QuantityError;
use std::sync::Arc;
use thiserror::Error;

/// A shared, comparable [`serde_json::Error`] (so that [`GeometryError`] stays `Clone` and
/// `PartialEq`; two JSON errors are equal when their messages are).
#[derive(Debug, Clone, Error)]
#[error(transparent)]
pub struct JsonError(#[from] Arc<serde_json::Error>);

impl From<serde_json::Error> for JsonError {
    fn from(e: serde_json::Error) -> Self {
        Self(Arc::new(e))
    }
}

impl PartialEq for JsonError {
    fn eq(&self, other: &Self) -> bool {
        self.0.to_string() == other.0.to_string()
    }
}

/// A shared, comparable [`std::io::Error`] (equal when kind and message are).
#[derive(Debug, Clone, Error)]
#[error(transparent)]
pub struct IoError(#[from] Arc<std::io::Error>);

impl From<std::io::Error> for IoError {
    fn from(e: std::io::Error) -> Self {
        Self(Arc::new(e))
    }
}

impl IoError {
    /// The kind of the underlying I/O error.
    pub fn kind(&self) -> std::io::ErrorKind {
        self.0.kind()
    }
}

impl PartialEq for IoError {
    fn eq(&self, other: &Self) -> bool {
        self.0.kind() == other.0.kind() && self.0.to_string() == other.0.to_string()
    }
}

/// Why a part, boundary or contact query was refused.
#[derive(Debug, Clone, PartialEq, Error)]
pub enum GeometryError {
    /// A value is NaN, infinite, or not positive where it must be.
    #[error(transparent)]
    Quantity(#[from] QuantityError),
    /// Fewer than three distinct vertices.
    #[error("a polygon needs at least 3 distinct vertices, got {0}")]
    TooFewVertices(usize),
    /// The vertices do not bound a convex polygon.
    #[error("the polygon is not convex (turns clockwise at vertex {vertex})")]
    NonConvex {
        /// Index (in the input) of the first reflex vertex found.
        vertex: usize,
    },
    /// The vertices wind around more than once (a star polygon).
    #[error("the polygon is self-intersecting (it winds {turns} times)")]
    SelfIntersecting {
        /// Number of turns of the boundary.
        turns: i64,
    },
    /// A boundary arc whose parameter range is empty, reversed or more than one turn.
    #[error("boundary piece {piece}: arc parameter range [{u0}, {u1}] is not within one turn")]
    ArcRange {
        /// Index of the piece.
        piece: usize,
        /// Start parameter.
        u0: f64,
        /// End parameter.
        u1: f64,
    },
    /// A boundary that runs clockwise.
    #[error("the boundary runs clockwise (signed area {signed_area})")]
    Clockwise {
        /// Its signed area (negative).
        signed_area: f64,
    },
    /// Two arcs given for the same polygon edge.
    #[error("two arcs on polygon edge {edge}")]
    DuplicateArc {
        /// The edge index (input order).
        edge: usize,
    },
    /// Zero or vanishing area.
    #[error("the part has zero area")]
    Degenerate,
    /// An arc specification that cannot be built.
    #[error("invalid arc on edge {edge}: {reason}")]
    InvalidArc {
        /// The edge index.
        edge: usize,
        /// What is wrong.
        reason: String,
    },
    /// A density or thickness that is not positive somewhere on the part.
    #[error("the density field is not positive over the part (minimum {min})")]
    NonPositiveDensity {
        /// The smallest value found on the part.
        min: f64,
    },
    /// The part description is not of a known form (valid JSON, wrong content).
    #[error("malformed part description: {0}")]
    Format(String),
    /// The part file is not valid JSON (or not of the file format's shape).
    #[error("malformed part file: {0}")]
    Json(#[from] JsonError),
    /// A part file read by [`crate::Part::from_file`] that does not describe a valid part:
    /// the error names the file.
    #[error("part file {path}: {source}")]
    PartFile {
        /// The path given.
        path: String,
        /// What is wrong with it.
        source: Box<GeometryError>,
    },
    /// The part file could not be read.
    #[error("cannot read part file {path}: {source}")]
    Io {
        /// The path given.
        path: String,
        /// The I/O error.
        source: IoError,
    },
    /// A boundary point query for a point that is not on the boundary.
    #[error("point ({x}, {y}) is not on the boundary (distance {distance})")]
    NotOnBoundary {
        /// Query x.
        x: f64,
        /// Query y.
        y: f64,
        /// Its distance from the boundary.
        distance: f64,
    },
    /// Two-point contact parameters that cannot be realised.
    #[error("invalid finger spacing: {0}")]
    InvalidSpacing(String),
}
