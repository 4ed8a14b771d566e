//! The crate's integration tests, one module per file, linked into one test binary
//! (one link and one copy of the dependencies' generic code instead of one per file:
//! CI minutes). Run one file's tests with `cargo test --test integration FILE::`.

mod contact;
mod mass;
mod platform;
mod props;
mod query;
mod support;
mod validation;
