//! `cargo xtask proptest`: the property suites with many cases.

use crate::DynResult;
use std::process::Command;

/// Runs every test of the workspace with `PROPTEST_CASES=cases` (property tests read it)
/// and `GRASPLESS_HEAVY=1` (tests with heavy variants turn them on).
pub fn run(cases: &str) -> DynResult<()> {
    let cargo = std::env::var("CARGO").unwrap_or_else(|_| "cargo".into());
    let status = Command::new(cargo)
        .args(["test", "--workspace", "--release", "--no-fail-fast"])
        .env("PROPTEST_CASES", cases)
        .env("GRASPLESS_HEAVY", "1")
        .status()?;
    if status.success() {
        Ok(())
    } else {
        Err(format!("property suites failed ({status})").into())
    }
}
