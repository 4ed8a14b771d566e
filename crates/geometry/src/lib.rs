//! Geometry (in progress).
