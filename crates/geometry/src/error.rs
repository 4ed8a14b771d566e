//! The geometry crate's error type.

use graspless_core_types::QuantityError;
use thiserror::Error;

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
    /// The part file is not valid JSON or not of a known form.
    #[error("malformed part description: {0}")]
    Format(String),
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
