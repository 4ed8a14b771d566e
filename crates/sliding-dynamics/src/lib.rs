//! # graspless-sliding-dynamics
//!
//! Free sliding under Coulomb friction and release-velocity planning (thesis ch. 4).
//! Work in progress.
