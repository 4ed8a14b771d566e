//! The crate's integration tests, one module per file, linked into one test binary
//! (one link and one copy of the dependencies' generic code instead of one per file:
//! CI minutes). Run one file's tests with `cargo test --test integration FILE::`.

mod physics;
mod planner;
mod plant;
mod props;
mod sensitivity;
mod tilted;
