//! The thesis's chapter 4 data: the six parts (ERRATA 12: our reconstruction, documented in
//! `docs/sliding.md`, files in `docs/data/parts/`) and Tables 4.1–4.2
//! (`docs/data/thesis/ch4.json`), as printed.

use graspless_geometry::{GeometryError, Part};
use serde::Deserialize;
use std::sync::OnceLock;

/// Coulomb friction of the support (§4.3.1).
pub const MU: f64 = 0.11;
/// Gravity (§4.3.1, m/s²).
pub const G: f64 = 9.8;
/// Density of aluminium (kg/m³); ρ(x, y) = 2700 z(x, y).
pub const ALUMINIUM_DENSITY: f64 = 2700.0;
/// The curved part's mass from the thesis's pentagon approximation (kg).
pub const CURVED_MASS: f64 = 0.111;
/// The curved part's inertia about the COM from the thesis (kg·m²).
pub const CURVED_INERTIA: f64 = 8.271e-5;
/// The thesis's bounds (4.66) for the curved part (m/s, m/s, rad/s).
pub const CURVED_BOUNDS: [f64; 3] = [0.5873, 0.3506, 10.885];

/// The six parts of Fig. 4.2, in the thesis's order.
pub const PART_NAMES: [&str; 6] = [
    "triangle",
    "rectangle",
    "pentagon",
    "curved",
    "step",
    "slope",
];

/// One of the six parts, parsed (`None` for another name).
pub fn part(name: &str) -> Option<Result<Part, GeometryError>> {
    PART_NAMES.contains(&name).then(|| crate::part_file(name))
}

/// A row of Table 4.1 as printed.
#[derive(Debug, Clone, PartialEq, Deserialize)]
pub struct Table41Row {
    /// Part name.
    pub part: String,
    /// Initial guess G (Ẋ, Ẏ, θ̇) (m/s, m/s, rad/s).
    pub guess: [f64; 3],
    /// Planned velocity P.
    pub planned: [f64; 3],
    /// Goal displacement Go (m, m, rad) from (0, 0, 0).
    pub goal: [f64; 3],
    /// Achieved displacement A.
    pub achieved: [f64; 3],
    /// Iterations of Algorithm 3.
    pub iterations: u32,
}

/// A row of Table 4.2 (curved part, goal [`table_4_2_goal`]) as printed.
#[derive(Debug, Clone, PartialEq, Deserialize)]
pub struct Table42Row {
    /// Case number.
    pub case: u32,
    /// Initial guess (Ẋ, Ẏ, θ̇).
    pub guess: [f64; 3],
    /// Planned velocity.
    pub planned: [f64; 3],
    /// Achieved displacement (m, m, rad; the header prints "(m)" for θ_f).
    pub achieved: [f64; 3],
    /// Iterations.
    pub iterations: u32,
}

#[derive(Deserialize)]
struct Tables {
    table_4_1: Vec<Table41Row>,
    table_4_2_goal: [f64; 3],
    table_4_2: Vec<Table42Row>,
}

fn tables() -> &'static Tables {
    static TABLES: OnceLock<Tables> = OnceLock::new();
    TABLES.get_or_init(|| {
        serde_json::from_str(&crate::read("thesis/ch4.json"))
            .unwrap_or_else(|e| panic!("data file thesis/ch4.json: {e}"))
    })
}

/// Table 4.1 (Algorithm 3 from the start pose (0, 0, 0)), in the thesis's part order.
pub fn table_4_1() -> &'static [Table41Row] {
    &tables().table_4_1
}

/// The Table 4.1 row of a part.
pub fn table_4_1_row(part: &str) -> Option<&'static Table41Row> {
    table_4_1().iter().find(|r| r.part == part)
}

/// The goal of Table 4.2 (the curved part's Table 4.1 goal).
pub fn table_4_2_goal() -> [f64; 3] {
    tables().table_4_2_goal
}

/// Table 4.2: eight initial guesses for the curved part.
pub fn table_4_2() -> &'static [Table42Row] {
    &tables().table_4_2
}
