//! The crate's integration tests, one binary (see `Cargo.toml`).

mod identify;
mod stage3;
mod task;
mod within_reach;
