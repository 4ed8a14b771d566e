//! Chapter 3 virtual-fence pushing: Figs. 3.15-3.23 and the referee's trajectory of a whole plan (to come).

use super::Report;
use crate::DynResult;
use std::path::Path;

/// Draws this module's figures into `out` and appends its report rows (to come).
pub fn run(_out: &Path, _report: &mut Report) -> DynResult<()> {
    Ok(())
}
