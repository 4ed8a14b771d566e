//! Chapter 6 H-infinity cooperative pushing: Figs. 6.3-6.13 (to come).

use super::Report;
use crate::DynResult;
use std::path::Path;

/// Draws this module's figures into `out` and appends its report rows (to come).
pub fn run(_out: &Path, _report: &mut Report) -> DynResult<()> {
    Ok(())
}
