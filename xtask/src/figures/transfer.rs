//! The whole parts transfer of Fig. 1.2: acceleration, release, slide, and its Monte Carlo spread (to come).

use super::Report;
use crate::DynResult;
use std::path::Path;

/// Draws this module's figures into `out` and appends its report rows (to come).
pub fn run(_out: &Path, _report: &mut Report) -> DynResult<()> {
    Ok(())
}
