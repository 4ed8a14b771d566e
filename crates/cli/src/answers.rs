//! Each command's JSON answer built from the library's typed results: what the binary
//! prints, for other front ends that must answer in the same form (the Python package's
//! `to_dict()`). Every function refuses an answer holding a non-finite number
//! ([`CliError::NonFinite`](crate::CliError::NonFinite)), as the binary does.

pub use crate::answer::answer;
pub use crate::args::{load_part, quasi_static_support, support_for};
pub use crate::commands::fence_push::{
    fence_answer, FENCE_MAX_FINGER_RADIUS, FENCE_ORIENTATION_TOLERANCE, FENCE_POSITION_TOLERANCE,
};
pub use crate::commands::part::{part_answer, support_load_answer};
pub use crate::commands::push::{push_answer, PUSH_MAX_STEPS};
pub use crate::commands::push_control::{push_control_answer, with_gamma};
pub use crate::commands::run::transfer_answer;
pub use crate::commands::slide::{simulate_answer, slide_answer, SLIDE_MAX_TURN};
