//! Figures and report rows of thesis chapter 4.

use super::Report;
use crate::DynResult;
use std::path::Path;

/// Draws this chapter's figures into `out` and appends its report rows.
pub fn run(_out: &Path, _report: &mut Report) -> DynResult<()> {
    Ok(())
}
