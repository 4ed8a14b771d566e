//! # graspless-thesis-data
//!
//! The one place that locates the workspace's data folder `docs/data/` (the thesis's parts,
//! tables, scenarios and tasks, documented in `docs/data-formats.md`) for tests, benches and
//! the xtask, so that none of them spells a relative path or embeds a file. The library crates
//! do not depend on it: they package on their own.
//!
//! ```
//! use graspless_thesis_data::{ch4, data_path};
//! assert!(data_path("parts/rectangle.json").is_file());
//! let part = ch4::part("rectangle").unwrap().unwrap();
//! assert!(part.mass() > 0.0);
//! let row = ch4::table_4_1_row("rectangle").unwrap();
//! assert_eq!(row.iterations, 7);
//! assert_eq!(ch4::table_4_2().len(), 8);
//! ```

#![warn(missing_docs)]

pub mod ch4;

use graspless_geometry::{GeometryError, Part};
use std::path::{Path, PathBuf};

/// The workspace's `docs/data/` folder.
pub fn data_dir() -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join("../../docs/data")
}

/// A path inside `docs/data/` (`data_path("parts/curved.json")`).
pub fn data_path(rel: impl AsRef<Path>) -> PathBuf {
    data_dir().join(rel)
}

/// The text of a data file. Panics with the path when it cannot be read: the data folder
/// is part of the repository, so a missing file is a broken checkout, not an input error.
pub fn read(rel: impl AsRef<Path>) -> String {
    let path = data_path(rel);
    std::fs::read_to_string(&path)
        .unwrap_or_else(|e| panic!("cannot read data file {}: {e}", path.display()))
}

/// The part file `docs/data/parts/NAME.json`, validated.
pub fn part_file(name: &str) -> Result<Part, GeometryError> {
    Part::from_json_str(&read(format!("parts/{name}.json")))
}
