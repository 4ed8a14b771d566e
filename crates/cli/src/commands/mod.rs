//! One module per subcommand.

pub mod fence_push;
pub mod part;
pub mod push;
pub mod push_control;
pub mod run;
pub mod slide;
pub mod stable_push;
