//! The crate's integration tests, one binary (see `Cargo.toml`).

mod task;
