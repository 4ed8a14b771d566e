//! Chapter 5 cooperative pushing with a known pressure distribution: Figs. 5.3-5.5 (to come).

use super::Report;
use crate::DynResult;
use std::path::Path;

/// Draws this module's figures into `out` and appends its report rows (to come).
pub fn run(_out: &Path, _report: &mut Report) -> DynResult<()> {
    Ok(())
}
