//! `cargo xtask sliding-bench`: robustness of the release-velocity planners (thesis ch. 4).

use crate::DynResult;
use std::path::Path;

/// Runs the benchmark over `goals` random goals per part and writes its table under `out`.
pub fn run(_goals: usize, _out: &Path) -> DynResult<()> {
    Err("sliding-bench is not implemented yet".into())
}
