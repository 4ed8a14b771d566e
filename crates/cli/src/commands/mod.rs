//! One module per subcommand.

pub mod fence_push;
pub mod part;
pub mod run;
pub mod slide;
pub mod stable_push;
