//! The thesis's chapter 4 data: the six parts (ERRATA 12 reconstruction) and Tables 4.1–4.2.
//!
//! The parts' geometry is only in the missing Fig. 4.2; ours are documented in
//! `docs/sliding.md` and kept as JSON files in `docs/data/parts/`, embedded here so tests,
//! benches and the xtask read the same files as the CLI.

use graspless_geometry::{GeometryError, Part};
use serde::{Deserialize, Serialize};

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

/// The JSON text of one of the six parts (`None` for another name).
pub fn part_json(name: &str) -> Option<&'static str> {
    Some(match name {
        "triangle" => include_str!("../../../docs/data/parts/triangle.json"),
        "rectangle" => include_str!("../../../docs/data/parts/rectangle.json"),
        "pentagon" => include_str!("../../../docs/data/parts/pentagon.json"),
        "curved" => include_str!("../../../docs/data/parts/curved.json"),
        "step" => include_str!("../../../docs/data/parts/step.json"),
        "slope" => include_str!("../../../docs/data/parts/slope.json"),
        _ => return None,
    })
}

/// One of the six parts, parsed (`None` for another name).
pub fn part(name: &str) -> Option<Result<Part, GeometryError>> {
    part_json(name).map(Part::from_json_str)
}

/// A row of Table 4.1 as printed.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct Table41Row {
    /// Part name.
    pub part: &'static str,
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

/// Table 4.1 (Algorithm 3 from the start pose (0, 0, 0)).
pub const TABLE_4_1: [Table41Row; 6] = [
    Table41Row {
        part: "triangle",
        guess: [0.438, 0.33, 3.1],
        planned: [0.542, 0.312, 3.448],
        goal: [0.158, 0.09, 1.190],
        achieved: [0.159, 0.091, 1.19],
        iterations: 19,
    },
    Table41Row {
        part: "rectangle",
        guess: [0.525, 0.40, 4.32],
        planned: [0.646, 0.372, 3.90],
        goal: [0.228, 0.131, 1.786],
        achieved: [0.225, 0.130, 1.781],
        iterations: 7,
    },
    Table41Row {
        part: "pentagon",
        guess: [0.599, 0.299, 3.95],
        planned: [0.6268, 0.2297, 3.9594],
        goal: [0.206, 0.074, 1.587],
        achieved: [0.198, 0.072, 1.586],
        iterations: 4,
    },
    Table41Row {
        part: "curved",
        guess: [0.528, 0.263, 4.35],
        planned: [0.569, 0.208, 4.34],
        goal: [0.16, 0.057, 1.6572],
        achieved: [0.164, 0.059, 1.65],
        iterations: 5,
    },
    Table41Row {
        part: "step",
        guess: [0.55, 0.214, 3.5],
        planned: [0.685, 0.251, 3.96],
        goal: [0.236, 0.085, 1.736],
        achieved: [0.2357, 0.0853, 1.7341],
        iterations: 36,
    },
    Table41Row {
        part: "slope",
        guess: [0.45, 0.258, 2.99],
        planned: [0.553, 0.294, 3.43],
        goal: [0.162, 0.086, 1.326],
        achieved: [0.1617, 0.0859, 1.3258],
        iterations: 31,
    },
];

/// The Table 4.1 row of a part.
pub fn table_4_1(part: &str) -> Option<&'static Table41Row> {
    TABLE_4_1.iter().find(|r| r.part == part)
}

/// A row of Table 4.2 (curved part, goal (0.16, 0.057, 1.6572)) as printed.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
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

/// The goal of Table 4.2 (the curved part's Table 4.1 goal).
pub const TABLE_4_2_GOAL: [f64; 3] = [0.16, 0.057, 1.6572];

/// Table 4.2: eight initial guesses for the curved part.
pub const TABLE_4_2: [Table42Row; 8] = [
    Table42Row {
        case: 1,
        guess: [0.528, 0.28, 4.8],
        planned: [0.572, 0.206, 4.332],
        achieved: [0.1653, 0.059, 1.675],
        iterations: 9,
    },
    Table42Row {
        case: 2,
        guess: [0.528, 0.263, 4.35],
        planned: [0.569, 0.208, 4.340],
        achieved: [0.164, 0.059, 1.650],
        iterations: 5,
    },
    Table42Row {
        case: 3,
        guess: [0.528, 0.28, 4.5],
        planned: [0.549, 0.202, 4.503],
        achieved: [0.153, 0.055, 1.655],
        iterations: 3,
    },
    Table42Row {
        case: 4,
        guess: [0.55, 0.3, 4.0],
        planned: [0.57, 0.206, 4.352],
        achieved: [0.1638, 0.0581, 1.654],
        iterations: 9,
    },
    Table42Row {
        case: 5,
        guess: [0.4, 0.3, 4.0],
        planned: [0.556, 0.199, 4.477],
        achieved: [0.156, 0.055, 1.662],
        iterations: 38,
    },
    Table42Row {
        case: 6,
        guess: [0.2, 0.35, 3.0],
        planned: [0.558, 0.222, 4.423],
        achieved: [0.159, 0.062, 1.656],
        iterations: 184,
    },
    Table42Row {
        case: 7,
        guess: [0.1, 0.1, 8.0],
        planned: [0.563, 0.203, 4.416],
        achieved: [0.160, 0.057, 1.660],
        iterations: 83,
    },
    Table42Row {
        case: 8,
        guess: [0.2, 0.15, 8.0],
        planned: [0.563, 0.204, 4.410],
        achieved: [0.160, 0.057, 1.657],
        iterations: 39,
    },
];
